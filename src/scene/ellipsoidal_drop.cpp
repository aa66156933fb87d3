#include "molsph/scene/ellipsoidal_drop.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/diagnostics/ellipsoidal_drop_exact.hpp"

namespace molsph {
namespace {

constexpr char kAxis[3] = {'a', 'b', 'c'};

/// Cell centres of the lattice of spacing dx strictly inside the unit ball, in x-fastest order
/// (slabs of z, rows of y): the scene's own numbering, local in memory like the 2-D drop's rings.
template <class Visit>
long for_each_ball_site(double dx, Visit&& visit) {
  const long m = static_cast<long>(std::ceil(1.0 / dx)) + 1;
  long c = 0;
  for (long r = -m; r <= m; ++r)
    for (long q = -m; q <= m; ++q)
      for (long p = -m; p <= m; ++p) {
        const double x = (static_cast<double>(p) + 0.5) * dx, y = (static_cast<double>(q) + 0.5) * dx,
                     z = (static_cast<double>(r) + 0.5) * dx;
        if (x * x + y * y + z * z < 1.0) {
          visit(c, x, y, z);
          ++c;
        }
      }
  return c;
}

/// The drop's measures, as the 2-D drop's (scene/elliptical_drop.cpp): semi-axes from
/// mass-weighted second moments, a_i = sqrt(sum m x_i^2 / sum m X_i^2) (exact for an affine
/// flow whatever the layout), and from the extreme particles (max |x_i| over its start value);
/// the exact solution; the kinetic energy. Errors are relative, per axis; `axes_error` is the
/// largest of the three, `abc_error` = |a b c - 1| (incompressibility). Each has its largest
/// value over the run beside the last one in summary.json.
class EllipsoidDiagnostics final : public SceneDiagnostics<3> {
 public:
  EllipsoidDiagnostics(const SceneSetup<3>& s, std::array<double, 3> strain_rate0)
      : model_(s.model), exact_(strain_rate0) {
    for (int i = 0; i < 3; ++i) {
      moment0_[i] = (s.x.row(i).array().square().matrix() * model_->mass)(0);
      extent0_[i] = s.x.row(i).cwiseAbs().maxCoeff();
    }
  }

  [[nodiscard]] double mechanical_energy(const ConstStateView<3>& y) const override {
    return 0.5 * (y.v.colwise().squaredNorm() * model_->mass)(0);
  }
  [[nodiscard]] double stored_energy(const ConstStateView<3>& y) const override {
    double e = 0.0;
    for (long i = 0; i < y.particles(); ++i) e += model_->mass[i] * model_->eos.internal_energy(y.rho[i]);
    return e;
  }
  [[nodiscard]] EnergyScale energy_scale(const ConstStateView<3>& y0) const override {
    return {mechanical_energy(y0) + stored_energy(y0), "the initial total energy"};
  }

  [[nodiscard]] std::vector<std::string> columns() const override {
    return {"a",        "b",        "c",        "a_exact",        "b_exact",   "c_exact",
            "a_extent", "b_extent", "c_extent", "kinetic_energy", "axes_error", "abc_error",
            "axes_extent_error"};
  }

  std::vector<double> measure(double t, const ConstStateView<3>& y, double) override {
    const auto ex = exact_.at(t);
    std::array<double, 3> a{}, e{};
    double axes = 0.0, axes_extent = 0.0;
    for (int i = 0; i < 3; ++i) {
      a[i] = std::sqrt((y.x.row(i).array().square().matrix() * model_->mass)(0) / moment0_[i]);
      e[i] = y.x.row(i).cwiseAbs().maxCoeff() / extent0_[i];
      axes = std::max(axes, std::abs(a[i] - ex.a[i]) / ex.a[i]);
      axes_extent = std::max(axes_extent, std::abs(e[i] - ex.a[i]) / ex.a[i]);
    }
    const double abc = std::abs(a[0] * a[1] * a[2] - 1.0);
    const double abc_extent = std::abs(e[0] * e[1] * e[2] - 1.0);
    last_ = {a[0], a[1], a[2], ex.a[0], ex.a[1], ex.a[2], e[0], e[1], e[2],
             mechanical_energy(y), axes, abc, axes_extent};
    max_[0] = std::max(max_[0], axes);
    max_[1] = std::max(max_[1], abc);
    max_[2] = std::max(max_[2], axes_extent);
    max_[3] = std::max(max_[3], abc_extent);
    return last_;
  }

  // [the four maxima, exact solution's t, a[3], a_dot[3], last measures...].
  static constexpr std::size_t kRunningHead = 11;
  [[nodiscard]] std::vector<double> running_state() const override {
    const auto v = exact_.value();
    std::vector<double> s = {max_[0], max_[1], max_[2], max_[3], exact_.time(),
                             v.a[0],  v.a[1],  v.a[2],  v.a_dot[0], v.a_dot[1], v.a_dot[2]};
    s.insert(s.end(), last_.begin(), last_.end());
    return s;
  }

  void restore_running_state(const std::vector<double>& s) override {
    if (s.size() != kRunningHead && s.size() != kRunningHead + columns().size())
      throw InputError(fmt::format("checkpoint carries {} ellipsoidal-drop diagnostics, expected {} or {}", s.size(),
                                   kRunningHead, kRunningHead + columns().size()));
    std::copy(s.begin(), s.begin() + 4, max_.begin());
    exact_.restore(s[4], {{s[5], s[6], s[7]}, {s[8], s[9], s[10]}});
    last_.assign(s.begin() + static_cast<long>(kRunningHead), s.end());
  }

  [[nodiscard]] std::vector<std::pair<std::string, double>> summary() const override {
    if (last_.empty()) return {};
    std::vector<std::pair<std::string, double>> out;
    for (int i = 0; i < 3; ++i) {
      out.emplace_back(std::string(1, kAxis[i]), last_[static_cast<std::size_t>(i)]);
      out.emplace_back(fmt::format("{}_exact", kAxis[i]), last_[static_cast<std::size_t>(3 + i)]);
    }
    for (int i = 0; i < 3; ++i) {
      const double ex = last_[static_cast<std::size_t>(3 + i)];
      out.emplace_back(fmt::format("{}_error", kAxis[i]), std::abs(last_[static_cast<std::size_t>(i)] - ex) / ex);
      out.emplace_back(fmt::format("{}_extent_error", kAxis[i]),
                       std::abs(last_[static_cast<std::size_t>(6 + i)] - ex) / ex);
    }
    out.emplace_back("axes_error", last_[10]);
    out.emplace_back("abc_error", last_[11]);
    out.emplace_back("axes_extent_error", last_[12]);
    out.emplace_back("abc_extent_error", std::abs(last_[6] * last_[7] * last_[8] - 1.0));
    out.emplace_back("max_axes_error", max_[0]);
    out.emplace_back("max_abc_error", max_[1]);
    out.emplace_back("max_axes_extent_error", max_[2]);
    out.emplace_back("max_abc_extent_error", max_[3]);
    return out;
  }

 private:
  std::shared_ptr<const SphModel<3>> model_;
  EllipsoidalDropExact exact_;
  std::array<double, 3> moment0_{}, extent0_{};
  std::vector<double> last_;
  std::array<double, 4> max_{};  // axes, abc, axes extent, abc extent
};

}  // namespace

BallLayout ball_lattice_layout(long target, double jitter, std::uint64_t seed) {
  if (target < 1) throw InputError("particles must be at least 1");
  if (!(jitter >= 0.0 && jitter <= 0.45)) throw InputError(fmt::format("jitter {} is outside [0, 0.45]", jitter));
  const auto count = [](double dx) { return for_each_ball_site(dx, [](long, double, double, double) {}); };
  const double dx0 = std::cbrt(4.0 * std::numbers::pi / (3.0 * static_cast<double>(target)));
  double dx = dx0;
  long best = count(dx);
  for (int k = -60; k <= 60; ++k) {  // the count is not monotone in dx: scan +-3 % about the estimate
    const double trial = dx0 * (1.0 + 0.0005 * k);
    const long c = count(trial);
    if (std::abs(c - target) < std::abs(best - target)) best = c, dx = trial;
  }
  // A few particles only: no cell centre lies inside the ball until dx < 2 / sqrt(3), where the
  // eight nearest the centre enter; the smallest layout is those eight.
  while (best == 0) best = count(dx *= 0.9);
  BallLayout out;
  out.x.resize(3, best);
  for_each_ball_site(dx, [&](long i, double x, double y, double z) { out.x.col(i) << x, y, z; });
  out.spacing = dx;
  if (jitter > 0.0) {
    // As jittered_layout in 2-D (scene/elliptical_drop.cpp): doubles from the top 53 bits of
    // each draw and explicit fmas, so a seed gives the same layout on every build; an offset
    // that would leave the ball is drawn again (the site itself is inside).
    std::mt19937_64 gen(seed);
    auto unit = [&] { return 2.0 * (static_cast<double>(gen() >> 11) * 0x1.0p-53) - 1.0; };
    const double half_width = jitter * dx;
    for (long i = 0; i < out.x.cols(); ++i) {
      const double x0 = out.x(0, i), y0 = out.x(1, i), z0 = out.x(2, i);
      for (int draw = 0; draw < 64; ++draw) {
        const double sx = unit(), sy = unit(), sz = unit();
        const double x = std::fma(sx, half_width, x0), y = std::fma(sy, half_width, y0),
                     z = std::fma(sz, half_width, z0);
        if (std::fma(x, x, std::fma(y, y, z * z)) < 1.0) {
          out.x.col(i) << x, y, z;
          break;
        }
      }
    }
    out.note = fmt::format("{} particles on a jittered cubic lattice of spacing {:.5g} (jitter {:g} dx, seed {})", best,
                           dx, jitter, seed);
  } else {
    out.note = fmt::format("{} particles on a cubic lattice of spacing {:.5g}", best, dx);
  }
  return out;
}

void EllipsoidalDrop::declare_parameters(ParameterSet& p) const {
  p.declare_integer("particles", 4000, 1, 100'000'000, "target particle count (the layout reports the real one)");
  p.declare_choice("layout", "lattice", {"lattice", "jittered"},
                   "initial particles: a cubic lattice in the unit ball, or that lattice with each particle moved");
  p.declare_real("jitter", 0.2, 0.0, 0.45,
                 "largest offset of layout=jittered per coordinate, in lattice spacings (uniform in [-j dx, j dx))");
  p.declare_integer("seed", 1, 0, 2'147'483'647, "seed of layout=jittered's offsets (std::mt19937_64)");
  p.declare_real("v0", 100.0, 0.0, 1.0e5, "initial strain rate A0 along z, 1/s");
  p.declare_real("asymmetry", 0.0, -1.0, 1.0,
                 "e in v0 = A0 (-(1+e) x/2, -(1-e) y/2, z); 0 is axisymmetric about z");
  p.declare_choice("initial_density", "exact-pressure", {"exact-pressure", "uniform"},
                   "rho from the exact pressure p_c(0)(1 - r^2) through the inverse EOS, or rho0");
  p.declare_real("B", 2.857e8, 1.0, 1.0e12, "Tait stiffness B, Pa (the 2-D drop's)");
  p.declare_real("gamma", 7.0, 1.0, 10.0, "Tait exponent gamma");
  p.declare_real("rho0", 1000.0, 1.0e-3, 1.0e5, "reference density, kg/m^3");
  // 1.5, not the 2-D drop's 1.3: at 1.3 the axis that stretches (c -> 1.9 by t_end) is sampled by one
  // neighbour each way (spacing 1.9 dx = 1.46 h) and the run does not converge (standard SPH, error of
  // the semi-axes 3.3 % at 4032 particles, 3.4 % at 32104); a sweep at 4032 particles gave
  // 1.3 / 1.5 / 1.6 / 1.73 / 2.0 -> 3.3 / 0.53 / 0.68 / 0.79 / 0.96 %. At 1.5 standard SPH still does not
  // converge with resolution (0.53 / 0.60 / 0.63 % at 4032 / 13416 / 32104); 2.0 does (0.96 / 0.50 /
  // 0.32 %, rate 1.6) at 1.6-2.8x the cost (paper/ellipsoidal_drop.md). 1.5 is the best at the default
  // resolution; convergence studies should set h_factor = 2.
  p.declare_real("h_factor", 1.5, 0.5, 4.0, "smoothing length h in units of the lattice spacing");
}

SceneSetup<3> EllipsoidalDrop::build(const ParameterSet& p) const {
  const BallLayout layout =
      ball_lattice_layout(p.integer("particles"), p.choice("layout") == "jittered" ? p.real("jitter") : 0.0,
                          static_cast<std::uint64_t>(p.integer("seed")));
  const long n = layout.x.cols();
  const double A0 = p.real("v0"), e = p.real("asymmetry");
  const std::array<double, 3> strain = {-0.5 * A0 * (1.0 + e), -0.5 * A0 * (1.0 - e), A0};

  SceneSetup<3> s;
  auto model = std::make_shared<SphModel<3>>();
  model->eos.B = p.real("B");
  model->eos.gamma = p.real("gamma");
  model->eos.rho0 = p.real("rho0");
  model->h = p.real("h_factor") * layout.spacing;
  model->domain_lo.setConstant(-10.0);  // 10 drop radii from the centre: a blow-up
  model->domain_hi.setConstant(10.0);

  s.x = layout.x;
  s.v.resize(3, n);
  for (int i = 0; i < 3; ++i) s.v.row(i) = strain[static_cast<std::size_t>(i)] * s.x.row(i);
  const double pc = EllipsoidalDropExact::central_pressure({{1.0, 1.0, 1.0}, strain}, model->eos.rho0);
  s.rho.resize(n);
  const bool uniform = p.choice("initial_density") == "uniform";
  for (long i = 0; i < n; ++i)
    s.rho[i] = uniform ? model->eos.rho0 : model->eos.density(pc * (1.0 - s.x.col(i).squaredNorm()));
  const double volume = layout.spacing * layout.spacing * layout.spacing;
  model->mass = s.rho * volume;  // m_i = rho_i dx^3
  s.model = model;
  s.layout_note = layout.note;
  s.velocity_scale = std::max(A0, 1.0);  // |v| <= A0 r with r <= 1
  s.length_scale = 1.0;
  s.diagnostics = std::make_unique<EllipsoidDiagnostics>(s, strain);
  return s;
}

}  // namespace molsph
