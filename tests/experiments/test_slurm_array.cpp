// `softpath sweep --slurm` and `--merge` on the real binary, without a cluster: the job script
// from --dry-run is run here once per array task (as Slurm would, with SLURM_ARRAY_TASK_ID set),
// submission goes to a stand-in sbatch that records what it got. The real cluster is
// tests/cluster/test_slurm_sweep.sh (ctest label `cluster`).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/SlurmArray.h"
#include "support/Commands.h"

namespace fs = std::filesystem;

namespace {

const std::string kSource = SOFTPATH_SOURCE_DIR;
const std::string kSealed = kSource + "/tests/experiments/data/sealed_goal.yaml";

using Output = softpath::test_support::CommandOutput;
using softpath::test_support::readFile;
using softpath::test_support::writeFile;

Output sh(const std::string& command) {
  return softpath::test_support::runCommand(command + " 2>&1");
}

// `prefix` goes before the binary: environment assignments, or `cd DIR &&`.
Output runSoftpath(const std::string& args, const std::string& prefix = "") {
  return sh(prefix + " " + std::string(SOFTPATH_BINARY) + " " + args);
}

// Only stdout: the --dry-run script.
Output softpathStdout(const std::string& args, const std::string& prefix = "") {
  return softpath::test_support::runCommand(prefix + " " + std::string(SOFTPATH_BINARY) + " " +
                                            args + " 2>/dev/null");
}

struct Scratch : softpath::test_support::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("softpath_slurm_", name) {}
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// results.csv without its timing columns (naive split: no cell of these sweeps holds a comma).
std::vector<std::vector<std::string>> tableWithoutTimings(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  if (rows.empty()) return rows;
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < rows[0].size(); ++c)
    if (rows[0][c].rfind("timing.", 0) != 0) keep.push_back(c);
  for (auto& r : rows) {
    std::vector<std::string> k;
    for (auto c : keep) k.push_back(c < r.size() ? r[c] : "<missing>");
    r = k;
  }
  return rows;
}

// Ten sealed-goal runs (no path: each ends in milliseconds with exit code 1).
std::string sealedSweep() {
  return "name: sealed_array\nbase: [" + kSealed +
         "]\nseeds: [1, 2]\nparameters:\n  roadmap.milestones: [100, 120, 140, 160, 180]\nset: "
         "{output.frames_every: 0}\n";
}

// A stand-in for sbatch: records its arguments and a copy of the script, answers as
// `sbatch --parsable` does. A stand-in squeue lists the tasks in the file `active` beside it.
fs::path fakeSlurm(const fs::path& dir) {
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  writeFile(bin / "sbatch",
            "#!/bin/sh\n"
            "echo \"$@\" >> '" +
                (bin / "sbatch.log").string() +
                "'\n"
                "for a; do script=$a; done\n"
                "cp \"$script\" '" +
                (bin / "submitted.sbatch").string() +
                "'\n"
                "echo '4242;local'\n");
  writeFile(bin / "squeue",
            "#!/bin/sh\ncat '" + (bin / "active").string() + "' 2>/dev/null\nexit 0\n");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  fs::permissions(bin / "squeue", fs::perms::owner_all);
  return bin;
}

std::string withPath(const fs::path& bin) { return "PATH='" + bin.string() + "':\"$PATH\""; }

}  // namespace

TEST(SlurmArray, ArrayRangeCompressesRuns) {
  using softpath::experiments::arrayRange;
  EXPECT_EQ(arrayRange({1, 2, 3, 4}), "1-4");
  EXPECT_EQ(arrayRange({3}), "3");
  EXPECT_EQ(arrayRange({1, 2, 3, 5, 7, 8}), "1-3,5,7-8");
}

TEST(SlurmArray, DryRunScriptRunsEveryShardAndMergesToTheLocalTable) {
  const Scratch scratch("dryrun");
  const fs::path& dir = scratch.path;
  writeFile(dir / "sweep.yaml", sealedSweep());
  // Relative sweep file and output directory: the script holds them absolute.
  const Output dry = softpathStdout(
      "sweep sweep.yaml --slurm --shards 3 --array-parallel 2 --partition short --time 0:10:00 "
      "--jobs 2 --out arr "
      "--dry-run",
      "cd '" + dir.string() + "' &&");
  ASSERT_EQ(dry.code, 0) << dry.text;
  const std::string& script = dry.text;
  const std::string exe = fs::canonical(SOFTPATH_BINARY).string();
  for (const std::string& line : std::vector<std::string>{
           "#!/bin/bash", "#SBATCH --array=1-3%2", "#SBATCH --partition=short",
           "#SBATCH --time=0:10:00", "#SBATCH --cpus-per-task=2",
           "#SBATCH --output=" + (dir / "arr" / "slurm" / "shard-%a.out").string(),
           "exec " + exe + " sweep " + (dir / "sweep.yaml").string() +
               " --shard \"${SLURM_ARRAY_TASK_ID}/3\" --jobs 2 --out " + (dir / "arr").string() +
               " --quiet"})
    EXPECT_TRUE(contains(script, line + "\n")) << "no line '" << line << "' in:\n" << script;
  EXPECT_FALSE(fs::exists(dir / "arr")) << "--dry-run must write nothing";

  // Each array task as Slurm would start it, from another directory.
  writeFile(dir / "job.sbatch", script);
  for (int k = 1; k <= 3; ++k) {
    const Output task = sh("cd / && SLURM_ARRAY_TASK_ID=" + std::to_string(k) +
                           " SLURM_ARRAY_JOB_ID=7 bash '" + (dir / "job.sbatch").string() + "'");
    ASSERT_EQ(task.code, 0) << task.text;
    // 10 runs in 3 interleaved shards: 4, 3, 3.
    EXPECT_TRUE(contains(task.text, std::to_string(k == 1 ? 4 : 3) + " runs in shard " +
                                        std::to_string(k) + "/3 of 10"))
        << task.text;
  }
  const Output merge = runSoftpath("sweep " + (dir / "sweep.yaml").string() +
                                   " --merge --shards 3 --out " + (dir / "arr").string());
  ASSERT_EQ(merge.code, 0) << merge.text;
  EXPECT_TRUE(contains(merge.text,
                       "10 runs in 3 shards: 10 complete (0 reached the goal, 10 failed honestly), "
                       "0 missing, 0 failed"))
      << merge.text;
  EXPECT_EQ(lines(merge.text), 1) << merge.text;
  EXPECT_TRUE(fs::exists(dir / "arr" / "results.ompl.log"));

  const Output local = runSoftpath("sweep " + (dir / "sweep.yaml").string() + " --jobs 2 --out " +
                                   (dir / "local").string());
  ASSERT_EQ(local.code, 0) << local.text;
  const auto merged = tableWithoutTimings(dir / "arr" / "results.csv");
  EXPECT_EQ(merged.size(), 11u);
  EXPECT_EQ(merged, tableWithoutTimings(dir / "local" / "results.csv"));
}

TEST(SlurmArray, SubmitsWithSbatchAndResubmitsOnlyIncompleteShards) {
  const Scratch scratch("submit");
  const fs::path& dir = scratch.path;
  const fs::path bin = fakeSlurm(dir);
  const std::string sweep = writeFile(dir / "sweep.yaml", sealedSweep()).string();
  const std::string out = (dir / "out").string();

  const Output first =
      runSoftpath("sweep " + sweep + " --slurm --shards 2 --out " + out, withPath(bin));
  ASSERT_EQ(first.code, 0) << first.text;
  EXPECT_TRUE(
      contains(first.text, "submitted job 4242: array tasks 1-2 of 2 shards, 10 of 10 runs"))
      << first.text;
  const fs::path script = dir / "out" / "slurm" / "sealed_array.sbatch";
  ASSERT_TRUE(fs::exists(script)) << first.text;
  EXPECT_EQ(readFile(bin / "sbatch.log"), "--parsable " + script.string() + "\n");
  EXPECT_TRUE(contains(readFile(bin / "submitted.sbatch"), "#SBATCH --array=1-2\n"));
  EXPECT_TRUE(contains(readFile(bin / "submitted.sbatch"), "--shard \"${SLURM_ARRAY_TASK_ID}/2\""));
  const auto record = nlohmann::json::parse(readFile(dir / "out" / "slurm" / "array.json"));
  EXPECT_EQ(record["job_id"], "4242");
  EXPECT_EQ(record["shards"], 2);

  // While Slurm still has tasks of the job, a second submission is refused.
  writeFile(bin / "active", "2 RUNNING\n");
  const Output busy = runSoftpath("sweep " + sweep + " --slurm --out " + out, withPath(bin));
  EXPECT_EQ(busy.code, 2) << busy.text;
  EXPECT_TRUE(
      contains(busy.text, "job 4242 still has 1 array task queued or running there (2 running)"))
      << busy.text;
  EXPECT_EQ(lines(readFile(bin / "sbatch.log")), 1) << "submitted while tasks of the job still run";

  // A merge meanwhile reports the tasks, in task order, and gives no rerun hint: a rerun would be
  // refused.
  writeFile(bin / "active", "10 PENDING\n2 RUNNING\n");
  const Output early = runSoftpath("sweep " + sweep + " --merge --out " + out, withPath(bin));
  EXPECT_EQ(early.code, 1) << early.text;
  EXPECT_TRUE(contains(
      early.text, "job 4242 still has 2 array tasks queued or running (2 running, 10 pending)"))
      << early.text;
  EXPECT_FALSE(contains(early.text, "rerun")) << early.text;
  fs::remove(bin / "active");

  // Shard 1 ran, shard 2 did not: the merge names shard 2, a resubmission runs shard 2 alone.
  ASSERT_EQ(runSoftpath("sweep " + sweep + " --shard 1/2 --out " + out).code, 0);
  const Output partial = runSoftpath("sweep " + sweep + " --merge --out " + out, withPath(bin));
  EXPECT_EQ(partial.code, 1) << partial.text;
  EXPECT_TRUE(contains(partial.text, "10 runs in 2 shards: 5 complete")) << partial.text;
  EXPECT_TRUE(contains(partial.text, "shard 2/2: 0 of 5 runs complete, 5 missing, 0 failed"))
      << partial.text;
  EXPECT_FALSE(contains(partial.text, "shard 1/2")) << partial.text;
  EXPECT_TRUE(contains(partial.text, "--shard 2/2")) << partial.text;

  const Output second = runSoftpath("sweep " + sweep + " --slurm --out " + out, withPath(bin));
  ASSERT_EQ(second.code, 0) << second.text;
  EXPECT_TRUE(contains(second.text, "array tasks 2 of 2 shards, 5 of 10 runs")) << second.text;
  EXPECT_TRUE(contains(readFile(bin / "submitted.sbatch"), "#SBATCH --array=2\n"));
  EXPECT_TRUE(contains(readFile(bin / "submitted.sbatch"), "--shard \"${SLURM_ARRAY_TASK_ID}/2\""));

  // Everything complete: nothing is submitted, the tables are merged.
  ASSERT_EQ(runSoftpath("sweep " + sweep + " --shard 2/2 --out " + out).code, 0);
  const Output done = runSoftpath("sweep " + sweep + " --slurm --out " + out, withPath(bin));
  EXPECT_EQ(done.code, 0) << done.text;
  EXPECT_TRUE(contains(done.text, "all 10 runs complete")) << done.text;
  EXPECT_TRUE(contains(done.text, "nothing to submit")) << done.text;
  EXPECT_TRUE(contains(done.text, "10 complete")) << done.text;
  EXPECT_EQ(lines(readFile(bin / "sbatch.log")), 2) << "sbatch called again for a complete sweep";
}

TEST(SlurmArray, MergeReportsFailedRunsByShard) {
  // The second start lies inside the box's top wall: the config loads, the run itself rejects it.
  const Scratch scratch("failed");
  const fs::path& dir = scratch.path;
  const std::string sweep =
      writeFile(dir / "sweep.yaml",
                "base: " + kSealed + "\nparameters:\n  robot.start: [[0, 0, 3], [0, 0, 1.35]]\n")
          .string();
  const std::string out = (dir / "out").string();
  EXPECT_EQ(runSoftpath("sweep " + sweep + " --shard 1/2 --out " + out).code, 0);
  EXPECT_EQ(runSoftpath("sweep " + sweep + " --shard 2/2 --out " + out).code, 1);
  const Output merge = runSoftpath("sweep " + sweep + " --merge --shards 2 --out " + out);
  EXPECT_EQ(merge.code, 1) << merge.text;
  EXPECT_TRUE(contains(merge.text,
                       "2 runs in 2 shards: 1 complete (0 reached the goal, 1 failed honestly), 0 "
                       "missing, 1 failed"))
      << merge.text;
  EXPECT_TRUE(contains(merge.text, "shard 2/2: 0 of 1 runs complete, 0 missing, 1 failed"))
      << merge.text;
  EXPECT_TRUE(contains(merge.text, "failed: sealed_goal__robot.start=_0__0__1.35_ exited 2"))
      << merge.text;
  EXPECT_TRUE(contains(merge.text, "inside an obstacle")) << merge.text;
  EXPECT_TRUE(fs::exists(dir / "out" / "results.csv"));
}

TEST(SlurmArray, BadInputExitsTwoAndSubmitsNothing) {
  const Scratch scratch("bad");
  const fs::path& dir = scratch.path;
  const fs::path bin = fakeSlurm(dir);
  const std::string sweep = writeFile(dir / "sweep.yaml", sealedSweep()).string();
  struct Case {
    std::string options;
    std::vector<std::string> message;
    std::string prefix;
  };
  const std::vector<Case> cases = {
      {"--slurm --shard 1/2", {"--shard 1/2", "--slurm"}, ""},
      {"--merge --shard 1/2", {"--shard 1/2", "--merge"}, ""},
      {"--slurm --merge", {"--slurm and --merge"}, ""},
      {"--slurm --dry-run --array-parallel 0", {"--array-parallel 0", "at least 1"}, ""},
      {"--slurm --dry-run --shards 0", {"--shards 0", "at least 1"}, ""},
      {"--slurm --dry-run --shards 11", {"--shards 11", "10 runs"}, ""},
      {"--slurm --dry-run --jobs 0", {"--jobs 0"}, ""},
      {"--slurm --dry-run --time ten", {"--time 'ten'", "Slurm time limit"}, ""},
      {"--slurm --dry-run --partition 'a b'", {"--partition 'a b'"}, ""},
      {"--partition short", {"--partition", "only with --slurm"}, ""},
      {"--dry-run", {"--dry-run", "only with --slurm"}, ""},
      {"--shards 2", {"--shards", "only with --slurm or --merge"}, ""},
      {"--merge --time 10", {"--time", "only with --slurm"}, ""},
      {"--merge", {"no runs to merge"}, ""},
      {"--slurm", {"sbatch not found on PATH", "--dry-run"}, "PATH=/nonexistent"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path out = dir / ("out" + std::to_string(i));
    const Output r = runSoftpath(
        "sweep " + sweep + " --out " + out.string() + " " + cases[i].options, cases[i].prefix);
    EXPECT_EQ(r.code, 2) << cases[i].options << "\n" << r.text;
    for (const auto& part : cases[i].message)
      EXPECT_TRUE(contains(r.text, part)) << "'" << part << "' not in: " << r.text;
    EXPECT_EQ(lines(r.text), 1) << "one message: " << r.text;
    EXPECT_FALSE(fs::exists(out)) << "bad input must write nothing: " << cases[i].options;
  }
  EXPECT_FALSE(fs::exists(bin / "sbatch.log")) << "bad input must submit nothing";

  // sbatch itself refuses (an unknown partition): its message, exit code 2.
  writeFile(bin / "sbatch",
            "#!/bin/sh\necho 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n");
  const Output refused = runSoftpath(
      "sweep " + sweep + " --slurm --partition nope --out " + (dir / "refused").string(),
      withPath(bin));
  EXPECT_EQ(refused.code, 2) << refused.text;
  EXPECT_TRUE(contains(refused.text, "invalid partition specified: nope")) << refused.text;
  EXPECT_FALSE(fs::exists(dir / "refused" / "slurm" / "array.json"));
}
