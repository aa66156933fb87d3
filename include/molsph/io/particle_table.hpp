// final.csv: the particles as a table, one row per particle in the scene's numbering (row `id`
// is the particle the scene made as number id, whatever the internal order), with columns
//   id, x, y[, z], vx, vy[, vz], rho, p, m
// every number with 17 significant digits, so that the table holds the state bit for bit.
#pragma once

#include <string>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/physics/sph_model.hpp"

namespace molsph {

/// ids[k] is the scene's number of internal particle k (a permutation of 0 .. n-1).
template <int Dim>
std::string particle_table_csv(const ConstStateView<Dim>& y, const SphModel<Dim>& model, const std::vector<long>& ids);

}  // namespace molsph
