// `softpath sweep` on the real binary: small sweeps of the sealed-goal scene (no path, done in
// a few milliseconds) and of Ball in Cup with frames off, their tables read back.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "experiments/Sweep.h"
#include "support/Commands.h"

namespace fs = std::filesystem;

namespace {

const std::string kSource = SOFTPATH_SOURCE_DIR;
const std::string kSealed = kSource + "/tests/experiments/data/sealed_goal.yaml";
const std::string kBallInCup = kSource + "/experiments/ball_in_cup.yaml";

using Output = softpath::test_support::CommandOutput;  // stdout and stderr
using softpath::test_support::readFile;
using softpath::test_support::writeFile;

Output runSoftpath(const std::string& args) {
  return softpath::test_support::runCommand(std::string(SOFTPATH_BINARY) + " " + args + " 2>&1");
}

struct Scratch : softpath::test_support::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("softpath_sweep_", name) {}
};

// results.csv as a header and rows.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string cell(std::size_t row, const std::string& column) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == column) return rows.at(row).at(c);
    ADD_FAILURE() << "no column " << column;
    return {};
  }
};

// RFC 4180 cells: quoted when they hold a comma or a quote (no cell here holds a newline).
std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

Csv readCsv(const fs::path& p) {
  Csv csv;
  std::ifstream in(p);
  std::string line;
  if (std::getline(in, line)) csv.header = splitCsvLine(line);
  while (std::getline(in, line)) csv.rows.push_back(splitCsvLine(line));
  return csv;
}

// The table without its timing columns, which differ from one execution to the next.
std::vector<std::vector<std::string>> withoutTimings(const Csv& csv) {
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < csv.header.size(); ++c)
    if (csv.header[c].rfind("timing.", 0) != 0) keep.push_back(c);
  std::vector<std::vector<std::string>> out;
  std::vector<std::string> h;
  for (auto c : keep) h.push_back(csv.header[c]);
  out.push_back(h);
  for (const auto& r : csv.rows) {
    std::vector<std::string> row;
    for (auto c : keep) row.push_back(r.at(c));
    out.push_back(row);
  }
  return out;
}

// Ten runs: two neighbour counts x (prm with two roadmap sizes | lazy_prm) x two seeds, less one
// combination dropped by `exclude`.
std::string sealedSweep(const std::string& name) {
  return "name: " + name + "\nbase: [" + kSealed +
         "]\n"
         "seeds: [1, 2]\n"
         "parameters:\n"
         "  roadmap.neighbors: [8, 10]\n"
         "groups:\n"
         "  - roadmap.planner: [prm]\n"
         "    roadmap.milestones: [100, 150]\n"
         "  - roadmap.planner: [lazy_prm]\n"
         "exclude:\n"
         "  - {roadmap.neighbors: 10, roadmap.milestones: 150}\n"
         "set: {output.frames_every: 0}\n";
}

// Sweep order: per group, its keys first, then the shared parameters, the last key fastest.
const std::vector<std::string> kSealedIds = {
    "sealed_goal__roadmap.planner=prm__roadmap.milestones=100__roadmap.neighbors=8__seed=1",
    "sealed_goal__roadmap.planner=prm__roadmap.milestones=100__roadmap.neighbors=8__seed=2",
    "sealed_goal__roadmap.planner=prm__roadmap.milestones=100__roadmap.neighbors=10__seed=1",
    "sealed_goal__roadmap.planner=prm__roadmap.milestones=100__roadmap.neighbors=10__seed=2",
    "sealed_goal__roadmap.planner=prm__roadmap.milestones=150__roadmap.neighbors=8__seed=1",
    "sealed_goal__roadmap.planner=prm__roadmap.milestones=150__roadmap.neighbors=8__seed=2",
    "sealed_goal__roadmap.planner=lazy_prm__roadmap.neighbors=8__seed=1",
    "sealed_goal__roadmap.planner=lazy_prm__roadmap.neighbors=8__seed=2",
    "sealed_goal__roadmap.planner=lazy_prm__roadmap.neighbors=10__seed=1",
    "sealed_goal__roadmap.planner=lazy_prm__roadmap.neighbors=10__seed=2",
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(Sweep, CrossProductCountAndRunIds) {
  const Scratch scratch("cross");
  const fs::path& dir = scratch.path;
  const fs::path sweep = writeFile(dir / "sweep.yaml", sealedSweep("cross"));
  const Output r = runSoftpath("sweep " + sweep.string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.text;
  EXPECT_TRUE(contains(r.text, "10 runs, 10 executed, 0 skipped")) << r.text;

  const Csv csv = readCsv(dir / "out" / "results.csv");
  ASSERT_EQ(csv.rows.size(), kSealedIds.size());
  const std::vector<std::string> lead = {
      "run_id", "base", "roadmap.planner", "roadmap.milestones", "roadmap.neighbors", "seed"};
  ASSERT_GE(csv.header.size(), lead.size() + 3);
  EXPECT_EQ(std::vector<std::string>(csv.header.begin(), csv.header.begin() + lead.size()), lead);
  EXPECT_EQ(csv.header.back(), "exit_code");
  for (const char* col :
       {"success", "stopped", "timing.simulation_s", "physics.max_volume_error", "path.replans"})
    EXPECT_NE(std::find(csv.header.begin(), csv.header.end(), col), csv.header.end()) << col;
  for (const char* omitted : {"path.milestones", "config", "config.seed", "warnings"})
    EXPECT_EQ(std::find(csv.header.begin(), csv.header.end(), omitted), csv.header.end())
        << omitted;
  EXPECT_EQ(std::set<std::string>(csv.header.begin(), csv.header.end()).size(), csv.header.size())
      << "duplicate column";

  for (std::size_t i = 0; i < kSealedIds.size(); ++i) {
    EXPECT_EQ(csv.cell(i, "run_id"), kSealedIds[i]);
    EXPECT_EQ(csv.cell(i, "exit_code"), "1");  // no path: an honest failure
    EXPECT_EQ(csv.cell(i, "success"), "false");
    EXPECT_EQ(csv.cell(i, "stopped"), "no_path");
    const fs::path run = dir / "out" / "runs" / kSealedIds[i];
    EXPECT_TRUE(fs::exists(run / "result.json")) << run;
    EXPECT_TRUE(fs::exists(run / "run.log")) << run;
    EXPECT_TRUE(fs::exists(run / "done")) << run;
    EXPECT_FALSE(fs::exists(run / "frames" / "frame_000000.obj"))
        << "the `set` block turns frames off";
    // The run's own config carries the swept values.
    const auto result = nlohmann::json::parse(readFile(run / "result.json"));
    EXPECT_EQ(std::to_string(result["config"]["roadmap"]["neighbors"].get<int>()),
              csv.cell(i, "roadmap.neighbors"));
    EXPECT_EQ(result["config"]["roadmap"]["planner"].get<std::string>(),
              csv.cell(i, "roadmap.planner"));
    EXPECT_EQ(std::to_string(result["seed"].get<int>()), csv.cell(i, "seed"));
  }
  EXPECT_EQ(csv.cell(6, "roadmap.milestones"), "") << "lazy_prm's group does not sweep milestones";
}

TEST(Sweep, RunIdsStayShortAndUniqueByAStableHash) {
  const Scratch scratch("long");
  const fs::path& dir = scratch.path;
  const fs::path sweep =
      writeFile(dir / "sweep.yaml",
                "base: " + kSealed +
                    "\nparameters:\n"
                    "  roadmap.milestones: [100]\n  roadmap.neighbors: [10]\n"
                    "  roadmap.planner: [prm, prm_star]\n  simulation.max_steps: [200]\n"
                    "  simulation.goal_tolerance: [0.05]\n  simulation.path_gain: [40.0]\n"
                    "  contact.tolerance: [0.01]\n  volume.method: [local_pressure]\n");
  const auto a = softpath::experiments::loadSweep(sweep.string());
  const auto b = softpath::experiments::loadSweep(sweep.string());
  ASSERT_EQ(a.runs.size(), 2u);
  EXPECT_EQ(a.name, "sweep");  // the file's stem without a `name`
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_LE(a.runs[i].id.size(), 160u);
    EXPECT_TRUE(std::regex_match(
        a.runs[i].id,
        std::regex("sealed_goal__roadmap\\.milestones=100__[-A-Za-z0-9._=+]*__[0-9a-f]{16}")))
        << a.runs[i].id;
    EXPECT_EQ(a.runs[i].id, b.runs[i].id);
  }
  EXPECT_NE(a.runs[0].id, a.runs[1].id);

  // Values that differ only in characters a file name cannot hold keep apart by their hash.
  const fs::path clash = writeFile(
      dir / "clash.yaml",
      "base: " + kSealed + "\nparameters:\n  robot.start: [[0, 0, 3], [0, 0, 2], \"[0 ,0 ,3]\"]\n");
  const auto c = softpath::experiments::loadSweep(clash.string());
  ASSERT_EQ(c.runs.size(), 3u);
  EXPECT_NE(c.runs[0].id, c.runs[2].id);
  for (std::size_t i : {0u, 2u})
    EXPECT_TRUE(std::regex_match(c.runs[i].id,
                                 std::regex("sealed_goal__robot\\.start=_0__0__3___[0-9a-f]{16}")))
        << c.runs[i].id;
  // A value whose id clashes with no other's keeps its readable id.
  EXPECT_EQ(c.runs[1].id, "sealed_goal__robot.start=_0__0__2_");
}

TEST(Sweep, ShardsTogetherEqualTheUnshardedSweep) {
  const Scratch scratch("shard");
  const fs::path& dir = scratch.path;
  const fs::path sweep = writeFile(dir / "sweep.yaml", sealedSweep("shard"));
  const std::string shared = (dir / "shared").string();
  const Output s1 = runSoftpath("sweep " + sweep.string() + " --out " + shared + " --shard 1/2");
  ASSERT_EQ(s1.code, 0) << s1.text;
  EXPECT_TRUE(contains(s1.text, "5 runs in shard 1/2 of 10")) << s1.text;
  EXPECT_EQ(readCsv(fs::path(shared) / "results.csv").rows.size(), 5u);
  const Output s2 = runSoftpath("sweep " + sweep.string() + " --out " + shared + " --shard 2/2");
  ASSERT_EQ(s2.code, 0) << s2.text;
  // Interleaved: shard 1 has the runs 0, 2, 4, ..., shard 2 the others.
  EXPECT_TRUE(fs::exists(fs::path(shared) / "runs" / kSealedIds[0]));
  EXPECT_TRUE(fs::exists(fs::path(shared) / "runs" / kSealedIds[1]));

  const Output whole =
      runSoftpath("sweep " + sweep.string() + " --out " + (dir / "whole").string());
  ASSERT_EQ(whole.code, 0) << whole.text;
  const Csv merged = readCsv(fs::path(shared) / "results.csv"),
            single = readCsv(dir / "whole" / "results.csv");
  EXPECT_EQ(merged.rows.size(), 10u);
  EXPECT_EQ(withoutTimings(merged), withoutTimings(single));
}

TEST(Sweep, TwoJobsEqualOneJob) {
  const Scratch scratch("jobs");
  const fs::path& dir = scratch.path;
  const fs::path sweep = writeFile(dir / "sweep.yaml", sealedSweep("jobs"));
  const Output one =
      runSoftpath("sweep " + sweep.string() + " --out " + (dir / "one").string() + " --jobs 1");
  const Output two =
      runSoftpath("sweep " + sweep.string() + " --out " + (dir / "two").string() + " --jobs 2");
  ASSERT_EQ(one.code, 0) << one.text;
  ASSERT_EQ(two.code, 0) << two.text;
  EXPECT_EQ(withoutTimings(readCsv(dir / "one" / "results.csv")),
            withoutTimings(readCsv(dir / "two" / "results.csv")));
}

TEST(Sweep, RerunSkipsCompletedRuns) {
  const Scratch scratch("rerun");
  const fs::path& dir = scratch.path;
  const fs::path sweep = writeFile(dir / "sweep.yaml", sealedSweep("rerun"));
  const std::string args =
      "sweep " + sweep.string() + " --out " + (dir / "out").string() + " --jobs 2";
  ASSERT_EQ(runSoftpath(args).code, 0);
  std::map<std::string, fs::file_time_type> logs;
  for (const auto& id : kSealedIds)
    logs[id] = fs::last_write_time(dir / "out" / "runs" / id / "run.log");
  const std::string table = readFile(dir / "out" / "results.csv");

  const Output again = runSoftpath(args);
  ASSERT_EQ(again.code, 0) << again.text;
  EXPECT_TRUE(contains(again.text, "0 executed, 10 skipped as complete")) << again.text;
  for (const auto& id : kSealedIds)
    EXPECT_EQ(fs::last_write_time(dir / "out" / "runs" / id / "run.log"), logs[id]) << id;
  EXPECT_EQ(readFile(dir / "out" / "results.csv"), table)
      << "rebuilt from the same run directories";

  // A run without its `done` marker (the sweep was killed while it ran) runs again, alone.
  fs::remove(dir / "out" / "runs" / kSealedIds[3] / "done");
  const Output third = runSoftpath(args);
  ASSERT_EQ(third.code, 0) << third.text;
  EXPECT_TRUE(contains(third.text, "1 executed, 9 skipped as complete")) << third.text;
  EXPECT_TRUE(fs::exists(dir / "out" / "runs" / kSealedIds[3] / "done"));
}

TEST(Sweep, BadInputExitsTwoNamingTheKey) {
  const Scratch scratch("bad");
  const fs::path& dir = scratch.path;
  const std::string base = "base: [" + kSealed + "]\n";
  struct Case {
    std::string sweep, options;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {base + "parameters:\n  simulation.integrater: [explicit]\n",
       "",
       {"simulation.integrater", "did you mean 'simulation.integrator'"}},
      {base + "parameters:\n  dt: [0.001]\n", "", {"'dt'", "did you mean 'simulation.dt'"}},
      {base + "parameter:\n  simulation.dt: [0.001]\n",
       "",
       {"'parameter'", "did you mean 'parameters'"}},
      {base + "parameters:\n  simulation.dt: []\n", "", {"parameters.simulation.dt", "empty list"}},
      {base + "seeds: []\n", "", {"seeds", "empty list"}},
      {base + "parameters:\n  simulation.dt: 0.001\n", "", {"simulation.dt", "must be a list"}},
      {"base: [missing.yaml]\n", "", {"base", "missing.yaml", "not found"}},
      {"parameters:\n  simulation.dt: [0.001]\n", "", {"base", "required"}},
      {base + "set: {output.frames_evry: 0}\n",
       "",
       {"set", "output.frames_evry", "did you mean 'output.frames_every'"}},
      {base + "parameters:\n  simulation.dt: [0.001]\nexclude:\n  - {simulation.dt: 0.002}\n",
       "",
       {"exclude[0].simulation.dt", "'0.002' is not one of the swept values"}},
      {base + "parameters:\n  simulation.dt: [0.001, -1]\n",
       "",
       {"run sealed_goal__simulation.dt=-1", "simulation.dt"}},
      {base + "seeds: [1]\n", "--shard 3/2", {"--shard", "3/2"}},
      {base + "seeds: [1]\n", "--shard 0/2", {"--shard", "0/2"}},
      {base + "seeds: [1]\n", "--shard 1/0", {"--shard", "1/0"}},
      {base + "seeds: [1]\n", "--shard two", {"--shard", "two"}},
      {base + "seeds: [1]\n", "--jobs 0", {"--jobs"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path sweep = writeFile(dir / ("bad" + std::to_string(i) + ".yaml"), cases[i].sweep);
    const fs::path out = dir / ("out" + std::to_string(i));
    const Output r =
        runSoftpath("sweep " + sweep.string() + " --out " + out.string() + " " + cases[i].options);
    EXPECT_EQ(r.code, 2) << cases[i].sweep << cases[i].options << "\n" << r.text;
    for (const auto& part : cases[i].message)
      EXPECT_TRUE(contains(r.text, part)) << "'" << part << "' not in: " << r.text;
    EXPECT_FALSE(fs::exists(out)) << "bad input must run nothing: " << cases[i].sweep;
    EXPECT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), 1) << "one message: " << r.text;
  }
  EXPECT_EQ(runSoftpath("sweep " + (dir / "nowhere.yaml").string()).code, 2);
}

TEST(Sweep, RunThatExitsTwoMakesTheSweepExitOne) {
  // The second start lies inside the box's top wall: the config loads, the run itself rejects it.
  const Scratch scratch("error");
  const fs::path& dir = scratch.path;
  const fs::path sweep =
      writeFile(dir / "sweep.yaml",
                "base: " + kSealed + "\nparameters:\n  robot.start: [[0, 0, 3], [0, 0, 1.35]]\n");
  const Output r = runSoftpath("sweep " + sweep.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.text;
  EXPECT_TRUE(contains(r.text, "exit code 2")) << r.text;
  EXPECT_TRUE(contains(r.text, "inside an obstacle")) << r.text;
  const Csv csv = readCsv(dir / "out" / "results.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.cell(0, "exit_code"), "1");
  EXPECT_EQ(csv.cell(1, "exit_code"), "2");
  EXPECT_EQ(csv.cell(1, "success"), "");
  EXPECT_EQ(csv.cell(1, "robot.start"), "[0, 0, 1.35]");
  // Run ids with characters a file name should not hold are made safe.
  for (const auto& row : csv.rows)
    EXPECT_TRUE(std::regex_match(row[0], std::regex("[-A-Za-z0-9._=+]+"))) << row[0];
}

TEST(Sweep, OmplLogParsesWithOnePlannerPerCombination) {
  const Scratch scratch("ompl");
  const fs::path& dir = scratch.path;
  const fs::path sweep =
      writeFile(dir / "sweep.yaml", "name: bic\nbase: " + kBallInCup +
                                        "\nseeds: [1, 2]\n"
                                        "parameters:\n  simulation.dt: [0.0025, 0.005]\n"
                                        "set: {output.frames_every: 0}\n");
  const Output r =
      runSoftpath("sweep " + sweep.string() + " --out " + (dir / "out").string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.text;
  const fs::path log = dir / "out" / "results.ompl.log";
  ASSERT_TRUE(fs::exists(log));

  // The reader follows ompl_benchmark_statistics.py line by line, into SQLite.
  const std::string cmd = "python3 " + kSource + "/tests/experiments/ompl_log_reader.py " +
                          log.string() + " > " + (dir / "log.json").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << readFile(log);
  const auto j = nlohmann::json::parse(readFile(dir / "log.json"));
  EXPECT_EQ(j["experiment"], "bic");
  EXPECT_EQ(j["runcount"], 2);
  ASSERT_EQ(j["planners"].size(), 2u);
  EXPECT_EQ(j["planners"][0]["name"], "softpath_dt0.0025");
  EXPECT_EQ(j["planners"][1]["name"], "softpath_dt0.005");
  EXPECT_EQ(j["planners"][0]["settings"], "simulation.dt = 0.0025\n;");
  for (const auto& p : j["planners"]) {
    EXPECT_EQ(p["runs"], 2);
    EXPECT_EQ(p["properties"]["time"], "REAL");
    EXPECT_EQ(p["properties"]["solved"], "BOOLEAN");
    EXPECT_EQ(p["properties"]["steps"], "INTEGER");
  }
  const auto& stops = j["enums"]["stopped"];
  ASSERT_EQ(j["runs"].size(), 4u);
  const Csv csv = readCsv(dir / "out" / "results.csv");
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& run = j["runs"][i];
    EXPECT_EQ(run["plannerid"], i < 2 ? 1 : 2);
    EXPECT_EQ(run["seed"], i % 2 + 1);
    EXPECT_GT(run["time"].get<double>(), 0);
    EXPECT_EQ(run["solved"].get<int>() == 1, csv.cell(i, "success") == "true");
    EXPECT_EQ(stops[run["stopped"].get<int>()], csv.cell(i, "stopped"));
    EXPECT_EQ(std::to_string(run["steps"].get<int>()), csv.cell(i, "timing.steps"));
    EXPECT_EQ(run["exit_code"], std::stoi(csv.cell(i, "exit_code")));
  }
  EXPECT_EQ(csv.cell(0, "success"), "true") << "Ball in Cup at the default dt reaches the goal";

  // And OMPL's own script, where installed (Debian's ompl-demos, scripts/install-deps.sh).
  const std::string ompl_script = "/usr/bin/ompl_benchmark_statistics";
  if (!fs::exists(ompl_script)) GTEST_SKIP() << "no " << ompl_script << " to read the log with";
  const fs::path db = dir / "benchmark.db";
  ASSERT_EQ(
      std::system(
          (ompl_script + " " + log.string() + " -d " + db.string() + " > /dev/null 2>&1").c_str()),
      0);
  const std::string query =
      "/usr/bin/python3 -c \"import sqlite3; c = sqlite3.connect('" + db.string() +
      "'); print(*[c.execute(q).fetchone()[0] for q in ['SELECT count(*) FROM plannerConfigs', "
      "'SELECT count(*) FROM runs', 'SELECT sum(solved) FROM runs', "
      "'SELECT runcount FROM experiments']])\" > " +
      (dir / "db.txt").string();
  ASSERT_EQ(std::system(query.c_str()), 0);
  int solved = 0;
  for (std::size_t i = 0; i < 4; ++i) solved += csv.cell(i, "success") == "true";
  EXPECT_EQ(readFile(dir / "db.txt"), "2 4 " + std::to_string(solved) + " 2\n");
}

TEST(Sweep, PlotScriptChartsTheResults) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no matplotlib for /usr/bin/python3 (scripts/install-deps.sh installs "
                    "python3-matplotlib)";
  const Scratch scratch("plot");
  const fs::path& dir = scratch.path;
  const fs::path sweep = writeFile(dir / "sweep.yaml", sealedSweep("plot"));
  ASSERT_EQ(
      runSoftpath("sweep " + sweep.string() + " --out " + (dir / "out").string() + " --jobs 2")
          .code,
      0);
  const std::string cmd =
      kSource + "/experiments/plot_sweep.py " + (dir / "out" / "results.csv").string() + " --out " +
      (dir / "chart.png").string() + " --table > " + (dir / "table.md").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string png = readFile(dir / "chart.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  std::istringstream table(readFile(dir / "table.md"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(table, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 2u + 5u) << "header, rule, one line per combination without its seed";
  EXPECT_EQ(lines[0].rfind("| planner | milestones | neighbors | runs | success |", 0), 0u)
      << lines[0];
  EXPECT_TRUE(contains(lines[2], "| prm | 100 | 8 | 2 | 0/2 |")) << lines[2];
}
