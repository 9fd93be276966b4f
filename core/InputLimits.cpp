#include "core/InputLimits.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/Error.h"

namespace softpath::core {

namespace {

std::string mib(std::uintmax_t bytes) {
  return bytes % kMiB == 0 ? std::to_string(bytes / kMiB) + " MiB"
                           : std::to_string(bytes) + " bytes";
}

// Opens without blocking (a FIFO with no writer would block open()) and checks the opened file.
int openChecked(const std::string& path, std::uintmax_t max_bytes, const std::string& what,
                std::uintmax_t& size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError(path + ": " + what + " not found");
    throw InputError(path + ": cannot open " + what + ": " + std::strerror(err));
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": " + what +
                     " is not a regular file (a directory, FIFO or device cannot be read as one)");
  }
  size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes) {
    ::close(fd);
    throw InputError(path + ": " + what + " is " + std::to_string(size) +
                     " bytes, more than the limit of " + mib(max_bytes));
  }
  return fd;
}

}  // namespace

void checkInputFile(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  std::uintmax_t size = 0;
  ::close(openChecked(path, max_bytes, what, size));
}

std::string readInputFile(const std::string& path, std::uintmax_t max_bytes,
                          const std::string& what) {
  std::uintmax_t size = 0;
  const int fd = openChecked(path, max_bytes, what, size);
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  std::size_t got = 0;
  // Reads no more than the size checked: a file that grows meanwhile is read as it was.
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw InputError(path + ": cannot read " + what + ": " + std::strerror(err));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(got);
  return text;
}

void checkJsonDepth(std::string_view text, int max_depth, const std::string& path) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw InputError(path + ": JSON nested deeper than the limit of " +
                         std::to_string(max_depth) + " levels (at byte " + std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace softpath::core
