// The pressure probe (diagnostics/pressure_probe.hpp) on lattices whose pressure field is known:
// the Shepard interpolant p(x) = sum p_j V_j W / sum V_j W is exact for a constant field wherever
// it is wet (the weights are normalised), also with a partly filled support; for a linear field
// it is exact at a point about which the particles within reach are symmetric (the odd moments
// of the weights vanish), here a lattice vertex in the middle of the lattice. A probe beyond
// the dry threshold reads 0. And the spec parser refuses every malformed probe.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/diagnostics/pressure_probe.hpp"
#include "molsph/kernel/cubic_spline.hpp"

using namespace molsph;

namespace {

constexpr double kDx = 0.1;
constexpr int kSide = 20;  // a 2 m x 2 m square lattice, centres at (i + 1/2) dx

/// The lattice as a model and state, with V_j = dx^2 and rho_j chosen so that the EOS gives
/// p_j = p(x_j) (rho_j = eos.density(p), m_j = rho_j dx^2).
struct Lattice {
  std::shared_ptr<SphModel<2>> model = std::make_shared<SphModel<2>>();
  std::vector<double> y;  // v, x, rho blocks, as StateLayout<2> lays them out
  StateLayout<2> layout{kSide * kSide};

  template <class Field>
  explicit Lattice(Field p) {
    model->h = 1.3 * kDx;
    model->eos.B = 1.0e5;  // a soft EOS: rho -> p -> rho round trips lose ~B * 1e-16 Pa, not more
    const long n = kSide * kSide;
    model->mass.resize(n);
    y.assign(static_cast<std::size_t>(layout.size()), 0.0);
    double* x = y.data() + layout.offset(StateBlock::position);
    double* rho = y.data() + layout.offset(StateBlock::density);
    for (long k = 0; k < n; ++k) {
      const double xi = (static_cast<double>(k % kSide) + 0.5) * kDx, yi = (static_cast<double>(k / kSide) + 0.5) * kDx;
      x[2 * k] = xi;
      x[2 * k + 1] = yi;
      rho[k] = model->eos.density(p(xi, yi));
      model->mass[k] = rho[k] * kDx * kDx;
    }
  }
  [[nodiscard]] ConstStateView<2> state() const { return {layout, y.data()}; }
  [[nodiscard]] double at(double px, double py) const {
    const CubicSpline<2> w(model->h);
    return shepard_pressure<2>([&](double r) { return w.value(r); }, w.support_radius(), Eigen::Vector2d(px, py),
                               state(), *model);
  }
};

std::string refusal(const std::string& text) {
  try {
    parse_probe_list(text, "--probe");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

BOOST_AUTO_TEST_SUITE(pressure_probe)

// Exact up to the EOS round trip: |p - p(density(p))| <= ~10 ulp of B = 1e5 Pa, ~1e-10 Pa; the
// sums add ~30 terms of ~1e3 Pa, ~1e-12 Pa of rounding. 1e-9 Pa is far below any modelling error.
constexpr double kRoundoff = 1e-9;

BOOST_AUTO_TEST_CASE(a_constant_field_is_read_exactly_wherever_the_probe_is_wet) {
  const Lattice lattice([](double, double) { return 1234.5; });
  for (const auto& [px, py] : {std::pair{1.0, 1.0}, {0.537, 0.81}, {0.0, 1.3}, {0.05, 0.05}, {1.9, 2.04}})
    BOOST_TEST(std::abs(lattice.at(px, py) - 1234.5) < kRoundoff, px << "," << py << ": " << lattice.at(px, py));
}

BOOST_AUTO_TEST_CASE(a_linear_field_is_exact_at_a_symmetric_point) {
  const auto p = [](double x, double y) { return 5000.0 + 300.0 * x - 2000.0 * y; };
  const Lattice lattice(p);
  // (1, 1) is a lattice vertex: the particles within 2h pair off as +-(x_j - x).
  BOOST_TEST(std::abs(lattice.at(1.0, 1.0) - p(1.0, 1.0)) < kRoundoff, lattice.at(1.0, 1.0));
  // Off the symmetry the interpolant reads p at the weights' centre, which the lattice's
  // discrete asymmetry moves off the point by a small fraction of dx: measured 0.23 Pa at
  // (0.93, 1.21); bounded by 0.1 % of p's change across the support diameter 4h (0.52 Pa), so a
  // wrong weight (V_j, W or the normalisation) fails by far.
  BOOST_TEST(std::abs(lattice.at(0.93, 1.21) - p(0.93, 1.21)) < 1e-3 * 2000.0 * 2.0 * 1.3 * kDx,
             lattice.at(0.93, 1.21));
}

BOOST_AUTO_TEST_CASE(a_dry_probe_reads_zero) {
  const Lattice lattice([](double, double) { return 1234.5; });
  BOOST_TEST(lattice.at(5.0, 5.0) == 0.0);       // no particle within 2h
  BOOST_TEST(lattice.at(1.0, 2.0 + 2.5 * kDx) == 0.0);  // 0.3 m above the top row: beyond 2h = 0.26 m
  // 1.5 h above the free surface (y = 2): particles are in reach (the top row at 1.95 is 1.88 h
  // away), but their weight is ~1e-4 of a full support, below kDryFraction = 0.05: dry.
  BOOST_TEST(lattice.at(1.0, 2.0 + 1.5 * 1.3 * kDx) == 0.0);
  // On the free surface the support is half filled (denominator ~0.5): wet and exact.
  BOOST_TEST(std::abs(lattice.at(1.0, 2.0) - 1234.5) < kRoundoff);
}

BOOST_AUTO_TEST_CASE(probes_have_as_many_coordinates_as_the_scene_dimensions) {
  const Lattice lattice([](double, double) { return 10.0; });
  const PressureProbes<2> probes({"a=1,1", "b=5,5"}, "cubic-spline", lattice.model);
  BOOST_TEST((probes.columns() == std::vector<std::string>{"p_a", "p_b"}));
  const std::vector<double> readings = probes.measure(lattice.state());
  BOOST_TEST(std::abs(readings[0] - 10.0) < kRoundoff);
  BOOST_TEST(readings[1] == 0.0);
  BOOST_CHECK_THROW(PressureProbes<2>({"a=1,1,1"}, "cubic-spline", lattice.model), InputError);
  BOOST_CHECK_THROW(PressureProbes<3>({"a=1,1"}, "cubic-spline", std::make_shared<SphModel<3>>()), InputError);
  BOOST_TEST(PressureProbes<2>({}, "cubic-spline", lattice.model).measure(lattice.state()).empty());
}

BOOST_AUTO_TEST_CASE(specs_are_normalised_and_bad_ones_refused) {
  const auto list = parse_probe_list("floor=0.50,5e-2;top_1=1,1.9,0", "--probe");
  BOOST_REQUIRE(list.size() == 2u);
  BOOST_TEST(probe_text(list[0]) == "floor=0.5,0.05");
  BOOST_TEST(probe_text(list[1]) == "top_1=1,1.9,0");
  BOOST_TEST(refusal("floor") == "--probe 'floor' has no '=': give NAME=X,Y (2-D) or NAME=X,Y,Z (3-D)");
  BOOST_TEST(refusal("=1,2") == "--probe: empty probe name: give NAME=X,Y");
  BOOST_TEST(refusal("a-b=1,2").find("probe name 'a-b' must be letters, digits and '_' only") != std::string::npos);
  BOOST_TEST(refusal("a=1,2;a=3,4") == "--probe: duplicate probe name 'a'");
  BOOST_TEST(refusal("a=1") == "--probe 'a' has 1 coordinates: give 2 (X,Y) or 3 (X,Y,Z)");
  BOOST_TEST(refusal("a=1,2,3,4") == "--probe 'a' has 4 coordinates: give 2 (X,Y) or 3 (X,Y,Z)");
  BOOST_TEST(refusal("a=1,x") == "--probe 'a' coordinate: 'x' is not a finite number");
  BOOST_TEST(refusal("a=1,nan") == "--probe 'a' coordinate: 'nan' is not a finite number");
  BOOST_TEST(refusal("a=inf,1") == "--probe 'a' coordinate: 'inf' is not a finite number");
  BOOST_TEST(refusal("a=1,") == "--probe 'a' coordinate: '' is not a finite number");
  BOOST_TEST(refusal("a=1,2\n") == "--probe: a probe spec holds the control byte \\x0a");
  std::string many;
  for (std::size_t k = 0; k <= kMaxProbes; ++k) many += (k ? ";p" : "p") + std::to_string(k) + "=0,0";
  BOOST_TEST(refusal(many) == "--probe: 1001 probes, more than the limit of 1000");
}

BOOST_AUTO_TEST_SUITE_END()
