// Neighbour searches by name (--neighbours NAME). The table below is the one list: each search's
// name is its own name(), and `molsph list`, --help and the error message are generated from it.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"
#include "molsph/neighbour/brute_force.hpp"
#include "molsph/neighbour/cell_list.hpp"
#include "molsph/neighbour/nanoflann_search.hpp"

namespace molsph {

template <int Dim>
using NeighbourSearchFactory = std::unique_ptr<NeighbourSearch<Dim>> (*)();

/// Every search --neighbours accepts; the first is the default.
template <int Dim>
inline constexpr std::array<NeighbourSearchFactory<Dim>, 3> kNeighbourSearches = {
    []() -> std::unique_ptr<NeighbourSearch<Dim>> { return std::make_unique<CellListSearch<Dim>>(); },
    []() -> std::unique_ptr<NeighbourSearch<Dim>> { return std::make_unique<NanoflannSearch<Dim>>(); },
    []() -> std::unique_ptr<NeighbourSearch<Dim>> { return std::make_unique<BruteForceSearch<Dim>>(); },
};

inline const std::vector<std::string>& neighbour_search_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto make : kNeighbourSearches<2>) out.emplace_back(make()->name());
    return out;
  }();
  return names;
}

template <int Dim>
std::unique_ptr<NeighbourSearch<Dim>> make_neighbour_search(const std::string& name) {
  for (const auto make : kNeighbourSearches<Dim>)
    if (auto search = make(); name == search->name()) return search;
  throw InputError(
      fmt::format("unknown neighbour search '{}' (choose one of: {})", name, fmt::join(neighbour_search_names(), ", ")));
}

}  // namespace molsph
