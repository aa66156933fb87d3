// A 3-D system through the same driver as the paper's 2-D scenes (issue 10, item 6): a test
// scene, registered at run time, builds a cube of fluid particles in three dimensions, and
// run_simulation composes, integrates and writes it as it does the drop. No 3-D scene ships
// yet (issue 14); what is proven here is that nothing between the registry and the files is
// two-dimensional: the dispatch on Scene::dimension(), make_system<3>, the runaway guard, the
// particle orders, final.csv's x,y,z columns, the VTK points and gravity along -z.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "../support/run_outputs.hpp"
#include "molsph/core/error.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/physics/gravity.hpp"
#include "molsph/scene/scene.hpp"

namespace fs = std::filesystem;
using namespace molsph;
using namespace molsph_test;

namespace {

/// Kinetic + potential (gravity along -z) + compression energy, for the runaway guard.
class CubeDiagnostics final : public SceneDiagnostics<3> {
 public:
  CubeDiagnostics(std::shared_ptr<const SphModel<3>> model, double g) : model_(std::move(model)), g_(g) {}
  [[nodiscard]] double mechanical_energy(const ConstStateView<3>& y) const override {
    return 0.5 * (y.v.colwise().squaredNorm() * model_->mass)(0) + g_ * (y.x.row(2) * model_->mass)(0);
  }
  [[nodiscard]] double stored_energy(const ConstStateView<3>& y) const override {
    double e = 0.0;
    for (long i = 0; i < y.particles(); ++i) e += model_->mass[i] * model_->eos.internal_energy(y.rho[i]);
    return e;
  }
  [[nodiscard]] EnergyScale energy_scale(const ConstStateView<3>& y0) const override {
    return {0.5 * (y0.v.colwise().squaredNorm() * model_->mass)(0) + 1.0, "the initial kinetic energy + 1 J"};
  }
  [[nodiscard]] std::vector<std::string> columns() const override { return {"kinetic_energy", "mean_vz"}; }
  std::vector<double> measure(double, const ConstStateView<3>& y, double) override {
    return {0.5 * (y.v.colwise().squaredNorm() * model_->mass)(0), y.v.row(2).mean()};
  }
  [[nodiscard]] std::vector<std::pair<std::string, double>> summary() const override { return {}; }

 private:
  std::shared_ptr<const SphModel<3>> model_;
  double g_;
};

/// n^3 particles on a lattice of spacing dx centred on the origin, density rho0 (pressure 0),
/// with the divergence-free velocity v = stretch * (-x, -y, 2z) and gravity g along -z.
class TestCube3d final : public SceneOf<3> {
 public:
  [[nodiscard]] std::string name() const override { return "test-cube-3d"; }
  [[nodiscard]] std::string description() const override { return "test only: a 3-D cube of fluid"; }
  [[nodiscard]] double default_t_end() const override { return 1e-3; }
  void declare_parameters(ParameterSet& p) const override {
    p.declare_integer("n", 6, 2, 40, "particles along an edge");
    p.declare_real("stretch", 0.0, 0.0, 100.0, "velocity gradient, 1/s");
    p.declare_real("g", 0.0, 0.0, 100.0, "gravity along -z, m/s^2");
  }
  [[nodiscard]] SceneSetup<3> build(const ParameterSet& p) const override {
    const long n = p.integer("n"), count = n * n * n;
    const double dx = 0.1, a = p.real("stretch");
    SceneSetup<3> s;
    auto model = std::make_shared<SphModel<3>>();
    model->h = 1.3 * dx;
    model->domain_lo.setConstant(-100.0);
    model->domain_hi.setConstant(100.0);
    s.x.resize(3, count);
    s.v.resize(3, count);
    for (long k = 0; k < count; ++k) {
      const Eigen::Vector3d c(static_cast<double>(k % n), static_cast<double>((k / n) % n), static_cast<double>(k / (n * n)));
      s.x.col(k) = dx * (c.array() - 0.5 * static_cast<double>(n - 1)).matrix();
      s.v.col(k) = a * Eigen::Vector3d(-s.x(0, k), -s.x(1, k), 2.0 * s.x(2, k));
    }
    s.rho = Eigen::VectorXd::Constant(count, model->eos.rho0);
    model->mass = Eigen::VectorXd::Constant(count, model->eos.rho0 * dx * dx * dx);
    s.model = model;
    if (p.real("g") > 0.0) s.forces.push_back(std::make_unique<Gravity<3>>(Gravity<3>::downward(p.real("g"))));
    s.diagnostics = std::make_unique<CubeDiagnostics>(model, p.real("g"));
    s.layout_note = std::to_string(count) + " particles on a cubic lattice";
    return s;
  }
};

/// Registers the test scene once for the whole runner.
void ensure_registered() {
  static const bool done = [] {
    register_scene(std::make_unique<TestCube3d>());
    return true;
  }();
  (void)done;
}

RunOptions cube_run(const std::string& dir, std::vector<std::string> assignments) {
  ensure_registered();
  RunOptions o;
  o.scene = "test-cube-3d";
  o.assignments = std::move(assignments);
  o.output = fs::temp_directory_path() / dir;
  o.quiet = true;
  o.t_end = 2e-3;
  o.output_every = 1e-3;
  fs::remove_all(o.output);
  return o;
}

/// final.csv's rows as numbers, and its header.
std::vector<std::vector<double>> final_rows(const fs::path& p, std::string& header) {
  std::istringstream in(read(p));
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> r;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(three_d_driver)

// Free fall: at the rest density the pressure is 0 and stays 0 (no relative motion), so every
// particle falls with v_z = -g t. Modified Euler integrates a constant acceleration exactly up
// to the rounding of v_n + dt * g over about 100 steps: relative error <= 1e-12. x,y,z and
// vx,vy,vz are final.csv's columns; gravity acts on the third axis only.
BOOST_AUTO_TEST_CASE(a_cube_falls_along_z_through_the_driver) {
  RunOptions o = cube_run("molsph_three_d_fall", {"g=9.81", "particle_order=hilbert"});
  const RunResult r = run_simulation(o);
  BOOST_TEST_REQUIRE(r.status == "ok", r.message);
  std::string header;
  const auto rows = final_rows(o.output / "final.csv", header);
  BOOST_TEST(header == "id,x,y,z,vx,vy,vz,rho,p,m");
  BOOST_REQUIRE(rows.size() == 216U);
  for (const auto& row : rows) {
    BOOST_TEST(std::abs(row[6] + 9.81 * 2e-3) <= 1e-12 * 9.81 * 2e-3);
    BOOST_TEST(row[4] == 0.0);
    BOOST_TEST(row[5] == 0.0);
  }
  BOOST_TEST(fs::exists(o.output / "vtk" / "particles_000002.vtp"));
  BOOST_TEST(read(o.output / "summary.json").find("\"status\": \"ok\"") != std::string::npos);
}

// A stretching cube (v = A (-x, -y, 2z), divergence-free) under standard SPH: the pair forces are
// antisymmetric, so the total momentum, zero at the start by the lattice's symmetry, stays zero
// to round-off: |sum m v| <= 1e-10 of sum m |v| (about 1e-14 a pair sum, 216 particles, 60-odd
// steps). The flow is three-dimensional: particles above the centre move up, below it down.
BOOST_AUTO_TEST_CASE(a_stretching_cube_keeps_zero_momentum) {
  RunOptions o = cube_run("molsph_three_d_stretch", {"stretch=5"});
  const RunResult r = run_simulation(o);
  BOOST_TEST_REQUIRE(r.status == "ok", r.message);
  std::string header;
  const auto rows = final_rows(o.output / "final.csv", header);
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  double scale = 0.0;
  for (const auto& row : rows) {
    const Eigen::Vector3d v(row[4], row[5], row[6]);
    momentum += row[9] * v;
    scale += row[9] * v.norm();
    if (std::abs(row[3]) > 0.1) BOOST_TEST(row[6] * row[3] > 0.0);
  }
  BOOST_TEST(scale > 0.0);
  BOOST_TEST(momentum.norm() <= 1e-10 * scale);
}

// Pressure probes in 3-D take X,Y,Z (the driver is dimension-free: the count must be the scene's).
// The stretching cube's pressure is not uniform at t_end; the Shepard reading is a convex
// combination of the particles' pressures (positive weights, normalised), so the wet centre
// probe lies within final.csv's range of p and is not 0 there; the far probe is dry: 0.
BOOST_AUTO_TEST_CASE(probes_take_three_coordinates_in_three_d) {
  RunOptions o = cube_run("molsph_three_d_probes", {"stretch=5"});
  o.probes = {"centre=0,0,0.05", "far=5,5,5"};
  const RunResult r = run_simulation(o);
  BOOST_TEST_REQUIRE(r.status == "ok", r.message);
  std::vector<std::string> series_header;
  const auto series = read_series(o.output / "series.csv", series_header);
  const auto column = [&](const std::string& name) {
    const auto at = std::find(series_header.begin(), series_header.end(), name);
    return static_cast<std::size_t>(at - series_header.begin());
  };
  BOOST_REQUIRE(column("p_centre") < series_header.size());
  BOOST_REQUIRE(column("p_far") == column("p_centre") + 1);
  std::string header;
  const auto rows = final_rows(o.output / "final.csv", header);
  double lo = rows[0][8], hi = rows[0][8];
  for (const auto& row : rows) {
    lo = std::min(lo, row[8]);
    hi = std::max(hi, row[8]);
  }
  const double centre = series.back()[column("p_centre")];
  BOOST_TEST(lo < hi);
  BOOST_TEST(centre >= lo);
  BOOST_TEST(centre <= hi);
  BOOST_TEST(centre != 0.0);
  for (const auto& row : series) BOOST_TEST(row[column("p_far")] == 0.0);
  RunOptions two = cube_run("molsph_three_d_probes_2d", {});
  two.probes = {"c=0,0"};
  BOOST_CHECK_THROW(run_simulation(two), InputError);
  BOOST_TEST(!fs::exists(two.output));
}

BOOST_AUTO_TEST_SUITE_END()
