#include "molsph/scene/dam_break_3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/physics/gravity.hpp"
#include "molsph/scene/dam_break.hpp"
#include "molsph/wall/adami_dummy_wall.hpp"

namespace molsph {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxParticles = 2.0e7;  // the 2-D tank's limit: the state alone would exceed ~1 GB

/// An axis-aligned rectangle bounding the fluid: the plane x_axis = at, the extent [lo, hi] on the
/// other two axes (lo[axis], hi[axis] unused), and the side of the solid behind it (sign = +1:
/// the solid is at x_axis > at).
struct Face {
  int axis;
  double at;
  int sign;
  Vec3 lo, hi;

  [[nodiscard]] double distance(const Vec3& p) const {
    double d2 = (p[axis] - at) * (p[axis] - at);
    for (int k = 0; k < 3; ++k)
      if (k != axis) {
        const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
        d2 += e * e;
      }
    return std::sqrt(d2);
  }
  /// p lies on the solid's side of the plane.
  [[nodiscard]] bool behind(const Vec3& p) const { return sign * (p[axis] - at) > 0.0; }
};

Vec3 vec(double x, double y, double z) { return Vec3(x, y, z); }

/// The surfaces of the tank (floor, back, far, the two sides) and of the obstacle (the face
/// towards the water, the back face, the two sides, the top), in tie-breaking order.
std::vector<Face> faces(const Spheric2Geometry& g) {
  const double L = g.tank_length, W = g.tank_width, Ht = g.tank_height;
  std::vector<Face> f = {
      {2, 0.0, -1, vec(0, 0, 0), vec(L, W, 0)},   // floor
      {0, 0.0, -1, vec(0, 0, 0), vec(0, W, Ht)},  // back wall
      {0, L, +1, vec(0, 0, 0), vec(0, W, Ht)},    // far wall
      {1, 0.0, -1, vec(0, 0, 0), vec(L, 0, Ht)},  // side y = 0
      {1, W, +1, vec(0, 0, 0), vec(L, 0, Ht)},    // side y = W
  };
  if (g.obstacle) {
    const Vec3 lo = g.obstacle_lo(), hi = g.obstacle_hi();
    f.push_back({0, lo.x(), +1, vec(0, lo.y(), 0), vec(0, hi.y(), hi.z())});  // towards the water
    f.push_back({0, hi.x(), -1, vec(0, lo.y(), 0), vec(0, hi.y(), hi.z())});
    f.push_back({1, lo.y(), +1, vec(lo.x(), 0, 0), vec(hi.x(), 0, hi.z())});
    f.push_back({1, hi.y(), -1, vec(lo.x(), 0, 0), vec(hi.x(), 0, hi.z())});
    f.push_back({2, hi.z(), -1, vec(lo.x(), lo.y(), 0), vec(hi.x(), hi.y(), 0)});  // top
  }
  return f;
}

/// Points of the rectangle [u0, u1] x [v0, v1] on the plane x_axis = at, u and v the axes
/// (axis + 1) % 3 and (axis + 2) % 3 (x: y, z; y: z, x; z: x, y), each side divided evenly at a
/// spacing <= s, ends included.
void add_rectangle(std::vector<Vec3>& out, int axis, double at, double u0, double u1, double v0, double v1, double s) {
  const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
  const auto parts = [s](double len) { return std::max(1L, static_cast<long>(std::ceil(len / s - 1e-9))); };
  const long nu = parts(u1 - u0), nv = parts(v1 - v0);
  for (long i = 0; i <= nu; ++i)
    for (long j = 0; j <= nv; ++j) {
      Vec3 p;
      p[axis] = at;
      p[ua] = u0 + (u1 - u0) * static_cast<double>(i) / static_cast<double>(nu);
      p[va] = v0 + (v1 - v0) * static_cast<double>(j) / static_cast<double>(nv);
      out.push_back(p);
    }
}

/// The points, with those closer than `tol` to an earlier one (in lexicographic order of
/// coordinates rounded to tol) removed: where two planes of boundary particles meet.
Points<3> without_duplicates(std::vector<Vec3> pts, double tol) {
  const auto key = [tol](const Vec3& p) {
    return std::make_tuple(std::llround(p.x() / tol), std::llround(p.y() / tol), std::llround(p.z() / tol));
  };
  std::sort(pts.begin(), pts.end(), [&](const Vec3& a, const Vec3& b) { return key(a) < key(b); });
  pts.erase(std::unique(pts.begin(), pts.end(), [&](const Vec3& a, const Vec3& b) { return key(a) == key(b); }),
            pts.end());
  Points<3> out(3, static_cast<long>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k) out.col(static_cast<long>(k)) = pts[k];
  return out;
}

/// p strictly inside the obstacle box (false without an obstacle).
bool inside_obstacle(const Spheric2Geometry& g, const Vec3& p) {
  return g.obstacle && (p.array() > g.obstacle_lo().array()).all() && (p.array() < g.obstacle_hi().array()).all();
}

}  // namespace

// ---- geometry ----------------------------------------------------------------------------------

Eigen::Vector3i Spheric2Geometry::cells() const {
  const auto n = [this](double len) { return static_cast<int>(std::max(1L, std::lround(len / dx))); };
  return {n(water_length), n(tank_width), n(water_height)};
}

Eigen::Vector3d Spheric2Geometry::spacing() const {
  const Eigen::Vector3i c = cells();
  return {water_length / c.x(), tank_width / c.y(), water_height / c.z()};
}

Eigen::Vector3d Spheric2Geometry::obstacle_lo() const {
  return {obstacle_x, 0.5 * (tank_width - obstacle_width), 0.0};
}
Eigen::Vector3d Spheric2Geometry::obstacle_hi() const {
  return {obstacle_x + obstacle_length, 0.5 * (tank_width + obstacle_width), obstacle_height};
}

void Spheric2Geometry::validate() const {
  const auto positive = [](const char* key, double v) {
    if (!(v > 0.0)) throw InputError(fmt::format("{} must be positive, got {}", key, v));
  };
  positive("tank_length", tank_length);
  positive("tank_width", tank_width);
  positive("tank_height", tank_height);
  positive("water_length", water_length);
  positive("water_height", water_height);
  positive("dx", dx);
  positive("lj_r0", r0);
  if (water_length > tank_length || water_height > tank_height)
    throw InputError(fmt::format("the water ({} x {} m) does not fit the tank ({} x {} m)", water_length,
                                 water_height, tank_length, tank_height));
  if (dx > 0.5 * std::min({water_length, tank_width, water_height}))
    throw InputError(fmt::format("dx = {} leaves fewer than two particles across the water ({} x {} x {} m)", dx,
                                 water_length, tank_width, water_height));
  const Eigen::Vector3i c = cells();
  if (static_cast<double>(c.x()) * c.y() * c.z() > kMaxParticles)
    throw InputError(fmt::format("dx = {} gives {} x {} x {} fluid particles, more than {:.0e}", dx, c.x(), c.y(),
                                 c.z(), kMaxParticles));
  const double half_cell = 0.5 * std::max(dx, spacing().maxCoeff());
  if (r0 < half_cell)
    throw InputError(fmt::format("lj_r0 = {} must be at least half the particle spacing, {}: the boundary particles "
                                 "sit r0 - dx/2 behind the walls", r0, half_cell));
  if (tank_width < 2.0 * r0 || tank_length < 2.0 * r0)
    throw InputError(fmt::format("the tank ({} x {} m) must be wider than twice the wall-force reach lj_r0 = {}",
                                 tank_length, tank_width, r0));
  if (!obstacle) return;
  positive("obstacle_length", obstacle_length);
  positive("obstacle_width", obstacle_width);
  positive("obstacle_height", obstacle_height);
  if (!(obstacle_x >= water_length && obstacle_x + obstacle_length <= tank_length))
    throw InputError(fmt::format("the obstacle [{}, {}] must stand downstream of the water (x >= water_length = {}) "
                                 "and inside the tank (x <= tank_length = {})",
                                 obstacle_x, obstacle_x + obstacle_length, water_length, tank_length));
  if (obstacle_width > tank_width || obstacle_height >= tank_height)
    throw InputError(fmt::format("the obstacle ({} m wide, {} m high) must fit the tank ({} m wide, {} m high)",
                                 obstacle_width, obstacle_height, tank_width, tank_height));
  // Its Lennard-Jones planes lie r0 - dx/2 inside it: it must be thicker than twice that.
  const double inner = 2.0 * wall_offset();
  if (obstacle_length <= inner || obstacle_width <= inner || obstacle_height <= wall_offset())
    throw InputError(fmt::format("the obstacle ({} x {} x {} m) is too small for walls r0 - dx/2 = {} m inside it",
                                 obstacle_length, obstacle_width, obstacle_height, wall_offset()));
}

Points<3> spheric2_boundary_particles(const Spheric2Geometry& g) {
  g.validate();
  const double s = g.boundary_spacing();
  const double ox = g.tank_offset(0), oy = g.tank_offset(1), oz = g.tank_offset(2);
  const double L = g.tank_length, W = g.tank_width, Ht = g.tank_height;
  std::vector<Vec3> pts;
  // The tank's planes, each extended over the edges it shares with another so that they meet
  // (the 2-D polyline's corners); up to the walls' top.
  add_rectangle(pts, 2, -oz, -ox, L + ox, -oy, W + oy, s);  // floor: axes (x, y)
  add_rectangle(pts, 0, -ox, -oy, W + oy, -oz, Ht, s);      // back: (y, z)
  add_rectangle(pts, 0, L + ox, -oy, W + oy, -oz, Ht, s);   // far
  add_rectangle(pts, 1, -oy, -oz, Ht, -ox, L + ox, s);      // side y = 0: (z, x)
  add_rectangle(pts, 1, W + oy, -oz, Ht, -ox, L + ox, s);   // side y = W
  if (g.obstacle) {
    // Inside the box, r0 - dx/2 behind its faces; the side planes reach down to the floor's
    // surface z = 0 (the floor's own plane lies oz below, so no two planes' points coincide).
    const double o = g.wall_offset();
    const Vec3 lo = g.obstacle_lo().array() + o, hi = g.obstacle_hi().array() - o;
    add_rectangle(pts, 0, lo.x(), lo.y(), hi.y(), 0.0, hi.z(), s);
    add_rectangle(pts, 0, hi.x(), lo.y(), hi.y(), 0.0, hi.z(), s);
    add_rectangle(pts, 1, lo.y(), 0.0, hi.z(), lo.x(), hi.x(), s);
    add_rectangle(pts, 1, hi.y(), 0.0, hi.z(), lo.x(), hi.x(), s);
    add_rectangle(pts, 2, hi.z(), lo.x(), hi.x(), lo.y(), hi.y(), s);
  }
  return without_duplicates(std::move(pts), 1e-9 * g.dx);
}

Points<3> spheric2_dummy_wall_particles(const Spheric2Geometry& g, int layers, Points<3>* normals) {
  g.validate();
  const double dx = g.dx, depth = layers * dx, tie = 1e-9 * dx;
  const std::vector<Face> fs = faces(g);
  const auto in_solid = [&](const Vec3& p) {
    return p.x() < 0.0 || p.x() > g.tank_length || p.y() < 0.0 || p.y() > g.tank_width || p.z() < 0.0 ||
           inside_obstacle(g, p);
  };
  std::vector<Vec3> pts, into_fluid;
  for (std::size_t f = 0; f < fs.size(); ++f) {
    const Face& face = fs[f];
    const int ua = (face.axis + 1) % 3, va = (face.axis + 2) % 3;
    const auto count = [&](int a) { return static_cast<long>(std::ceil((face.hi[a] - face.lo[a]) / dx - 1e-9)); };
    const long nu = count(ua), nv = count(va);
    for (long i = -layers; i < nu + layers; ++i)
      for (long j = -layers; j < nv + layers; ++j)
        for (long k = 0; k < layers; ++k) {
          Vec3 p;
          p[face.axis] = face.at + face.sign * (static_cast<double>(k) + 0.5) * dx;
          p[ua] = face.lo[ua] + (static_cast<double>(i) + 0.5) * dx;
          p[va] = face.lo[va] + (static_cast<double>(j) + 0.5) * dx;
          if (p.z() > g.tank_height || !in_solid(p)) continue;
          // The nearest surface that p lies behind owns it (the first within `tie` on a tie): a
          // point inside the obstacle is not behind the floor, so the box's corners are filled.
          double nearest = kInf;
          for (const Face& o : fs)
            if (o.behind(p)) nearest = std::min(nearest, o.distance(p));
          if (!(nearest < depth)) continue;
          std::size_t owner = 0;
          while (!(fs[owner].behind(p) && fs[owner].distance(p) <= nearest + tie)) ++owner;
          if (owner != f) continue;
          pts.push_back(p);
          Vec3 n = Vec3::Zero();
          n[face.axis] = -face.sign;
          into_fluid.push_back(n);
        }
  }
  Points<3> out(3, static_cast<long>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k) out.col(static_cast<long>(k)) = pts[k];
  if (normals) {
    normals->resize(3, out.cols());
    for (std::size_t k = 0; k < pts.size(); ++k) normals->col(static_cast<long>(k)) = into_fluid[k];
  }
  return out;
}

Tank3Limits::Tank3Limits(const Spheric2Geometry& g)
    : lo(-g.tank_offset(0), -g.tank_offset(1), -g.tank_offset(2)),
      hi(g.tank_length + g.tank_offset(0), g.tank_width + g.tank_offset(1), g.tank_height),
      obstacle(g.obstacle),
      obstacle_lo(g.obstacle_lo().array() + g.wall_offset()),
      obstacle_hi(g.obstacle_hi().array() - g.wall_offset()) {}

Tank3Place tank3_place(const Tank3Limits& t, const Eigen::Vector3d& x) {
  const bool over_tank = x.x() >= t.lo.x() && x.x() <= t.hi.x() && x.y() >= t.lo.y() && x.y() <= t.hi.y();
  if (x.z() > t.hi.z()) return over_tank ? Tank3Place::inside : Tank3Place::escaped;
  const bool in_obstacle = t.obstacle && x.x() > t.obstacle_lo.x() && x.x() < t.obstacle_hi.x() &&
                           x.y() > t.obstacle_lo.y() && x.y() < t.obstacle_hi.y() && x.z() < t.obstacle_hi.z();
  if (!over_tank || x.z() < t.lo.z() || in_obstacle) return Tank3Place::penetrated;
  return Tank3Place::inside;
}

std::string Tank3Containment::violation(const Eigen::Matrix<double, 3, 1>& x) const {
  switch (tank3_place(limits_, x)) {
    case Tank3Place::inside: return {};
    case Tank3Place::penetrated:
      return fmt::format("passed through a wall (at x = {:.4g}, y = {:.4g}, z = {:.4g} m)", x[0], x[1], x[2]);
    case Tank3Place::escaped:
      return fmt::format("escaped over the walls (at x = {:.4g}, y = {:.4g}, z = {:.4g} m, above tank_height = {:g} m "
                         "and outside the tank)", x[0], x[1], x[2], limits_.hi.z());
  }
  return {};
}

// ---- diagnostics -------------------------------------------------------------------------------

namespace {

/// The 3-D dam break's measures: T = t sqrt(g / H) (the validation data's time, H = water_height);
/// front = largest x + dx/2 over fluid touching the floor (centre below dx); energies, J: kinetic,
/// potential m g z, the Lennard-Jones walls' potential, the Tait internal energy m e(rho) (their
/// sum is what the runaway guard watches and energy_rate differentiates); penetrated, escaped.
class DamBreak3dDiagnostics final : public SceneDiagnostics<3> {
 public:
  DamBreak3dDiagnostics(const Spheric2Geometry& g, double gravity, std::shared_ptr<const SphModel<3>> model,
                        Points<3> boundary, std::optional<LennardJonesLaw> law, int dummy_layers)
      : g_(g), limits_(g), gravity_(gravity), model_(std::move(model)), dummy_layers_(dummy_layers),
        boundary_count_(boundary.cols()) {
    if (law) wall_.emplace(std::move(boundary), *law);
  }

  [[nodiscard]] double mechanical_energy(const ConstStateView<3>& y) const override {
    const auto& m = model_->mass;
    double e = 0.0;
    for (long i = 0; i < y.particles(); ++i) e += m[i] * (0.5 * y.v.col(i).squaredNorm() + gravity_ * y.x(2, i));
    return e;
  }
  [[nodiscard]] double stored_energy(const ConstStateView<3>& y) const override {
    double e = 0.0;
    for (long i = 0; i < y.particles(); ++i) e += model_->mass[i] * model_->eos.internal_energy(y.rho[i]);
    return e + wall_energy(y);
  }
  [[nodiscard]] EnergyScale energy_scale(const ConstStateView<3>& y0) const override {
    double pe = 0.0;
    for (long i = 0; i < y0.particles(); ++i) pe += model_->mass[i] * gravity_ * y0.x(2, i);
    return {pe, "the initial potential energy"};
  }
  [[nodiscard]] std::vector<std::string> columns() const override {
    return {"T", "front", "kinetic_energy", "potential_energy", "wall_energy", "internal_energy", "energy_rate",
            "penetrated", "escaped"};
  }
  [[nodiscard]] bool measures_energy_rate() const override { return true; }
  std::vector<double> measure(double t, const ConstStateView<3>& y, double energy_rate) override {
    const auto& m = model_->mass;
    double front = 0.0, ke = 0.0, pe = 0.0, ie = 0.0;
    long penetrated = 0, escaped = 0;
    for (long i = 0; i < y.particles(); ++i) {
      if (y.x(2, i) < g_.dx) front = std::max(front, y.x(0, i) + 0.5 * g_.dx);
      ke += 0.5 * m[i] * y.v.col(i).squaredNorm();
      pe += m[i] * gravity_ * y.x(2, i);
      ie += m[i] * model_->eos.internal_energy(y.rho[i]);
      switch (tank3_place(limits_, y.x.col(i))) {
        case Tank3Place::penetrated: ++penetrated; break;
        case Tank3Place::escaped: ++escaped; break;
        case Tank3Place::inside: break;
      }
    }
    last_ = {t * std::sqrt(gravity_ / g_.water_height), front, ke, pe, wall_energy(y), ie, energy_rate,
             static_cast<double>(penetrated), static_cast<double>(escaped)};
    max_penetrated_ = std::max(max_penetrated_, last_[7]);
    max_escaped_ = std::max(max_escaped_, last_[8]);
    max_energy_rate_ = std::max(max_energy_rate_, energy_rate);  // NaN leaves it
    return last_;
  }
  [[nodiscard]] std::vector<std::pair<std::string, double>> summary() const override {
    std::vector<std::pair<std::string, double>> s = {{"boundary_particles", static_cast<double>(boundary_count_)},
                                                     {"dx", g_.dx}};
    if (wall_) s.insert(s.end(), {{"lj_D_used", wall_->law().D}, {"lj_r0_used", wall_->law().r0}});
    else s.emplace_back("dummy_wall_layers", static_cast<double>(dummy_layers_));
    if (last_.empty()) return s;
    s.insert(s.end(), {{"T", last_[0]},
                       {"front", last_[1]},
                       {"max_penetrated", max_penetrated_},
                       {"max_escaped", max_escaped_},
                       {"max_energy_rate", max_energy_rate_}});
    return s;
  }
  [[nodiscard]] std::vector<double> running_state() const override {
    std::vector<double> s = {max_penetrated_, max_escaped_, max_energy_rate_};
    s.insert(s.end(), last_.begin(), last_.end());
    return s;
  }
  void restore_running_state(const std::vector<double>& s) override {
    constexpr std::size_t kMaxima = 3;
    if (s.size() != kMaxima && s.size() != kMaxima + columns().size())
      throw InputError(fmt::format("checkpoint carries {} dam-break-3d diagnostics, expected {} or {}", s.size(),
                                   kMaxima, kMaxima + columns().size()));
    max_penetrated_ = s[0];
    max_escaped_ = s[1];
    max_energy_rate_ = s[2];
    last_.assign(s.begin() + kMaxima, s.end());
  }

 private:
  [[nodiscard]] double wall_energy(const ConstStateView<3>& y) const {
    return wall_ ? wall_->potential_energy(y, model_->mass) : 0.0;
  }

  Spheric2Geometry g_;
  Tank3Limits limits_;
  double gravity_;
  std::shared_ptr<const SphModel<3>> model_;
  std::optional<LennardJonesWall<3>> wall_;  // its own copy, for the wall energy only
  int dummy_layers_;
  long boundary_count_;
  std::vector<double> last_;
  double max_penetrated_ = 0.0, max_escaped_ = 0.0;
  double max_energy_rate_ = -std::numeric_limits<double>::infinity();
};

}  // namespace

// ---- scene -------------------------------------------------------------------------------------

void DamBreak3dScene::declare_parameters(ParameterSet& p) const {
  const Spheric2Geometry d;
  using B = ParameterSet::Bounds;
  p.declare_real("tank_length", d.tank_length, 0.0, 1.0e4, "tank length along x, m", B::open_min);
  p.declare_real("tank_width", d.tank_width, 0.0, 1.0e4, "tank width along y (the water spans it), m", B::open_min);
  p.declare_real("tank_height", d.tank_height, 0.0, 1.0e4, "height of the tank walls, m (open top)", B::open_min);
  p.declare_real("water_length", d.water_length, 0.0, 1.0e4, "water column length along x from the back wall, m",
                 B::open_min);
  p.declare_real("water_height", d.water_height, 0.0, 1.0e4, "water column height H, m", B::open_min);
  p.declare_choice("obstacle", "on", {"on", "off"}, "the box on the floor (SPHERIC test 2's obstacle)");
  p.declare_real("obstacle_x", d.obstacle_x, 0.0, 1.0e4, "x of the obstacle's face towards the water, m");
  p.declare_real("obstacle_length", d.obstacle_length, 0.0, 1.0e4, "obstacle size along x, m", B::open_min);
  p.declare_real("obstacle_width", d.obstacle_width, 0.0, 1.0e4, "obstacle size along y (centred), m", B::open_min);
  p.declare_real("obstacle_height", d.obstacle_height, 0.0, 1.0e4, "obstacle height, m", B::open_min);
  p.declare_real("dx", d.dx, 0.0, 1.0e3,
                 "nominal particle spacing, m (each axis of the water divided evenly at the nearest spacing)",
                 B::open_min);
  DamBreakScene::declare_water_and_wall_parameters(p, 'z');
  // 1.5 dx, not the 2-D tank's 1.3: on the ellipsoidal drop (scene/ellipsoidal_drop.cpp) 1.3 did not
  // converge where the flow stretches the lattice, as the dam break's spreading sheet does.
  p.set_default("h_factor", "1.5");
  DamBreakScene::set_viscosity_defaults(p);
  // Density diffusion (Antuono et al. 2010) for every formulation here, standard SPH included:
  // this scene is validated on a wall pressure, and standard SPH's pressure at the obstacle
  // without it swings between -7 and +3.6 rho g H in the 0.1 s after the impact (dx = 0.04,
  // P1, outputs 0.02 s apart); with it the signal after the impact peak stays within
  // [-0.7, 2.5] rho g H (paper/spheric2.md). The paper's scenes keep their defaults.
  if (p.has("density_diffusion")) p.set_default("density_diffusion", "antuono2010");
}

Spheric2Geometry DamBreak3dScene::geometry(const ParameterSet& p) {
  Spheric2Geometry g;
  g.tank_length = p.real("tank_length");
  g.tank_width = p.real("tank_width");
  g.tank_height = p.real("tank_height");
  g.water_length = p.real("water_length");
  g.water_height = p.real("water_height");
  g.obstacle = p.choice("obstacle") == "on";
  g.obstacle_x = p.real("obstacle_x");
  g.obstacle_length = p.real("obstacle_length");
  g.obstacle_width = p.real("obstacle_width");
  g.obstacle_height = p.real("obstacle_height");
  g.dx = p.real("dx");
  g.r0 = DamBreakScene::wall_reach(p, g.dx);
  g.validate();
  return g;
}

SceneSetup<3> DamBreak3dScene::build(const ParameterSet& p) const {
  const Spheric2Geometry g = geometry(p);  // validated: nothing is made for a bad geometry
  const double grav = p.real("gravity");
  const double H = g.water_height, dx = g.dx;
  const double v_max = std::sqrt(2.0 * grav * H);
  const LennardJonesLaw law{p.real("lj_D") > 0.0 ? p.real("lj_D") : 5.0 * grav * H, g.r0};

  auto model = std::make_shared<SphModel<3>>();
  model->eos.rho0 = p.real("rho0");
  model->eos.gamma = p.real("gamma");
  model->eos.B = TaitEos::stiffness_for(p.real("c0_factor") * v_max, model->eos.rho0, model->eos.gamma);
  model->h = p.real("h_factor") * dx;
  const double margin = g.tank_length + g.tank_height;
  model->domain_lo.setConstant(-margin);
  model->domain_hi << g.tank_length + margin, g.tank_width + margin, g.tank_height + margin;
  if (p.choice("wall_failure") == "stop") model->containment = std::make_shared<Tank3Containment>(g);

  const Eigen::Vector3i c = g.cells();
  const Eigen::Vector3d h = g.spacing();
  const long n = static_cast<long>(c.x()) * c.y() * c.z();
  SceneSetup<3> s;
  s.x.resize(3, n);
  s.v = Points<3>::Zero(3, n);
  s.rho.resize(n);
  // Hydrostatic start along z, as the 2-D column's (scene/dam_break.cpp).
  const TaitEos& eos = model->eos;
  const double k = (eos.gamma - 1.0) / eos.gamma;
  long q = 0;
  for (int i = 0; i < c.x(); ++i)
    for (int j = 0; j < c.y(); ++j)
      for (int l = 0; l < c.z(); ++l, ++q) {
        const double z = (l + 0.5) * h.z();
        s.x.col(q) << (i + 0.5) * h.x(), (j + 0.5) * h.y(), z;
        const double P = std::pow(1.0 + k * eos.rho0 * grav * (H - z) / eos.B, 1.0 / k);
        s.rho[q] = eos.rho0 * std::pow(P, 1.0 / eos.gamma);
      }
  model->mass = s.rho * (h.x() * h.y() * h.z());
  s.forces.push_back(std::make_unique<Gravity<3>>(Gravity<3>::downward(grav)));
  s.model = model;
  s.velocity_scale = v_max;
  s.length_scale = H;
  const std::string fluid = fmt::format("{} fluid particles on a {} x {} x {} lattice (spacing {:.5g} x {:.5g} x {:.5g} m)",
                                        n, c.x(), c.y(), c.z(), h.x(), h.y(), h.z());
  if (p.choice("walls") == "dummy") {
    const int layers = static_cast<int>(std::ceil(2.0 * model->h / dx - 1e-9));  // to the support's depth
    auto walls = std::make_shared<DummyWallParticles<3>>();
    walls->x = spheric2_dummy_wall_particles(g, layers, &walls->n);
    walls->mass = eos.rho0 * dx * dx * dx;
    walls->gravity << 0.0, 0.0, -grav;
    walls->layers = layers;
    walls->free_slip = p.choice("wall_slip") == "free";
    s.boundary = walls->x;
    s.dummy_walls = walls;
    s.layout_note = fmt::format("{}, {} dummy wall particles in {} layers", fluid, s.boundary.cols(), layers);
    s.diagnostics = std::make_unique<DamBreak3dDiagnostics>(g, grav, model, s.boundary, std::nullopt, layers);
    return s;
  }
  s.boundary = spheric2_boundary_particles(g);
  s.forces.push_back(std::make_unique<LennardJonesWall<3>>(s.boundary, law));
  s.layout_note = fmt::format("{}, {} boundary particles at spacing <= {:.5g} m", fluid, s.boundary.cols(),
                              g.boundary_spacing());
  s.diagnostics = std::make_unique<DamBreak3dDiagnostics>(g, grav, model, s.boundary, law, 0);
  return s;
}

}  // namespace molsph
