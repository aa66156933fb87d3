#include "molsph/io/vtk_writer.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/io/atomic_file.hpp"

namespace molsph {
namespace {

constexpr const char* byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

/// Appends one binary DataArray: base64 of [UInt64 byte count][raw values], encoded together
/// (VTK's reader decodes the inline stream continuously).
template <class T>
void data_array(std::string& out, const char* type, const char* name, int components, const std::vector<T>& values) {
  const std::uint64_t bytes = values.size() * sizeof(T);
  std::vector<unsigned char> raw(sizeof bytes + bytes);
  std::memcpy(raw.data(), &bytes, sizeof bytes);
  if (bytes > 0) std::memcpy(raw.data() + sizeof bytes, values.data(), bytes);
  out += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"binary\">", type,
                     name, components);
  out += base64_encode(raw.data(), raw.size());
  out += "</DataArray>\n";
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string base64_encode(const unsigned char* data, std::size_t size) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (unsigned{data[i]} << 16) | (unsigned{data[i + 1]} << 8) | unsigned{data[i + 2]};
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < size) {
    const unsigned v = (unsigned{data[i]} << 16) | (i + 1 < size ? unsigned{data[i + 1]} << 8 : 0U);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < size ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

template <int Dim>
std::string vtp_text(double t, const ConstStateView<Dim>& y, const SphModel<Dim>& model,
                     const Eigen::Matrix<double, Dim, Eigen::Dynamic>& boundary, const std::vector<long>* ids) {
  const long nf = y.particles(), nb = boundary.cols(), n = nf + nb;
  const auto un = static_cast<std::size_t>(n);
  std::vector<double> points(3 * un, 0.0), velocity(3 * un, 0.0), density(un), pressure(un, 0.0);
  std::vector<std::uint8_t> kind(un, 0);
  std::vector<std::int64_t> id(un), connectivity(un), offsets(un);
  for (long i = 0; i < nf; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int d = 0; d < Dim; ++d) {  // VTK points are 3-D: z stays 0 in 2-D
      points[3 * k + static_cast<std::size_t>(d)] = y.x(d, i);
      velocity[3 * k + static_cast<std::size_t>(d)] = y.v(d, i);
    }
    density[k] = y.rho[i];
    pressure[k] = model.eos.pressure(y.rho[i]);
    id[k] = ids != nullptr ? (*ids)[k] : i;
  }
  for (long b = 0; b < nb; ++b) {
    const auto k = static_cast<std::size_t>(nf + b);
    for (int d = 0; d < Dim; ++d) points[3 * k + static_cast<std::size_t>(d)] = boundary(d, b);
    density[k] = model.eos.rho0;
    kind[k] = 1;
    id[k] = b;
  }
  for (std::size_t k = 0; k < un; ++k) {
    connectivity[k] = static_cast<std::int64_t>(k);
    offsets[k] = static_cast<std::int64_t>(k + 1);
  }

  std::string out;
  out.reserve(un * 120 + 2048);
  out += fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"{}\" "
                     "header_type=\"UInt64\">\n  <PolyData>\n",
                     byte_order());
  out += fmt::format("    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                     "format=\"ascii\">{:.17g}</DataArray>\n    </FieldData>\n",
                     t);
  out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                     "NumberOfPolys=\"0\">\n",
                     n, n);
  out += "      <Points>\n";
  data_array(out, "Float64", "Points", 3, points);
  out += "      </Points>\n      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  data_array(out, "Float64", "velocity", 3, velocity);
  data_array(out, "Float64", "density", 1, density);
  data_array(out, "Float64", "pressure", 1, pressure);
  data_array(out, "UInt8", "kind", 1, kind);
  data_array(out, "Int64", "id", 1, id);
  out += "      </PointData>\n      <Verts>\n";
  data_array(out, "Int64", "connectivity", 1, connectivity);
  data_array(out, "Int64", "offsets", 1, offsets);
  out += "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

VtkWriter::VtkWriter(std::filesystem::path folder, bool enabled, std::vector<std::pair<double, std::string>> resumed)
    : folder_(std::move(folder)), enabled_(enabled), written_(std::move(resumed)) {
  if (!enabled_) return;
  const auto dir = folder_ / "vtk";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  // Only this writer's own names: files of an earlier run would otherwise linger unlisted.
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool kept = std::any_of(written_.begin(), written_.end(),
                                  [&](const auto& w) { return w.second == "vtk/" + name; });
    if (!kept && name.starts_with("particles_") && name.ends_with(".vtp")) std::filesystem::remove(e.path(), ec);
  }
  if (!written_.empty()) write_collection();
}

template <int Dim>
void VtkWriter::write(double t, const ConstStateView<Dim>& y, const SphModel<Dim>& model,
                      const Eigen::Matrix<double, Dim, Eigen::Dynamic>& boundary, const std::vector<long>* ids) {
  if (!enabled_) return;
  const std::string relative = fmt::format("vtk/particles_{:06d}.vtp", written_.size());
  write_file_atomically(folder_ / relative, vtp_text(t, y, model, boundary, ids));
  written_.emplace_back(t, relative);
  write_collection();
}

void VtkWriter::write_collection() const {
  std::string pvd = fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
                                "byte_order=\"{}\">\n  <Collection>\n",
                                byte_order());
  for (const auto& [time, file] : written_)
    pvd += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", time,
                       xml_escape(file));
  pvd += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(collection_path(), pvd);
}

template std::string vtp_text<2>(double, const ConstStateView<2>&, const SphModel<2>&,
                                 const Eigen::Matrix<double, 2, Eigen::Dynamic>&, const std::vector<long>*);
template std::string vtp_text<3>(double, const ConstStateView<3>&, const SphModel<3>&,
                                 const Eigen::Matrix<double, 3, Eigen::Dynamic>&, const std::vector<long>*);
template void VtkWriter::write<2>(double, const ConstStateView<2>&, const SphModel<2>&,
                                  const Eigen::Matrix<double, 2, Eigen::Dynamic>&, const std::vector<long>*);
template void VtkWriter::write<3>(double, const ConstStateView<3>&, const SphModel<3>&,
                                  const Eigen::Matrix<double, 3, Eigen::Dynamic>&, const std::vector<long>*);

}  // namespace molsph
