#include "molsph/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {
namespace {

/// Is process `pid` alive (another run writing its temporaries)? EPERM: alive, not ours.
bool process_alive(long pid) {
  if (pid <= 0 || pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path tmp = path.string() + fmt::format(".tmp{}", ::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(errno)));
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                  std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;  // a full disk can show only here (deferred write)
  if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int why = !ok ? saved : errno;
    std::remove(tmp.c_str());
    throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(why)));
  }
}

void overwrite_file(const std::filesystem::path& path, std::string_view content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(errno)));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int why = errno;
      ::close(fd);
      throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(why)));
    }
    done += static_cast<std::size_t>(n);
  }
  const bool ok = ::fsync(fd) == 0;
  const int why = errno;
  if (::close(fd) != 0 || !ok)
    throw OutputError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(ok ? errno : why)));
}

int remove_stale_temporaries(const std::filesystem::path& folder) {
  int removed = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    const auto at = name.rfind(".tmp");
    if (at == std::string::npos || at == 0 || at + 4 == name.size()) continue;
    if (name.find_first_not_of("0123456789", at + 4) != std::string::npos) continue;
    // A live writer's temporary is its file in the making (a run of an older molsph without the
    // folder lock, or one writing elsewhere in a shared folder): never ours to remove.
    if (name.size() - at - 4 <= 9 && process_alive(std::stol(name.substr(at + 4)))) continue;
    if (e.is_regular_file(ec) && std::filesystem::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace molsph
