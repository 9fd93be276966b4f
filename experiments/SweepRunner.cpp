// `softpath sweep`, the runner: each run in a process of its own (experiments/Process.h), at most
// --jobs at once, with a `done` marker per run so that a rerun skips what is complete.
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "core/Error.h"
#include "core/Files.h"
#include "core/Stopwatch.h"
#include "experiments/Process.h"
#include "experiments/SelfExecutable.h"
#include "experiments/Sweep.h"
#include "experiments/SweepInternal.h"

namespace softpath::experiments {

std::optional<sweep_detail::Json> sweep_detail::readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return Json::parse(in);
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

std::optional<sweep_detail::DoneMarker> sweep_detail::readDone(const std::filesystem::path& dir) {
  const auto j = readJson(dir / "done");
  if (!j || !j->is_object() || !j->contains("exit_code") || !(*j)["exit_code"].is_number_integer())
    return std::nullopt;
  DoneMarker d;
  d.exit_code = (*j)["exit_code"].get<int>();
  if (j->contains("wall_s") && (*j)["wall_s"].is_number()) d.wall_s = (*j)["wall_s"].get<double>();
  return d;
}

namespace {

namespace fs = std::filesystem;
using core::InputError;
using namespace sweep_detail;

Json runMetadata(const SweepPlan& plan, const SweepRun& run) {
  Json j;
  j["sweep"] = plan.name;
  j["run_id"] = run.id;
  j["base"] = run.base;
  j["parameters"] = Json::array();
  for (const auto& [k, v] : run.parameters) j["parameters"].push_back({k, v});
  j["overrides"] = run.overrides;
  return j;
}

bool isComplete(const SweepPlan& plan, const SweepRun& run, const fs::path& dir) {
  const auto done = readDone(dir);
  if (!done || (done->exit_code != 0 && done->exit_code != 1)) return false;
  const auto result = readJson(dir / "result.json");
  if (!result || !result->is_object() || !result->contains("success")) return false;
  // Same run id but other fixed overrides (the `set` block was edited): the old result is stale.
  const auto meta = readJson(dir / "sweep_run.json");
  if (!meta) return false;
  const Json want = runMetadata(plan, run);
  return (*meta)["base"] == want["base"] && (*meta)["overrides"] == want["overrides"];
}

std::string lastLogLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// ------------------------------------------------------------------------------------ processes
struct Running {
  std::size_t run = 0;
  std::chrono::steady_clock::time_point start;
};

pid_t spawnRun(const std::string& exe, const SweepPlan& plan, const SweepRun& run,
               const fs::path& dir) {
  fs::remove_all(dir);  // a stale, incomplete attempt: start clean
  fs::create_directories(dir);
  core::writeFileAtomically((dir / "sweep_run.json").string(),
                            runMetadata(plan, run).dump(2) + "\n");
  std::vector<std::string> args = {exe, "run", run.base_path, "--out", dir.string(), "--quiet"};
  for (const auto& o : run.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  SpawnSpec spec;
  spec.argv = std::move(args);
  const std::string log = (dir / "run.log").string();
  spec.output_file = log;
  // A SIGTERM from an interrupted sweep that comes while the run is still starting stays pending
  // and ends the run with its output (SpawnSpec::block_stop_signals).
  spec.block_stop_signals = true;
  int rc = 0;
  const pid_t pid = spawnProcess(spec, &rc);
  if (rc != 0) {
    std::ofstream(log, std::ios::app)
        << "cannot start " << exe << ": " << std::strerror(rc) << "\n";
    return -1;
  }
  return pid;
}

}  // namespace

SweepRunState sweepRunState(const SweepPlan& plan, const SweepRun& run,
                            const std::string& out_dir) {
  const fs::path dir = fs::path(out_dir) / "runs" / run.id;
  SweepRunState s;
  std::error_code ec;
  s.started = fs::is_regular_file(dir / "sweep_run.json", ec);
  if (const auto done = readDone(dir)) s.exit_code = done->exit_code;
  s.complete = isComplete(plan, run, dir);
  s.log_tail = lastLogLine(dir / "run.log");
  return s;
}

// ------------------------------------------------------------------------------------ running
namespace {

// The runs of this shard that are not complete yet; counts the complete ones in `sum`.
std::vector<std::size_t> runsToDo(const SweepPlan& plan, const SweepOptions& options,
                                  const fs::path& runs_dir, SweepSummary& sum) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.shard.count)) !=
        options.shard.index - 1)
      continue;
    ++sum.total;
    const fs::path dir = runs_dir / plan.runs[i].id;
    if (isComplete(plan, plan.runs[i], dir)) {
      ++sum.skipped;
      (readDone(dir)->exit_code == 0 ? sum.succeeded : sum.failed)++;
    } else {
      todo.push_back(i);
    }
  }
  return todo;
}

// A finished run's exit code and how it ended, from waitpid's status.
std::pair<int, std::string> exitOf(int status) {
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    return {code, "exit code " + std::to_string(code)};
  }
  const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  // 128 + signal: the shell's convention.
  return {128 + sig,
          std::string("killed by signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")"};
}

// The run's one line.
std::string sweepLine(const SweepPlan& plan, const SweepOptions& options, const SweepSummary& sum,
                      bool stopping, int incomplete, const fs::path& out) {
  std::ostringstream line;
  line << "sweep " << plan.name << ": " << sum.total << " runs";
  if (options.shard.count > 1)
    line << " in shard " << options.shard.index << "/" << options.shard.count << " of "
         << plan.runs.size();
  line << ", " << sum.executed << " executed, " << sum.skipped << " skipped as complete";
  if (stopping) line << ", " << incomplete << " left by the interrupt";
  line << ": " << sum.succeeded << " reached the goal, " << sum.failed << " failed honestly, "
       << sum.errors << " errors";
  line << " -> " << (out / "results.csv").string() << " (" << sum.rows << " rows)";
  return line.str();
}

// Runs the plan's `todo` runs, options.jobs at a time, and counts them in `sum`.
class SweepLoop {
 public:
  SweepLoop(const SweepPlan& plan, const SweepOptions& options, std::string exe, fs::path runs_dir,
            SweepSummary& sum)
      : plan_(plan),
        options_(options),
        exe_(std::move(exe)),
        runs_dir_(std::move(runs_dir)),
        sum_(sum) {}

  void run(const std::vector<std::size_t>& todo) {
    std::size_t next = 0;
    progress(0);
    while (true) {
      if (interrupted() && !stopping_) {
        stopping_ = true;
        for (const auto& [pid, r] : running_)
          kill(pid, SIGTERM);  // ends the run cleanly, with what it has
      }
      while (!stopping_ && running_.size() < static_cast<std::size_t>(options_.jobs) &&
             next < todo.size())
        start(todo[next++]);
      if (running_.empty()) break;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;  // a signal: the loop head sees the interrupt
        break;                         // no children left (ECHILD)
      }
      finish(pid, status);
    }
    incomplete_ += static_cast<int>(todo.size() - next);
    if (options_.progress) std::printf("\r\033[K");
  }

  bool stopping() const { return stopping_; }
  int incomplete() const { return incomplete_; }

 private:
  bool interrupted() const { return options_.interrupt && options_.interrupt->load(); }

  void progress(int running) const {
    if (!options_.progress) return;
    std::printf("\r\033[K%s: %d/%d runs done, %d running, %d failed honestly, %d errors",
                plan_.name.c_str(), sum_.executed + sum_.skipped, sum_.total, running, sum_.failed,
                sum_.errors);
    std::fflush(stdout);
  }

  void report(const std::string& msg) const {
    if (options_.progress) std::printf("\r\033[K");
    std::fprintf(stderr, "%s\n", msg.c_str());
  }

  void start(std::size_t i) {
    const SweepRun& run = plan_.runs[i];
    const pid_t pid = spawnRun(exe_, plan_, run, runs_dir_ / run.id);
    if (pid < 0) {
      ++sum_.executed;
      ++sum_.errors;
      sum_.error_runs.push_back(run.id);
      core::writeFileAtomically((runs_dir_ / run.id / "done").string(),
                                "{\"exit_code\": 127, \"wall_s\": 0}\n");
      report("run " + run.id + ": cannot start " + exe_);
      return;
    }
    running_[pid] = Running{i, std::chrono::steady_clock::now()};
    progress(static_cast<int>(running_.size()));
  }

  void finish(pid_t pid, int status) {
    auto it = running_.find(pid);
    if (it == running_.end()) return;
    const SweepRun& run = plan_.runs[it->second.run];
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running_.erase(it);
    const fs::path dir = runs_dir_ / run.id;
    const auto [code, how] = exitOf(status);
    // After an interrupt a run that stopped early is not a measurement: no `done`, so it runs
    // again.
    if (stopping_) {
      const auto result = readJson(dir / "result.json");
      const bool whole = (code == 0 || code == 1) && result && result->is_object() &&
                         result->value("stopped", "") != "interrupted";
      if (!whole) {
        ++incomplete_;
        return;
      }
    }
    Json done;
    done["exit_code"] = code;
    done["wall_s"] = wall;
    core::writeFileAtomically((dir / "done").string(), done.dump() + "\n");
    ++sum_.executed;
    if (code == 0) {
      ++sum_.succeeded;
    } else if (code == 1) {
      ++sum_.failed;
    } else {
      ++sum_.errors;
      sum_.error_runs.push_back(run.id);
      const std::string last = lastLogLine(dir / "run.log");
      report("run " + run.id + ": " + how + " (" + (dir / "run.log").string() + ")" +
             (last.empty() ? "" : ": " + last));
    }
    progress(static_cast<int>(running_.size()));
  }

  const SweepPlan& plan_;
  const SweepOptions& options_;
  const std::string exe_;
  const fs::path runs_dir_;
  SweepSummary& sum_;
  std::map<pid_t, Running> running_;
  bool stopping_ = false;
  int incomplete_ = 0;  // runs left unfinished by an interrupt
};

}  // namespace

SweepSummary runSweep(const SweepPlan& plan, const SweepOptions& options) {
  if (options.jobs < 1)
    throw InputError("--jobs " + std::to_string(options.jobs) + ": must be at least 1");
  if (options.shard.count < 1 || options.shard.index < 1 ||
      options.shard.index > options.shard.count)
    throw InputError("--shard: K must be in 1..N");
  const std::string exe = options.executable.empty() ? requireSelfExecutable() : options.executable;
  const fs::path out =
      options.out_dir.empty() ? fs::path("out") / plan.name : fs::path(options.out_dir);
  const fs::path runs_dir = out / "runs";
  std::error_code ec;
  fs::create_directories(runs_dir, ec);
  if (ec) throw InputError(out.string() + ": cannot create the output directory: " + ec.message());
  const std::string started_at = core::localTimestamp();

  SweepSummary sum;
  const std::vector<std::size_t> todo = runsToDo(plan, options, runs_dir, sum);
  SweepLoop loop(plan, options, exe, runs_dir, sum);
  loop.run(todo);
  sum.rows = writeSweepTables(plan, out.string(), started_at);
  sum.exit_code = sum.errors > 0 || (loop.stopping() && loop.incomplete() > 0) ? 1 : 0;
  sum.line = sweepLine(plan, options, sum, loop.stopping(), loop.incomplete(), out);
  return sum;
}

}  // namespace softpath::experiments
