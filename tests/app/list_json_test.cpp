// `molsph list --json` (src/app/listing.hpp), the listing scripts read: it parses as JSON, it
// names everything the plain listing names, and each scene carries every key its --help shows.
#include <boost/test/unit_test.hpp>

#include <fmt/format.h>

#include <set>
#include <sstream>
#include <string>

#include "../driver/molsph_process.hpp"

using molsph_test::run_molsph;

namespace {

// Reads the JSON on stdin with Python's parser (json.load fails on anything invalid) and prints
// one line per name ("name NAME") and per scene key ("key SCENE KEY").
constexpr const char* kFlatten = R"(
import json, sys
d = json.load(sys.stdin)
for s in ("scenes", "formulations", "integrators"):
    for e in d[s]: print("name", e["name"])
for s in ("kernels", "neighbour_searches"):
    for n in d[s]: print("name", n)
for s in d["scenes"]:
    for k in s["keys"]: print("key", s["name"], k["key"])
)";

struct Flattened {
  int status;
  std::set<std::string> names;
  std::set<std::pair<std::string, std::string>> keys;  // (scene, key)
};

Flattened flatten_json_listing() {
  const std::string cmd = fmt::format("'{}' list --json | '{}' -c '{}'", MOLSPH_BINARY, MOLSPH_PYTHON, kFlatten);
  FILE* p = popen(cmd.c_str(), "r");
  BOOST_REQUIRE(p);
  std::string out;
  char buf[4096];
  while (const auto n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int rc = pclose(p);
  Flattened f{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, {}, {}};
  std::istringstream in(out);
  for (std::string what, a, b; in >> what >> a;) {
    if (what == "name") f.names.insert(a);
    else if (in >> b) f.keys.insert({a, b});
  }
  return f;
}

/// The first word of every indented line after the first line starting with `after` (all when
/// empty): the names of `molsph list`, the keys of `molsph run SCENE --help`.
std::set<std::string> indented_first_words(const std::string& text, const std::string& after) {
  std::set<std::string> words;
  std::istringstream in(text);
  bool on = after.empty();
  for (std::string line; std::getline(in, line);) {
    if (!on) {
      on = line.starts_with(after);
      continue;
    }
    if (!line.starts_with("  ")) continue;
    std::istringstream fields(line);
    std::string w;
    if (fields >> w) words.insert(w);
  }
  return words;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(list_json)

BOOST_AUTO_TEST_CASE(parses_and_names_everything_the_plain_listing_names) {
  const Flattened json = flatten_json_listing();
  BOOST_TEST_REQUIRE(json.status == 0, "molsph list --json is not valid JSON (or python failed)");
  const auto plain = run_molsph("list");
  BOOST_TEST_REQUIRE(plain.status == 0);
  const std::set<std::string> names = indented_first_words(plain.output, "");
  BOOST_TEST(names.size() > 20u);  // 3 scenes, 3 formulations, ~30 integrators, kernels, searches
  for (const auto& n : names) BOOST_TEST(json.names.count(n) == 1u, n << " missing from list --json");
}

BOOST_AUTO_TEST_CASE(each_scene_carries_the_keys_of_its_help) {
  const Flattened json = flatten_json_listing();
  BOOST_TEST_REQUIRE(json.status == 0);
  const std::string list = run_molsph("list").output;
  std::size_t checked = 0;
  for (const auto& scene : indented_first_words(list.substr(0, list.find("\n\n")), "scenes:")) {
    const auto help = run_molsph("run " + scene + " --help");
    BOOST_TEST_REQUIRE(help.status == 0, scene);
    const std::set<std::string> keys = indented_first_words(help.output, "keys for --set");
    BOOST_TEST(keys.size() > 5u, scene);
    for (const auto& k : keys) BOOST_TEST(json.keys.count({scene, k}) == 1u, scene << ": " << k << " missing");
    ++checked;
  }
  BOOST_TEST(checked >= 2u);
}

BOOST_AUTO_TEST_CASE(plain_list_refuses_an_unknown_option) {
  const auto r = run_molsph("list --yaml");
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.output.find("unknown option '--yaml' for list") != std::string::npos, r.output);
}

BOOST_AUTO_TEST_SUITE_END()
