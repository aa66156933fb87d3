// SPHERIC benchmark test 2 (Kleefsman et al. 2005, J. Comput. Phys. 206:363), the 3-D dam break
// with an obstacle (issue 14, item 2): scene `dam-break-3d`.
//
// Geometry, in the frame of the validation data (experiments/13_spheric2/data): a tank
// [0, tank_length] x [0, tank_width] x [0, tank_height] = 3.22 x 1 x 1 m, open at the top, gravity
// along -z; the water [0, water_length] x [0, tank_width] x [0, water_height] = 1.228 x 1 x 0.55 m
// against the back wall x = 0; an obstacle box on the floor, obstacle_length x obstacle_width x
// obstacle_height = 0.16 x 0.4 x 0.161 m, its face towards the water at x = obstacle_x = 2.42 m,
// centred in y. Pressure probe P1 of the experiment sits on that face at (2.42, 0.5, 0.021).
//
// The water is a lattice of cells of about dx (each axis divided evenly: 1.228 / 0.04 is not a
// whole number, so the x spacing is 1.228 / 31), hydrostatic at the start like the 2-D column.
// Both wall models of the 2-D tank (scene/dam_break.hpp) for the tank and the obstacle:
//   lennard-jones  boundary particles on planes r0 - dx/2 behind every surface (the tank's: r0 minus
//                  half the water lattice's spacing normal to it), spaced <= r0/2,
//                  exerting the paper's eq. (40) (the 2-D wall's rule, for the same reason);
//   dummy          Adami et al. (2012) wall particles, a lattice of spacing dx in `layers` layers
//                  behind every surface (inside the obstacle), owned by the nearest surface.
// Containment: a fluid particle behind a wall's boundary plane below the walls' top, or inside the
// obstacle's, has penetrated; one above the walls' top and outside the tank's footprint has
// escaped (one above the top over the tank is airborne, and falls back).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "molsph/physics/containment.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/scene/scene.hpp"
#include "molsph/wall/lennard_jones_wall.hpp"

namespace molsph {

struct Spheric2Geometry {
  double tank_length = 3.22, tank_width = 1.0, tank_height = 1.0;  // m
  double water_length = 1.228, water_height = 0.55;                // m; the water spans the tank's width
  bool obstacle = true;
  double obstacle_x = 2.42;        // x of the face towards the water, m
  double obstacle_length = 0.16;   // along x, m
  double obstacle_width = 0.4;     // along y, centred in the tank, m
  double obstacle_height = 0.161;  // m
  double dx = 0.04;                // nominal particle spacing, m
  double r0 = 0.04;                // reach of the Lennard-Jones wall force (dx by default), m

  /// Throws InputError naming the offending keys unless the geometry is buildable.
  void validate() const;
  /// Lattice cells of the water along x, y, z: each extent / dx rounded to the nearest whole number.
  [[nodiscard]] Eigen::Vector3i cells() const;
  /// The lattice's spacing along each axis: extent / cells.
  [[nodiscard]] Eigen::Vector3d spacing() const;
  /// Distance of the obstacle's Lennard-Jones planes behind its faces, r0 - dx/2.
  [[nodiscard]] double wall_offset() const { return r0 - 0.5 * dx; }
  /// The same for the tank's walls normal to `axis`: r0 - (the water lattice's spacing on that
  /// axis)/2, so that the first row of water is exactly r0 from them and eq. (40) exerts no force
  /// at t = 0 (with the nominal dx/2 the floor's row at 0.0393/2 m would start 0.5 % inside the
  /// reach at dx = 0.04, pushed at about 3 g).
  [[nodiscard]] double tank_offset(int axis) const { return r0 - 0.5 * spacing()[axis]; }
  [[nodiscard]] double boundary_spacing() const { return 0.5 * r0; }
  [[nodiscard]] Eigen::Vector3d obstacle_lo() const;
  [[nodiscard]] Eigen::Vector3d obstacle_hi() const;
};

/// The Lennard-Jones boundary particles of the tank and the obstacle (see the file comment),
/// duplicates where planes meet removed.
Points<3> spheric2_boundary_particles(const Spheric2Geometry& g);
/// The dummy wall particles in `layers` layers, and (if given) each one's surface normal into the fluid.
Points<3> spheric2_dummy_wall_particles(const Spheric2Geometry& g, int layers, Points<3>* normals = nullptr);

/// Where fluid may be, judged by a particle's centre against the Lennard-Jones planes (computed
/// once from the geometry: the containment check runs on every particle after every step).
struct Tank3Limits {
  explicit Tank3Limits(const Spheric2Geometry& g);
  Eigen::Vector3d lo, hi;                // the tank's planes (hi.z() = the walls' top)
  bool obstacle;
  Eigen::Vector3d obstacle_lo, obstacle_hi;  // the obstacle's planes
};
enum class Tank3Place { inside, penetrated, escaped };
Tank3Place tank3_place(const Tank3Limits& t, const Eigen::Vector3d& x);

class Tank3Containment final : public Containment<3> {
 public:
  explicit Tank3Containment(const Spheric2Geometry& g) : limits_(g) {}
  [[nodiscard]] std::string violation(const Eigen::Matrix<double, 3, 1>& x) const override;

 private:
  Tank3Limits limits_;
};

class DamBreak3dScene final : public SceneOf<3> {
 public:
  [[nodiscard]] std::string name() const override { return "dam-break-3d"; }
  [[nodiscard]] std::string description() const override {
    return "3-D: SPHERIC test 2 (Kleefsman et al. 2005), dam break onto a box, pressure probe P1";
  }
  /// 6 s: the experiment's records reach T = t sqrt(g / H) = 25.
  [[nodiscard]] double default_t_end() const override { return 6.0; }
  void declare_parameters(ParameterSet& p) const override;
  [[nodiscard]] SceneSetup<3> build(const ParameterSet& p) const override;
  [[nodiscard]] static Spheric2Geometry geometry(const ParameterSet& p);
};

}  // namespace molsph
