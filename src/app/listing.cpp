#include "listing.hpp"

#include <fmt/format.h>

#include "molsph/core/parameter_set.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/driver/run_parameters.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/io/json_writer.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {
namespace {

// The formulation whose keys a scene's listing includes: --formulation's default
// (RunOptions, driver/run.hpp), as `molsph run SCENE --help` without --formulation shows them.
const std::string kDefaultFormulation = RunOptions{}.formulation;

const char* kind_name(ParameterSet::Kind k) {
  switch (k) {
    case ParameterSet::Kind::real: return "real";
    case ParameterSet::Kind::integer: return "integer";
    case ParameterSet::Kind::choice: return "choice";
  }
  return "";
}

/// One declared key: its kind, default and the values it accepts, as ParameterSet enforces them.
JsonObject key_json(const ParameterSet::Parameter& p, const std::string& origin) {
  JsonObject j;
  j.add("key", p.key).add("kind", kind_name(p.kind));
  if (p.kind == ParameterSet::Kind::choice) {
    j.add("default", p.default_value);
    JsonArray choices;
    for (const auto& c : p.choices) choices.push(c);
    j.add_array("choices", choices);
  } else if (p.kind == ParameterSet::Kind::integer) {
    j.add("default", parse_integer(p.default_value, p.key))
        .add("min", static_cast<long>(p.min))
        .add("max", static_cast<long>(p.max));
  } else {
    j.add_shortest("default", parse_real(p.default_value, p.key)).add_shortest("min", p.min).add_shortest("max", p.max);
    j.add("min_inclusive", p.bounds == ParameterSet::Bounds::closed)
        .add("max_inclusive", p.bounds != ParameterSet::Bounds::open);
  }
  if (!origin.empty()) j.add("origin", origin);
  j.add("description", p.description);
  return j;
}

/// Keys [from, to) of `p`, each marked with where it was declared (empty: not marked).
void push_keys(JsonArray& out, const ParameterSet& p, std::size_t from, std::size_t to, const std::string& origin) {
  for (std::size_t k = from; k < to; ++k) out.push(key_json(p.all()[k], origin));
}

/// A scene's keys as a run resolves them (driver/run_parameters.hpp): the formulation's, the
/// scene's (which may change the formulation's defaults), then the keys every scene has.
JsonArray scene_keys(const Scene& scene) {
  const ParameterSet p = run_parameters(scene, kDefaultFormulation, {});
  const std::size_t formulation_end = formulation_defaults(kDefaultFormulation).all().size();
  ParameterSet own;
  scene.declare_parameters(own);
  const std::size_t scene_end = formulation_end + own.all().size();
  JsonArray keys;
  push_keys(keys, p, 0, formulation_end, "formulation");
  push_keys(keys, p, formulation_end, scene_end, "scene");
  push_keys(keys, p, scene_end, p.all().size(), "every scene");
  return keys;
}

JsonArray names_json(const std::vector<std::string>& names) {
  JsonArray a;
  for (const auto& n : names) a.push(n);
  return a;
}

}  // namespace

std::string list_text() {
  std::string out = "scenes:\n";
  for (const auto& s : scenes()) out += fmt::format("  {:<20} {}\n", s->name(), s->description());
  out += "\nformulations:\n";
  for (const auto& f : formulations()) out += fmt::format("  {:<20} {:<10} {}\n", f.name, f.equations, f.description);
  out += "\nintegrators:                order  embedded  steps           evaluations/step  description\n";
  for (const auto& i : integrators())
    out += fmt::format("  {:<24} {:>5}  {:>8}  {:<14}  {:<16}  {}\n", i.name, i.order,
                       i.embedded_order ? fmt::format("{}", i.embedded_order) : std::string("-"),
                       i.fixed_step && i.adaptive ? "fixed/adaptive" : i.adaptive ? "adaptive" : "fixed",
                       i.evaluations, i.description);
  out += "\nkernels:\n";
  for (const auto& k : kernel_names()) out += fmt::format("  {}\n", k);
  out += "\nneighbour searches:\n";
  for (const auto& n : neighbour_search_names()) out += fmt::format("  {}\n", n);
  return out;
}

std::string list_json() {
  JsonArray scene_list;
  for (const auto& s : scenes()) {
    JsonObject j;
    j.add("name", s->name()).add("description", s->description()).add_shortest("default_t_end", s->default_t_end());
    j.add("formulation", kDefaultFormulation).add_array("keys", scene_keys(*s));
    scene_list.push(j);
  }
  JsonArray formulation_list;
  for (const auto& f : formulations()) {
    ParameterSet p;
    declare_formulation_parameters(f.name, p);
    JsonArray keys;
    push_keys(keys, p, 0, p.all().size(), "");
    JsonObject j;
    j.add("name", f.name).add("equations", f.equations).add("description", f.description).add_array("keys", keys);
    formulation_list.push(j);
  }
  JsonArray integrator_list;
  for (const auto& i : integrators()) {
    JsonObject j;
    j.add("name", i.name).add("family", i.family).add("order", i.order);
    if (i.embedded_order) j.add("embedded_order", i.embedded_order);
    else j.add_null("embedded_order");
    j.add("evaluations", i.evaluations).add("fixed_step", i.fixed_step).add("adaptive", i.adaptive);
    j.add("description", i.description);
    integrator_list.push(j);
  }
  const RunOptions defaults;
  JsonObject default_choices;
  default_choices.add("formulation", defaults.formulation)
      .add("integrator", defaults.integrator)
      .add("kernel", defaults.kernel)
      .add("neighbour_search", defaults.neighbour_search);
  JsonObject out;
  out.add("molsph_version", MOLSPH_VERSION)
      .add_object("defaults", default_choices)
      .add_array("scenes", scene_list)
      .add_array("formulations", formulation_list)
      .add_array("integrators", integrator_list)
      .add_array("kernels", names_json(kernel_names()))
      .add_array("neighbour_searches", names_json(neighbour_search_names()));
  return out.str() + "\n";
}

}  // namespace molsph
