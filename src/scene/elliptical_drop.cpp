#include "molsph/scene/elliptical_drop.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/diagnostics/elliptical_drop_exact.hpp"

namespace molsph {
namespace {

constexpr double kPi = std::numbers::pi;

// Particles on ring k (1-based) of `rings`, at tangential spacing ds. The one place this is
// computed: the bisection below ends on a jump of the count, where any other rounding of the
// same expression could disagree by one particle.
long ring_particles(long k, long rings, double ds, double radius) {
  const double r = (static_cast<double>(k) - 0.5) * radius / static_cast<double>(rings);
  return std::max(1L, std::lround(2.0 * kPi * r / ds));
}

long ring_count(long rings, double ds, double radius) {
  long total = 0;
  for (long k = 1; k <= rings; ++k) total += ring_particles(k, rings, ds, radius);
  return total;
}

/// The drop's measures: semi-axes from mass-weighted second moments (note 9; exact for an
/// affine flow whatever the layout) and from the extreme particles (PySPH's measure), the
/// exact solution, and the kinetic energy. The masses are read from the shared model, so a
/// renumbering of the particles after the scene is built (scene/particle_order.hpp) reaches them.
class DropDiagnostics final : public SceneDiagnostics<2> {
 public:
  DropDiagnostics(const SceneSetup<2>& s, double A0) : model_(s.model), exact_(A0), rho0_(s.model->eos.rho0) {
    const auto& x = s.x;
    const Eigen::VectorXd& mass = model_->mass;
    xx0_ = (x.row(0).array().square().matrix() * mass)(0);
    yy0_ = (x.row(1).array().square().matrix() * mass)(0);
    xmax0_ = x.row(0).cwiseAbs().maxCoeff();
    ymax0_ = x.row(1).cwiseAbs().maxCoeff();
  }

  // Kinetic + internal: the drop has no body force, so this is what a barotropic SPH drop
  // conserves up to the artificial viscosity's dissipation.
  [[nodiscard]] double mechanical_energy(const ConstStateView<2>& y) const override {
    return 0.5 * (y.v.colwise().squaredNorm() * model_->mass)(0);
  }
  [[nodiscard]] double stored_energy(const ConstStateView<2>& y) const override {
    double e = 0.0;
    for (long i = 0; i < y.particles(); ++i) e += model_->mass[i] * model_->eos.internal_energy(y.rho[i]);
    return e;
  }

  [[nodiscard]] EnergyScale energy_scale(const ConstStateView<2>& y0) const override {
    return {mechanical_energy(y0) + stored_energy(y0), "the initial total energy"};
  }

  [[nodiscard]] std::vector<std::string> columns() const override {
    return {"a", "b", "ab", "a_exact", "b_exact", "a_extent", "b_extent", "kinetic_energy", "a_error", "ab_error"};
  }

  std::vector<double> measure(double t, const ConstStateView<2>& y, double) override {
    const Eigen::VectorXd& mass = model_->mass;
    const double xx = (y.x.row(0).array().square().matrix() * mass)(0);
    const double yy = (y.x.row(1).array().square().matrix() * mass)(0);
    const double a = std::sqrt(xx / xx0_), b = std::sqrt(yy / yy0_);
    const auto ex = exact_.at(t);
    const double ke = 0.5 * (y.v.colwise().squaredNorm() * mass)(0);
    last_ = {a, b, a * b, ex.a, ex.b(), y.x.row(0).cwiseAbs().maxCoeff() / xmax0_,
             y.x.row(1).cwiseAbs().maxCoeff() / ymax0_, ke, std::abs(a - ex.a) / ex.a, std::abs(a * b - 1.0)};
    max_a_error_ = std::max(max_a_error_, last_[8]);
    max_ab_error_ = std::max(max_ab_error_, last_[9]);
    max_b_error_ = std::max(max_b_error_, std::abs(b - ex.b()) / ex.b());
    // The same three errors from the extreme particles (a_extent, b_extent): a referee's second
    // measure, which the moments can hide (a ragged tip moves the extent, hardly the moment).
    max_a_extent_error_ = std::max(max_a_extent_error_, std::abs(last_[5] - ex.a) / ex.a);
    max_b_extent_error_ = std::max(max_b_extent_error_, std::abs(last_[6] - ex.b()) / ex.b());
    max_ab_extent_error_ = std::max(max_ab_extent_error_, std::abs(last_[5] * last_[6] - 1.0));
    return last_;
  }

  // [max_a_error, max_b_error, max_ab_error, exact solution's t, A, a, the three extent maxima,
  // last measures...]: the exact solution is integrated on from the previous output, so its
  // point is state too.
  static constexpr std::size_t kRunningHead = 9;
  [[nodiscard]] std::vector<double> running_state() const override {
    const auto e = exact_.value();
    std::vector<double> s = {max_a_error_,        max_b_error_,        max_ab_error_,
                             exact_.time(),       e.A,                 e.a,
                             max_a_extent_error_, max_b_extent_error_, max_ab_extent_error_};
    s.insert(s.end(), last_.begin(), last_.end());
    return s;
  }

  void restore_running_state(const std::vector<double>& s) override {
    if (s.size() != kRunningHead && s.size() != kRunningHead + columns().size())
      throw InputError(fmt::format("checkpoint carries {} drop diagnostics, expected {} or {}", s.size(),
                                   kRunningHead, kRunningHead + columns().size()));
    max_a_error_ = s[0];
    max_b_error_ = s[1];
    max_ab_error_ = s[2];
    exact_.restore(s[3], {s[4], s[5]});
    max_a_extent_error_ = s[6];
    max_b_extent_error_ = s[7];
    max_ab_extent_error_ = s[8];
    last_.assign(s.begin() + static_cast<long>(kRunningHead), s.end());
  }

  [[nodiscard]] std::vector<std::pair<std::string, double>> summary() const override {
    if (last_.empty()) return {};
    return {{"a", last_[0]},
            {"b", last_[1]},
            {"a_exact", last_[3]},
            {"b_exact", last_[4]},
            {"a_error", last_[8]},
            {"b_error", std::abs(last_[1] - last_[4]) / last_[4]},
            {"ab_error", last_[9]},
            {"a_extent_error", std::abs(last_[5] - last_[3]) / last_[3]},
            {"b_extent_error", std::abs(last_[6] - last_[4]) / last_[4]},
            {"ab_extent_error", std::abs(last_[5] * last_[6] - 1.0)},
            {"max_a_error", max_a_error_},
            {"max_b_error", max_b_error_},
            {"max_ab_error", max_ab_error_},
            {"max_a_extent_error", max_a_extent_error_},
            {"max_b_extent_error", max_b_extent_error_},
            {"max_ab_extent_error", max_ab_extent_error_}};
  }

 private:
  std::shared_ptr<const SphModel<2>> model_;
  EllipticalDropExact exact_;
  double rho0_;
  double xx0_ = 1, yy0_ = 1, xmax0_ = 1, ymax0_ = 1;
  std::vector<double> last_;
  double max_a_error_ = 0.0, max_b_error_ = 0.0, max_ab_error_ = 0.0;
  double max_a_extent_error_ = 0.0, max_b_extent_error_ = 0.0, max_ab_extent_error_ = 0.0;
};

}  // namespace

DiscLayout ring_layout(long target, double radius) {
  if (target < 1) throw InputError("particles must be at least 1");
  const long rings = std::max(1L, std::lround(std::sqrt(static_cast<double>(target) / kPi)));
  const double dr = radius / static_cast<double>(rings);
  // The count falls as the tangential spacing ds grows: bisect ds for the nearest count.
  double lo = 0.5 * dr, hi = 2.0 * dr;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ring_count(rings, mid, radius) > target ? lo : hi) = mid;
  }
  const double ds = std::abs(ring_count(rings, lo, radius) - target) <= std::abs(ring_count(rings, hi, radius) - target) ? lo : hi;
  const long n = ring_count(rings, ds, radius);

  DiscLayout out;
  out.x.resize(2, n);
  out.area.resize(n);
  long i = 0;
  for (long k = 1; k <= rings; ++k) {
    const double r = (static_cast<double>(k) - 0.5) * dr;
    const long nk = ring_particles(k, rings, ds, radius);
    const double offset = k % 2 == 1 ? 0.5 : 0.0;  // stagger alternate rings by half a spacing
    for (long q = 0; q < nk; ++q, ++i) {
      const double th = 2.0 * kPi * (static_cast<double>(q) + offset) / static_cast<double>(nk);
      out.x(0, i) = nk == 1 ? 0.0 : r * std::cos(th);
      out.x(1, i) = nk == 1 ? 0.0 : r * std::sin(th);
      out.area[i] = 2.0 * kPi * r * dr / static_cast<double>(nk);
    }
  }
  out.spacing = radius * std::sqrt(kPi / static_cast<double>(n));
  out.note = fmt::format("{} particles on {} rings (radial spacing {:.5g}, tangential {:.5g})", n, rings, dr, ds);
  return out;
}

DiscLayout lattice_layout(long target, double radius) {
  if (target < 1) throw InputError("particles must be at least 1");
  auto count = [&](double dx) {
    const long m = static_cast<long>(std::ceil(radius / dx)) + 1;
    long c = 0;
    for (long p = -m; p <= m; ++p)
      for (long q = -m; q <= m; ++q) {
        const double x = (static_cast<double>(p) + 0.5) * dx, y = (static_cast<double>(q) + 0.5) * dx;
        if (x * x + y * y < radius * radius) ++c;
      }
    return c;
  };
  double dx = radius * std::sqrt(kPi / static_cast<double>(target));
  long best = count(dx);
  double best_dx = dx;
  for (double f = 0.97; f <= 1.03; f += 0.0005) {  // the count is not monotone: scan near the estimate
    const long c = count(dx * f);
    if (std::abs(c - target) < std::abs(best - target)) best = c, best_dx = dx * f;
  }
  dx = best_dx;
  DiscLayout out;
  out.x.resize(2, best);
  out.area.setConstant(best, dx * dx);
  const long m = static_cast<long>(std::ceil(radius / dx)) + 1;
  long i = 0;
  for (long p = -m; p <= m; ++p)
    for (long q = -m; q <= m; ++q) {
      const double x = (static_cast<double>(p) + 0.5) * dx, y = (static_cast<double>(q) + 0.5) * dx;
      if (x * x + y * y < radius * radius) out.x.col(i++) << x, y;
    }
  out.spacing = dx;
  out.note = fmt::format("{} particles on a square lattice of spacing {:.5g}", best, dx);
  return out;
}

DiscLayout jittered_layout(long target, double jitter, std::uint64_t seed, double radius) {
  if (!(jitter >= 0.0 && jitter <= 0.45)) throw InputError(fmt::format("jitter {} is outside [0, 0.45]", jitter));
  DiscLayout out = lattice_layout(target, radius);
  const double dx = out.spacing;
  const double half_width = jitter * dx;
  // The generator's 64-bit outputs are turned into doubles here, not by
  // std::uniform_real_distribution, whose algorithm the standard leaves to each library: the
  // top 53 bits times 2^-53 is a double in [0, 1) on every platform, so a seed gives the same
  // bits everywhere. 2u - 1 is exact (u is a multiple of 2^-53), so the offset is in
  // [-jitter dx, jitter dx) before the one rounding of the move below.
  // The move x0 + s * half_width (s = 2u - 1) is written as one std::fma: the compiler may fuse
  // a*b + c into an FMA with -march=native and not without, which would change the last bit
  // between builds; an explicit fma is one correctly rounded operation on every build. The disc
  // test is written so for the same reason.
  std::mt19937_64 gen(seed);
  auto unit = [&] { return 2.0 * (static_cast<double>(gen() >> 11) * 0x1.0p-53) - 1.0; };
  // An offset that would leave the open disc is rejected and drawn again, so the particle stays
  // in its own box [-jitter dx, jitter dx)^2 about its lattice site (what the spacing bound
  // (1 - 2 jitter) dx between any two particles rests on: two sites differ by at least dx in
  // one coordinate) and is uniform on the part of the box inside the disc. Clamping onto the
  // rim instead would pile particles on the circle and could break that bound. A box small
  // against the disc and centred inside it has about half of its area inside or more, so 64
  // rejections in a row (probability about 2^-64) do not happen in practice; should they (a few
  // particles in a disc, boxes as large as the disc), the particle keeps its lattice site, which
  // is inside. Every particle draws in index order, so the layout depends on the seed and the
  // lattice only.
  constexpr int kMaxDraws = 64;
  for (long i = 0; i < out.x.cols(); ++i) {
    const double x0 = out.x(0, i), y0 = out.x(1, i);
    for (int draw = 0; draw < kMaxDraws; ++draw) {
      const double sx = unit(), sy = unit();  // in this order: x's draw first
      const double x = std::fma(sx, half_width, x0), y = std::fma(sy, half_width, y0);
      if (std::fma(x, x, y * y) < radius * radius) {
        out.x(0, i) = x;
        out.x(1, i) = y;
        break;
      }
    }
  }
  // Areas stay the lattice's dx^2: each particle carries the mass of the lattice cell it was
  // moved from, so the areas sum to exactly the lattice's (n dx^2) and, for a uniform density,
  // the total mass is the unjittered lattice's; with the exact-pressure density rho_i is taken
  // at the moved position, which changes the total by the density's variation over one offset.
  // A per-particle area (a Voronoi cell) would make the masses as irregular as the positions;
  // equal masses keep the layout the only thing that differs from layout=lattice.
  out.note = fmt::format("{} particles on a jittered square lattice of spacing {:.5g} (jitter {:g} dx, seed {})",
                         out.x.cols(), dx, jitter, seed);
  return out;
}

void EllipticalDrop::declare_parameters(ParameterSet& p) const {
  p.declare_integer("particles", 1308, 1, 10'000'000, "target particle count (the layout reports the real one)");
  p.declare_choice("layout", "rings", {"rings", "lattice", "jittered"},
                   "initial particle layout of the unit disc (jittered: the lattice, each particle moved at random)");
  // Read by layout=jittered only; the other layouts ignore them, as the formulations ignore
  // `delta` with density_diffusion=off (they are still resolved and recorded in summary.json).
  p.declare_real("jitter", 0.2, 0.0, 0.45,
                 "largest offset of layout=jittered per coordinate, in lattice spacings (uniform in [-j dx, j dx))");
  p.declare_integer("seed", 1, 0, 2'147'483'647, "seed of layout=jittered's offsets (std::mt19937_64)");
  p.declare_real("v0", 100.0, 0.0, 1.0e5, "initial strain rate A0 in v0 = (-A0 x, A0 y), 1/s");
  p.declare_choice("initial_density", "exact-pressure", {"exact-pressure", "uniform"},
                   "rho from the exact pressure p_c(0)(1 - r^2) through the inverse EOS (note 8), or rho0");
  p.declare_real("B", 2.857e8, 1.0, 1.0e12, "Tait stiffness B, Pa (the paper's k, note 1)");
  p.declare_real("gamma", 7.0, 1.0, 10.0, "Tait exponent gamma");
  p.declare_real("rho0", 1000.0, 1.0e-3, 1.0e5, "reference density, kg/m^3");
  p.declare_real("h_factor", 1.3, 0.5, 4.0, "smoothing length h in units of the mean particle spacing");
}

SceneSetup<2> EllipticalDrop::build(const ParameterSet& p) const {
  const long target = p.integer("particles");
  const std::string& kind = p.choice("layout");
  const DiscLayout layout = kind == "rings"     ? ring_layout(target)
                            : kind == "lattice" ? lattice_layout(target)
                                                : jittered_layout(target, p.real("jitter"),
                                                                  static_cast<std::uint64_t>(p.integer("seed")));
  const long n = layout.x.cols();
  const double A0 = p.real("v0");

  SceneSetup<2> s;
  auto model = std::make_shared<SphModel<2>>();
  model->eos.B = p.real("B");
  model->eos.gamma = p.real("gamma");
  model->eos.rho0 = p.real("rho0");
  model->h = p.real("h_factor") * layout.spacing;
  // A particle 10 drop radii from the centre has left the flow: that is a blow-up.
  model->domain_lo.setConstant(-10.0);
  model->domain_hi.setConstant(10.0);

  s.x = layout.x;
  s.v.resize(2, n);
  s.v.row(0) = -A0 * s.x.row(0);
  s.v.row(1) = A0 * s.x.row(1);
  s.rho.resize(n);
  const double pc = 0.5 * model->eos.rho0 * A0 * A0;  // p_c(0) of note 8 (dA/dt = 0 at a = 1)
  for (long i = 0; i < n; ++i) {
    const double r2 = s.x.col(i).squaredNorm();
    s.rho[i] = p.choice("initial_density") == "uniform" ? model->eos.rho0
                                                        : model->eos.density(pc * (1.0 - r2));
  }
  model->mass = s.rho.cwiseProduct(layout.area);  // m_i = rho_i * (area owned by particle i)
  s.model = model;
  s.layout_note = layout.note;
  s.velocity_scale = std::max(A0, 1.0);  // |v| <= A0 r with r <= 1
  s.length_scale = 1.0;
  s.diagnostics = std::make_unique<DropDiagnostics>(s, A0);
  return s;
}

}  // namespace molsph
