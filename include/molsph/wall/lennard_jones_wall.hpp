// Lennard-Jones walls, the wall model of the paper's eq. (40) (sec. 7.2; wall_model.hpp says
// what a wall model provides): boundary particles fixed in space - they are not part of the
// integrated state - push every fluid particle closer than r0 away with the central
// Lennard-Jones-type force per unit mass
//
//   f(r) = D [ (r0/r)^p1 - (r0/r)^p2 ] r / r^2   for r <= r0,   0 otherwise,   p1 = 4, p2 = 2,
//
// r = x_fluid - x_boundary. For r < r0 the bracket is positive, so the force points from the
// boundary particle to the fluid particle (repulsion) and vanishes continuously at r = r0.
// D (a velocity squared) is "comparable to or exceeding the kinetic energy per unit mass",
// D ~ 5 g H in the paper; r0 is the initial particle spacing.
//
// The force derives from the potential per unit mass (f = -dU/dr along r):
//   U(r) = D/4 ((r0/r)^2 - 1)^2   for r < r0,   0 otherwise,
// which grows without bound as r -> 0: a particle with kinetic energy e per unit mass coming
// straight at one boundary particle turns back at r = r0 / sqrt(1 + 2 sqrt(e / D)) (at
// r = 0.73 r0 for e = g H, D = 5 g H). The fluid-wall pairs come from a cell grid over the
// boundary particles built once (StaticPointGrid), so a fluid particle scans only the few
// boundary particles around it; add() allocates nothing.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/neighbour/static_point_grid.hpp"
#include "molsph/physics/body_force.hpp"
#include "molsph/wall/wall_model.hpp"

namespace molsph {

/// Eq. (40) for one pair, as a function of the squared distance (no square root needed).
struct LennardJonesLaw {
  double D = 0.0;   // m^2/s^2
  double r0 = 0.0;  // m

  /// g(r2) such that f = g * r (r = x_fluid - x_boundary); zero for r >= r0.
  [[nodiscard]] double factor(double r2) const {
    if (!(r2 < r0 * r0)) return 0.0;
    const double q = r0 * r0 / r2;  // (r0/r)^2
    return D * (q * q - q) / r2;    // D [(r0/r)^4 - (r0/r)^2] / r^2
  }
  /// The potential per unit mass U(r) = D/4 ((r0/r)^2 - 1)^2; zero for r >= r0.
  [[nodiscard]] double potential(double r2) const {
    if (!(r2 < r0 * r0)) return 0.0;
    const double q = r0 * r0 / r2 - 1.0;
    return 0.25 * D * q * q;
  }
};

template <int Dim>
class LennardJonesWall final : public BodyForce<Dim>, public WallModel<Dim> {
 public:
  using Points = typename WallModel<Dim>::Points;

  LennardJonesWall(Points boundary, LennardJonesLaw law) : law_(law), grid_(std::move(boundary), law.r0) {
    if (!(law.D > 0.0)) throw InputError(fmt::format("lj_D must be positive, got {}", law.D));
    if (!(law.r0 > 0.0)) throw InputError(fmt::format("lj_r0 must be positive, got {}", law.r0));
  }

  [[nodiscard]] const char* name() const override { return "lennard-jones-wall"; }
  [[nodiscard]] const LennardJonesLaw& law() const { return law_; }
  [[nodiscard]] const Points& boundary() const override { return grid_.points(); }
  [[nodiscard]] const StaticPointGrid<Dim>& grid() const { return grid_; }

  void add(double t, const ConstStateView<Dim>& y,
           Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> acceleration) override {
    const long n = y.particles();
    // A fluid particle exactly on a boundary particle meets an infinite force: that state can
    // only come from a blown-up step. Flagged in the loop (no exception may leave an OpenMP
    // region) and reported after it.
    // The lowest such particle is named, whatever the thread count.
    long bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
    for (long i = 0; i < n; ++i) {
      Eigen::Matrix<double, Dim, 1> f = Eigen::Matrix<double, Dim, 1>::Zero();
      grid_.for_each_within(y.x.col(i), [&](long, const Eigen::Matrix<double, Dim, 1>& d, double r2) {
        if (r2 > 0.0) f += law_.factor(r2) * d;
        else bad = std::min(bad, i);
      });
      acceleration.col(i) += f;
    }
    if (bad < n)
      throw UnstableError(fmt::format("fluid particle {} sits on a boundary particle at t = {:.6g}", bad, t), bad);
  }

  /// Wall potential energy sum_i m_i sum_k U(|x_i - b_k|), J (per metre of depth in 2-D).
  [[nodiscard]] double potential_energy(const ConstStateView<Dim>& y, const Eigen::VectorXd& mass) const override {
    double e = 0.0;
    for (long i = 0; i < y.particles(); ++i) {
      double u = 0.0;
      grid_.for_each_within(y.x.col(i), [&](long, const Eigen::Matrix<double, Dim, 1>&, double r2) {
        u += r2 > 0.0 ? law_.potential(r2) : std::numeric_limits<double>::infinity();
      });
      e += mass[i] * u;
    }
    return e;
  }

  /// Number of fluid-boundary pairs closer than r0 (the force's reach), for the diagnostics.
  [[nodiscard]] long pairs(const ConstStateView<Dim>& y) const {
    long c = 0;
    for (long i = 0; i < y.particles(); ++i)
      grid_.for_each_within(y.x.col(i), [&](long, const Eigen::Matrix<double, Dim, 1>&, double) { ++c; });
    return c;
  }

 private:
  LennardJonesLaw law_;
  StaticPointGrid<Dim> grid_;
};

}  // namespace molsph
