#include "molsph/io/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {

std::string read_input_file(const std::filesystem::path& path, std::size_t max_bytes, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(fmt::format("cannot read {} '{}': {}", what, path.string(), std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw InputError(fmt::format("cannot read {} '{}': not a regular file", what, path.string()));
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InputError(fmt::format("cannot read {} '{}': {} bytes, more than the limit of {} bytes", what,
                                 path.string(), st.st_size, max_bytes));
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(fmt::format("cannot read {} '{}': {}", what, path.string(), std::strerror(errno)));
  // The size stat reports is a hint (0 for /proc files, a file may grow): read in pieces, to
  // at most max_bytes + 1 so that growth past the limit is caught too.
  std::string out;
  out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  while (true) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f.get());
    out.append(buf, n);
    if (out.size() > max_bytes)
      throw InputError(fmt::format("cannot read {} '{}': more than the limit of {} bytes", what, path.string(),
                                   max_bytes));
    if (n < sizeof buf) break;
  }
  if (std::ferror(f.get()))
    throw InputError(fmt::format("cannot read {} '{}': {}", what, path.string(), std::strerror(errno)));
  return out;
}

}  // namespace molsph
