// Memory layout for locality: the fluid particles are renumbered once, at set-up, along a
// space-filling curve (or the cell grid), so that particles close in space are close in memory
// and the gather loops over neighbour lists stay in cache.
//
//   particle_order = input     the scene's own numbering (rings of the drop, columns of the dam break)
//                    cells     row-major order of cells of side 2h (the cell list's own order)
//                    morton    Z-order curve over cells of side h
//                    hilbert   Hilbert curve over cells of side h
//                    shuffled  a fixed-seed random permutation (the worst case, for benchmarks)
//
// At set-up the initial state is permuted (x, v, rho and the masses together), before the system
// and the integrator exist. Particles keep their identity:
// `id` (the index in the scene's numbering) is what final.csv, the VTK files and failure
// messages report. The physics is the same; only the order of the sums over neighbours changes,
// so results agree with the input order to round-off, not bit for bit (tests/scene/
// particle_order_test.cpp).
//
// During a run (`resort_every = K`, issue 13 item 2) the driver re-numbers the fluid along
// `resort_order` at the first output after every K neighbour-list builds, as an in-memory
// checkpoint and resume with a permutation (driver/run.cpp): the state, the integrator's carried
// vectors (IntegratorState) and the masses are permuted together, the system is composed afresh
// for the new order and the integrator resumes. The one-step methods and the SUNDIALS tables at a
// fixed or CFL step continue exactly (only the order of the sums changes); an adaptive SUNDIALS
// stepper restarts from its last step size, as after `molsph resume`.
#pragma once

#include <string>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/core/state_layout.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {

enum class ParticleOrder { input, cells, morton, hilbert, shuffled };

/// The choice of key `particle_order`; throws InputError for an unknown name.
ParticleOrder parse_particle_order(const std::string& name);

/// Declares the keys `particle_order` (input|cells|morton|hilbert|shuffled), `resort_every`
/// (K >= 0) and `resort_order` (cells|morton|hilbert).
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

/// Permutes one state array in place: new particle k is old particle perm[k] (v, x, rho blocks).
template <int Dim>
void permute_state(const StateLayout<Dim>& layout, const std::vector<long>& perm, double* y);

/// Permutes an array of `per_particle` consecutive values a particle (Dim for a velocity block).
void permute_values(const std::vector<long>& perm, int per_particle, double* data);

/// The same permutation of the model's masses.
template <int Dim>
void permute_masses(SphModel<Dim>& model, const std::vector<long>& perm);

/// ids after a permutation: out[k] = ids[perm[k]].
std::vector<long> permuted_ids(const std::vector<long>& ids, const std::vector<long>& perm);

/// The permutation that takes particles numbered by ids `from` to the numbering `to`:
/// from[perm[k]] == to[k]. Throws InputError when `to` is not a permutation of `from`.
std::vector<long> permutation_between(const std::vector<long>& from, const std::vector<long>& to);

/// Applies the order named by the key `particle_order` of `p` to `s`, on cells of side h, and
/// returns the ids: ids[k] = index in the scene's numbering of particle k (identity for `input`).
template <int Dim>
std::vector<long> order_particles(SceneSetup<Dim>& s, const ParameterSet& p);

}  // namespace molsph
