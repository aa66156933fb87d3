// Pressure probes (issue 11 item 5): the fluid's pressure at fixed points, written to series.csv
// as p_NAME (Pa) at every output. A probe is the Shepard (zeroth-order normalised) SPH
// interpolant of the particle pressures (Shepard 1968; its use in SPH: Randles and Libersky 1996):
//
//   p(x) = sum_j p_j V_j W(x - x_j) / sum_j V_j W(x - x_j),   V_j = m_j / rho_j,  p_j = p(rho_j),
//
// the sums over the fluid particles within the kernel support 2h of x, p(rho) the model's
// equation of state (physics/tait_eos.hpp). The normalisation makes it exact for a constant
// field wherever any particle is in reach, and keeps it unbiased at a free surface or a wall,
// where the support is only partly filled and the plain sum sum_j p_j V_j W would fall off with
// the filled fraction. A probe whose denominator is below kDryFraction counts as dry and reads 0
// (see kDryFraction). The evaluation is a brute-force pass over the particles at output times
// only, O(n) per probe: nothing of it is in the right-hand side.
//
// A probe is given as NAME=X,Y[,Z] (the --probe run option, driver/run_option_table.cpp, or a
// [probes] table in a --config file); several specs join with ';' in the recorded text.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/physics/sph_model.hpp"

namespace molsph {

/// At most this many probes a run. Each costs O(n) at every output (a row of series.csv is
/// written at most kMaxOutputs = 1e5 times): 1000 probes of a 1e6-particle run are 1e9 distance
/// evaluations an output, already minutes; far more is a mistyped script, not a measurement.
inline constexpr std::size_t kMaxProbes = 1000;

/// The dry threshold, as a fraction of the denominator's value in a full support.
/// sum_j V_j W(x - x_j) approximates the integral of W over the fluid-covered part of the
/// support, which is 1 when the support is full (W integrates to 1), 1/2 on a flat free surface
/// and falls to 0 as the point leaves the fluid. Below 0.05 the fluid covers only the outer rim
/// of the support: on a square lattice with the cubic spline at h = 1.3 dx the denominator is
/// 0.50 on a flat free surface (half a spacing above the top row), 0.17 at 0.5 h above it, 0.063
/// at 0.8 h, 0.041 at 0.9 h and 0.025 at h (computed for this comment), so a probe is dry from
/// ~0.85 h outside the fluid, or when a lone droplet at the edge of its reach is all it sees.
/// There the reading would be the pressure of a few particles that do not surround the point,
/// so the probe reports the air's gauge pressure, 0, as at the free surface.
inline constexpr double kDryFraction = 0.05;

/// One probe: its name ([A-Za-z0-9_]+, the column p_NAME) and point (2 or 3 coordinates).
struct ProbeSpec {
  std::string name;
  std::vector<double> at;
};

/// Parses "NAME=X,Y[,Z]" or several joined by ';'. Throws InputError (message prefixed with
/// `what`, e.g. "--probe") for a missing '=', an empty name or one not of [A-Za-z0-9_]+, not
/// 2 or 3 coordinates, a coordinate that is not a finite number, a duplicate name, more than
/// kMaxProbes probes, or an empty list.
std::vector<ProbeSpec> parse_probe_list(const std::string& text, const std::string& what);
/// The normal text of one probe ("floor=0.5,0.05", numbers as their shortest round-trip text),
/// which parses back to the same bits.
std::string probe_text(const ProbeSpec& p);
/// Throws InputError unless `name` is a probe name: non-empty, [A-Za-z0-9_]+.
void check_probe_name(const std::string& name, const std::string& what);

/// The Shepard interpolant of the pressure at `at`; 0 when the probe is dry (denominator below
/// kDryFraction). `w` is the kernel W(r) of the run, `support` its radius 2h.
template <int Dim>
double shepard_pressure(const std::function<double(double)>& w, double support,
                        const Eigen::Matrix<double, Dim, 1>& at, const ConstStateView<Dim>& s,
                        const SphModel<Dim>& model) {
  double num = 0.0, den = 0.0;
  const double support2 = support * support;
  for (long j = 0; j < s.particles(); ++j) {
    const double r2 = (s.x.col(j) - at).squaredNorm();
    if (r2 >= support2) continue;
    const double vw = model.mass[j] / s.rho[j] * w(std::sqrt(r2));
    num += model.eos.pressure(s.rho[j]) * vw;
    den += vw;
  }
  return den >= kDryFraction ? num / den : 0.0;
}

/// The probes of a run: their series.csv columns and readings, in the order given.
template <int Dim>
class PressureProbes {
 public:
  /// `probes`: normal texts (RunOptions::probes); `kernel`: the run's (--kernel), at the model's h.
  /// Throws InputError if a probe has not Dim coordinates, or for an unknown kernel.
  PressureProbes(const std::vector<std::string>& probes, const std::string& kernel,
                 std::shared_ptr<const SphModel<Dim>> model);

  [[nodiscard]] std::vector<std::string> columns() const {
    std::vector<std::string> c;
    for (const auto& [name, at] : probes_) c.push_back("p_" + name);
    return c;
  }
  [[nodiscard]] std::vector<double> measure(const ConstStateView<Dim>& s) const {
    std::vector<double> p;
    for (const auto& [name, at] : probes_) p.push_back(shepard_pressure<Dim>(w_, support_, at, s, *model_));
    return p;
  }

 private:
  std::vector<std::pair<std::string, Eigen::Matrix<double, Dim, 1>>> probes_;
  std::function<double(double)> w_;
  double support_;
  std::shared_ptr<const SphModel<Dim>> model_;
};

extern template class PressureProbes<2>;
extern template class PressureProbes<3>;

}  // namespace molsph
