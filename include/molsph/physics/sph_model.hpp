// What a particle system is, apart from its state: masses, smoothing length, equation of state
// and the constants of the terms a scene asked for. Built once by a scene; read-only afterwards.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>

#include "molsph/physics/containment.hpp"
#include "molsph/physics/tait_eos.hpp"

namespace molsph {

/// Corrected SPH's momentum equation (30), with G_ij the corrected gradient at x_i of j's kernel:
/// variational = -(1/rho_i) sum_j V_j T_j G_ji (Bonet and Lok 1999), collocation = div T at x_i.
enum class CorrectedMomentum { variational, collocation };
/// The kernel gradient in standard-corrected SPH's pair term (34): (G_ij - G_ji)/2, G_ij or -G_ji.
enum class CorrectedPairGradient { antisymmetric, collocation, transpose };
/// Density diffusion in the continuity equation (formulation/density_diffusion_antuono2010.hpp).
enum class DensityDiffusion { off, antuono2010 };

template <int Dim>
struct SphModel {
  Eigen::VectorXd mass;  // one per fluid particle, constant in time (mass is conserved exactly)
  double h = 0.0;        // smoothing length; kernel support is 2h
  TaitEos eos;

  // Monaghan artificial viscosity, eq. (24)-(26); alpha = beta = 0 switches it off.
  double alpha = 0.01;
  double beta = 0.0;
  double eta2_factor = 0.01;  // eta^2 = 0.01 h^2 in mu_ij, eq. (25)
  // XSPH, eq. (28)-(29); epsilon = 0 switches it off.
  double xsph_epsilon = 0.5;
  // Physical dynamic viscosity for the corrected formulation, eq. (30)-(33); water's, Pa s.
  double mu = 1.0e-3;
  // Mixed kernel-gradient correction of the corrected and standard-corrected formulations
  // (eq. 17-21, correction/gradient_correction.hpp): the full correction where the condition
  // measure sigma_min(L) >= correction_threshold, a smooth blend towards the Shepard gradient
  // below it, the Shepard gradient alone below correction_threshold / 2 (fallback_blend.hpp).
  // Measured sigma_min(L) (cubic spline, h = 1.3 dx): 0.9-1.02 in the interior, about 0.45 at a
  // free surface or a right-angled corner, 0.36 in a filament two particles thick, 0 for
  // collinear neighbours or fewer than two. 0.25 corrects all of these but the degenerate ones.
  double correction_threshold = 0.25;
  // Which reading of the momentum equations the corrected formulations use (the printed
  // equations admit several; formulation/corrected_sph.hpp, standard_corrected_sph.hpp and
  // paper/equations.md say what each conserves and how each fares on a free surface).
  CorrectedMomentum corrected_momentum = CorrectedMomentum::variational;              // eq. (30)
  CorrectedPairGradient corrected_pair_gradient = CorrectedPairGradient::antisymmetric;  // eq. (34)

  // Density diffusion, any formulation: off (the paper's equations) or the delta-SPH term of
  // Antuono et al. (2010) with coefficient delta (their 0.1).
  DensityDiffusion density_diffusion = DensityDiffusion::off;
  double delta = 0.1;

  // Axis-aligned box a fluid particle must stay inside; leaving it ends the run as unstable.
  Eigen::Matrix<double, Dim, 1> domain_lo =
      Eigen::Matrix<double, Dim, 1>::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Matrix<double, Dim, 1> domain_hi =
      Eigen::Matrix<double, Dim, 1>::Constant(std::numeric_limits<double>::infinity());
  // The region the scene's walls hold the fluid in (null: no walls, nothing checked). Checked
  // after every accepted step; a particle outside ends the run as unstable.
  std::shared_ptr<const Containment<Dim>> containment;

  [[nodiscard]] long particles() const { return mass.size(); }
};

}  // namespace molsph
