// Standard SPH (eq. 22-29): the right-hand side is the equations' sums (against an all-pairs
// implementation of them here, also in a shuffled particle order where the vectorised loops'
// lanes carry very different neighbour counts), overwrites every entry, is a pure function of
// the state, conserves linear and angular momentum to round-off, keeps a uniform state at rest
// at rest, and its pressure pushes particles apart (the sign reading of eq. 22, note 2).
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "molsph/system/sph_system.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/elliptical_drop.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace {

struct Drop {
  std::shared_ptr<SphModel<2>> model;
  std::unique_ptr<SphSystem<2>> system;
  std::vector<double> y;
};

// The paper's drop, perturbed so that no symmetry hides a sign error: random velocities and
// densities on top of the affine field.
Drop make_drop(const std::string& kernel, long particles, double skin, unsigned seed = 5) {
  EllipticalDrop scene;
  ParameterSet p;
  declare_formulation_parameters("standard", p);
  scene.declare_parameters(p);
  p.set("particles", std::to_string(particles));
  p.set("beta", "0.5");  // exercise every term of eq. 24
  p.set("alpha", "0.5");
  SceneSetup<2> s = scene.build(p);
  Drop d;
  d.model = s.model;
  const double support = 2.0 * s.model->h;
  d.system = std::make_unique<SphSystem<2>>(s.model, make_formulation<2>("standard", kernel, *s.model, p),
                                            make_neighbour_search<2>("cell-list"), support, skin * support);
  d.y.assign(static_cast<std::size_t>(d.system->size()), 0.0);
  StateView<2> v(d.system->layout(), d.y.data());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  v.x = s.x;
  v.v = s.v;
  v.rho = s.rho;
  for (long i = 0; i < v.particles(); ++i) {
    v.v.col(i) += 5.0 * Eigen::Vector2d(g(rng), g(rng));
    v.rho[i] *= 1.0 + 1e-4 * g(rng);
  }
  return d;
}


/// dy/dt of eq. (22), (23)/(29), (28) with Monaghan's viscosity (24)-(26) for the cubic spline,
/// written from the equations over all pairs (no neighbour list, no lanes): what the
/// formulation's vectorised loops must reproduce.
std::vector<double> all_pairs_rhs(const SphModel<2>& model, const ConstStateView<2>& y, double alpha, double beta,
                                  double eps) {
  const long n = y.particles();
  const double h = model.h, sigma = 10.0 / (7.0 * M_PI * h * h);
  auto w = [&](double r) {
    const double q = r / h;
    return q < 1.0 ? sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q) : q < 2.0 ? sigma * 0.25 * std::pow(2.0 - q, 3) : 0.0;
  };
  auto dw = [&](double r) {  // dW/dr
    const double q = r / h;
    return q < 1.0 ? sigma / h * (-3.0 * q + 2.25 * q * q) : q < 2.0 ? -sigma / h * 0.75 * std::pow(2.0 - q, 2) : 0.0;
  };
  const auto& m = model.mass;
  Eigen::Matrix2Xd u = y.v;  // XSPH, eq. (28)
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      u.col(i) += eps * m[j] * (y.v.col(j) - y.v.col(i)) / (0.5 * (y.rho[i] + y.rho[j])) *
                  w((y.x.col(i) - y.x.col(j)).norm());
  std::vector<double> f(static_cast<std::size_t>(5 * n), 0.0);
  StateView<2> dy(StateLayout<2>{n}, f.data());
  for (long i = 0; i < n; ++i) {
    for (long j = 0; j < n; ++j) {
      const Eigen::Vector2d xij = y.x.col(i) - y.x.col(j);
      const double r = xij.norm();
      if (j == i || r >= 2.0 * h) continue;
      const Eigen::Vector2d grad = dw(r) * xij / r;
      const double vr = (y.v.col(i) - y.v.col(j)).dot(xij);
      const double mu = h * vr / (r * r + 0.01 * h * h);
      const double c = 0.5 * (model.eos.sound_speed(y.rho[i]) + model.eos.sound_speed(y.rho[j]));
      const double pi = vr < 0.0 ? (-alpha * c * mu + beta * mu * mu) / (0.5 * (y.rho[i] + y.rho[j])) : 0.0;
      const double pi_i = model.eos.pressure(y.rho[i]) / (y.rho[i] * y.rho[i]);
      const double pi_j = model.eos.pressure(y.rho[j]) / (y.rho[j] * y.rho[j]);
      dy.v.col(i) -= m[j] * (pi_i + pi_j + pi) * grad;
      dy.rho[i] += y.rho[i] * m[j] / y.rho[j] * (u.col(i) - u.col(j)).dot(grad);
    }
    dy.x.col(i) = u.col(i);
  }
  return f;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(standard_sph)

// The vectorised pair loops (neighbour/neighbour_tiles.hpp) against the equations. In the
// scene's order neighbouring particles have similar neighbour counts; shuffled, the lanes of a
// block have very different ones and most lanes run on padding for part of the block. The
// tolerance: the two sum the same ~20 terms per particle in different orders, with and without
// FMAs, each term exact to ~1e-16 of the largest; the sums cancel (pressure forces balance to
// a few percent of a term), so 1e-12 of the largest term's scale is round-off with margin,
// while a missing or doubled pair moves a particle's sum by a whole term (~1e-2 of the scale).
BOOST_DATA_TEST_CASE(right_hand_side_is_the_all_pairs_sum, bdata::make({false, true}), shuffled) {
  Drop d = make_drop("cubic-spline", 300, 0.1);
  StateView<2> v(d.system->layout(), d.y.data());
  if (shuffled) {
    std::vector<long> perm(static_cast<std::size_t>(v.particles()));
    std::iota(perm.begin(), perm.end(), 0L);
    std::shuffle(perm.begin(), perm.end(), std::mt19937_64(11));
    const Eigen::Matrix2Xd x = v.x, vel = v.v;
    const Eigen::VectorXd rho = v.rho;
    for (std::size_t k = 0; k < perm.size(); ++k) {
      v.x.col(static_cast<long>(k)) = x.col(perm[k]);
      v.v.col(static_cast<long>(k)) = vel.col(perm[k]);
      v.rho[static_cast<long>(k)] = rho[perm[k]];
    }
    // The drop's particles have different masses by ring: shuffle them alongside.
    const Eigen::VectorXd m = d.model->mass;
    for (std::size_t k = 0; k < perm.size(); ++k) d.model->mass[static_cast<long>(k)] = m[perm[k]];
  }
  std::vector<double> f(d.y.size());
  d.system->rhs(0.0, d.y.data(), f.data());
  const ConstStateView<2> y(d.system->layout(), d.y.data());
  const std::vector<double> expected = all_pairs_rhs(*d.model, y, 0.5, 0.5, 0.5);
  const ConstStateView<2> got(d.system->layout(), f.data()), want(d.system->layout(), expected.data());
  const double acc_scale = want.v.cwiseAbs().maxCoeff(), rho_scale = want.rho.cwiseAbs().maxCoeff(),
               u_scale = want.x.cwiseAbs().maxCoeff();
  BOOST_TEST_REQUIRE(acc_scale > 0.0);
  BOOST_TEST((got.v - want.v).cwiseAbs().maxCoeff() <= 1e-12 * acc_scale);
  BOOST_TEST((got.rho - want.rho).cwiseAbs().maxCoeff() <= 1e-12 * rho_scale);
  BOOST_TEST((got.x - want.x).cwiseAbs().maxCoeff() <= 1e-12 * u_scale);
}

BOOST_DATA_TEST_CASE(rhs_overwrites_every_entry_and_is_pure, bdata::make(kernel_names()), kernel) {
  Drop d = make_drop(kernel, 400, 0.1);
  std::vector<double> f1(d.y.size(), std::numeric_limits<double>::quiet_NaN()), f2(d.y.size(), 1e300);
  d.system->rhs(0.0, d.y.data(), f1.data());
  d.system->rhs(0.0, d.y.data(), f2.data());
  for (std::size_t k = 0; k < f1.size(); ++k) BOOST_REQUIRE(std::isfinite(f1[k]));
  BOOST_TEST(f1 == f2, boost::test_tools::per_element());  // same input, same bits
}

// A reused Verlet list (skin > 0) and a fresh search every evaluation (skin = 0) hand the pair
// loops the same pairs in the same order: dy/dt agrees bit for bit.
BOOST_AUTO_TEST_CASE(neighbour_reuse_gives_the_same_bits) {
  Drop reused = make_drop("cubic-spline", 600, 0.3);
  Drop fresh = make_drop("cubic-spline", 600, 0.0);
  std::vector<double> f1(reused.y.size()), f2(reused.y.size());
  // Move the particles a little (less than skin/2) so the reused list has stale extra pairs.
  reused.system->rhs(0.0, reused.y.data(), f1.data());
  StateView<2> a(reused.system->layout(), reused.y.data()), b(fresh.system->layout(), fresh.y.data());
  a.x += 1e-4 * a.v;
  b.x = a.x;
  reused.system->rhs(0.0, reused.y.data(), f1.data());
  fresh.system->rhs(0.0, fresh.y.data(), f2.data());
  BOOST_TEST(reused.system->neighbour_lists().builds() == 1);
  BOOST_TEST(f1 == f2, boost::test_tools::per_element());
}

// Pairwise antisymmetric central forces: sum_i m_i dv_i/dt = 0 and the torque
// sum_i m_i (x_i x dv_i/dt + dx_i/dt x v_i) = 0 (the XSPH term is antisymmetric too). Round-off
// relative to the sum of magnitudes is ~n_pairs * eps ~ 1e-12; 1e-11 bounds it.
BOOST_DATA_TEST_CASE(conserves_linear_and_angular_momentum, bdata::make(kernel_names()), kernel) {
  Drop d = make_drop(kernel, 1308, 0.1);
  std::vector<double> f(d.y.size());
  d.system->rhs(0.0, d.y.data(), f.data());
  const ConstStateView<2> y(d.system->layout(), d.y.data()), dy(d.system->layout(), f.data());
  const auto& m = d.model->mass;
  Eigen::Vector2d p = Eigen::Vector2d::Zero(), p_scale = Eigen::Vector2d::Zero();
  double torque = 0.0, torque_scale = 0.0;
  for (long i = 0; i < y.particles(); ++i) {
    p += m[i] * dy.v.col(i);
    p_scale += m[i] * dy.v.col(i).cwiseAbs();
    const double t1 = y.x(0, i) * dy.v(1, i) - y.x(1, i) * dy.v(0, i);
    const double t2 = dy.x(0, i) * y.v(1, i) - dy.x(1, i) * y.v(0, i);
    torque += m[i] * (t1 + t2);
    torque_scale += m[i] * (std::abs(t1) + std::abs(t2));
  }
  BOOST_TEST(std::abs(p[0]) < 1e-11 * p_scale[0]);
  BOOST_TEST(std::abs(p[1]) < 1e-11 * p_scale[1]);
  BOOST_TEST(std::abs(torque) < 1e-11 * torque_scale);
  BOOST_TEST(p_scale.norm() > 0.0);  // the forces are not trivially zero
}

// Mass lives in the model, not in the state: the integrated quantities cannot change it.
BOOST_AUTO_TEST_CASE(mass_is_exactly_conserved) {
  Drop d = make_drop("cubic-spline", 400, 0.1);
  const double total = d.model->mass.sum();
  std::vector<double> f(d.y.size());
  for (int k = 0; k < 3; ++k) {
    d.system->rhs(0.0, d.y.data(), f.data());
    for (std::size_t j = 0; j < f.size(); ++j) d.y[j] += 1e-6 * f[j];
  }
  BOOST_TEST(d.system->model().mass.sum() == total);
}

// rho = rho0 everywhere (p = 0) and v = 0: every term of eq. 22-29 vanishes identically.
BOOST_AUTO_TEST_CASE(uniform_state_at_rest_stays_at_rest) {
  auto model = std::make_shared<SphModel<2>>();
  const int side = 12;
  const double dx = 0.1;
  model->h = 1.3 * dx;
  model->mass = Eigen::VectorXd::Constant(side * side, 1000.0 * dx * dx);
  SphSystem<2> sys(model, make_formulation<2>("standard", "cubic-spline", *model, formulation_defaults("standard")),
                   make_neighbour_search<2>("cell-list"), 2.0 * model->h, 0.1);
  std::vector<double> y(static_cast<std::size_t>(sys.size()), 0.0), f(y.size(), 1.0);
  StateView<2> s(sys.layout(), y.data());
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) s.x.col(side * i + j) << i * dx, j * dx;
  s.rho.setConstant(1000.0);
  sys.rhs(0.0, y.data(), f.data());
  for (double v : f) BOOST_REQUIRE(v == 0.0);
}

// Two particles closer than 2h with p > 0 accelerate apart along their line of centres, and
// their densities grow when they approach (continuity sign).
BOOST_AUTO_TEST_CASE(pressure_pushes_two_close_particles_apart) {
  auto model = std::make_shared<SphModel<2>>();
  model->h = 0.1;
  model->mass = Eigen::VectorXd::Constant(2, 10.0);
  ParameterSet p = formulation_defaults("standard");
  p.set("alpha", "0");
  p.set("xsph_epsilon", "0");
  SphSystem<2> sys(model, make_formulation<2>("standard", "cubic-spline", *model, p),
                   make_neighbour_search<2>("brute-force"), 0.2, 0.0);
  std::vector<double> y(static_cast<std::size_t>(sys.size()), 0.0), f(y.size());
  StateView<2> s(sys.layout(), y.data());
  s.x.col(0) << 0.0, 0.0;
  s.x.col(1) << 0.06, 0.08;  // distance 0.1 = h
  s.v.col(0) << 1.0, 0.0;    // approaching each other
  s.v.col(1) << -1.0, 0.0;
  s.rho.setConstant(1010.0);  // compressed: p > 0
  sys.rhs(0.0, y.data(), f.data());
  const ConstStateView<2> dy(sys.layout(), f.data());
  const Eigen::Vector2d e = (s.x.col(1) - s.x.col(0)).normalized();
  BOOST_TEST(dy.v.col(1).dot(e) > 0.0);
  BOOST_TEST(dy.v.col(0).dot(e) < 0.0);
  // central: no component across the line of centres (round-off of O(1e-16) relative)
  BOOST_TEST(std::abs(dy.v(0, 1) * e[1] - dy.v(1, 1) * e[0]) < 1e-12 * dy.v.col(1).norm());
  BOOST_TEST(dy.rho[0] > 0.0);
  BOOST_TEST(dy.rho[1] > 0.0);
}

BOOST_AUTO_TEST_CASE(non_finite_state_is_reported_with_its_particle) {
  Drop d = make_drop("cubic-spline", 100, 0.1);
  StateView<2> s(d.system->layout(), d.y.data());
  s.v(1, 17) = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> f(d.y.size());
  try {
    d.system->rhs(0.0, d.y.data(), f.data());
    BOOST_FAIL("a NaN in the state must be rejected");
  } catch (const UnstableError& e) {
    BOOST_TEST(e.particle() == 17);
  }
}

BOOST_AUTO_TEST_SUITE_END()
