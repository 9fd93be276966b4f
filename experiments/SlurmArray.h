#pragma once
// `softpath sweep SWEEP.yaml --slurm` and `--merge` (docs/cluster.md): a sweep as a Slurm job
// array, one array task per shard, each task `softpath sweep SWEEP.yaml --shard K/N --out DIR`
// into one shared DIR; then the shards' run directories merged into one results.csv and one
// OMPL benchmark log, with a report of the shards that have missing or failed runs.
#include <string>
#include <vector>

#include "experiments/Sweep.h"

namespace softpath::experiments {

struct SlurmOptions {
  bool submit = false;   // --slurm
  bool merge = false;    // --merge
  bool dry_run = false;  // --dry-run: print the script, submit nothing, write nothing
  int shards = -1;       // --shards N: array tasks; -1: one per run, at most kMaxDefaultShards
  int array_parallel =
      -1;  // --array-parallel M: at most M tasks at once (#SBATCH --array=1-N%M); -1: no limit
  std::string partition;  // --partition P; empty: the cluster's default
  std::string time;  // --time T (Slurm's formats: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS)
  // Whether any of these options was given: then `softpath sweep` goes through slurmSweep().
  bool any() const {
    return submit || merge || dry_run || shards != -1 || array_parallel != -1 ||
           !partition.empty() || !time.empty();
  }
};

// Array tasks when --shards is not given: one run each, up to this many (Slurm's default
// MaxArraySize of 1001 allows the indices 1..1000).
constexpr int kMaxDefaultShards = 1000;

// Everything the --slurm and --merge forms of `softpath sweep` take from the command line.
struct SlurmSweepRequest {
  std::string sweep_file;
  std::string out_dir;     // empty: out/<sweep name>
  std::string shard;       // --shard as given: an error with --slurm and --merge
  int jobs = 1;            // --jobs inside each array task (and --cpus-per-task)
  std::string executable;  // the softpath binary the tasks run; empty: this process's executable
  SlurmOptions slurm;
};

// The job-array script: `#SBATCH --array=<tasks>` over shards 1..shards, each task running
// `<executable> sweep <sweep_file> --shard ${SLURM_ARRAY_TASK_ID}/<shards> --jobs J --out
// <out_dir>`, every path absolute. N is written into the script rather than read from
// SLURM_ARRAY_TASK_COUNT, so that resubmitting some tasks (`--array=2,4`) keeps the shards.
std::string slurmArrayScript(const SweepPlan& plan, const std::string& sweep_file,
                             const std::string& out_dir, const std::string& executable, int jobs,
                             int shards, const std::vector<int>& tasks,
                             const SlurmOptions& options);

// "1-4", "2,4", "1-3,5" (with "%M" appended by the caller).
std::string arrayRange(const std::vector<int>& tasks);

// Shards (1-based) holding at least one run that is not complete under out_dir.
std::vector<int> incompleteShards(const SweepPlan& plan, const std::string& out_dir, int shards);

// Runs `softpath sweep --slurm` or `--merge`: checks the options (core::InputError, exit code 2,
// before anything is written or submitted), then submits the array (or prints it for --dry-run),
// or merges. Prints its report and returns the exit code: 0 submitted, or every run complete;
// 1 the merge found missing or failed runs.
int slurmSweep(const SlurmSweepRequest& request);

}  // namespace softpath::experiments
