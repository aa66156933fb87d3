#include "molsph/io/config_file.hpp"

#include <toml++/toml.h>

#include <algorithm>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/io/input_file.hpp"

namespace molsph {
namespace {

/// A scalar TOML value as the text a flag or --set would take; InputError for anything else.
std::string scalar_text(const toml::node& node, const std::string& where) {
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* i = node.as_integer()) return fmt::format("{}", i->get());
  if (const auto* f = node.as_floating_point()) return fmt::format("{}", f->get());  // shortest round-trip
  if (const auto* b = node.as_boolean()) return b->get() ? "on" : "off";
  throw InputError(fmt::format("{}: expected a number, string or boolean", where));
}

}  // namespace

ConfigFile parse_config(std::string_view text, const std::string& source) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: {}", source, e.source().begin.line, e.source().begin.column,
                                 e.description()));
  }
  ConfigFile config;
  for (auto&& [key, node] : table) {
    const std::string k(key.str());
    if (k == "run") {
      const auto* run = node.as_table();
      if (!run) throw InputError(fmt::format("{}: 'run' must be a table ([run])", source));
      for (auto&& [rkey, rnode] : *run) {
        std::string flag(rkey.str());
        std::replace(flag.begin(), flag.end(), '_', '-');
        config.run_options.emplace_back(flag, scalar_text(rnode, fmt::format("{}: [run] {}", source, rkey.str())));
      }
    } else if (k == "probes") {
      const auto* probes = node.as_table();
      if (!probes) throw InputError(fmt::format("{}: 'probes' must be a table ([probes] NAME = [X, Y])", source));
      for (auto&& [name, pnode] : *probes) {
        const std::string where = fmt::format("{}: [probes] {}", source, name.str());
        const InputError not_a_point(fmt::format("{}: expected an array of numbers [X, Y] or [X, Y, Z]", where));
        std::string coords;
        if (const auto* list = pnode.as_array()) {
          for (auto&& c : *list) {
            if (!c.is_number()) throw not_a_point;
            coords += (coords.empty() ? "" : ",") + scalar_text(c, where);
          }
        } else if (const auto* s = pnode.as_string()) {
          coords = s->get();
        } else {
          throw not_a_point;
        }
        config.probes.emplace_back(std::string(name.str()), coords);
      }
    } else {
      config.assignments.push_back(k + "=" + scalar_text(node, fmt::format("{}: {}", source, k)));
    }
  }
  return config;
}

ConfigFile read_config_file(const std::filesystem::path& path) {
  return parse_config(read_input_file(path, kMaxConfigBytes, "config file"), path.string());
}

}  // namespace molsph
