// SIGINT / SIGTERM / SIGHUP end a run cleanly (SIGHUP: a closed terminal must not lose a run):
// the handler only records the signal; the driver installs it before it creates the output
// folder and checks it after every accepted step and at every output, stops there with a valid
// state, writes every output with `status: interrupted` and DIR/checkpoint (with or without
// --checkpoint-every), so that `molsph resume DIR` continues the run, and exits with 128 + the
// signal number.
#pragma once

namespace molsph {

/// Installs the handlers for the lifetime of the object and restores the previous ones after.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /// The signal received so far, or 0.
  [[nodiscard]] static int received();
};

/// Thrown from the step observer when a signal has arrived.
struct Interrupted {
  int signal;
};

}  // namespace molsph
