#pragma once
// An output directory belongs to one run at a time (docs/failure-modes.md#output-directories).
// The run holds an exclusive flock on DIR/.softpath.lock from its start to its end: a second run
// into the same DIR is refused (exit 2) instead of mixing its files with the first one's. The
// files themselves are written into DIR/.softpath-staging and moved into DIR when the run ends,
// under an exclusive flock on DIR itself; readers (softpath view) take it shared, so they see
// the previous run's files or the new run's, never a mix.
#include <string>

namespace softpath::experiments {

class RunLock {
 public:
  // Throws core::InputError when another process holds the lock or DIR cannot hold the file.
  explicit RunLock(const std::string& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

class DirLock {
 public:
  // Blocks until the lock is granted (a commit takes milliseconds). No lock when DIR cannot be
  // opened.
  DirLock(const std::string& dir, bool exclusive);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace softpath::experiments
