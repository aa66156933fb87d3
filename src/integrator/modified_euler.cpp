#include "molsph/integrator/modified_euler.hpp"

#include "molsph/core/error.hpp"
#include "molsph/core/parallel.hpp"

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

// Element-wise updates in fixed blocks (core/parallel.hpp): the same bits at any thread count.
void ModifiedEuler::step(double dt) {
  const double half = 0.5 * dt;
  double* f = f_prev_.data();
  double* yp = y_pred_.data();
  double* y = y_;
  parallel::for_blocks(n_, [&](long b, long e) {
    for (long k = b; k < e; ++k) yp[k] = y[k] + half * f[k];
  });

  const auto kin = system_->kinematics();
  if (kin) {  // x^ = x_n + dt/2 v_n (eq. 37)
    const long vo = kin->velocity_offset, xo = kin->position_offset;
    parallel::for_blocks(kin->block_length, [&](long b, long e) {
      for (long k = b; k < e; ++k) yp[xo + k] = y[xo + k] + half * y[vo + k];
    });
  }

  evaluate(t_ + half, yp, f);  // F(y^) becomes a_{n-1/2} of the next step

  if (kin) {
    const long vo = kin->velocity_offset, xo = kin->position_offset, len = kin->block_length;
    // Positions first: they need v_n and v^, which the velocity update below overwrites.
    parallel::for_blocks(len, [&](long b, long e) {
      for (long k = b; k < e; ++k) {
        const double v_half = y[vo + k] + half * f[vo + k];
        const double xsph = f[xo + k] - yp[vo + k];
        y[xo + k] += dt * (v_half + xsph);
      }
    });
    // Everything but the positions: [0, xo) and [xo + len, n).
    parallel::for_blocks(xo, [&](long b, long e) {
      for (long k = b; k < e; ++k) y[k] += dt * f[k];
    });
    parallel::for_blocks(xo + len, n_, [&](long b, long e) {
      for (long k = b; k < e; ++k) y[k] += dt * f[k];
    });
  } else {
    parallel::for_blocks(n_, [&](long b, long e) {
      for (long k = b; k < e; ++k) y[k] += dt * f[k];
    });
  }
}

}  // namespace molsph
