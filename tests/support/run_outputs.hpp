// Reading a run's output files in the in-process suites (those that call run_simulation): the
// whole text of a file, a number of summary.json, series.csv as numbers.
#pragma once

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace molsph_test {

inline std::string read(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The number after "key": in a flat JSON text.
inline double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "summary.json lacks " << key);
  return std::stod(json.substr(at + key.size() + 3));
}

/// series.csv as rows of numbers; its column names go to `header`.
inline std::vector<std::vector<double>> read_series(const std::filesystem::path& path,
                                                    std::vector<std::string>& header) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  header.clear();
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace molsph_test
