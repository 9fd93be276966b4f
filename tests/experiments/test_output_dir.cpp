// An output directory belongs to one run at a time (experiments/OutputLock.h), on the real binary:
// a second run into it is refused, two runs never mix their files, a reader sees one run or the
// other, the user's own files stay; signals at any moment of a run, of view --serve and of figures
// end it with complete output; a full disk ends a run with exit 1 and no temporary file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/Commands.h"
#include "support/Processes.h"

namespace fs = std::filesystem;
using softpath::test_support::objVertices;
using softpath::test_support::readFile;
using softpath::test_support::spawnSoftpath;
using softpath::test_support::waitOrKill;

namespace {

struct Scratch : softpath::test_support::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("softpath_outdir_", name) {}
};

const std::string kBallInCup = std::string(SOFTPATH_SOURCE_DIR) + "/experiments/ball_in_cup.yaml";
// Ball in Cup at a fiftieth of its step, to be cut short; and two short runs whose robots differ
// in size (162 and 642 nodes), so that a mix of their files shows.
const std::vector<std::string> kLongRun = {
    "--set", "simulation.dt=0.00005",   "--set",  "simulation.max_steps=4000000",
    "--set", "output.frames_every=500", "--quiet"};
std::vector<std::string> shortRun(int subdivisions) {
  return {"--set",  "robot.shape.icosphere.subdivisions=" + std::to_string(subdivisions),
          "--set",  "simulation.dt=0.0005",
          "--set",  "simulation.max_steps=1500",
          "--set",  "output.frames_every=20",
          "--quiet"};
}

pid_t start(const fs::path& out, const std::vector<std::string>& extra, const fs::path& log) {
  std::vector<std::string> args = {"run", kBallInCup, "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return spawnSoftpath(args, log);
}

// Waits until `p` exists and is not empty, or the process ends, or 120 s pass.
bool waitForFile(const fs::path& p, pid_t pid) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (fs::file_size(p, ec) > 0 && !ec) return true;
    if (pid > 0 && waitpid(pid, nullptr, WNOHANG) != 0) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The files of `out` are one run's: result.json's robot_nodes, rest.obj and every frame agree.
// Read under a shared lock on the directory, as softpath view reads it.
void expectOneRun(const fs::path& out) {
  const int fd = open(out.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0) << out;
  flock(fd, LOCK_SH);
  const nlohmann::json r = nlohmann::json::parse(readFile(out / "result.json"));
  const int nodes = r["robot_nodes"].get<int>();
  EXPECT_EQ(objVertices(out / "rest.obj"), nodes);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(out / "frames"))
    if (e.path().filename().string().rfind("frame_0", 0) == 0) {
      EXPECT_EQ(objVertices(e.path()), nodes) << e.path();
      ++frames;
    }
  EXPECT_GT(frames, 1);
  const std::string log = readFile(out / "log.csv");
  EXPECT_EQ(static_cast<int>(std::count(log.begin(), log.end(), '\n')),
            2 + r["timing"]["steps"].get<int>());
  close(fd);
}

int exitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST(OutputDir, ASecondRunIntoTheSameDirectoryIsRefused) {
  const Scratch s("second");
  const fs::path out = s.path / "out";
  const pid_t first = start(out, kLongRun, s.path / "first.log");
  ASSERT_GT(first, 0);
  ASSERT_TRUE(waitForFile(out / ".softpath-staging" / "log.csv", first))
      << readFile(s.path / "first.log");
  const pid_t second = start(out, shortRun(2), s.path / "second.log");
  const int second_status = waitOrKill(second, std::chrono::seconds(120));
  EXPECT_EQ(exitCode(second_status), 2) << readFile(s.path / "second.log");
  const std::string err = readFile(s.path / "second.log");
  EXPECT_NE(err.find("another softpath run"), std::string::npos) << err;
  EXPECT_NE(err.find(".softpath.lock"), std::string::npos) << err;
  ASSERT_EQ(kill(first, SIGINT), 0);
  EXPECT_EQ(exitCode(waitOrKill(first, std::chrono::seconds(60))), 1)
      << readFile(s.path / "first.log");
  expectOneRun(out);
  EXPECT_EQ(nlohmann::json::parse(readFile(out / "result.json"))["stopped"], "interrupted");
}

TEST(OutputDir, TwoRunsStartedTogetherNeverMixTheirFiles) {
  const Scratch s("together");
  const fs::path out = s.path / "out";
  const pid_t a = start(out, shortRun(2), s.path / "a.log");
  const pid_t b = start(out, shortRun(3), s.path / "b.log");
  const int ca = exitCode(waitOrKill(a, std::chrono::seconds(180)));
  const int cb = exitCode(waitOrKill(b, std::chrono::seconds(180)));
  EXPECT_TRUE(ca <= 2 && cb <= 2) << ca << " " << cb << readFile(s.path / "a.log")
                                  << readFile(s.path / "b.log");
  EXPECT_TRUE(ca != 2 || cb != 2) << "one of them ran";
  expectOneRun(out);
  EXPECT_FALSE(fs::exists(out / ".softpath-staging"));
}

TEST(OutputDir, AReaderSeesOneRunOrTheOtherWhileASecondRunWritesAndMovesItsFiles) {
  const Scratch s("reader");
  const fs::path out = s.path / "out";
  ASSERT_LE(
      exitCode(waitOrKill(start(out, shortRun(2), s.path / "a.log"), std::chrono::seconds(180))), 1)
      << readFile(s.path / "a.log");
  const pid_t b = start(out, shortRun(3), s.path / "b.log");
  int looks = 0;
  while (waitpid(b, nullptr, WNOHANG) == 0) {
    expectOneRun(out);  // the first run's files until the second's replace them all at once
    ++looks;
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(looks, 3);
  expectOneRun(out);
  EXPECT_EQ(objVertices(out / "rest.obj"), 642) << "the second run's files in the end";
}

TEST(OutputDir, TheUsersOwnFilesStayAndOnlyTheRunsFramesAreReplaced) {
  const Scratch s("own_files");
  const fs::path out = s.path / "out";
  fs::create_directories(out / "frames");
  softpath::test_support::writeFile(out / "notes.txt", "mine\n");
  softpath::test_support::writeFile(out / "frames" / "mine.txt", "mine too\n");
  softpath::test_support::writeFile(out / "frames" / "frame_1.obj",
                                    "v 0 0 0\n");  // not a name a run writes
  softpath::test_support::writeFile(out / "frames" / "frame_999999.obj",
                                    "v 0 0 0\n");  // an earlier run's
  ASSERT_LE(
      exitCode(waitOrKill(start(out, shortRun(2), s.path / "a.log"), std::chrono::seconds(180))), 1)
      << readFile(s.path / "a.log");
  EXPECT_EQ(readFile(out / "notes.txt"), "mine\n");
  EXPECT_EQ(readFile(out / "frames" / "mine.txt"), "mine too\n");
  EXPECT_EQ(readFile(out / "frames" / "frame_1.obj"), "v 0 0 0\n");
  EXPECT_FALSE(fs::exists(out / "frames" / "frame_999999.obj"))
      << "a frame of an earlier run would mix";
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_000000.obj"));
}

// Waits until process `pid` blocks `sig` (its /proc status' SigBlk mask), or it ends, or 60 s
// pass.
bool waitUntilBlocked(pid_t pid, int sig) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string status = "/proc/" + std::to_string(pid) + "/status";
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::ifstream in(status);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("SigBlk:", 0) == 0 &&
          (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1) & 1))
        return true;
    if (waitpid(pid, nullptr, WNOHANG) != 0) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

// A SIGTERM at several moments from the very start: the launcher blocks it before the program's
// libraries load, so even the first milliseconds end with complete output and exit 1. The moments
// count from that block: before the process has run its first instruction, which on a busy
// machine can take several milliseconds after fork, no program can catch it (a parent that must
// be sure starts it blocked, as sweep does), so a clock started at fork would test the machine's
// load, not the program.
class EarlySignal : public ::testing::TestWithParam<int> {};

TEST_P(EarlySignal, SigtermInTheFirstMillisecondsStillLeavesCompleteOutput) {
  const Scratch s("early_" + std::to_string(GetParam()));
  const fs::path out = s.path / "out";
  const pid_t pid = start(out, kLongRun, s.path / "run.log");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(waitUntilBlocked(pid, SIGTERM)) << readFile(s.path / "run.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(GetParam()));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  const int status = waitOrKill(pid, std::chrono::seconds(120));
  ASSERT_NE(status, -1);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(s.path / "run.log");
  const nlohmann::json r = nlohmann::json::parse(readFile(out / "result.json"));
  EXPECT_EQ(r["stopped"], "interrupted");
  EXPECT_EQ(objVertices(out / "rest.obj"), r["robot_nodes"].get<int>());
  EXPECT_TRUE(fs::exists(out / "log.csv"));
  EXPECT_FALSE(fs::exists(out / ".softpath-staging"));
}

INSTANTIATE_TEST_SUITE_P(Moments, EarlySignal, ::testing::Values(0, 5, 10, 20, 50, 100),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "After" + std::to_string(info.param) + "ms";
                         });

TEST(Signals, ViewServeEndsOnSighupAndSigtermAsOnCtrlC) {
  const Scratch s("serve");
  const fs::path out = s.path / "out";
  ASSERT_LE(
      exitCode(waitOrKill(start(out, shortRun(2), s.path / "a.log"), std::chrono::seconds(180))),
      1);
  for (int sig : {SIGHUP, SIGTERM}) {
    const fs::path log = s.path / ("serve" + std::to_string(sig) + ".log");
    const pid_t pid = spawnSoftpath({"view", out.string(), "--serve", "--port", "0"}, log);
    const auto t0 = std::chrono::steady_clock::now();
    while (readFile(log).find("serving") == std::string::npos &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(kill(pid, sig), 0);
    const int status = waitOrKill(pid, std::chrono::seconds(30));
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << sig << " killed it: " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
    EXPECT_NE(readFile(out / "viewer.html").find("</html>"), std::string::npos);
  }
}

TEST(Signals, FiguresInterruptedEndsWithExitOneAndACompleteViewer) {
  if (access("/usr/bin/chromium", X_OK) != 0 && !std::getenv("SOFTPATH_CHROMIUM"))
    GTEST_SKIP() << "no Chromium";
  const Scratch s("figures");
  const fs::path out = s.path / "out";
  ASSERT_LE(
      exitCode(waitOrKill(start(out, shortRun(2), s.path / "a.log"), std::chrono::seconds(180))),
      1);
  const fs::path log = s.path / "figures.log";
  const pid_t pid = spawnSoftpath({"figures", out.string()}, log);
  ASSERT_TRUE(waitForFile(out / "viewer.html", pid)) << readFile(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the renderer has started
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  const int status = waitOrKill(pid, std::chrono::seconds(60));
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  // 0 when the renderer was already done; else interrupted.
  EXPECT_LE(WEXITSTATUS(status), 1) << readFile(log);
  if (WEXITSTATUS(status) == 1) {
    EXPECT_NE(readFile(log).find("interrupted"), std::string::npos) << readFile(log);
  }
  EXPECT_NE(readFile(out / "viewer.html").find("</html>"), std::string::npos);
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

// A full disk, as root on a 300 KiB tmpfs (the file size limit of test_hostile_inputs.cpp is
// the same failure for any user).
TEST(FullDisk, ARunOnAFullFilesystemEndsWithExitOneNamingThePathAndLeavesNoTemporaryFile) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  const Scratch s("full_disk");
  const fs::path mnt = s.path / "mnt";
  fs::create_directories(mnt);
  if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=300k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here";
  const fs::path log = s.path / "run.log";
  const int status = waitOrKill(start(mnt / "out", shortRun(2), log), std::chrono::seconds(180));
  const std::string err = readFile(log);
  EXPECT_EQ(exitCode(status), 1) << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_NE(err.find((mnt / "out").string()), std::string::npos) << err;
  for (const auto& e : fs::recursive_directory_iterator(mnt))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  EXPECT_FALSE(fs::exists(mnt / "out" / ".softpath-staging"))
      << "the staged files are removed to free the space";
  umount(mnt.c_str());
}

// A sweep of 90 000 runs checks every run's config before it starts one (about 45 s): SIGTERM,
// SIGINT or SIGHUP during the check ends it with exit 1 and nothing run.
class SweepCheckSignal : public ::testing::TestWithParam<int> {};

TEST_P(SweepCheckSignal, EndsTheCheckingOfItsRunsWithExitOne) {
  const Scratch s("sweep_check_" + std::to_string(GetParam()));
  std::string masses = "[", steps = "[";
  for (int i = 0; i < 300; ++i) {
    if (i) masses += ", ", steps += ", ";
    masses += std::to_string(1 + i);
    steps += std::to_string(10 + i);
  }
  softpath::test_support::writeFile(
      s.path / "sweep.yaml", "name: big\nbase: " + kBallInCup + "\nparameters:\n  robot.mass: " +
                                 masses + "]\n  simulation.max_steps: " + steps + "]\n");
  const fs::path log = s.path / "sweep.log";
  const pid_t pid = spawnSoftpath(
      {"sweep", (s.path / "sweep.yaml").string(), "--out", (s.path / "out").string()}, log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(pid, GetParam()), 0);
  const int status = waitOrKill(pid, std::chrono::seconds(20));
  ASSERT_NE(status, -1) << "the sweep went on checking for 20 s after the signal";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  EXPECT_NE(readFile(log).find("interrupted while checking its runs"), std::string::npos)
      << readFile(log);
  EXPECT_FALSE(fs::exists(s.path / "out" / "runs")) << "nothing ran";
}

INSTANTIATE_TEST_SUITE_P(Signals, SweepCheckSignal, ::testing::Values(SIGTERM, SIGINT, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGTERM  ? "Sigterm"
                                              : info.param == SIGINT ? "Sigint"
                                                                     : "Sighup");
                         });
