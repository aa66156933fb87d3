// A column of water at rest in a tank exactly its width: the check of the pressure probes
// (diagnostics/pressure_probe.hpp) and of a formulation's hydrostatic balance. It is the dam
// break's tank and lattice (scene/dam_break.hpp) with tank_length = column_width and no slope:
// the fluid fills [0, L] x [0, H] between the back and far walls, starting from the hydrostatic
// density of the dam break, and should stay at rest with p(y) = rho0 g (H - y) to the
// compressibility's first order. Its measures are the dam break's plus max_speed, the largest
// particle speed at each output (series.csv), and largest_speed, the largest over the outputs
// (summary.json): a column at rest moves only by its numerical errors. Keys: those of the dam
// break except tank_length (it is column_width) and the slope's; tank_height defaults to 2 H.
#pragma once

#include <string>

#include "molsph/scene/dam_break.hpp"

namespace molsph {

class HydrostaticColumnScene final : public DamBreakScene {
 public:
  HydrostaticColumnScene() : DamBreakScene(false) {}
  [[nodiscard]] std::string name() const override { return "hydrostatic-column"; }
  [[nodiscard]] std::string description() const override;
  /// 2 s: ~60 sound crossings H / c0 at the defaults (c0 = 10 sqrt(2 g H) = 63 m/s) for the
  /// start's acoustic transients to decay, and 4.4 free-fall times sqrt(H / g) of any drift.
  [[nodiscard]] double default_t_end() const override { return 2.0; }
  void declare_parameters(ParameterSet& p) const override;
  [[nodiscard]] DamBreakGeometry geometry(const ParameterSet& p) const override;
  /// The dam break's set-up of this geometry, its diagnostics extended by the speeds.
  [[nodiscard]] SceneSetup<2> build(const ParameterSet& p) const override;
};

}  // namespace molsph
