// Reliability of the real binary: determinism (the same config and seed give the same
// result.json apart from timings and the same frames, across runs and across --jobs in a sweep);
// a run ended by SIGINT or SIGTERM, or by its wall-clock budget, at a step boundary with complete
// output; and a sweep interrupted by SIGTERM in the middle: children stopped cleanly, tables
// complete, resumed on the rerun.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/Commands.h"
#include "support/Processes.h"

namespace fs = std::filesystem;

namespace {

const std::string kBallInCup = std::string(SOFTPATH_SOURCE_DIR) + "/experiments/ball_in_cup.yaml";

struct Scratch : softpath::test_support::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("softpath_reliab_", name) {}
};

using softpath::test_support::objVertices;
using softpath::test_support::readFile;
using softpath::test_support::spawnSoftpath;
using softpath::test_support::waitOrKill;

int runSoftpath(const std::string& args, const fs::path& log) {
  const std::string cmd =
      std::string(SOFTPATH_BINARY) + " " + args + " > " + log.string() + " 2>&1 < /dev/null";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// result.json with its timing section removed, as text.
std::string withoutTiming(const fs::path& result) {
  nlohmann::json j = nlohmann::json::parse(readFile(result));
  j.erase("timing");
  return j.dump(1);
}

// Every file under dir/frames by name.
std::vector<std::pair<std::string, std::string>> frames(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    out.emplace_back(e.path().filename().string(), readFile(e.path()));
  std::sort(out.begin(), out.end());
  return out;
}

void expectSameRun(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(withoutTiming(a / "result.json"), withoutTiming(b / "result.json")) << a << " vs " << b;
  EXPECT_EQ(readFile(a / "log.csv"), readFile(b / "log.csv")) << a << " vs " << b;
  const auto fa = frames(a), fb = frames(b);
  EXPECT_GE(fa.size(), 3u);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    EXPECT_EQ(fa[i].first, fb[i].first);
    EXPECT_TRUE(fa[i].second == fb[i].second)
        << fa[i].first << " differs between " << a << " and " << b;
  }
}

int lineCount(const fs::path& p) {
  const std::string text = readFile(p);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// A run that ended early (interrupted or out of wall clock) left a complete output directory:
// no temporary file, a result.json that parses and says `stopped`, log.csv with the start row and
// one row per step taken, the first and the last frame, every frame with the rest shape's nodes.
nlohmann::json expectCompleteOutput(const fs::path& out, const std::string& stopped) {
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  nlohmann::json r;
  try {
    r = nlohmann::json::parse(readFile(out / "result.json"));
  } catch (const std::exception& e) {
    ADD_FAILURE() << out / "result.json"
                  << " does not parse: " << e.what();
    return r;
  }
  EXPECT_EQ(r["stopped"], stopped);
  EXPECT_EQ(r["success"], false);
  const int steps = r["timing"]["steps"];
  EXPECT_GT(steps, 0) << "ended during the simulation, not before it";
  EXPECT_EQ(lineCount(out / "log.csv"), 1 + 1 + steps) << "header, start row and one row per step";
  const std::string log = readFile(out / "log.csv");
  const std::size_t last = log.rfind('\n', log.size() - 2);
  EXPECT_EQ(log.substr(last + 1, log.find(',', last) - last - 1), std::to_string(steps))
      << "the last row is the last step";
  EXPECT_NO_THROW(nlohmann::json::parse(readFile(out / "roadmap.json")));
  const int nodes = objVertices(out / "rest.obj");
  EXPECT_EQ(nodes, r["robot_nodes"].get<int>());
  EXPECT_GT(objVertices(out / "scene.obj"), 0);
  char last_frame[32];
  std::snprintf(last_frame, sizeof last_frame, "frame_%06d.obj", steps);
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_000000.obj"));
  EXPECT_TRUE(fs::exists(out / "frames" / last_frame)) << last_frame;
  for (const auto& e : fs::directory_iterator(out / "frames"))
    EXPECT_EQ(objVertices(e.path()), nodes) << e.path();
  return r;
}

// Ball in Cup at a fiftieth of its step: a simulation of many seconds, to be cut short.
const std::vector<std::string> kLongRun = {
    "--set", "simulation.dt=0.00005",   "--set",  "simulation.max_steps=4000000",
    "--set", "output.frames_every=500", "--quiet"};

// Processes whose command line mentions `part` (children a sweep left behind).
int processesMentioning(const std::string& part) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos ||
        name == std::to_string(getpid()))
      continue;
    std::string cmd = readFile(e.path() / "cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(part) != std::string::npos && cmd.find(SOFTPATH_BINARY) != std::string::npos) ++n;
  }
  return n;
}

}  // namespace

TEST(Determinism, SameConfigAndSeedGiveTheSameResultAndFrames) {
  const Scratch s("det_run");
  const std::string args =
      "run " + kBallInCup + " --seed 4 --set output.frames_every=20 --quiet --out ";
  ASSERT_EQ(runSoftpath(args + (s.path / "a").string(), s.path / "a.log"), 0)
      << readFile(s.path / "a.log");
  ASSERT_EQ(runSoftpath(args + (s.path / "b").string(), s.path / "b.log"), 0)
      << readFile(s.path / "b.log");
  expectSameRun(s.path / "a", s.path / "b");
}

TEST(Determinism, SweepGivesTheSameRunsWithOneJobAndWithTwo) {
  const Scratch s("det_sweep");
  std::ofstream(s.path / "sweep.yaml") << "name: det\nbase: " << kBallInCup
                                       << "\nseeds: [1, 2, 3]\nset: {output.frames_every: 25}\n";
  const std::string sweep = "sweep " + (s.path / "sweep.yaml").string() + " --quiet --out ";
  ASSERT_EQ(runSoftpath(sweep + (s.path / "one").string() + " --jobs 1", s.path / "one.log"), 0)
      << readFile(s.path / "one.log");
  ASSERT_EQ(runSoftpath(sweep + (s.path / "two").string() + " --jobs 2", s.path / "two.log"), 0)
      << readFile(s.path / "two.log");
  int runs = 0;
  for (const auto& e : fs::directory_iterator(s.path / "one" / "runs")) {
    SCOPED_TRACE(e.path().filename().string());
    expectSameRun(e.path(), s.path / "two" / "runs" / e.path().filename());
    ++runs;
  }
  EXPECT_EQ(runs, 3);
}

TEST(Interruption, SigtermStopsASweepCleanlyAndTheRerunResumesIt) {
  const Scratch s("sweep_term");
  // Six runs of about a second each (a tenth of Ball in Cup's step), two at a time.
  std::ofstream(s.path / "sweep.yaml")
      << "name: term\nbase: " << kBallInCup
      << "\nseeds: [1, 2, 3, 4, 5, 6]\n"
         "set: {output.frames_every: 0, simulation.dt: 0.00025, simulation.max_steps: 40000}\n";
  const fs::path out = s.path / "out";
  const std::string sweep = (s.path / "sweep.yaml").string(), out_s = out.string();
  const fs::path log = s.path / "first.log";
  const pid_t pid = spawnSoftpath({"sweep", sweep, "--out", out_s, "--jobs", "2", "--quiet"}, log);
  ASSERT_GT(pid, 0);

  // Wait for the first complete run, then interrupt the sweep in the middle.
  auto doneRuns = [&] {
    int n = 0;
    if (fs::is_directory(out / "runs"))
      for (const auto& e : fs::directory_iterator(out / "runs")) n += fs::exists(e.path() / "done");
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (doneRuns() == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(doneRuns(), 0) << readFile(log);
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  const int status = waitOrKill(pid, std::chrono::seconds(60));
  ASSERT_NE(status, -1) << "the sweep did not end within 60 s of SIGTERM";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  const std::string text = readFile(log);
  EXPECT_NE(text.find("left by the interrupt"), std::string::npos) << text;
  EXPECT_EQ(processesMentioning(out_s), 0) << "children still running after the sweep ended";

  // The output is complete: no temporary files, tables and every result.json parse.
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  const int done = doneRuns();
  EXPECT_LT(done, 6) << "interrupted in the middle";
  const std::string csv = readFile(out / "results.csv");
  EXPECT_EQ(csv.rfind("run_id,base,", 0), 0u) << csv;
  int run_dirs = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out / "runs")) ++run_dirs;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), run_dirs + 1)
      << "a header and one whole row per run:\n"
      << csv;
  EXPECT_FALSE(readFile(out / "results.ompl.log").empty());
  int interrupted = 0;
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    if (!fs::exists(e.path() / "result.json")) continue;
    const nlohmann::json r =
        nlohmann::json::parse(readFile(e.path() / "result.json"));  // throws if half-written
    if (!fs::exists(e.path() / "done")) {
      EXPECT_EQ(r["stopped"], "interrupted") << e.path();
      interrupted += r["stopped"] == "interrupted";
    }
  }
  EXPECT_GE(interrupted, 1) << "a run in flight ends at a step boundary with what it has";

  // The rerun skips the complete runs and does the rest.
  ASSERT_EQ(runSoftpath("sweep " + sweep + " --out " + out_s + " --jobs 2 --quiet",
                        s.path / "second.log"),
            0)
      << readFile(s.path / "second.log");
  const std::string second = readFile(s.path / "second.log");
  EXPECT_NE(second.find(std::to_string(6 - done) + " executed, " + std::to_string(done) +
                        " skipped as complete"),
            std::string::npos)
      << second;
  EXPECT_EQ(doneRuns(), 6);
  for (const auto& e : fs::directory_iterator(out / "runs"))
    EXPECT_EQ(nlohmann::json::parse(readFile(e.path() / "result.json"))["stopped"], "goal")
        << e.path();
}

class RunSignal : public ::testing::TestWithParam<int> {};

TEST_P(RunSignal, EndsTheRunAtAStepBoundaryWithCompleteOutput) {
  const int sig = GetParam();
  const Scratch s(std::string("run_") + (sig == SIGINT ? "int" : sig == SIGTERM ? "term" : "hup"));
  const fs::path out = s.path / "out", log = s.path / "run.log";
  std::vector<std::string> args = {"run", kBallInCup, "--out", out.string()};
  args.insert(args.end(), kLongRun.begin(), kLongRun.end());
  const pid_t pid = spawnSoftpath(args, log);
  ASSERT_GT(pid, 0);
  // The log reaches the disk in buffer-sized pieces once the simulation runs: then interrupt it.
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  int early = 0;
  pid_t ended = 0;
  // (into the staging directory, moved into out/ when the run ends: OutputLock.h)
  while (!(fs::file_size(out / ".softpath-staging" / "log.csv", ec) > 0 && !ec) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300) &&
         (ended = waitpid(pid, &early, WNOHANG)) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(ended, 0) << "the run ended before the signal, status " << early << ": "
                      << readFile(log);
  ASSERT_EQ(kill(pid, sig), 0) << readFile(log);
  const int status = waitOrKill(pid, std::chrono::seconds(60));
  ASSERT_NE(status, -1) << "the run did not end within 60 s of the signal";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  const nlohmann::json r = expectCompleteOutput(out, "interrupted");
  EXPECT_LT(r["timing"]["steps"].get<int>(), 4000000);
  EXPECT_NE(readFile(log).find("interrupted"), std::string::npos)
      << "the summary line says how the run ended";
}

INSTANTIATE_TEST_SUITE_P(Interruption, RunSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT    ? "Sigint"
                                              : info.param == SIGTERM ? "Sigterm"
                                                                      : "Sighup");
                         });

// A sweep's SIGTERM can reach a run before it has caught the signal: the run starts with it
// blocked, so it stays pending until softpath catches it, and the run still ends as interrupted
// with a result, instead of dying without one.
TEST(Interruption, SigtermWhileARunStartsStillEndsItWithAResult) {
  const Scratch s("run_term_start");
  const fs::path out = s.path / "out", log = s.path / "run.log";
  std::vector<std::string> args = {"run", kBallInCup, "--out", out.string()};
  args.insert(args.end(), kLongRun.begin(), kLongRun.end());
  const pid_t pid = spawnSoftpath(args, log, /*blocked=*/true);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(kill(pid, SIGTERM), 0);  // at once: before main() has run
  const int status = waitOrKill(pid, std::chrono::seconds(120));
  ASSERT_NE(status, -1) << "the run did not end within 120 s of the signal";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  const nlohmann::json r = nlohmann::json::parse(readFile(out / "result.json"));
  EXPECT_EQ(r["stopped"], "interrupted");
  EXPECT_EQ(r["success"], false);
  EXPECT_LT(r["timing"]["steps"].get<int>(), 1000) << "ended at the first step boundary";
  EXPECT_EQ(lineCount(out / "log.csv"), 2 + r["timing"]["steps"].get<int>());
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(MaxWall, TheWallClockBudgetEndsARunHonestly) {
  const Scratch s("max_wall");
  const fs::path out = s.path / "out", log = s.path / "run.log";
  std::vector<std::string> args = {"run",        kBallInCup, "--out",
                                   out.string(), "--set",    "simulation.max_wall_s=1.5"};
  args.insert(args.end(), kLongRun.begin(), kLongRun.end());
  const pid_t pid = spawnSoftpath(args, log);
  ASSERT_GT(pid, 0);
  const int status = waitOrKill(pid, std::chrono::seconds(300));
  ASSERT_NE(status, -1) << "a 1.5 s budget did not end the run within 300 s";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  const nlohmann::json r = expectCompleteOutput(out, "max_wall");
  EXPECT_EQ(r["config"]["simulation"]["max_wall_s"], 1.5);
  // The budget holds the whole run (total_s: roadmap, setup and simulation); the check comes
  // before every step.
  const double run = r["timing"]["total_s"].get<double>();
  EXPECT_GE(run, 1.5);
  EXPECT_LT(run, 1.5 + 5.0) << "stopped at the first step past the budget";
  EXPECT_NE(readFile(log).find("max_wall"), std::string::npos)
      << "the summary line says how the run ended";
}

// A roadmap far too large to build in the budget: the build itself is cut short.
const std::vector<std::string> kHugeRoadmap = {"--set", "roadmap.milestones=5000000", "--set",
                                               "roadmap.max_milestones=5000000", "--quiet"};

// An early stop before the first step: result.json says why, with no step taken and no temporary
// file.
nlohmann::json expectStoppedBeforeTheSimulation(const fs::path& out, const std::string& stopped) {
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  const nlohmann::json r = nlohmann::json::parse(readFile(out / "result.json"));
  EXPECT_EQ(r["stopped"], stopped);
  EXPECT_EQ(r["success"], false);
  EXPECT_EQ(r["timing"]["steps"], 0);
  EXPECT_EQ(lineCount(out / "log.csv"), 2) << "header and start row";
  EXPECT_NO_THROW(nlohmann::json::parse(readFile(out / "roadmap.json")));
  return r;
}

TEST(MaxWall, TheBudgetAlsoEndsALongRoadmapBuild) {
  const Scratch s("max_wall_roadmap");
  const fs::path out = s.path / "out", log = s.path / "run.log";
  std::vector<std::string> args = {"run",        kBallInCup, "--out",
                                   out.string(), "--set",    "simulation.max_wall_s=1"};
  args.insert(args.end(), kHugeRoadmap.begin(), kHugeRoadmap.end());
  const pid_t pid = spawnSoftpath(args, log);
  ASSERT_GT(pid, 0);
  const int status = waitOrKill(pid, std::chrono::seconds(120));
  ASSERT_NE(status, -1) << "a 1 s budget did not end the roadmap build within 120 s";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  const nlohmann::json r = expectStoppedBeforeTheSimulation(out, "max_wall");
  EXPECT_GE(r["timing"]["total_s"].get<double>(), 1.0);
  EXPECT_LT(r["timing"]["roadmap_s"].get<double>(), 1.0 + 5.0)
      << "the build checks the budget between samples";
}

TEST(Interruption, SigintDuringTheRoadmapBuildEndsTheRunWithAResult) {
  const Scratch s("int_roadmap");
  const fs::path out = s.path / "out", log = s.path / "run.log";
  std::vector<std::string> args = {"run", kBallInCup, "--out", out.string()};
  args.insert(args.end(), kHugeRoadmap.begin(), kHugeRoadmap.end());
  const pid_t pid = spawnSoftpath(args, log);
  ASSERT_GT(pid, 0);
  // scene.obj is written (staged) just before the roadmap build starts.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / ".softpath-staging" / "scene.obj") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(pid, SIGINT), 0) << readFile(log);
  const int status = waitOrKill(pid, std::chrono::seconds(30));
  ASSERT_NE(status, -1) << "the roadmap build did not end within 30 s of the signal";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  const nlohmann::json r = expectStoppedBeforeTheSimulation(out, "interrupted");
  EXPECT_GT(r["timing"]["roadmap_s"].get<double>(), 0.2);
  EXPECT_NE(readFile(log).find("interrupted"), std::string::npos)
      << "the summary line says how the run ended";
}
