// `molsph list` and `molsph list --json`: what a run can be made of, generated from the registries
// of scenes, formulations, integrators, kernels and neighbour searches (no name is typed here).
#pragma once

#include <string>

namespace molsph {

/// The plain listing, for people: one name a line with its description, by registry.
std::string list_text();

/// The same as one JSON object (for scripts: experiments/lib/molsphexp.py reads it): every
/// scene with its --set keys as `molsph run SCENE --help` shows them, every formulation with
/// its keys, every integrator with what its registry entry knows, kernels and searches.
std::string list_json();

}  // namespace molsph
