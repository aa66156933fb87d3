#include "molsph/driver/checkpoint.hpp"

#include <cstring>
#include <type_traits>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/io/atomic_file.hpp"
#include "molsph/io/input_file.hpp"

namespace molsph {
namespace {

constexpr std::uint32_t kByteOrderMarker = 0x01020304;

class Writer {
 public:
  template <class T>
  void raw(T value) {
    static_assert(std::is_trivially_copyable_v<T> && (sizeof(T) == 8 || sizeof(T) == 4));
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void i64(long v) { raw(static_cast<std::int64_t>(v)); }
  void u64(std::size_t v) { raw(static_cast<std::uint64_t>(v)); }
  void f64(double v) { raw(v); }
  void str(std::string_view s) {
    u64(s.size());
    out_.append(s);
  }
  void vec(const std::vector<double>& v) {
    u64(v.size());
    for (double x : v) f64(x);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

/// Reads the payload; every read is bounds-checked, so a crafted or damaged file (one that
/// passed the checksum by chance or by design) cannot read past the end or allocate wildly.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& source) : in_(bytes), source_(source) {}
  template <class T>
  T raw(const char* field) {
    need(sizeof(T), field);
    T value;
    std::memcpy(&value, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  long i64(const char* field) { return static_cast<long>(raw<std::int64_t>(field)); }
  std::size_t count(const char* field, std::size_t item_bytes) {
    const auto n = raw<std::uint64_t>(field);
    if (item_bytes > 0 && n > (in_.size() - at_) / item_bytes) fail(field);
    return static_cast<std::size_t>(n);
  }
  double f64(const char* field) { return raw<double>(field); }
  std::string str(const char* field) {
    const std::size_t n = count(field, 1);
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  std::vector<double> vec(const char* field) {
    std::vector<double> v(count(field, 8));
    for (double& x : v) x = f64(field);
    return v;
  }
  void finish() const {
    if (at_ != in_.size())
      throw InputError(fmt::format("checkpoint '{}' is corrupt: {} bytes after the last field", source_,
                                   in_.size() - at_));
  }

 private:
  void need(std::size_t n, const char* field) const {
    if (n > in_.size() - at_) fail(field);
  }
  [[noreturn]] void fail(const char* field) const {
    throw InputError(fmt::format("checkpoint '{}' is corrupt: field '{}' runs past the end of its payload", source_,
                                 field));
  }
  std::string_view in_;
  const std::string& source_;
  std::size_t at_ = 0;
};

template <class T>
T header_field(std::string_view bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string encode_checkpoint(const Checkpoint& c) {
  Writer p;
  for (const std::string* s : {&c.molsph_version, &c.git_commit, &c.scene, &c.formulation, &c.integrator}) p.str(*s);
  p.i64(c.particles);
  p.f64(c.t);
  p.f64(c.t_end);
  p.i64(c.next_output);
  p.i64(c.rhs_evaluations);
  p.i64(c.neighbour_builds);
  const IntegratorStats& st = c.integrator_state.stats;
  p.i64(st.steps);
  p.i64(st.rhs_evaluations);
  p.i64(st.rejected_steps);
  p.f64(st.last_dt);
  p.u64(c.integrator_state.vectors.size());
  for (const auto& v : c.integrator_state.vectors) p.vec(v);
  p.vec(c.state);
  p.vec(c.diagnostics);
  p.vec(c.runaway_guard);
  p.u64(c.vtk_files.size());
  for (const auto& [t, file] : c.vtk_files) {
    p.f64(t);
    p.str(file);
  }
  p.str(c.series);
  p.str(c.config);
  p.u64(c.options.size());
  for (const auto& [key, value] : c.options) {
    p.str(key);
    p.str(value);
  }
  p.f64(c.integration_seconds);
  p.u64(c.ids.size());
  for (const long id : c.ids) p.i64(id);
  p.i64(c.resort_builds);
  p.vec(c.neighbour_reference);
  p.i64(c.resorts);

  Writer out;
  out.bytes().append(kCheckpointMagic);
  out.raw(kCheckpointFormat);
  out.raw(kByteOrderMarker);
  out.u64(p.bytes().size());
  out.bytes() += p.bytes();
  out.raw(fnv1a64(out.bytes()));
  return std::move(out.bytes());
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& source) {
  const std::size_t minimum = kCheckpointHeaderBytes + 8;
  if (bytes.size() >= kCheckpointMagic.size() && bytes.substr(0, kCheckpointMagic.size()) != kCheckpointMagic)
    throw InputError(fmt::format("'{}' is not a molsph checkpoint (no MOLSPHCK header)", source));
  if (bytes.size() < minimum)
    throw InputError(fmt::format("checkpoint '{}' is truncated: {} bytes, shorter than its {}-byte frame", source,
                                 bytes.size(), minimum));
  if (header_field<std::uint32_t>(bytes, 12) != kByteOrderMarker)
    throw InputError(fmt::format("checkpoint '{}' was written with the other byte order", source));
  if (const auto format = header_field<std::uint32_t>(bytes, 8); format != kCheckpointFormat)
    throw InputError(fmt::format("checkpoint '{}' has format version {}; molsph {} reads format {}", source, format,
                                 MOLSPH_VERSION, kCheckpointFormat));
  const auto length = header_field<std::uint64_t>(bytes, 16);
  if (length > bytes.size() - minimum)
    throw InputError(fmt::format("checkpoint '{}' is truncated: {} bytes of the {} its header announces", source,
                                 bytes.size(), length + minimum));
  if (length < bytes.size() - minimum)
    throw InputError(fmt::format("checkpoint '{}' is corrupt: {} bytes, {} more than its header announces", source,
                                 bytes.size(), bytes.size() - minimum - length));
  const std::size_t body = kCheckpointHeaderBytes + static_cast<std::size_t>(length);
  if (fnv1a64(bytes.substr(0, body)) != header_field<std::uint64_t>(bytes, body))
    throw InputError(fmt::format("checkpoint '{}' is corrupt: checksum mismatch", source));

  Reader r(bytes.substr(kCheckpointHeaderBytes, static_cast<std::size_t>(length)), source);
  Checkpoint c;
  c.molsph_version = r.str("molsph_version");
  c.git_commit = r.str("git_commit");
  c.scene = r.str("scene");
  c.formulation = r.str("formulation");
  c.integrator = r.str("integrator");
  c.particles = r.i64("particles");
  c.t = r.f64("t");
  c.t_end = r.f64("t_end");
  c.next_output = r.i64("next_output");
  c.rhs_evaluations = r.i64("rhs_evaluations");
  c.neighbour_builds = r.i64("neighbour_builds");
  IntegratorStats& st = c.integrator_state.stats;
  st.steps = r.i64("steps");
  st.rhs_evaluations = r.i64("integrator rhs_evaluations");
  st.rejected_steps = r.i64("rejected_steps");
  st.last_dt = r.f64("last_dt");
  c.integrator_state.vectors.resize(r.count("integrator vectors", 8));
  for (auto& v : c.integrator_state.vectors) v = r.vec("integrator vector");
  c.state = r.vec("state");
  c.diagnostics = r.vec("diagnostics");
  c.runaway_guard = r.vec("runaway guard");
  c.vtk_files.resize(r.count("vtk files", 16));
  for (auto& [t, file] : c.vtk_files) {
    t = r.f64("vtk time");
    file = r.str("vtk file");
  }
  c.series = r.str("series");
  c.config = r.str("config");
  c.options.resize(r.count("options", 16));
  for (auto& [key, value] : c.options) {
    key = r.str("option key");
    value = r.str("option value");
  }
  c.integration_seconds = r.f64("integration_seconds");
  c.ids.resize(r.count("ids", 8));
  for (long& id : c.ids) id = r.i64("id");
  c.resort_builds = r.i64("resort_builds");
  c.neighbour_reference = r.vec("neighbour_reference");
  c.resorts = r.i64("resorts");
  r.finish();
  return c;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  write_file_atomically(path, encode_checkpoint(c));
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !std::filesystem::is_symlink(path, ec))
    throw InputError(fmt::format("no checkpoint '{}' (a run writes one with --checkpoint-every or when SIGINT, "
                                 "SIGTERM or SIGHUP end it)",
                                 path.string()));
  return decode_checkpoint(read_input_file(path, kMaxCheckpointBytes, "checkpoint"), path.string());
}

}  // namespace molsph
