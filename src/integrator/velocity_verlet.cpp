#include "molsph/integrator/velocity_verlet.hpp"

#include <span>

#include "molsph/core/error.hpp"
#include "molsph/core/parallel.hpp"

namespace molsph {
namespace {

long length(std::span<const double> s) { return static_cast<long>(s.size()); }

}  // namespace

void VelocityVerlet::setup() {
  if (!kinematics_) throw InputError("integrator 'verlet' needs a system with positions and velocities");
  f_.assign(static_cast<std::size_t>(n_), 0.0);
  y_pred_.assign(static_cast<std::size_t>(n_), 0.0);
  const auto v = kinematics_->velocity(state());
  v_eval_.assign(v.begin(), v.end());
  evaluate(t_, y_, f_.data());
}

void VelocityVerlet::restore(const std::vector<std::vector<double>>& vectors) {
  if (!kinematics_) throw InputError("integrator 'verlet' needs a system with positions and velocities");
  if (vectors.size() != 2 || static_cast<long>(vectors[0].size()) != n_ ||
      static_cast<long>(vectors[1].size()) != kinematics_->block_length())
    throw InputError("checkpoint of 'verlet' must carry F and the velocity it was evaluated at");
  f_ = vectors[0];
  v_eval_ = vectors[1];
  y_pred_.assign(static_cast<std::size_t>(n_), 0.0);
}

void VelocityVerlet::step(double dt) {
  const KinematicLayout& kin = *kinematics_;
  const double half = 0.5 * dt;
  const std::span<double> y = state(), f(f_), yp(y_pred_), ve(v_eval_);
  const auto v = kin.velocity(y), x = kin.position(y), rest = kin.rest(y);
  const auto a = kin.velocity(f), rest_rate = kin.rest(f);
  const auto v_pred = kin.velocity(yp), x_pred = kin.position(yp), rest_pred = kin.rest(yp);
  // Element-wise in fixed blocks (core/parallel.hpp): the same bits at any thread count.
  // Drift (needs v_n, a_n and the XSPH increment u_n - v_n of the last evaluation).
  {
    const TransportCorrection du = kin.transport_correction(f, ve);
    parallel::for_blocks(length(x), [&](long b, long e) {
      for (long k = b; k < e; ++k) x[k] += dt * (v[k] + half * a[k] + du[k]);
    });
  }
  // Predict v and rho to n+1 with the old derivative, positions as drifted; keep the old
  // derivative's v and rho parts in y_ via the trapezoidal update below. Velocity and the
  // rest only, never the positions.
  const auto predict_and_kick = [&](std::span<double> out, std::span<double> in, std::span<const double> rate) {
    parallel::for_blocks(length(in), [&](long b, long e) {
      for (long k = b; k < e; ++k) {
        out[k] = in[k] + dt * rate[k];
        in[k] += half * rate[k];
      }
    });
  };
  predict_and_kick(v_pred, v, a);
  predict_and_kick(rest_pred, rest, rest_rate);
  parallel::for_blocks(length(x), [&](long b, long e) {
    for (long k = b; k < e; ++k) x_pred[k] = x[k];
  });
  parallel::for_blocks(length(ve), [&](long b, long e) {
    for (long k = b; k < e; ++k) ve[k] = v_pred[k];
  });
  evaluate(t_ + dt, yp.data(), f.data());
  const auto kick = [&](std::span<double> out, std::span<const double> rate) {
    parallel::for_blocks(length(out), [&](long b, long e) {
      for (long k = b; k < e; ++k) out[k] += half * rate[k];
    });
  };
  kick(v, a);
  kick(rest, rest_rate);
}

}  // namespace molsph
