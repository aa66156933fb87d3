#include "molsph/integrator/modified_euler.hpp"

#include "molsph/core/error.hpp"

namespace molsph {

void ModifiedEuler::setup() {
  f_prev_.assign(static_cast<std::size_t>(n_), 0.0);
  y_pred_.assign(static_cast<std::size_t>(n_), 0.0);
  evaluate(t_, y_, f_prev_.data());  // F(y_0) stands in for the missing a_{-1/2}
}

void ModifiedEuler::restore(const std::vector<std::vector<double>>& vectors) {
  if (vectors.size() != 1 || static_cast<long>(vectors[0].size()) != n_) throw InputError("checkpoint of 'modified-euler' must carry a_{n-1/2} (one vector)");
  f_prev_ = vectors[0];
  y_pred_.assign(static_cast<std::size_t>(n_), 0.0);
}

void ModifiedEuler::step(double dt) {
  const double half = 0.5 * dt;
  double* f = f_prev_.data();
  double* yp = y_pred_.data();
  for (long k = 0; k < n_; ++k) yp[k] = y_[k] + half * f[k];

  const auto kin = system_->kinematics();
  if (kin) {  // x^ = x_n + dt/2 v_n (eq. 37)
    for (long k = 0; k < kin->block_length; ++k)
      yp[kin->position_offset + k] = y_[kin->position_offset + k] + half * y_[kin->velocity_offset + k];
  }

  evaluate(t_ + half, yp, f);  // F(y^) becomes a_{n-1/2} of the next step

  if (kin) {
    const long vo = kin->velocity_offset, xo = kin->position_offset, len = kin->block_length;
    // Positions first: they need v_n and v^, which the velocity update below overwrites.
    for (long k = 0; k < len; ++k) {
      const double v_half = y_[vo + k] + half * f[vo + k];
      const double xsph = f[xo + k] - yp[vo + k];
      y_[xo + k] += dt * (v_half + xsph);
    }
    for (long k = 0; k < n_; ++k)
      if (k < xo || k >= xo + len) y_[k] += dt * f[k];
  } else {
    for (long k = 0; k < n_; ++k) y_[k] += dt * f[k];
  }
}

}  // namespace molsph
