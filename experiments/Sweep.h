#pragma once
// `softpath sweep` (docs/sweeps.md): a sweep file names base configs and lists of values for
// dotted config keys; each base config x combination is one `softpath run` in a process of its
// own, so that a crash or a hang stays in one run and --jobs runs them side by side. The runs'
// result.json files are then gathered into results.csv and an OMPL benchmark log.
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace softpath::experiments {

struct SweepRun {
  std::string id;         // deterministic and filesystem-safe: <base>__<key>=<value>__...__seed=<n>
  std::string base;       // the base config as written in the sweep file
  std::string base_path;  // the same, absolute
  std::vector<std::pair<std::string, std::string>>
      parameters;  // swept key and value text, in column order
  std::vector<std::string>
      overrides;  // `key=value` for `run --set`: the fixed `set` block, then parameters
};

struct SweepPlan {
  std::string name;
  std::string source;                // the sweep file
  std::vector<std::string> columns;  // every swept key, in the order of the sweep file (seeds last)
  std::vector<SweepRun> runs;  // per base, per group, the cross product with the last key fastest
};

// Reads and validates a sweep file, every run's config included (loadConfig with the run's
// overrides), so that nothing starts unless every run can. Throws core::InputError naming the
// file, the key and its line, or the run id.
// A sweep holds at most this many runs (docs/failure-modes.md#limits).
constexpr std::uint64_t kMaxSweepRuns = 100000;
// With `stop`: checking the runs' configs ends with core::Interrupted once *stop is set. With
// `progress`: a "checking runs K / N" line on stdout while they are checked (a large sweep takes
// a while: about 0.4 ms a run).
SweepPlan loadSweep(const std::string& path, const std::atomic<bool>* stop = nullptr,
                    bool progress = false);

struct Shard {
  int index = 1;  // 1-based
  int count = 1;
};

// "K/N" with 1 <= K <= N; throws core::InputError naming --shard.
Shard parseShard(const std::string& text);

struct SweepOptions {
  std::string out_dir;     // default out/<name>
  Shard shard;             // runs i with i % count == index - 1
  int jobs = 1;            // runs at once
  bool progress = false;   // a "runs done / total" line on the terminal
  std::string executable;  // the softpath binary to run; default /proc/self/exe
  const std::atomic<bool>* interrupt = nullptr;  // set: start no more runs, stop the running ones
};

struct SweepSummary {
  int exit_code =
      0;  // 0 every run executed (goal or honest failure); 1 a run exited otherwise, or interrupted
  int total = 0;                  // runs in this shard
  int executed = 0, skipped = 0;  // skipped: complete from an earlier sweep into the same DIR
  int succeeded = 0, failed = 0, errors = 0;  // exit codes 0, 1, anything else (2, crash)
  int rows = 0;  // rows of results.csv (every run directory under DIR/runs)
  std::vector<std::string> error_runs;
  std::string line;  // one-line summary
};

// Runs this shard's runs that are not complete yet under out_dir/runs, then rebuilds the tables.
// Throws core::InputError for bad options (jobs < 1) before anything runs.
SweepSummary runSweep(const SweepPlan& plan, const SweepOptions& options);

// Rebuilds out_dir/results.csv, out_dir/results.ompl.log and out_dir/sweep.json from every run
// directory under out_dir/runs, whichever sweep or shard wrote it; plan gives the row and column
// order of its own runs. Returns the number of rows.
int writeSweepTables(const SweepPlan& plan, const std::string& out_dir,
                     const std::string& started_at);

// How a rerun into out_dir would judge one run of the plan (shard merging, docs/cluster.md).
struct SweepRunState {
  bool started = false;  // its directory holds sweep_run.json
  bool complete =
      false;           // a rerun skips it: done with exit code 0 or 1, result.json, same overrides
  int exit_code = -1;  // from its `done` marker; -1 without one (not run, running, stopped early)
  std::string log_tail;  // the last line of its run.log
};
SweepRunState sweepRunState(const SweepPlan& plan, const SweepRun& run, const std::string& out_dir);

}  // namespace softpath::experiments
