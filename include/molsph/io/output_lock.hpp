// DIR/molsph.lock: one run (or resume) at a time in an output folder. Two runs writing the same
// files would replace each other's results silently and remove each other's temporaries.
//
// The lock is an flock(2) on DIR/molsph.lock, which holds the PID of its owner as text. The
// kernel drops an flock when its process dies however it dies, so a lock file left by a killed
// run (a stale lock of a dead PID) is simply taken over; the owner removes the file when it
// ends. A folder whose lock is held by a live process is refused, naming that PID.
#pragma once

#include <filesystem>

namespace molsph {

class OutputLock {
 public:
  /// Takes the lock of `folder` (which must exist); throws InputError naming the PID of the
  /// live run that holds it, or the reason the lock file cannot be made.
  explicit OutputLock(const std::filesystem::path& folder);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  [[nodiscard]] static std::filesystem::path path_in(const std::filesystem::path& folder) {
    return folder / "molsph.lock";
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace molsph
