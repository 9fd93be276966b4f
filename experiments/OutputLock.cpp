#include "experiments/OutputLock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/Error.h"

namespace softpath::experiments {

RunLock::RunLock(const std::string& dir) {
  const std::string path = dir + "/.softpath.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw core::InputError("output directory " + dir + ": cannot create " + path + ": " +
                           std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char pid[32] = {0};
    const ssize_t n = pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw core::InputError("output directory " + dir + ": cannot lock " + path + ": " +
                             std::strerror(err));
    std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string("?");
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
    throw core::InputError("output directory " + dir + ": another softpath run (pid " + holder +
                           ") is writing into this directory (it holds " + path +
                           "); wait for it to end or choose another one with --out");
  }
  // The holder's pid, for the message above; the file stays (removing a lock file races).
  const std::string me = std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) == 0 && pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // The pid is only for the message: a lock without it still holds.
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);
}

DirLock::DirLock(const std::string& dir, bool exclusive) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) return;
  while (flock(fd_, exclusive ? LOCK_EX : LOCK_SH) != 0 && errno == EINTR) {}
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace softpath::experiments
