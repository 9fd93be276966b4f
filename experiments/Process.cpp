#include "experiments/Process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

extern char** environ;

namespace softpath::experiments {

pid_t spawnProcess(const SpawnSpec& spec, int* error) {
  std::vector<std::string> args = spec.argv;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = spec.environment;
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (spec.stdin_null)
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (!spec.output_file.empty()) {
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, spec.output_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  } else if (spec.output_fd >= 0) {
    posix_spawn_file_actions_adddup2(&fa, spec.output_fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&fa, spec.output_fd, STDERR_FILENO);
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  if (spec.block_stop_signals) {
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigaddset(&stop, SIGHUP);
    posix_spawnattr_setsigmask(&attr, &stop);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  }
  pid_t pid = -1;
  char** child_env = spec.environment.empty() ? environ : envp.data();
  const int rc = spec.search_path ? posix_spawnp(&pid, argv[0], &fa, &attr, argv.data(), child_env)
                                  : posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), child_env);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  if (error) *error = rc;
  return rc == 0 ? pid : -1;
}

}  // namespace softpath::experiments
