#include "molsph/driver/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <exception>

#include <fmt/format.h>

namespace molsph {

ProgressLine::ProgressLine(double t_end, bool quiet) : t_end_(t_end), enabled_(!quiet && ::isatty(STDERR_FILENO) == 1) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(double t, const IntegratorStats& s) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 2.0 || std::chrono::duration<double>(now - last_).count() < 0.25) return;
  last_ = now;
  const double fraction = t / t_end_;
  const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  // A terminal that has gone (SIGHUP, then EIO) must not end the run: the line is only a view.
  try {
    fmt::print(stderr, "\r  t = {:.4e} s ({:5.1f} %)  steps {}  dt {:.3e}  rejected {}  ETA {:.0f} s   ", t,
               100.0 * fraction, s.steps, s.last_dt, s.rejected_steps, eta);
    std::fflush(stderr);
    shown_ = true;
  } catch (const std::exception&) {
    enabled_ = false;
  }
}

void ProgressLine::finish() {
  if (shown_) std::fputs("\n", stderr);  // no exception here: also called by the destructor
  shown_ = false;
}

}  // namespace molsph
