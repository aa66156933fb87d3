// Memory layout for locality: the fluid particles are renumbered once, at set-up, along a
// space-filling curve (or the cell grid), so that particles close in space are close in memory
// and the gather loops over neighbour lists stay in cache.
//
//   particle_order = input     the scene's own numbering (rings of the drop, columns of the dam break)
//                    cells     row-major order of cells of side 2h (the cell list's own order)
//                    morton    Z-order curve over cells of side h
//                    hilbert   Hilbert curve over cells of side h
//
// Only the initial state is permuted (x, v, rho and the masses together), before the system and
// the integrator exist, so no integrator history is involved. Particles keep their identity:
// `id` (the index in the scene's numbering) is what final.csv, the VTK files and failure
// messages report. The physics is the same; only the order of the sums over neighbours changes,
// so results agree with the input order to round-off, not bit for bit (tests/scene/
// particle_order_test.cpp). Renumbering during a run would also have to permute every
// integrator's stored vectors (modified Euler's previous derivative, the Runge-Kutta stages,
// CVODE's Nordsieck history - or reinitialise the adaptive SUNDIALS integrators, which loses
// their step-size history); molsph does not do it (paper/performance.md measures why not yet).
#pragma once

#include <string>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {

enum class ParticleOrder { input, cells, morton, hilbert };

/// The choice of key `particle_order`; throws InputError for an unknown name.
ParticleOrder parse_particle_order(const std::string& name);

/// Declares the key `particle_order` (choice input|cells|morton|hilbert).
void declare_particle_order(ParameterSet& p);

/// The permutation that orders the points x along `order`, on a grid of cells of side `cell`
/// (`hilbert`, `morton`) or 2 `cell` (`cells`): slot k of the new numbering holds old point
/// perm[k]. Ties (points in one cell) keep their input order, so the result is deterministic.
/// In 2-D and 3-D (Morton and Hilbert keys of 64 bits: 32 bits of cell coordinate an axis in
/// 2-D, 21 in 3-D).
template <int Dim>
std::vector<long> locality_permutation(const Points<Dim>& x, double cell, ParticleOrder order);

/// Renumbers the fluid particles of `s`: new particle k is old particle perm[k] (x, v, rho and
/// the model's masses together; the model is shared with the diagnostics, which therefore see
/// the new order). perm must be a permutation of 0 .. n-1.
template <int Dim>
void permute_particles(SceneSetup<Dim>& s, const std::vector<long>& perm);

/// Applies the order named by the key `particle_order` of `p` to `s`, on cells of side h, and
/// returns the ids: ids[k] = index in the scene's numbering of particle k (identity for `input`).
template <int Dim>
std::vector<long> order_particles(SceneSetup<Dim>& s, const ParameterSet& p);

}  // namespace molsph
