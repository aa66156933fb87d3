// Helpers of the driver suites that run the molsph binary as a user does: run it and collect
// its exit status and output, start it in the background, read and compare files.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace molsph_test {

struct ProcessResult {
  int status;          // exit status, or -1 if the process did not exit normally
  std::string output;  // stdout and stderr
};

/// Runs a shell command line, waits for it; its stdout and stderr together.
inline ProcessResult run_shell(const std::string& command) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buf{};
  while (const auto n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

/// Runs `molsph ARGS` through the shell, waits for it.
inline ProcessResult run_molsph(const std::string& args) { return run_shell(std::string(MOLSPH_BINARY) + " " + args); }

/// Starts `molsph ARGS...` in the background with stdout and stderr discarded; returns its pid.
inline pid_t spawn_molsph(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv = {const_cast<char*>(MOLSPH_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (FILE* null = std::fopen("/dev/null", "w")) {
      dup2(fileno(null), 1);
      dup2(fileno(null), 2);
    }
    execv(MOLSPH_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

inline void write_file(const std::filesystem::path& p, const std::string& content) {
  std::ofstream(p, std::ios::binary) << content;
}

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("molsph_test_" + name);
  std::filesystem::remove_all(d);
  return d;
}

/// The rows of a CSV text (no quoting: molsph's CSV files have none), split at commas.
inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f);
    rows.push_back(row);
  }
  return rows;
}

/// The value text of `"key": value` in a summary.json (as written, 17 significant digits).
inline std::string json_value(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return "<missing " + key + ">";
  const auto start = at + key.size() + 4;
  return json.substr(start, json.find_first_of(",\n", start) - start);
}

}  // namespace molsph_test
