#include "molsph/integrator/modified_euler.hpp"

#include <span>

#include "molsph/core/error.hpp"
#include "molsph/core/parallel.hpp"

namespace molsph {
namespace {

long length(std::span<const double> s) { return static_cast<long>(s.size()); }

}  // namespace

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
  const std::span<double> y = state(), f(f_prev_), yp(y_pred_);
  parallel::for_blocks(n_, [&](long b, long e) {
    for (long k = b; k < e; ++k) yp[k] = y[k] + half * f[k];
  });

  if (kinematics_) {  // x^ = x_n + dt/2 v_n (eq. 37)
    const auto x_pred = kinematics_->position(yp);
    const auto x = kinematics_->position(y);
    const auto v = kinematics_->velocity(y);
    parallel::for_blocks(length(x), [&](long b, long e) {
      for (long k = b; k < e; ++k) x_pred[k] = x[k] + half * v[k];
    });
  }

  evaluate(t_ + half, yp.data(), f.data());  // F(y^) becomes a_{n-1/2} of the next step

  if (kinematics_) {
    const KinematicLayout& kin = *kinematics_;
    const auto v = kin.velocity(y), x = kin.position(y), rest = kin.rest(y);
    const auto a = kin.velocity(f), rest_rate = kin.rest(f);
    const TransportCorrection du = kin.transport_correction(f, kin.velocity(yp));  // u^ - v^
    // Positions first (eq. 38): they need v_n and v^, which the velocity update overwrites.
    parallel::for_blocks(length(x), [&](long b, long e) {
      for (long k = b; k < e; ++k) {
        const double v_half = v[k] + half * a[k];
        const double xsph = du[k];
        x[k] += dt * (v_half + xsph);
      }
    });
    // Eq. 38-39 folded: v_{n+1} = v_n + dt a^, and likewise the rest (rho) with D^.
    parallel::for_blocks(length(v), [&](long b, long e) {
      for (long k = b; k < e; ++k) v[k] += dt * a[k];
    });
    parallel::for_blocks(length(rest), [&](long b, long e) {
      for (long k = b; k < e; ++k) rest[k] += dt * rest_rate[k];
    });
  } else {
    parallel::for_blocks(n_, [&](long b, long e) {
      for (long k = b; k < e; ++k) y[k] += dt * f[k];
    });
  }
}

}  // namespace molsph
