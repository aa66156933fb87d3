#include "molsph/scene/dam_break.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/physics/gravity.hpp"
#include "molsph/physics/monaghan_artificial_viscosity.hpp"

namespace molsph {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Defaults of the geometry; default_t_end() is the dimensionless end time at these.
constexpr double kDefaultWidth = 1.0, kDefaultGravity = 9.81;
constexpr double kEndT = 8.0, kEndTSlope = 10.0;
// The largest lattice a run may ask for: beyond it the state alone would exceed ~1 GB.
constexpr double kMaxParticles = 2.0e7;

/// n = a / b when b divides a (to a relative 1e-9, far below any meaningful spacing), else -1.
long exact_ratio(double a, double b) {
  const double q = a / b;
  const double n = std::round(q);
  return n >= 1.0 && std::abs(q - n) <= 1e-9 * n ? static_cast<long>(n) : -1;
}

double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay;
  const double len2 = ux * ux + uy * uy;
  const double s = len2 > 0.0 ? std::clamp(((px - ax) * ux + (py - ay) * uy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - ax - s * ux, py - ay - s * uy);
}

/// Appends points from a (included) towards b (excluded) at a spacing <= s, evenly divided.
void add_segment(std::vector<Eigen::Vector2d>& out, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double s) {
  const double len = (b - a).norm();
  const long n = std::max(1L, static_cast<long>(std::ceil(len / s - 1e-9)));
  for (long k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / static_cast<double>(n)));
}

}  // namespace

// ---- geometry ----------------------------------------------------------------------------------

long DamBreakGeometry::columns() const { return exact_ratio(column_width, dx); }
long DamBreakGeometry::rows() const { return exact_ratio(column_height, dx); }

double DamBreakGeometry::slope_tan() const {
  return slope ? std::tan(slope_angle_deg * std::numbers::pi / 180.0) : 0.0;
}

double DamBreakGeometry::slope_height(double x) const {
  return slope && x > slope_start ? (x - slope_start) * slope_tan() : 0.0;
}

double DamBreakGeometry::slope_distance(double x, double y) const {
  if (!slope) return kInf;
  return segment_distance(x, y, slope_start, 0.0, tank_length, slope_height(tank_length));
}

double DamBreakGeometry::bottom_distance(double x, double y) const {
  const double floor_end = slope ? slope_start : tank_length;
  return std::min(segment_distance(x, y, 0.0, 0.0, floor_end, 0.0), slope_distance(x, y));
}

void DamBreakGeometry::validate() const {
  auto positive = [](const char* key, double v) {
    if (!(v > 0.0)) throw InputError(fmt::format("{} must be positive, got {}", key, v));
  };
  positive("column_width", column_width);
  positive("column_height", column_height);
  positive("tank_length", tank_length);
  positive("tank_height", tank_height);
  positive("dx", dx);
  positive("lj_r0", r0);
  if (column_width > tank_length)
    throw InputError(fmt::format("the column does not fit the tank: column_width = {} > tank_length = {}",
                                 column_width, tank_length));
  if (column_height > tank_height)
    throw InputError(fmt::format("the column does not fit the tank: column_height = {} > tank_height = {}",
                                 column_height, tank_height));
  if (columns() < 0 || rows() < 0)
    throw InputError(fmt::format("dx = {} must divide column_width = {} and column_height = {} "
                                 "(ratios {:.6g} and {:.6g}): the square lattice fills the column exactly",
                                 dx, column_width, column_height, column_width / dx, column_height / dx));
  if (static_cast<double>(columns()) * static_cast<double>(rows()) > kMaxParticles)
    throw InputError(fmt::format("dx = {} gives {} x {} fluid particles, more than {:.0e}", dx, columns(), rows(),
                                 kMaxParticles));
  if (r0 < 0.5 * dx)
    throw InputError(fmt::format("lj_r0 = {} must be at least dx/2 = {}: the boundary particles sit r0 - dx/2 "
                                 "behind the walls", r0, 0.5 * dx));
  // The walls are made of points a distance r0/2 apart: a tank smaller than r0 has no inside.
  if (tank_length < r0 || tank_height < r0)
    throw InputError(fmt::format("the tank ({} x {}) must be larger than the wall-force reach lj_r0 = {}",
                                 tank_length, tank_height, r0));
  if (!slope) return;
  if (!(slope_angle_deg > 0.0 && slope_angle_deg < 90.0))
    throw InputError(fmt::format("slope_angle_deg must be in (0, 90), got {}", slope_angle_deg));
  if (!(slope_start >= column_width && slope_start < tank_length))
    throw InputError(fmt::format("slope_start = {} must lie in [column_width, tank_length) = [{}, {}): the slope "
                                 "starts downstream of the column and inside the tank",
                                 slope_start, column_width, tank_length));
  const double top = slope_height(tank_length);
  if (top > tank_height)
    throw InputError(fmt::format("the slope leaves the tank: rising from x = {} at {} degrees it reaches {:.6g} m "
                                 "at the far wall, above tank_height = {}",
                                 slope_start, slope_angle_deg, top, tank_height));
}

Vectors2 boundary_particles(const DamBreakGeometry& g) {
  g.validate();
  const double o = g.wall_offset(), s = g.boundary_spacing();
  const double xl = -o, xr = g.tank_length + o, yf = -o, top = g.tank_height;
  // The walls as one polyline: back wall top -> back corner -> (slope foot -> slope top) ->
  // far corner -> far wall top.
  std::vector<Eigen::Vector2d> vertices = {{xl, top}, {xl, yf}};
  if (!g.slope) {
    vertices.emplace_back(xr, yf);
  } else {
    // The slope's boundary line is the slope surface moved by o along its outward normal
    // (sin a, -cos a); it meets the floor line y = -o at x = xs + o (1 - cos a) / sin a and the
    // far-wall line x = xr at y = tan a (xr - xs) - o / cos a, which is at most the slope's top
    // surface height, itself at most tank_height (validate()).
    const double a = g.slope_angle_deg * std::numbers::pi / 180.0;
    vertices.emplace_back(g.slope_start + o * (1.0 - std::cos(a)) / std::sin(a), yf);
    vertices.emplace_back(xr, std::tan(a) * (xr - g.slope_start) - o / std::cos(a));
  }
  vertices.emplace_back(xr, top);
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t k = 0; k + 1 < vertices.size(); ++k)
    if ((vertices[k + 1] - vertices[k]).norm() > 0.0) add_segment(pts, vertices[k], vertices[k + 1], s);
  pts.push_back(vertices.back());  // each segment leaves its end out: close the last one
  Vectors2 out(2, static_cast<long>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k) out.col(static_cast<long>(k)) = pts[k];
  return out;
}

Vectors2 dummy_wall_particles(const DamBreakGeometry& g, int layers, Vectors2* normals) {
  g.validate();
  const double dx = g.dx, L = g.tank_length, top = g.tank_height;
  const double floor_end = g.slope ? g.slope_start : L;
  const double far_base = g.slope_height(L);  // where the far wall starts (the slope's top)
  const double depth = static_cast<double>(layers) * dx;
  const auto count = [&](double length) { return static_cast<long>(std::ceil(length / dx - 1e-9)); };
  // The surfaces bounding the fluid's region, in tie-breaking order, and each one's lattice:
  // origin + (i + 1/2) dx t + (k + 1/2) dx n, n pointing into the solid, i from -layers (the
  // corner blocks) to past the surface's end by `layers`.
  struct Surface {
    Eigen::Vector2d a, b;  // the segment
    Eigen::Vector2d t, n;  // lattice directions along and into the solid
  };
  std::vector<Surface> surfaces = {
      {{0.0, 0.0}, {0.0, top}, {0.0, 1.0}, {-1.0, 0.0}},            // back wall
      {{0.0, 0.0}, {floor_end, 0.0}, {1.0, 0.0}, {0.0, -1.0}},      // floor
  };
  if (g.slope) {
    const double a = g.slope_angle_deg * std::numbers::pi / 180.0;
    surfaces.push_back({{g.slope_start, 0.0}, {L, far_base}, {std::cos(a), std::sin(a)}, {std::sin(a), -std::cos(a)}});
  }
  surfaces.push_back({{L, far_base}, {L, top}, {0.0, 1.0}, {1.0, 0.0}});  // far wall
  const auto in_solid = [&](const Eigen::Vector2d& p) {
    return p.x() < 0.0 || p.x() > L || p.y() < g.slope_height(p.x());  // slope_height is 0 upstream
  };
  std::vector<Eigen::Vector2d> pts, into_fluid;
  const double tie = 1e-9 * dx;
  for (std::size_t f = 0; f < surfaces.size(); ++f) {
    const Surface& s = surfaces[f];
    const long along = count((s.b - s.a).norm());
    for (long i = -layers; i < along + layers; ++i)
      for (long k = 0; k < layers; ++k) {
        const Eigen::Vector2d p = s.a + ((static_cast<double>(i) + 0.5) * dx) * s.t +
                                  ((static_cast<double>(k) + 0.5) * dx) * s.n;
        if (p.y() > top || !in_solid(p)) continue;
        // The surface nearest to p (the first within `tie` of the nearest) owns it.
        double nearest = kInf;
        for (const Surface& o : surfaces)
          nearest = std::min(nearest, segment_distance(p.x(), p.y(), o.a.x(), o.a.y(), o.b.x(), o.b.y()));
        if (!(nearest < depth)) continue;
        std::size_t owner = 0;
        while (segment_distance(p.x(), p.y(), surfaces[owner].a.x(), surfaces[owner].a.y(), surfaces[owner].b.x(),
                                surfaces[owner].b.y()) > nearest + tie)
          ++owner;
        if (owner == f) {
          pts.push_back(p);
          into_fluid.push_back(-s.n);
        }
      }
  }
  Vectors2 out(2, static_cast<long>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k) out.col(static_cast<long>(k)) = pts[k];
  if (normals) {
    normals->resize(2, out.cols());
    for (std::size_t k = 0; k < pts.size(); ++k) normals->col(static_cast<long>(k)) = into_fluid[k];
  }
  return out;
}

TankPlace tank_place(const DamBreakGeometry& g, double x, double y) {
  if (y > g.tank_height) return TankPlace::escaped;
  const double o = g.wall_offset();
  if (x < -o || x > g.tank_length + o || y < -o) return TankPlace::penetrated;
  if (g.slope) {
    const double a = g.slope_angle_deg * std::numbers::pi / 180.0;
    if (y < std::tan(a) * (x - g.slope_start) - o / std::cos(a)) return TankPlace::penetrated;
  }
  return TankPlace::inside;
}

std::string TankContainment::violation(const Eigen::Matrix<double, 2, 1>& x) const {
  switch (tank_place(g_, x[0], x[1])) {
    case TankPlace::inside: return {};
    case TankPlace::penetrated:
      return fmt::format("passed through a wall of boundary particles (at x = {:.4g}, y = {:.4g} m)", x[0], x[1]);
    case TankPlace::escaped:
      return fmt::format("escaped over the walls (y = {:.4g} m > tank_height = {:g} m)", x[1], g_.tank_height);
  }
  return {};
}

// ---- diagnostics -------------------------------------------------------------------------------

DamBreakDiagnostics::DamBreakDiagnostics(const DamBreakGeometry& geometry, double gravity,
                                         std::shared_ptr<const SphModel<2>> model, Vectors2 boundary,
                                         std::optional<LennardJonesLaw> law, int dummy_layers)
    : g_(geometry), gravity_(gravity), model_(std::move(model)), dummy_layers_(dummy_layers),
      boundary_count_(boundary.cols()) {
  if (law) wall_.emplace(std::move(boundary), *law);
}

double DamBreakDiagnostics::wall_energy(const ConstStateView<2>& y) const {
  return wall_ ? wall_->potential_energy(y, model_->mass) : 0.0;
}

double DamBreakDiagnostics::mechanical_energy(const ConstStateView<2>& y) const {
  const auto& m = model_->mass;
  double e = 0.0;
  for (long i = 0; i < y.particles(); ++i) e += m[i] * (0.5 * y.v.col(i).squaredNorm() + gravity_ * y.x(1, i));
  return e;
}

double DamBreakDiagnostics::stored_energy(const ConstStateView<2>& y) const {
  const auto& m = model_->mass;
  double e = 0.0;
  for (long i = 0; i < y.particles(); ++i) e += m[i] * model_->eos.internal_energy(y.rho[i]);
  return e + wall_energy(y);
}

EnergyScale DamBreakDiagnostics::energy_scale(const ConstStateView<2>& y0) const {
  const auto& m = model_->mass;
  double pe = 0.0;
  for (long i = 0; i < y0.particles(); ++i) pe += m[i] * gravity_ * y0.x(1, i);
  return {pe, "the initial potential energy"};
}

std::vector<std::string> DamBreakDiagnostics::columns() const {
  std::vector<std::string> c = {"T", "front", "Z", "column_height", "eta", "kinetic_energy", "potential_energy",
                                "wall_energy", "internal_energy", "energy_rate", "penetrated", "escaped"};
  if (g_.slope) c.emplace_back("runup");
  return c;
}

std::vector<double> DamBreakDiagnostics::measure(double t, const ConstStateView<2>& y, double energy_rate) {
  const auto& m = model_->mass;
  const double dx = g_.dx;
  double front = 0.0, column = 0.0, runup = 0.0, ke = 0.0, pe = 0.0, ie = 0.0;
  long penetrated = 0, escaped = 0;
  for (long i = 0; i < y.particles(); ++i) {
    const double xi = y.x(0, i), yi = y.x(1, i);
    if (g_.bottom_distance(xi, yi) < dx) front = std::max(front, xi + 0.5 * dx);
    if (xi < dx) column = std::max(column, yi + 0.5 * dx);
    if (g_.slope && g_.slope_distance(xi, yi) < dx) runup = std::max(runup, yi);
    ke += 0.5 * m[i] * y.v.col(i).squaredNorm();
    pe += m[i] * gravity_ * yi;
    ie += m[i] * model_->eos.internal_energy(y.rho[i]);
    switch (tank_place(g_, xi, yi)) {
      case TankPlace::penetrated: ++penetrated; break;
      case TankPlace::escaped: ++escaped; break;
      case TankPlace::inside: break;
    }
  }
  const double L = g_.column_width;
  const double T = t * std::sqrt(2.0 * gravity_ / L);
  last_ = {T, front, front / L, column, column / g_.column_height, ke, pe, wall_energy(y), ie,
           energy_rate, static_cast<double>(penetrated), static_cast<double>(escaped)};
  if (g_.slope) last_.push_back(runup);
  max_penetrated_ = std::max(max_penetrated_, static_cast<double>(penetrated));
  max_escaped_ = std::max(max_escaped_, static_cast<double>(escaped));
  max_runup_ = std::max(max_runup_, runup);
  max_energy_rate_ = std::max(max_energy_rate_, energy_rate);  // NaN (no rate measured) leaves it
  // The front "reaches the far wall" when it is within one spacing of it (the particle's own
  // half-width plus the gap the wall force keeps): the end of the validation range.
  if (t_far_wall_ < 0.0 && !g_.slope && front >= g_.tank_length - dx) t_far_wall_ = T;
  return last_;
}

std::vector<std::pair<std::string, double>> DamBreakDiagnostics::summary() const {
  std::vector<std::pair<std::string, double>> s = {{"boundary_particles", static_cast<double>(boundary_count_)}};
  if (wall_)
    s.insert(s.end(), {{"boundary_spacing", g_.boundary_spacing()},
                       {"lj_D_used", wall_->law().D},
                       {"lj_r0_used", wall_->law().r0}});
  else
    s.insert(s.end(), {{"boundary_spacing", g_.dx}, {"dummy_wall_layers", static_cast<double>(dummy_layers_)}});
  s.emplace_back("dx", g_.dx);
  if (last_.empty()) return s;
  s.insert(s.end(), {{"T", last_[0]},
                     {"front", last_[1]},
                     {"Z", last_[2]},
                     {"eta", last_[4]},
                     {"max_penetrated", max_penetrated_},
                     {"max_escaped", max_escaped_}, {"max_energy_rate", max_energy_rate_}});
  if (g_.slope) s.emplace_back("max_runup", max_runup_);
  if (!g_.slope) s.emplace_back("T_front_at_far_wall", t_far_wall_);
  return s;
}

std::vector<double> DamBreakDiagnostics::running_state() const {
  std::vector<double> s = {max_penetrated_, max_escaped_, max_runup_, t_far_wall_, max_energy_rate_};
  s.insert(s.end(), last_.begin(), last_.end());
  return s;
}

void DamBreakDiagnostics::restore_running_state(const std::vector<double>& s) {
  constexpr std::size_t kMaxima = 5;
  if (s.size() != kMaxima && s.size() != kMaxima + columns().size())
    throw InputError(fmt::format("checkpoint carries {} dam-break diagnostics, expected {} or {}", s.size(), kMaxima,
                                 kMaxima + columns().size()));
  max_penetrated_ = s[0];
  max_escaped_ = s[1];
  max_runup_ = s[2];
  t_far_wall_ = s[3];
  max_energy_rate_ = s[4];
  last_.assign(s.begin() + kMaxima, s.end());
}

// ---- scenes ------------------------------------------------------------------------------------

std::string DamBreakScene::description() const {
  return slope_ ? "paper sec. 7.2 / Figure 2: water column collapsing onto a slope, Lennard-Jones walls (eq. 40)"
                : "paper sec. 7.2, flat floor: water column collapse, Martin & Moyce (1952) validation";
}

double DamBreakScene::default_t_end() const {
  return (slope_ ? kEndTSlope : kEndT) / std::sqrt(2.0 * kDefaultGravity / kDefaultWidth);
}

void DamBreakScene::declare_parameters(ParameterSet& p) const {
  const DamBreakGeometry d;
  p.declare_real("column_width", d.column_width, 0.0, 1.0e4, "water column width L, m",
                 ParameterSet::Bounds::open_min);
  p.declare_real("column_height", d.column_height, 0.0, 1.0e4, "water column height H, m",
                 ParameterSet::Bounds::open_min);
  p.declare_real("tank_length", d.tank_length, 0.0, 1.0e4, "tank length from the back to the far wall, m",
                 ParameterSet::Bounds::open_min);
  p.declare_real("tank_height", d.tank_height, 0.0, 1.0e4, "height of the tank walls, m (open top)",
                 ParameterSet::Bounds::open_min);
  p.declare_real("dx", d.dx, 0.0, 1.0e3, "particle spacing, m; must divide column_width and column_height",
                 ParameterSet::Bounds::open_min);
  declare_water_and_wall_parameters(p);
  if (slope_) {
    p.declare_real("slope_start", d.slope_start, 0.0, 1.0e4, "x of the slope's foot, m (>= column_width)");
    p.declare_real("slope_angle_deg", d.slope_angle_deg, 0.0, 90.0, "slope inclination, degrees, in (0, 90)",
                   ParameterSet::Bounds::open);
  }
  set_viscosity_defaults(p);
}

void DamBreakScene::declare_water_and_wall_parameters(ParameterSet& p, char vertical) {
  p.declare_real("gravity", kDefaultGravity, 0.0, 1.0e3,
                 fmt::format("gravitational acceleration g, m/s^2 (along -{})", vertical),
                 ParameterSet::Bounds::open_min);
  p.declare_real("rho0", 1000.0, 1.0e-3, 1.0e5, "reference density, kg/m^3");
  p.declare_real("gamma", 7.0, 1.0, 10.0, "Tait exponent gamma");
  p.declare_real("c0_factor", 10.0, 0.1, 1.0e3,
                 "sound speed c0 = c0_factor * sqrt(2 g H): ten times the largest free-fall speed keeps "
                 "density variations near 1 % (Monaghan 1994)");
  p.declare_real("h_factor", 1.3, 0.5, 4.0, "smoothing length h in units of dx");
  p.declare_choice("walls", "lennard-jones", {"lennard-jones", "dummy"},
                   "wall model: lennard-jones (the paper's eq. 40, a force from one line of boundary particles) or "
                   "dummy (Adami et al. 2012: layers of wall particles inside every sum, pressure extrapolated "
                   "from the fluid)");
  p.declare_choice("wall_slip", "no", {"no", "free"},
                   "dummy walls' velocity: no (zero: a no-slip wall) or free (the tangential part of the fluid's "
                   "mean velocity near each wall particle: no normal flow, no shear)");
  p.declare_real("lj_D", 0.0, 0.0, 1.0e9, "wall strength D of eq. 40, m^2/s^2; 0 (default): 5 g H, the paper's");
  p.declare_real("lj_r0", 0.0, 0.0, 1.0e3, "wall-force reach r0 of eq. 40, m; 0 (default): dx, the paper's");
  p.declare_choice("wall_failure", "stop", {"stop", "count"},
                   "a fluid particle through a wall or over it: stop (the run ends unstable, naming it) or "
                   "count (only counted in series.csv: penetrated, escaped)");
}

void DamBreakScene::set_viscosity_defaults(ParameterSet& p) {
  // Formulation defaults for these scenes (paper/dam_break.md): artificial viscosity alpha = 0.1,
  // ten times the paper's "typical" 0.01 (sec. 5.1), beta = 0; XSPH keeps the paper's
  // epsilon = 0.5. With alpha = 0.01 the acoustic ringing of the column settling onto the walls
  // is hardly damped, and at the default CFL step the paper's predictor-corrector, like every
  // two-stage explicit scheme, slowly amplifies undamped oscillations: a column at rest gains
  // energy (+0.7 % in 1.5 s at dx = 0.1; +27 % with alpha = 0 and XSPH off) and its bottom rows
  // pair up. alpha = 0.1 removes that and moves the surge front by at most 3 % (measured in
  // experiments/02_dam_break_validation, which also runs alpha = 0.01).
  // Only formulations with the term declared its keys (set_defaults sets nothing otherwise).
  MonaghanViscosityParameters viscosity;
  viscosity.alpha = 0.1;
  viscosity.beta = 0.0;
  viscosity.set_defaults(p);
}

double DamBreakScene::wall_reach(const ParameterSet& p, double dx) {
  if (p.choice("walls") == "dummy") {
    // The containment lines of the tank are r0 - dx/2 behind the surfaces: with r0 = dx they run
    // through the first layer of dummy particles, as they run through the Lennard-Jones particles.
    // Values other than the defaults only: a config.toml lists every key with its value.
    for (const char* key : {"lj_D", "lj_r0"})
      if (p.real(key) != 0.0)
        throw InputError(fmt::format("{} = {} applies to walls = lennard-jones only; this run has walls = dummy", key,
                                     p.real(key)));
    return dx;
  }
  if (p.choice("wall_slip") != "no")
    throw InputError("wall_slip = free applies to walls = dummy only; the Lennard-Jones walls' central force is "
                     "free-slip already");
  return p.real("lj_r0") > 0.0 ? p.real("lj_r0") : dx;
}

DamBreakGeometry DamBreakScene::geometry(const ParameterSet& p) const {
  DamBreakGeometry g;
  g.column_width = p.real("column_width");
  g.column_height = p.real("column_height");
  g.tank_length = p.real("tank_length");
  g.tank_height = p.real("tank_height");
  g.dx = p.real("dx");
  g.r0 = wall_reach(p, g.dx);
  g.slope = slope_;
  if (slope_) {
    g.slope_start = p.real("slope_start");
    g.slope_angle_deg = p.real("slope_angle_deg");
  }
  g.validate();
  return g;
}

SceneSetup<2> DamBreakScene::build(const ParameterSet& p) const {
  const DamBreakGeometry g = geometry(p);  // validated: nothing is made for a bad geometry
  const double grav = p.real("gravity");
  if (!(grav > 0.0))
    throw InputError(fmt::format("gravity must be positive, got {}: it drives the flow and sets c0 and D", grav));
  const double H = g.column_height, dx = g.dx;
  const double v_max = std::sqrt(2.0 * grav * H);  // free fall from the top of the column
  const LennardJonesLaw law{p.real("lj_D") > 0.0 ? p.real("lj_D") : 5.0 * grav * H, g.r0};

  auto model = std::make_shared<SphModel<2>>();
  model->eos.rho0 = p.real("rho0");
  model->eos.gamma = p.real("gamma");
  model->eos.B = TaitEos::stiffness_for(p.real("c0_factor") * v_max, model->eos.rho0, model->eos.gamma);
  model->h = p.real("h_factor") * dx;
  // A particle this far outside the tank has blown up: the run ends as unstable. With
  // wall_failure = stop (the default) one that tunnels or overtops ends it already.
  const double margin = g.tank_length + g.tank_height;
  model->domain_lo << -margin, -margin;
  model->domain_hi << g.tank_length + margin, g.tank_height + margin;
  if (p.choice("wall_failure") == "stop") model->containment = std::make_shared<TankContainment>(g);

  const long nx = g.columns(), ny = g.rows(), n = nx * ny;
  SceneSetup<2> s;
  s.x.resize(2, n);
  s.v = Vectors2::Zero(2, n);
  s.rho.resize(n);
  // Hydrostatic start: dp/dy = -rho(p) g with the Tait rho(p) integrates exactly to
  //   P^((gamma-1)/gamma) = 1 + (gamma-1)/gamma * rho0 g (H - y) / B,   P = 1 + p / B,
  // so the column starts in the continuum's equilibrium (p = 0 at the free surface).
  const TaitEos& eos = model->eos;
  const double k = (eos.gamma - 1.0) / eos.gamma;
  for (long i = 0; i < nx; ++i)
    for (long j = 0; j < ny; ++j) {
      const long q = i * ny + j;
      const double xq = (static_cast<double>(i) + 0.5) * dx, yq = (static_cast<double>(j) + 0.5) * dx;
      s.x.col(q) << xq, yq;
      const double P = std::pow(1.0 + k * eos.rho0 * grav * (H - yq) / eos.B, 1.0 / k);
      s.rho[q] = eos.rho0 * std::pow(P, 1.0 / eos.gamma);
    }
  model->mass = s.rho * (dx * dx);  // each particle owns a dx^2 cell of the column at its density

  s.forces.push_back(std::make_unique<Gravity<2>>(Gravity<2>::downward(grav)));
  s.model = model;
  s.velocity_scale = v_max;
  s.length_scale = H;
  if (p.choice("walls") == "dummy") {
    // Layers to the depth of the kernel support 2h (3 for h = 1.3 dx).
    const int layers = static_cast<int>(std::ceil(2.0 * model->h / dx - 1e-9));
    auto walls = std::make_shared<DummyWallParticles<2>>();
    walls->x = dummy_wall_particles(g, layers, &walls->n);
    walls->mass = eos.rho0 * dx * dx;
    walls->gravity << 0.0, -grav;
    walls->layers = layers;
    walls->free_slip = p.choice("wall_slip") == "free";
    s.boundary = walls->x;
    s.dummy_walls = walls;
    s.layout_note = fmt::format("{} fluid particles on a {} x {} lattice (dx = {:.6g} m), {} dummy wall particles "
                                "in {} layers",
                                n, nx, ny, dx, s.boundary.cols(), layers);
    s.diagnostics = std::make_unique<DamBreakDiagnostics>(g, grav, model, s.boundary, std::nullopt, layers);
    return s;
  }
  s.boundary = boundary_particles(g);
  s.forces.push_back(std::make_unique<LennardJonesWall<2>>(s.boundary, law));
  s.layout_note = fmt::format("{} fluid particles on a {} x {} lattice (dx = {:.6g} m), {} boundary particles at "
                              "spacing <= {:.6g} m",
                              n, nx, ny, dx, s.boundary.cols(), g.boundary_spacing());
  s.diagnostics = std::make_unique<DamBreakDiagnostics>(g, grav, model, s.boundary, law);
  return s;
}

}  // namespace molsph
