#include "molsph/scene/hydrostatic_column.hpp"

#include <algorithm>
#include <memory>
#include <utility>

#include "molsph/core/error.hpp"

namespace molsph {
namespace {

/// The dam break's diagnostics and the speeds: max_speed at each output, largest_speed over them.
class ColumnDiagnostics final : public SceneDiagnostics<2> {
 public:
  explicit ColumnDiagnostics(std::unique_ptr<SceneDiagnostics<2>> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] double mechanical_energy(const ConstStateView<2>& y) const override {
    return inner_->mechanical_energy(y);
  }
  [[nodiscard]] double stored_energy(const ConstStateView<2>& y) const override { return inner_->stored_energy(y); }
  [[nodiscard]] EnergyScale energy_scale(const ConstStateView<2>& y0) const override {
    return inner_->energy_scale(y0);
  }
  [[nodiscard]] std::vector<std::string> columns() const override {
    std::vector<std::string> c = inner_->columns();
    c.emplace_back("max_speed");
    return c;
  }
  [[nodiscard]] bool measures_energy_rate() const override { return inner_->measures_energy_rate(); }
  std::vector<double> measure(double t, const ConstStateView<2>& y, double energy_rate) override {
    std::vector<double> m = inner_->measure(t, y, energy_rate);
    double speed = 0.0;
    for (long i = 0; i < y.particles(); ++i) speed = std::max(speed, y.v.col(i).norm());
    largest_ = std::max(largest_, speed);
    m.push_back(speed);
    return m;
  }
  [[nodiscard]] std::vector<std::pair<std::string, double>> summary() const override {
    auto s = inner_->summary();
    s.emplace_back("largest_speed", largest_);
    return s;
  }
  /// The dam break's running state, then largest_speed.
  [[nodiscard]] std::vector<double> running_state() const override {
    std::vector<double> s = inner_->running_state();
    s.push_back(largest_);
    return s;
  }
  void restore_running_state(const std::vector<double>& s) override {
    if (s.empty()) throw InputError("checkpoint carries no hydrostatic-column diagnostics");
    inner_->restore_running_state(std::vector<double>(s.begin(), s.end() - 1));
    largest_ = s.back();
  }

 private:
  std::unique_ptr<SceneDiagnostics<2>> inner_;
  double largest_ = 0.0;
};

}  // namespace

SceneSetup<2> HydrostaticColumnScene::build(const ParameterSet& p) const {
  SceneSetup<2> s = DamBreakScene::build(p);
  s.diagnostics = std::make_unique<ColumnDiagnostics>(std::move(s.diagnostics));
  return s;
}

std::string HydrostaticColumnScene::description() const {
  return "water column at rest in a tank its width (the dam break's tank, no slope): hydrostatic check";
}

void HydrostaticColumnScene::declare_parameters(ParameterSet& p) const {
  // The dam break's keys and defaults (DamBreakScene::declare_parameters, whose build reads them),
  // without tank_length (= column_width here) and the slope's; walls 2 H high.
  const DamBreakGeometry d;
  p.declare_real("column_width", d.column_width, 0.0, 1.0e4, "water column width L = tank length, m",
                 ParameterSet::Bounds::open_min);
  p.declare_real("column_height", d.column_height, 0.0, 1.0e4, "water column height H, m",
                 ParameterSet::Bounds::open_min);
  p.declare_real("tank_height", 2.0 * d.column_height, 0.0, 1.0e4, "height of the tank walls, m (open top)",
                 ParameterSet::Bounds::open_min);
  p.declare_real("dx", d.dx, 0.0, 1.0e3, "particle spacing, m; must divide column_width and column_height",
                 ParameterSet::Bounds::open_min);
  // The water, the walls and the viscosity defaults are the dam break's (alpha = 0.1, beta = 0):
  // the column at rest rings acoustically as it settles onto the walls, and that ringing must decay.
  declare_water_and_wall_parameters(p);
  set_viscosity_defaults(p);
}

DamBreakGeometry HydrostaticColumnScene::geometry(const ParameterSet& p) const {
  DamBreakGeometry g;
  g.column_width = p.real("column_width");
  g.column_height = p.real("column_height");
  g.tank_length = g.column_width;  // the tank is exactly the column's width: nothing can flow
  g.tank_height = p.real("tank_height");
  g.dx = p.real("dx");
  g.r0 = wall_reach(p, g.dx);
  g.slope = false;
  g.validate();
  return g;
}

}  // namespace molsph
