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
  du_old_.assign(static_cast<std::size_t>(kinematics_->block_length()), 0.0);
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
  du_old_.assign(static_cast<std::size_t>(kinematics_->block_length()), 0.0);
}

void VelocityVerlet::step(double dt) {
  const KinematicLayout& kin = *kinematics_;
  const double half = 0.5 * dt;
  const std::span<double> y = state(), f(f_), yp(y_pred_), ve(v_eval_), du_old(du_old_);
  const auto v = kin.velocity(y), x = kin.position(y), rest = kin.rest(y);
  const auto a = kin.velocity(f), rest_rate = kin.rest(f);
  const auto v_pred = kin.velocity(yp), x_pred = kin.position(yp), rest_pred = kin.rest(yp);
  // Element-wise in fixed blocks (core/parallel.hpp): the same bits at any thread count.
  // Drift (needs v_n, a_n and the XSPH increment du_n = u_n - v_n of the last evaluation);
  // du_n is kept for the trapezoidal correction below.
  {
    const TransportCorrection du = kin.transport_correction(f, ve);
    parallel::for_blocks(length(x), [&](long b, long e) {
      for (long k = b; k < e; ++k) {
        du_old[k] = du[k];
        x[k] += dt * (v[k] + half * a[k] + du[k]);
      }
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
  // The drift's dt^2/2 a_n is the second-order term of v alone; that of the transport velocity
  // u = v + du also has dt^2/2 d(du)/dt, which a drift with du_n held constant misses: a local
  // error O(eps dt^2), a first-order position (measured on the drop with XSPH: position order
  // 1.27-1.43, 2.00 with xsph_epsilon = 0; paper/convergence.md). The trapezoidal rule on du,
  // x_{n+1} = x_n + dt (v_n + dt/2 a_n) + dt/2 (du_n + du*), restores the term, with du* from
  // the evaluation just made (at y*, whose position lacks this O(dt^2) correction: its effect on
  // a* and du* is O(dt^2), on the next steps O(dt^3) a step). Zero without XSPH (du = 0 exactly),
  // so a run without XSPH keeps its bits; no extra evaluation.
  {
    const TransportCorrection du_new = kin.transport_correction(f, ve);
    parallel::for_blocks(length(x), [&](long b, long e) {
      for (long k = b; k < e; ++k) x[k] += half * (du_new[k] - du_old[k]);
    });
  }
  const auto kick = [&](std::span<double> out, std::span<const double> rate) {
    parallel::for_blocks(length(out), [&](long b, long e) {
      for (long k = b; k < e; ++k) out[k] += half * rate[k];
    });
  };
  kick(v, a);
  kick(rest, rest_rate);
}

}  // namespace molsph
