#include "molsph/integrator/explicit_midpoint.hpp"

#include "molsph/core/error.hpp"
#include "molsph/core/parallel.hpp"

namespace molsph {

void ExplicitMidpoint::setup() {
  const auto n = static_cast<std::size_t>(n_);
  k1_.assign(n, 0.0);
  k2_.assign(n, 0.0);
  y_mid_.assign(n, 0.0);
  k1_current_ = false;
}

void ExplicitMidpoint::restore(const std::vector<std::vector<double>>& vectors) {
  if (!vectors.empty()) throw InputError("checkpoint of 'midpoint' must carry no vector");
  setup();
}

const double* ExplicitMidpoint::derivative_for_step_rule() {
  if (!k1_current_) {
    evaluate(t_, y_, k1_.data());
    k1_current_ = true;
  }
  return k1_.data();
}

void ExplicitMidpoint::step(double dt) {
  if (!k1_current_) evaluate(t_, y_, k1_.data());
  double* y = y_;
  const double* k1 = k1_.data();
  const double* k2 = k2_.data();
  double* ym = y_mid_.data();
  parallel::for_blocks(n_, [&](long b, long e) {
    for (long k = b; k < e; ++k) ym[k] = y[k] + 0.5 * dt * k1[k];
  });
  evaluate(t_ + 0.5 * dt, y_mid_.data(), k2_.data());
  parallel::for_blocks(n_, [&](long b, long e) {
    for (long k = b; k < e; ++k) y[k] += dt * k2[k];
  });
  k1_current_ = false;
}

}  // namespace molsph
