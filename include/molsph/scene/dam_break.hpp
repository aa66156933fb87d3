// The paper's second example (sec. 7.2, Figure 2): a 2-D water column collapsing under gravity
// in an open tank, held by walls of fixed boundary particles exerting eq. (40).
//
//   dam-break        flat floor, for validation against Martin and Moyce (1952)
//   dam-break-slope  the same column, with a straight slope on the floor downstream
//
// Geometry (paper/dam_break.md has the figure and every measure). The tank's inner surfaces are
// the back wall x = 0, the floor y = 0 and the far wall x = tank_length, open at the top
// (walls up to y = tank_height). The column fills [0, column_width] x [0, column_height] with a
// square lattice of spacing dx, particle centres at (i + 1/2, j + 1/2) dx, each owning dx^2.
// The boundary particles lie on lines a distance r0 - dx/2 behind every surface, so the first
// fluid row is exactly r0 from them and eq. (40), zero for r >= r0, exerts no force at t = 0.
// The slope rises from (slope_start, 0) at slope_angle_deg up to the far wall and replaces the
// floor downstream of its foot.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "molsph/physics/sph_model.hpp"
#include "molsph/scene/scene.hpp"
#include "molsph/wall/lennard_jones_wall.hpp"

namespace molsph {

struct DamBreakGeometry {
  double column_width = 1.0;   // L, m
  double column_height = 2.0;  // H, m
  double tank_length = 4.0;    // m, inner length between the back and the far wall
  double tank_height = 8.0;    // m, height of the walls above the floor (4 H: the far-wall jet rises to ~3.3 H)
  double dx = 0.02;            // lattice spacing of the column, m
  double r0 = 0.02;            // reach of the wall force, eq. (40), m
  bool slope = false;
  double slope_start = 2.0;      // x of the slope's foot, m
  double slope_angle_deg = 45.0; // inclination, degrees

  /// Throws InputError, naming the offending keys, unless the geometry is buildable: positive
  /// sizes, a column that fits the tank (and stands upstream of the slope), dx dividing the
  /// column, r0 >= dx/2 (boundary lines behind the surfaces) and a slope inside the tank.
  void validate() const;

  [[nodiscard]] long columns() const;  // lattice columns, column_width / dx
  [[nodiscard]] long rows() const;     // lattice rows, column_height / dx
  /// Distance of the boundary-particle lines behind the surfaces, r0 - dx/2.
  [[nodiscard]] double wall_offset() const { return r0 - 0.5 * dx; }
  /// Spacing of the boundary particles along every wall: r0 / 2 (see boundary_particles).
  [[nodiscard]] double boundary_spacing() const { return 0.5 * r0; }
  [[nodiscard]] double slope_tan() const;
  /// Height of the slope surface above the floor at x (0 upstream of the foot).
  [[nodiscard]] double slope_height(double x) const;
  /// Distance from a point to the bottom surface (floor, and slope if any).
  [[nodiscard]] double bottom_distance(double x, double y) const;
  /// Distance from a point to the slope surface (infinite without a slope).
  [[nodiscard]] double slope_distance(double x, double y) const;
};

/// The boundary particles: along the back wall, the floor (up to the slope's foot), the slope and
/// the far wall, on lines wall_offset() behind the surfaces, each segment divided evenly at a
/// spacing <= boundary_spacing() = r0/2, corners shared.
///
/// Why r0/2: a fluid particle can only pass between two boundary particles through the midpoint
/// of their gap, the weakest spot of the wall. With spacing s = r0/2 the wall potential of
/// eq. (40) there is U = 2 (D/4)(16 - 1)^2 + 2 (D/4)(16/9 - 1)^2 = 112.7 D = 563 g H for
/// D = 5 g H, against a kinetic energy per unit mass of 4 g H at twice the free-fall speed
/// sqrt(2 g H); and the largest normal force the gap can exert, 2.45e3 g H / r0 per unit mass,
/// exceeds the hydrostatic load of a particle at the bottom of the column, ~ g H / dx, by three
/// orders of magnitude, and the load of a water-hammer pressure rho0 c0 sqrt(2 g H) by two. At
/// s = r0 the same force would be only ~60 g H / r0 (estimate from the two nearest particles),
/// within reach of an impact's pressure peak. tests/wall/lennard_jones_wall_test.cpp computes
/// the barrier and the force from this layout, and throws particles at the walls.
Vectors2 boundary_particles(const DamBreakGeometry& g);

/// The dummy wall particles of Adami et al. (2012) for `walls = dummy` (wall/adami_dummy_wall.hpp):
/// a square lattice of spacing dx in `layers` layers behind every surface - the back wall, the
/// floor, the slope (its lattice turned with it) and the far wall - at depths (k + 1/2) dx,
/// k = 0 .. layers-1, up to the tops of the walls, so the first layer lies where the
/// Lennard-Jones boundary particles of the default r0 = dx do. Each lattice point belongs to the
/// surface nearest to it (the first in that order on a tie): the corner blocks are filled once,
/// and where the slope meets the floor and the far wall the lattices meet without overlapping.
/// Points farther than layers * dx from the fluid's region are left out (beyond any support).
/// `normals`, if given, receives each point's surface normal, pointing into the fluid.
Vectors2 dummy_wall_particles(const DamBreakGeometry& g, int layers, Vectors2* normals = nullptr);

/// Where a fluid particle is, judged by its centre against the boundary-particle lines.
enum class TankPlace { inside, penetrated, escaped };
/// escaped: above the tops of the walls (y > tank_height), where nothing holds it in;
/// penetrated: otherwise behind a boundary-particle line (back wall, floor, slope, far wall).
TankPlace tank_place(const DamBreakGeometry& g, double x, double y);

/// The tank as the region the walls hold the fluid in (physics/containment.hpp): a particle that
/// penetrated a wall or escaped over it ends the run as unstable (the scene's default,
/// `wall_failure = stop`; `count` only counts them in series.csv, for studies of the failure).
class TankContainment final : public Containment<2> {
 public:
  explicit TankContainment(const DamBreakGeometry& g) : g_(g) {}
  [[nodiscard]] std::string violation(const Eigen::Matrix<double, 2, 1>& x) const override;

 private:
  DamBreakGeometry g_;
};

/// The dam break's measures (paper/dam_break.md defines each):
///   T = t sqrt(2 g / L); front = largest x_i + dx/2 over fluid touching the bottom (centre
///   closer than dx to the floor or slope surface), from the back wall; Z = front / L;
///   column_height = largest y_i + dx/2 over fluid touching the back wall (x_i < dx);
///   eta = column_height / H; energies (J per metre of depth); energy_rate = dE/dt of the
///   semi-discrete system (W per metre, physics/energy_rate.hpp); penetrated, escaped counts;
///   with a slope also runup = largest y_i over fluid touching the slope.
class DamBreakDiagnostics final : public SceneDiagnostics<2> {
 public:
  DamBreakDiagnostics(const DamBreakGeometry& geometry, double gravity,
                      std::shared_ptr<const SphModel<2>> model, Vectors2 boundary,
                      std::optional<LennardJonesLaw> law, int dummy_layers = 0);

  /// Kinetic + potential energy, and internal + wall energy: together what series.csv's energy
  /// columns add up to.
  [[nodiscard]] double mechanical_energy(const ConstStateView<2>& y) const override;
  [[nodiscard]] double stored_energy(const ConstStateView<2>& y) const override;
  /// The initial potential energy sum m g y (y = 0 on the floor): what the column can release.
  [[nodiscard]] EnergyScale energy_scale(const ConstStateView<2>& y0) const override;
  [[nodiscard]] std::vector<std::string> columns() const override;
  /// Its energy is kinetic + potential + wall + the Tait internal energy m e(rho): the energy
  /// physics/energy_rate.hpp differentiates.
  [[nodiscard]] bool measures_energy_rate() const override { return true; }
  std::vector<double> measure(double t, const ConstStateView<2>& y, double energy_rate) override;
  [[nodiscard]] std::vector<std::pair<std::string, double>> summary() const override;
  /// [max_penetrated, max_escaped, max_runup, T_front_at_far_wall, max_energy_rate, last measures...]
  [[nodiscard]] std::vector<double> running_state() const override;
  void restore_running_state(const std::vector<double>& state) override;

 private:
  [[nodiscard]] double wall_energy(const ConstStateView<2>& y) const;

  DamBreakGeometry g_;
  double gravity_;
  std::shared_ptr<const SphModel<2>> model_;
  // Its own copy of the Lennard-Jones wall, for the wall energy only; none for dummy walls,
  // which store no energy (wall/adami_dummy_wall.hpp).
  std::optional<LennardJonesWall<2>> wall_;
  int dummy_layers_ = 0;
  long boundary_count_;
  std::vector<double> last_;
  double max_penetrated_ = 0.0, max_escaped_ = 0.0, max_runup_ = 0.0, t_far_wall_ = -1.0;
  // The largest energy_rate measured; -inf until one is (the first output's rate may be < 0).
  double max_energy_rate_ = -std::numeric_limits<double>::infinity();
};

/// Shared implementation of the two scenes.
class DamBreakScene : public SceneOf<2> {
 public:
  explicit DamBreakScene(bool slope) : slope_(slope) {}
  [[nodiscard]] std::string name() const override { return slope_ ? "dam-break-slope" : "dam-break"; }
  [[nodiscard]] std::string description() const override;
  /// Dimensionless end time T = t sqrt(2 g / L): 8 for the flat floor (the front has hit the far
  /// wall at T ~ 3.4 and the surge has run up and back), 10 with the slope.
  [[nodiscard]] double default_t_end() const override;
  void declare_parameters(ParameterSet& p) const override;
  [[nodiscard]] SceneSetup<2> build(const ParameterSet& p) const override;
  /// The geometry the parameters describe (validated). Virtual: the hydrostatic column
  /// (scene/hydrostatic_column.hpp) builds the same tank with its own keys.
  [[nodiscard]] virtual DamBreakGeometry geometry(const ParameterSet& p) const;

  /// The keys of the water and the walls that build() reads besides the geometry's (gravity,
  /// the equation of state, h, the Lennard-Jones walls, wall_failure), and the viscosity defaults
  /// of these scenes: shared with the hydrostatic column, whose build is this one's, and the 3-D
  /// dam break (scene/dam_break_3d.hpp), whose gravity is along -`vertical`.
  static void declare_water_and_wall_parameters(ParameterSet& p, char vertical = 'y');
  static void set_viscosity_defaults(ParameterSet& p);
  /// The reach r0 the tank's containment lines are placed with: lj_r0 (0: dx) for Lennard-Jones
  /// walls, dx for dummy walls. Refuses (InputError) lj_D or lj_r0 other than 0 (auto) for dummy
  /// walls and wall_slip = free for Lennard-Jones walls.
  static double wall_reach(const ParameterSet& p, double dx);

 private:
  bool slope_;
};

}  // namespace molsph
