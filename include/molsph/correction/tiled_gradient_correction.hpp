// The mixed kernel-gradient correction (gradient_correction.hpp, the paper's eq. 17-21) computed
// for 8 particles at a time in SIMD lanes (neighbour/neighbour_tiles.hpp; issue 13 item 1), and,
// in the same sweep, the renormalised gradient of a scalar field f,
//
//   <grad f>_i = sum_j V_j (f_j - f_i) G_ij,   G_ij = (A_i / S_i) grad W_ij - W_ij (A_i grad S_i / S_i^2),
//
// which the density diffusion needs for f = rho (density_diffusion_antuono2010.hpp). Each lane
// sums its particle's moments of GradientCorrection::at (S, grad S, P = sum V_j grad W_j d_j^T,
// m = sum V_j W_j d_j, d_j = r_j - x_i) over its list in the list's order; G_ij is linear in
// (W_ij, grad W_ij), so <grad f>_i is A_i / S_i applied once to a_g = sum_j V_j (f_j - f_i) grad W_ij,
// minus a_w = sum_j V_j (f_j - f_i) W_ij times A_i grad S_i / S_i^2: the pair-by-pair sum's value,
// with another rounding (tests/formulation/density_diffusion_test.cpp compares the two). A lane
// past the end of its own list is padded with its particle itself, whose W(0) is not zero: those
// steps are masked (their volume weight is 0).
//
// With WithVelocity the same sweep also gives the velocity gradient of corrected SPH's eq. (33),
// grad v_i = sum_j V_j (v_j - v_i) G_ij^T, by the same factoring applied to each component of v:
// (grad v_i)_ab = <grad v_a>_i,b. Corrected SPH then needs no pass of its own for it
// (formulation/corrected_sph.hpp).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "molsph/correction/gradient_correction.hpp"
#include "molsph/correction/shepard_kernel.hpp"
#include "molsph/neighbour/neighbour_list.hpp"
#include "molsph/neighbour/neighbour_tiles.hpp"

namespace molsph {

/// For the particles [0, moving) of `tiles` (built from `nl`): calls store(i, G_i, <grad f>_i)
/// with the corrected gradient of particle i and, when WithField, the renormalised gradient of
/// the field f (else a zero vector). x: positions, particle-major (Dim a particle); volume: V_j;
/// field: f_j (read only when WithField). With WithVelocity, store(i, G_i, <grad f>_i, grad v_i)
/// with grad v_i of eq. (33) from velocity_all (particle-major, Dim a particle). Runs the blocks
/// in parallel; store must not throw.
template <bool WithField, bool WithVelocity = false, int Dim, class Kernel, int L, class Store>
void tiled_corrected_gradients(const GradientCorrection<Dim, Kernel>& correction, const double* x_all,
                               const double* volume_all, const double* field_all, const NeighbourList& nl,
                               const TiledNeighbourList<L>& tiles, long moving, Store&& store,
                               [[maybe_unused]] const double* velocity_all = nullptr) {
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;
  const Kernel kernel_all = correction.kernel();
  tiles.for_each(moving, [&](const NeighbourTile<L>& t) {
    // Local copies: the vectoriser does not analyse loads through the closure's references.
    const double* __restrict const x = x_all;
    const double* __restrict const volume = volume_all;
    [[maybe_unused]] const double* __restrict const f = field_all;
    [[maybe_unused]] const double* __restrict const v = velocity_all;
    const Kernel kernel = kernel_all;
    double xi[Dim][L], count[L], s[L], gs[Dim][L], pm[Dim * Dim][L], fm[Dim][L];
    [[maybe_unused]] double fi[L], aw[L], ag[Dim][L];
    // sum_j V_j (v_j - v_i)_a W_ij and sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b, with v_i
    [[maybe_unused]] double vi[Dim][L], avw[Dim][L], avg[Dim * Dim][L];
    load_lanes<Dim>(t, x, xi);
    if constexpr (WithVelocity) load_lanes<Dim>(t, v, vi);
    for (int l = 0; l < L; ++l) {
      const long i = t.i[l];
      count[l] = static_cast<double>(nl.end(i) - nl.begin(i));
      s[l] = 0.0;
      for (int a = 0; a < Dim; ++a) gs[a][l] = fm[a][l] = 0.0;
      for (int ab = 0; ab < Dim * Dim; ++ab) pm[ab][l] = 0.0;
      if constexpr (WithField) {
        fi[l] = f[i];
        aw[l] = 0.0;
        for (int a = 0; a < Dim; ++a) ag[a][l] = 0.0;
      }
      if constexpr (WithVelocity) {
        for (int a = 0; a < Dim; ++a) avw[a][l] = 0.0;
        for (int ab = 0; ab < Dim * Dim; ++ab) avg[ab][l] = 0.0;
      }
    }
    for (int st = 0; st < t.width; ++st) {
      const ParticleIndex* const js = t.j + st * L;
      const double step = static_cast<double>(st);
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const long j = js[l];
        double d[Dim];  // r_j - x_i
#pragma GCC unroll 3
        for (int k = 0; k < Dim; ++k) d[k] = x[Dim * j + k] - xi[k][l];
        double r2 = d[0] * d[0];
#pragma GCC unroll 3
        for (int k = 1; k < Dim; ++k) r2 += d[k] * d[k];
        const double r = std::sqrt(r2);
        // A product, not a select of the load: GCC vectorises the gather only unconditionally.
        const double vj = (step < count[l] ? 1.0 : 0.0) * volume[j];
        const double w = kernel.value(r);
        const double gf = kernel.gradient_factor(r);
        const double vw = vj * w;
        double vgrad[Dim];  // V_j grad_x W(x - r_j) = -V_j gf d
#pragma GCC unroll 3
        for (int a = 0; a < Dim; ++a) vgrad[a] = vj * (-gf * d[a]);
        s[l] += vw;
#pragma GCC unroll 3
        for (int a = 0; a < Dim; ++a) gs[a][l] += vgrad[a];
#pragma GCC unroll 3
        for (int a = 0; a < Dim; ++a) fm[a][l] += vw * d[a];
#pragma GCC unroll 9
        for (int ab = 0; ab < Dim * Dim; ++ab) pm[ab][l] += vgrad[ab / Dim] * d[ab % Dim];
        if constexpr (WithField) {
          const double df = f[j] - fi[l];
          aw[l] += df * vw;
#pragma GCC unroll 3
          for (int a = 0; a < Dim; ++a) ag[a][l] += df * vgrad[a];
        }
        if constexpr (WithVelocity) {
#pragma GCC unroll 3
          for (int a = 0; a < Dim; ++a) {
            const double dv = v[Dim * j + a] - vi[a][l];
            avw[a][l] += dv * vw;
#pragma GCC unroll 3
            for (int b = 0; b < Dim; ++b) avg[Dim * a + b][l] += dv * vgrad[b];
          }
        }
      }
    }
    for (int l = 0; l < t.lanes; ++l) {
      ShepardKernel<Dim> shepard;
      shepard.sum = s[l];
      Matrix p;
      Vector m;
      for (int a = 0; a < Dim; ++a) {
        shepard.sum_gradient[a] = gs[a][l];
        m[a] = fm[a][l];
        for (int b = 0; b < Dim; ++b) p(a, b) = pm[Dim * a + b][l];
      }
      const CorrectedGradient<Dim> g = correction.finish(shepard, p, m);
      Vector field_gradient = Vector::Zero();
      if constexpr (WithField) {
        Vector a_g;
        for (int a = 0; a < Dim; ++a) a_g[a] = ag[a][l];
        field_gradient = g.scaled_correction * a_g - aw[l] * g.shepard_term;
      }
      if constexpr (WithVelocity) {
        Matrix velocity_gradient;  // row a: <grad v_a>_i = (A_i / S_i) a_g(v_a) - a_w(v_a) A_i grad S_i / S_i^2
        for (int a = 0; a < Dim; ++a) {
          Vector a_g;
          for (int b = 0; b < Dim; ++b) a_g[b] = avg[Dim * a + b][l];
          velocity_gradient.row(a) = (g.scaled_correction * a_g - avw[a][l] * g.shepard_term).transpose();
        }
        store(t.first + l, g, field_gradient, velocity_gradient);
      } else {
        store(t.first + l, g, field_gradient);
      }
    }
  });
}

}  // namespace molsph
