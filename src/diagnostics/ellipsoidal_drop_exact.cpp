#include "molsph/diagnostics/ellipsoidal_drop_exact.hpp"

#include <cmath>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {
namespace {

using Value = EllipsoidalDropExact::Value;

/// sum_j (a_j'/a_j)^2 / sum_j a_j^-2 = 2 p_c / rho (see the header's derivation).
double twice_pc_over_rho(const Value& s) {
  double num = 0.0, den = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double r = s.a_dot[i] / s.a[i];
    num += r * r;
    den += 1.0 / (s.a[i] * s.a[i]);
  }
  return num / den;
}

/// d/dt (a, a') = (a', a'') with a_i'' = (2 p_c / rho) / a_i.
Value rate(const Value& s) {
  const double q = twice_pc_over_rho(s);
  Value d;
  for (int i = 0; i < 3; ++i) {
    d.a[i] = s.a_dot[i];
    d.a_dot[i] = q / s.a[i];
  }
  return d;
}

Value axpy(const Value& s, double h, const Value& d) {
  Value r;
  for (int i = 0; i < 3; ++i) {
    r.a[i] = s.a[i] + h * d.a[i];
    r.a_dot[i] = s.a_dot[i] + h * d.a_dot[i];
  }
  return r;
}

}  // namespace

EllipsoidalDropExact::EllipsoidalDropExact(std::array<double, 3> strain_rate0) {
  const double sum = strain_rate0[0] + strain_rate0[1] + strain_rate0[2];
  const double scale = std::abs(strain_rate0[0]) + std::abs(strain_rate0[1]) + std::abs(strain_rate0[2]);
  if (!(std::abs(sum) <= 1e-12 * scale))
    throw InputError(fmt::format("the strain rates {}, {}, {} 1/s do not sum to 0: the drop's start is not incompressible",
                                 strain_rate0[0], strain_rate0[1], strain_rate0[2]));
  s0_ = {{1.0, 1.0, 1.0}, strain_rate0};
  s_ = s0_;
}

EllipsoidalDropExact::Value EllipsoidalDropExact::at(double t) {
  if (t < t_) {  // restart for a query into the past
    t_ = 0.0;
    s_ = s0_;
  }
  constexpr double max_step = 1e-8;
  const long steps = static_cast<long>(std::ceil((t - t_) / max_step));
  if (steps <= 0) return s_;
  const double h = (t - t_) / static_cast<double>(steps);
  for (long k = 0; k < steps; ++k) {
    const Value k1 = rate(s_);
    const Value k2 = rate(axpy(s_, 0.5 * h, k1));
    const Value k3 = rate(axpy(s_, 0.5 * h, k2));
    const Value k4 = rate(axpy(s_, h, k3));
    for (int i = 0; i < 3; ++i) {
      s_.a[i] += h / 6.0 * (k1.a[i] + 2.0 * k2.a[i] + 2.0 * k3.a[i] + k4.a[i]);
      s_.a_dot[i] += h / 6.0 * (k1.a_dot[i] + 2.0 * k2.a_dot[i] + 2.0 * k3.a_dot[i] + k4.a_dot[i]);
    }
  }
  t_ = t;
  return s_;
}

double EllipsoidalDropExact::central_pressure(const Value& s, double rho0) {
  return 0.5 * rho0 * twice_pc_over_rho(s);
}

}  // namespace molsph
