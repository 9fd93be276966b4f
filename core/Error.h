#pragma once
// Bad input of any kind (config, mesh, parameters). The message names the file and the key or
// line, so that the user can act on it; the CLI turns it into exit code 2.
#include <stdexcept>
#include <string>

namespace softpath::core {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Output that could not be written (a full disk, a file size limit, permissions lost): the message
// names the path and the system's reason. The CLI turns it into exit code 1, as for a failed run.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A command stopped by SIGINT, SIGTERM or SIGHUP before it had anything to write (a sweep
// checking its runs): the CLI turns it into exit code 1, as for an interrupted run.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softpath::core
