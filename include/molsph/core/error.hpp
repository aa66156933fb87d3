// Error types shared by the whole code. Each carries enough context for a one-line message.
#pragma once

#include <stdexcept>
#include <string>

namespace molsph {

/// Bad user input (flag, key, value, file): the CLI prints the message and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output file could not be written (disk full, folder removed, I/O error) after the run
/// began writing: the driver ends the run with `status: error` naming the file (exit 1), unlike
/// the unwritable folder found before anything is written, which is refused as input (exit 2).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The simulation cannot continue (non-finite state, step collapse, particle out of the domain).
/// The driver ends the run with `status: unstable`, keeping every output written so far.
class UnstableError : public std::runtime_error {
 public:
  UnstableError(const std::string& what, long particle = -1)
      : std::runtime_error(what), particle_(particle) {}
  [[nodiscard]] long particle() const { return particle_; }

 private:
  long particle_;
};

}  // namespace molsph
