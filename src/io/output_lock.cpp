#include "molsph/io/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {

OutputLock::OutputLock(const std::filesystem::path& folder) : path_(path_in(folder)) {
  // A few attempts: the file can be removed by its previous owner between our open and flock;
  // the lock is only ours if the file we locked is still the one at path_.
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0)
      throw InputError(fmt::format("cannot create the lock file '{}': {}", path_.string(), std::strerror(errno)));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      if (why != EWOULDBLOCK)
        throw InputError(fmt::format("cannot lock '{}': {}", path_.string(), std::strerror(why)));
      const std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
      throw InputError(fmt::format("output folder '{}' is in use by molsph process {} (lock file '{}'); wait for it "
                                   "or choose another --output",
                                   folder.string(), pid.substr(0, pid.find('\n')), path_.string()));
    }
    struct stat held {}, now {};
    if (::fstat(fd, &held) == 0 && ::stat(path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      const std::string pid = fmt::format("{}\n", ::getpid());
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
        const int why = errno;
        ::close(fd);
        throw InputError(fmt::format("cannot write the lock file '{}': {}", path_.string(), std::strerror(why)));
      }
      fd_ = fd;
      return;
    }
    ::close(fd);  // locked a file that its owner unlinked meanwhile: try the new one
  }
  throw InputError(fmt::format("cannot lock '{}': it keeps being replaced", path_.string()));
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding it: a waiting opener then sees another inode
  ::close(fd_);
}

}  // namespace molsph
