#include "molsph/driver/run_command_line.hpp"

#include <algorithm>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"
#include "molsph/diagnostics/pressure_probe.hpp"
#include "molsph/driver/run_option_table.hpp"
#include "molsph/io/config_file.hpp"

namespace molsph {
namespace {

using Kind = RunOption::Kind;
using Step = RunOption::Step;

struct Arguments {
  std::vector<GivenOption> given;
  std::vector<std::string> positional;
  std::optional<std::string> config;
  bool help = false;
};

bool is_help(const std::string& a) { return a == "--help" || a == "-h"; }

/// The flags of `args` from `first` on that `use` allows; `unknown` completes the message of
/// one it does not ("unknown option '--x'" + unknown).
Arguments parse_flags(const std::vector<std::string>& args, std::size_t first, unsigned use,
                      const std::string& unknown) {
  Arguments out;
  for (std::size_t k = first; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (is_help(a)) {
      out.help = true;
      continue;
    }
    if (!a.starts_with("-")) {
      out.positional.push_back(a);
      continue;
    }
    const RunOption* o = a.starts_with("--") ? find_run_option(a.substr(2)) : nullptr;
    if (!o || a.substr(2) != o->name || !(o->use & use) || (o->use & kPositional))
      throw InputError(fmt::format("unknown option '{}'{}", a, unknown));
    if (o->kind == Kind::flag) {
      out.given.push_back({o, "on"});
      continue;
    }
    if (k + 1 >= args.size()) throw InputError(fmt::format("{} needs a value", a));
    if (o->kind == Kind::config) out.config = args[++k];
    else out.given.push_back({o, args[++k]});
  }
  return out;
}

bool sets_step_mode(const GivenOption& g) {
  return g.option->step == Step::fixed || g.option->step == Step::cfl || g.option->step == Step::adaptive;
}

/// A --config file's options and --set assignments, as given options, checked against the table.
std::vector<GivenOption> config_options(const std::string& path) {
  const ConfigFile file = read_config_file(path);
  std::vector<GivenOption> out;
  for (const auto& [key, value] : file.run_options) {
    const RunOption* o = find_run_option(key);
    if (!o || !(o->use & kInConfigFile)) {
      std::vector<std::string> valid;
      for (const auto& option : run_option_table())
        if (option.use & kInConfigFile) valid.push_back(toml_key(option));
      std::string spelt = key;
      std::replace(spelt.begin(), spelt.end(), '-', '_');
      throw InputError(fmt::format("{}: unknown [run] key '{}' (valid: {})", path, spelt, fmt::join(valid, ", ")));
    }
    out.push_back({o, value});
  }
  const RunOption& set = run_option_of_kind(Kind::assignment);
  for (const auto& a : file.assignments) out.push_back({&set, a});
  const RunOption& probe = run_option_of_kind(Kind::probes);
  for (const auto& [name, coords] : file.probes) {
    check_probe_name(name, fmt::format("{}: [probes]", path));  // before it is joined into NAME=X,Y
    if (coords.find(';') != std::string::npos)
      throw InputError(fmt::format("{}: [probes] {}: one point a name, as \"X,Y\" or [X, Y]", path, name));
    out.push_back({&probe, name + "=" + coords});
  }
  return out;
}

const RunOption& scene_option() {
  for (const auto& o : run_option_table())
    if (o.use & kPositional) return o;
  throw std::logic_error("run option table: no positional option");
}

}  // namespace

RunCommand parse_run_command(const std::vector<std::string>& args) {
  const std::string config_flag = fmt::format("--{}", run_option_of_kind(Kind::config).name);
  const bool has_config = std::find(args.begin(), args.end(), config_flag) != args.end();
  const bool scene_given = args.size() >= 2 && !args[1].starts_with("-");
  RunCommand out;
  if (!scene_given && !has_config) {
    if (args.size() >= 2 && is_help(args[1])) {
      out.help = true;
      return out;
    }
    throw InputError("run needs a scene name (see 'molsph list')");
  }
  const Arguments cli = parse_flags(args, scene_given ? 2 : 1, kOnCommandLine, " (see 'molsph run --help')");
  if (!cli.positional.empty())
    throw InputError(fmt::format("unknown option '{}' (see 'molsph run --help')", cli.positional.front()));
  std::vector<GivenOption> given;
  if (cli.config) {
    const bool cli_sets_mode = std::any_of(cli.given.begin(), cli.given.end(), sets_step_mode);
    for (const GivenOption& g : config_options(*cli.config))
      if (!(cli_sets_mode && g.option->step != Step::none)) given.push_back(g);
  }
  if (scene_given) given.push_back({&scene_option(), args[1]});
  given.insert(given.end(), cli.given.begin(), cli.given.end());
  out.options = apply_options(given);
  out.help = cli.help;
  if (out.options.scene.empty() && !out.help)
    throw InputError(fmt::format("run needs a scene name (on the command line or as [run] {} in the config file)",
                                 toml_key(scene_option())));
  return out;
}

RunCommand parse_resume_command(const std::vector<std::string>& args) {
  const std::string usage = fmt::format("molsph resume DIR {}", resume_synopsis());
  const Arguments a = parse_flags(args, 1, kOnResume, fmt::format(" for resume (usage: {})", usage));
  RunCommand out;
  out.help = a.help;
  if (out.help) return out;
  if (a.positional.size() > 1)
    throw InputError(fmt::format("unknown option '{}' for resume (usage: {})", a.positional[1], usage));
  if (a.positional.empty()) throw InputError("resume needs the run's output folder: molsph resume DIR");
  out.options = apply_options(a.given);
  out.options.output = a.positional.front();
  return out;
}

}  // namespace molsph
