#include "molsph/integrator/explicit_midpoint.hpp"

#include "molsph/core/error.hpp"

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
  for (long k = 0; k < n_; ++k) y_mid_[k] = y_[k] + 0.5 * dt * k1_[k];
  evaluate(t_ + 0.5 * dt, y_mid_.data(), k2_.data());
  for (long k = 0; k < n_; ++k) y_[k] += dt * k2_[k];
  k1_current_ = false;
}

}  // namespace molsph
