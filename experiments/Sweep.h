#pragma once
// `softpath sweep` (docs/sweeps.md): a sweep file names base configs and lists of values for
// dotted config keys; each base config x combination is one `softpath run` in a process of its
// own, so that a crash or a hang stays in one run and --jobs runs them side by side. The runs'
// result.json files are then gathered into results.csv and an OMPL benchmark log.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace softpath::experiments {

// A sweep holds at most this many runs (docs/failure-modes.md#limits).
constexpr std::uint64_t kMaxSweepRuns = 100000;

struct SweepRun {
  std::string id;         // deterministic and filesystem-safe: <base>__<key>=<value>__...__seed=<n>
  std::string base;       // the base config as written in the sweep file
  std::string base_path;  // the same, absolute
  std::vector<std::pair<std::string, std::string>>
      parameters;  // swept key and value text, in column order
  std::vector<std::string>
      overrides;  // `key=value` for `run --set`: the fixed `set` block, then parameters
};

// The runs of a plan, made one at a time from the sweep file's lists instead of held: per base,
// per group, the cross product with the last key fastest, less the excluded combinations. A plan
// of N runs holds N indices into the cross product (none when nothing is excluded), so that a
// sweep's memory does not grow with its runs' text.
class SweepRuns {
 public:
  struct Base {
    std::string written, abs, stem;  // as in the sweep file, absolute, file name without .yaml
  };
  // One group of swept keys (the shared `parameters` included): key -> value texts, file order.
  using Block = std::vector<std::pair<std::string, std::vector<std::string>>>;
  using Combination = std::vector<std::pair<std::string, std::string>>;  // in column order

  SweepRuns() = default;
  SweepRuns(std::vector<Base> bases, std::vector<Block> blocks, std::vector<std::string> columns,
            std::vector<std::string> fixed);

  // Runs of the cross product before exclusion (at most kMaxSweepRuns + 1, saturating).
  std::uint64_t combinations() const { return total_; }
  // Keeps the combinations `keep` accepts.
  void keepOnly(const std::function<bool(const Combination&)>& keep);
  // After keepOnly: gives ids that clash after sanitising or shortening a hash of their own (the
  // id rule of docs/sweeps.md), and returns the raw id of a run that comes twice (groups overlap),
  // or "".
  std::string assignIds();

  std::size_t size() const { return all_ ? static_cast<std::size_t>(total_) : kept_.size(); }
  bool empty() const { return size() == 0; }
  SweepRun operator[](std::size_t i) const;

  class iterator {
   public:
    using value_type = SweepRun;
    using difference_type = std::ptrdiff_t;
    iterator(const SweepRuns* runs, std::size_t i) : runs_(runs), i_(i) {}
    SweepRun operator*() const { return (*runs_)[i_]; }
    iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator==(const iterator& o) const { return i_ == o.i_; }
    bool operator!=(const iterator& o) const { return i_ != o.i_; }

   private:
    const SweepRuns* runs_;
    std::size_t i_;
  };
  iterator begin() const { return {this, 0}; }
  iterator end() const { return {this, size()}; }

 private:
  struct Located {
    std::size_t base = 0, block = 0;
    Combination combination;
  };
  Located locate(std::uint64_t combination) const;  // an index into the whole cross product
  std::uint64_t combinationOf(std::size_t run) const { return all_ ? run : kept_[run]; }
  std::string rawId(const Located& at) const;

  std::vector<Base> bases_;
  std::vector<Block> blocks_;
  std::vector<std::string> columns_, fixed_;
  std::vector<std::uint64_t> block_sizes_;  // combinations of each block, for one base
  std::uint64_t per_base_ = 0, total_ = 0;
  bool all_ = true;                    // nothing excluded: run i is combination i
  std::vector<std::uint64_t> kept_;    // otherwise the combination of each run
  std::vector<std::uint64_t> hashed_;  // sorted: the combinations whose ids get the hash
};

struct SweepPlan {
  std::string name;
  std::string source;                // the sweep file
  std::vector<std::string> columns;  // every swept key, in the order of the sweep file (seeds last)
  SweepRuns runs;
};

// Reads and validates a sweep file, every run's config included (loadConfig with the run's
// overrides), so that nothing starts unless every run can. Throws core::InputError naming the
// file, the key and its line, or the run id.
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
