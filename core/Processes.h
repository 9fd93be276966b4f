#pragma once
// The POSIX calls that every layer starting child processes or writing descriptors repeats: the
// whole-buffer write, the wait that survives signals, and a signal's name.
#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <string>

namespace softpath::core {

// Writes all `size` bytes to `fd`, retrying short writes and EINTR. Returns 0, or the errno of
// the write that failed (0 bytes written counts as EIO).
int writeAll(int fd, const char* data, std::size_t size);

// Waits for pid to end (retrying when a signal interrupts the wait); returns its wait status.
// With `stop`, the child gets SIGTERM (once) as soon as *stop is set, and is waited for.
int waitForProcess(pid_t pid, const std::atomic<bool>* stop = nullptr);

// "SIGSEGV (segmentation fault)", or "signal N".
std::string describeSignal(int signal);

}  // namespace softpath::core
