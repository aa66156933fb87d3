// ParaView output: one VTK XML PolyData file (.vtp) per output time, and a .pvd collection that
// lists them with their times, so ParaView opens the whole run as one time series.
//
//   DIR/particles.pvd              the collection (rewritten at every output)
//   DIR/vtk/particles_NNNNNN.vtp   one per output time, N = output index from 0
//
// Each .vtp holds the fluid particles (ids 0 .. n-1) followed by the fixed boundary particles,
// one vertex cell each, with point data
//   velocity  Float64 x 3   (points and velocities: z = 0 in 2-D; 0 for boundary particles, which do not move)
//   density   Float64       (rho; rho0 for boundary particles, which carry no density)
//   pressure  Float64       (the EOS pressure; 0 for boundary particles)
//   kind      UInt8         0 = fluid, 1 = boundary
//   id        Int64         index within its kind; for fluid particles the index in the scene's
//                           numbering (`ids`, when the particles were renumbered at set-up)
// and the time as the field TimeValue. Arrays are base64-encoded binary (header UInt64), about
// a third of the size of ASCII at full double precision. Every file is written atomically.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "molsph/core/state_layout.hpp"
#include "molsph/physics/sph_model.hpp"

namespace molsph {

/// The text of one .vtp file for the given fluid state and boundary particles (2-D or 3-D).
/// `ids` (null: 0 .. n-1) gives each fluid particle's id, see scene/particle_order.hpp.
template <int Dim>
std::string vtp_text(double t, const ConstStateView<Dim>& y, const SphModel<Dim>& model,
                     const Eigen::Matrix<double, Dim, Eigen::Dynamic>& boundary, const std::vector<long>* ids = nullptr);

/// Base64 (RFC 4648, with padding) of a byte string; exposed for the tests.
std::string base64_encode(const unsigned char* data, std::size_t size);

class VtkWriter {
 public:
  /// `enabled = false` makes write() a no-op (`--vtk off`). Removes stale
  /// DIR/vtk/particles_*.vtp files of an earlier run in the same folder, except those in
  /// `resumed` (time, path relative to the folder): a run resumed from a checkpoint continues
  /// the files written before it, and the collection is rewritten to list exactly those.
  VtkWriter(std::filesystem::path folder, bool enabled = true,
            std::vector<std::pair<double, std::string>> resumed = {});

  /// Writes the next .vtp and rewrites the .pvd collection.
  template <int Dim>
  void write(double t, const ConstStateView<Dim>& y, const SphModel<Dim>& model,
             const Eigen::Matrix<double, Dim, Eigen::Dynamic>& boundary, const std::vector<long>* ids = nullptr);

  [[nodiscard]] bool enabled() const { return enabled_; }
  /// (time, path relative to the folder) of every file written, for a checkpoint.
  [[nodiscard]] const std::vector<std::pair<double, std::string>>& written() const { return written_; }
  [[nodiscard]] std::filesystem::path collection_path() const { return folder_ / "particles.pvd"; }

 private:
  void write_collection() const;

  std::filesystem::path folder_;
  bool enabled_;
  std::vector<std::pair<double, std::string>> written_;  // (time, path relative to folder)
};

}  // namespace molsph
