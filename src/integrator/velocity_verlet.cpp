#include "molsph/integrator/velocity_verlet.hpp"

#include "molsph/core/error.hpp"
#include "molsph/core/parallel.hpp"

namespace molsph {

void VelocityVerlet::setup() {
  const auto kin = system_->kinematics();
  if (!kin) throw InputError("integrator 'verlet' needs a system with positions and velocities");
  f_.assign(static_cast<std::size_t>(n_), 0.0);
  y_pred_.assign(static_cast<std::size_t>(n_), 0.0);
  v_eval_.assign(y_ + kin->velocity_offset, y_ + kin->velocity_offset + kin->block_length);
  evaluate(t_, y_, f_.data());
}

void VelocityVerlet::restore(const std::vector<std::vector<double>>& vectors) {
  const auto kin = system_->kinematics();
  if (!kin) throw InputError("integrator 'verlet' needs a system with positions and velocities");
  if (vectors.size() != 2 || static_cast<long>(vectors[0].size()) != n_ ||
      static_cast<long>(vectors[1].size()) != kin->block_length)
    throw InputError("checkpoint of 'verlet' must carry F and the velocity it was evaluated at");
  f_ = vectors[0];
  v_eval_ = vectors[1];
  y_pred_.assign(static_cast<std::size_t>(n_), 0.0);
}

void VelocityVerlet::step(double dt) {
  const auto kin = *system_->kinematics();
  const long vo = kin.velocity_offset, xo = kin.position_offset, len = kin.block_length;
  const double half = 0.5 * dt;
  double* f = f_.data();
  double* yp = y_pred_.data();
  double* y = y_;
  double* ve = v_eval_.data();
  // Element-wise in fixed blocks (core/parallel.hpp): the same bits at any thread count.
  // Drift (needs v_n, a_n and the XSPH increment of the last evaluation).
  parallel::for_blocks(len, [&](long b, long e) {
    for (long k = b; k < e; ++k) y[xo + k] += dt * (y[vo + k] + half * f[vo + k] + (f[xo + k] - ve[k]));
  });
  // Predict v and rho to n+1 with the old derivative, positions as drifted; keep the old
  // derivative's v and rho parts in y_ via the trapezoidal update below. Outside the
  // position block [xo, xo + len) only.
  const auto predict_and_kick = [&](long b, long e) {
    for (long k = b; k < e; ++k) {
      yp[k] = y[k] + dt * f[k];
      y[k] += half * f[k];
    }
  };
  parallel::for_blocks(xo, predict_and_kick);
  parallel::for_blocks(xo + len, n_, predict_and_kick);
  parallel::for_blocks(len, [&](long b, long e) {
    for (long k = b; k < e; ++k) yp[xo + k] = y[xo + k];
  });
  parallel::for_blocks(len, [&](long b, long e) {
    for (long k = b; k < e; ++k) ve[k] = yp[vo + k];
  });
  evaluate(t_ + dt, yp, f);
  const auto kick = [&](long b, long e) {
    for (long k = b; k < e; ++k) y[k] += half * f[k];
  };
  parallel::for_blocks(xo, kick);
  parallel::for_blocks(xo + len, n_, kick);
}

}  // namespace molsph
