// The corrected formulations' variants and the drop systems their suites evaluate
// (corrected_sph_test.cpp, corrected_sph_momentum_test.cpp).
#pragma once

#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include "../correction/irregular_cloud.hpp"
#include "molsph/system/sph_system.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/elliptical_drop.hpp"

namespace molsph_test::corrected {

namespace bdata = boost::unit_test::data;
using namespace molsph;


// A formulation with its --set keys: the two momentum forms of corrected SPH are separate
// variants because they conserve different things.
struct Variant {
  const char* label;
  const char* formulation;
  std::vector<std::string> settings;
};
inline std::ostream& operator<<(std::ostream& os, const Variant& v) { return os << v.label; }

const Variant kVariational{"corrected (variational, default)", "corrected", {}};
// Eq. (30)-(33) alone: the continuity equation without the default density diffusion.
const Variant kVariationalWithoutDiffusion{"corrected (variational, no density diffusion)", "corrected",
                                           {"density_diffusion=off"}};
const Variant kCollocation{"corrected (collocation)", "corrected", {"momentum_form=collocation"}};
const Variant kAntisymmetric{"standard-corrected (antisymmetric, default)", "standard-corrected", {}};
const Variant kStandardCollocation{"standard-corrected (collocation)", "standard-corrected", {"pair_gradient=collocation"}};
const Variant kTranspose{"standard-corrected (transpose)", "standard-corrected", {"pair_gradient=transpose"}};
const Variant kVariants[] = {kVariational, kCollocation, kAntisymmetric, kStandardCollocation, kTranspose};

struct System {
  std::shared_ptr<SphModel<2>> model;
  std::unique_ptr<SphSystem<2>> system;
  std::vector<double> y;
  [[nodiscard]] StateView<2> state() { return {system->layout(), y.data()}; }
  std::vector<double> rhs() {
    std::vector<double> f(y.size(), std::numeric_limits<double>::quiet_NaN());
    system->rhs(0.0, y.data(), f.data());
    return f;
  }
};

inline System make_system(const Variant& v, std::shared_ptr<SphModel<2>> model, double skin,
                   const std::string& search = "cell-list") {
  System s;
  s.model = std::move(model);
  const double support = 2.0 * s.model->h;
  ParameterSet p = formulation_defaults(v.formulation);  // the variant's settings on the defaults
  for (const auto& a : v.settings) p.set_assignment(a);
  s.system = std::make_unique<SphSystem<2>>(s.model, make_formulation<2>(v.formulation, "cubic-spline", *s.model, p),
                                            make_neighbour_search<2>(search), support, skin * support);
  s.y.assign(static_cast<std::size_t>(s.system->size()), 0.0);
  return s;
}

/// The paper's drop at its initial state (exact-pressure density, v = (-A0 x, A0 y)), with
/// optional random perturbations of velocity (m/s) and relative density so that no symmetry of
/// the layout hides an imbalance.
inline System make_drop(const Variant& v, long particles, double skin, double velocity_noise = 0.0,
                 double density_noise = 0.0, unsigned seed = 5) {
  EllipticalDrop scene;
  ParameterSet p;
  declare_formulation_parameters(v.formulation, p);
  scene.declare_parameters(p);
  p.set("particles", std::to_string(particles));
  for (const auto& a : v.settings) p.set_assignment(a);
  SceneSetup<2> setup = scene.build(p);
  System s = make_system(v, setup.model, skin);
  StateView<2> y = s.state();
  y.x = setup.x;
  y.v = setup.v;
  y.rho = setup.rho;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (long i = 0; i < y.particles(); ++i) {
    y.v.col(i) += velocity_noise * Eigen::Vector2d(g(rng), g(rng));
    y.rho[i] *= 1.0 + density_noise * g(rng);
  }
  return s;
}

struct MomentumBalance {
  double linear = 0.0, linear_scale = 0.0;    // |sum_i m_i a_i|, sum_i m_i |a_i|
  double angular = 0.0, angular_scale = 0.0;  // |sum_i m_i x_i x a_i|, sum_i m_i |x_i x a_i|
  [[nodiscard]] double linear_ratio() const { return linear / linear_scale; }
  [[nodiscard]] double angular_ratio() const { return angular / angular_scale; }
};

/// Rates of total linear and angular momentum. dx/dt = v in the corrected formulations, so
/// d/dt sum m x x v = sum m x x a.
inline MomentumBalance momentum_balance(System& s) {
  const std::vector<double> f = s.rhs();
  const ConstStateView<2> y(s.system->layout(), s.y.data()), dy(s.system->layout(), f.data());
  const auto& m = s.model->mass;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  MomentumBalance b;
  double torque = 0.0;
  for (long i = 0; i < y.particles(); ++i) {
    p += m[i] * dy.v.col(i);
    b.linear_scale += m[i] * dy.v.col(i).norm();
    const double t = y.x(0, i) * dy.v(1, i) - y.x(1, i) * dy.v(0, i);
    torque += m[i] * t;
    b.angular_scale += m[i] * std::abs(t);
  }
  b.linear = p.norm();
  b.angular = std::abs(torque);
  return b;
}

/// The variational corrected formulation behind a system (for its velocity gradients), with
/// density diffusion (the default) or without it (kVariationalWithoutDiffusion).
template <bool Diffusion = true>
const CorrectedSph<2, CubicSpline<2>, CorrectedMomentum::variational, Diffusion>& as_corrected(const System& s) {
  return dynamic_cast<const CorrectedSph<2, CubicSpline<2>, CorrectedMomentum::variational, Diffusion>&>(
      s.system->formulation());
}


}  // namespace molsph_test::corrected
