// softpath: the command line (docs/usage.md). Bad input of any kind ends with one message and exit
// code 2; planning outcomes are 0 (goal reached) or 1 (honest failure).
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/ConfigReference.h"
#include "experiments/Experiment.h"
#include "experiments/JsonForms.h"
#include "experiments/SelfExecutable.h"
#include "experiments/SlurmArray.h"
#include "experiments/StopSignals.h"
#include "experiments/Sweep.h"
#include "experiments/Viewer.h"
#include "geometry/ExactVolume.h"
#include "solvers/ThreadPinning.h"

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void onSignal(int) { g_interrupted.store(true); }

// SIGINT, SIGTERM and SIGHUP blocked before anything else runs, the shared libraries'
// initialisers included (a preinit function of the executable runs first): one that arrives in
// the first milliseconds stays pending until main() catches it, instead of killing the process
// before it has written anything.
extern "C" void blockStopSignalsEarly(int, char**, char**) {
  softpath::experiments::blockStopSignals();
}
__attribute__((section(".preinit_array"),
               used)) void (*kBlockStopSignalsEarly)(int, char**, char**) = blockStopSignalsEarly;

// SIGINT, SIGTERM and SIGHUP end a run at its next step (docs/usage.md). They are blocked from the
// first instruction (the launcher, launch.cpp, and blockStopSignalsEarly above) across the
// thread-pinning restart below, and a sweep starts its runs with them blocked (SweepRunner.cpp):
// one that arrives before a command takes it stays pending instead of killing the process before it
// has written anything.
using softpath::experiments::kStopSignals;
sigset_t stopSignals() { return softpath::experiments::stopSignalSet(); }
// restart: with SA_RESTART, so that file writes go on undisturbed; without, so that a signal
// wakes a wait (for runs, children, connections) to look at g_interrupted.
void catchStopSignals(bool restart) {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = restart ? SA_RESTART : 0;
  for (int sig : kStopSignals) sigaction(sig, &sa, nullptr);
  const sigset_t s = stopSignals();
  sigprocmask(SIG_UNBLOCK, &s, nullptr);
}
// `run` keeps them blocked in every thread and takes them in a thread of its own (sigwait): no
// library can catch them then. METIS, under CHOLMOD's ordering, installs its own SIGTERM handler
// around every analysis and restores ours with System V semantics (reset after one signal), so a
// handler alone lost the signal, or the process, in those moments.
void watchStopSignals() {
  std::thread([] {
    const sigset_t s = stopSignals();
    for (int sig = 0;;)
      if (sigwait(&s, &sig) == 0) g_interrupted.store(true);
  }).detach();
}
// validate, scenes and --slurm have no partial output to save: the default action, and a signal
// that came meanwhile ends the process as it would have.
void defaultStopSignals() {
  for (int sig : kStopSignals) std::signal(sig, SIG_DFL);
  const sigset_t s = stopSignals();
  sigprocmask(SIG_UNBLOCK, &s, nullptr);
}

namespace fs = std::filesystem;
using namespace softpath;

fs::path scenesDir() {
  if (const char* env = std::getenv("SOFTPATH_EXPERIMENTS")) return env;
  return fs::path(SOFTPATH_SOURCE_DIR) / "experiments";
}

// --seed as the config's `seed` takes it: a decimal integer in [0, 2147483647], so that
// `--seed 0x10` and `--set seed=0x10` are both refused, with the real range in the message.
std::string checkedSeed(const std::string& text) {
  const bool digits =
      !text.empty() && text.size() <= 10 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || std::stoll(text) > 2147483647LL)
    throw core::InputError("--seed '" + text + "': expected a decimal integer in [0, 2147483647]");
  return text;
}

int cmdRun(const std::string& config_path, const std::string& out, const std::string& seed,
           const std::vector<std::string>& sets, bool quiet) {
  std::vector<std::string> overrides = sets;
  if (!seed.empty()) overrides.push_back("seed=" + checkedSeed(seed));
  core::ExperimentConfig cfg = experiments::loadConfig(config_path, overrides);
  experiments::PreparedExperiment e = experiments::prepareExperiment(cfg);
  for (const auto& w : e.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  experiments::RunOptions opt;
  opt.out_dir = out.empty() ? (fs::path("out") / cfg.name).string() : out;
  opt.progress = !quiet && isatty(STDOUT_FILENO);
  opt.interrupt = &g_interrupted;  // pending since the first instruction, taken by watchStopSignals
  const experiments::RunSummary s = experiments::runExperiment(e, opt);
  std::printf("%s\n", s.line.c_str());
  return s.exit_code;
}

int cmdSweep(const std::string& sweep_path, const std::string& out, const std::string& shard,
             int jobs, bool quiet) {
  experiments::SweepOptions opt;
  // Options first, then the whole sweep file: bad input of either kind runs nothing.
  if (!shard.empty()) opt.shard = experiments::parseShard(shard);
  if (jobs < 1) throw core::InputError("--jobs " + std::to_string(jobs) + ": must be at least 1");
  opt.jobs = jobs;
  catchStopSignals(
      false);  // so that Ctrl-C ends the checking of the runs and wakes the wait for them
  opt.progress = !quiet && isatty(STDOUT_FILENO);
  const experiments::SweepPlan plan =
      experiments::loadSweep(sweep_path, &g_interrupted, opt.progress);
  opt.out_dir = out;
  opt.interrupt = &g_interrupted;
  const experiments::SweepSummary s = experiments::runSweep(plan, opt);
  std::printf("%s\n", s.line.c_str());
  return s.exit_code;
}

// A signal while viewer.html is written lets it finish (it is written whole or not at all) and
// then ends with exit 1; while serving, it is the way to stop, and ends with exit 0
// (docs/viewer.md).
int cmdView(const std::string& dir, bool serve, int port) {
  catchStopSignals(true);
  const fs::path html = experiments::writeViewer(dir);
  std::printf("wrote %s\n", html.string().c_str());
  if (g_interrupted.load()) {
    std::fprintf(stderr, "interrupted\n");
    return 1;
  }
  if (!serve) return 0;
  catchStopSignals(false);  // so that Ctrl-C wakes the server from waiting for a connection
  experiments::serveFile(html, port, &g_interrupted);
  // Serving ends only by a signal; like every interrupted command it exits 1 (viewer.html is
  // complete: it was written before serving began).
  std::fprintf(stderr, "interrupted: stopped serving %s\n", html.string().c_str());
  return 1;
}

int cmdValidate(const std::string& config_path) {
  core::ExperimentConfig cfg = experiments::loadConfig(config_path);
  experiments::PreparedExperiment e = experiments::prepareExperiment(cfg);
  std::printf("config %s: valid\n", config_path.c_str());
  for (std::size_t i = 0; i < e.scene.obstacles.size(); ++i) {
    const auto& m = e.scene.obstacles[i];
    std::printf("  %s: %d triangles, %d vertices, volume %.6g\n",
                e.scene.obstacle_labels[i].c_str(), m.numFaces(), m.numVertices(),
                geometry::exactVolume(m));
  }
  for (const auto& r : e.scene.reports)
    std::printf(
        "  mesh %s: %d -> %d faces, merged %d vertices, removed %d degenerate and %d duplicate "
        "faces, "
        "flipped %d faces, reoriented %d of %d components, %s\n",
        r.path.c_str(), r.input_faces, r.input_faces - r.removed_degenerate - r.removed_duplicate,
        r.merged_vertices, r.removed_degenerate, r.removed_duplicate, r.flipped_faces,
        r.reoriented_components, r.components, r.closed ? "closed" : "open");
  std::printf(
      "  obstacles: %d triangles in all, %s\n", e.obstacles.numTriangles(),
      e.obstacles.closed() ? "closed" : "not closed (inside tests fall back to surface distance)");
  const auto& robot = *e.robot;
  if (robot.isRod()) {
    const core::RodMaterial& m = robot.rodMaterial();
    std::printf("  robot: a rod of %d segments, radius %.4g, EA %g, EI %g, mass %g\n",
                robot.numNodes() - 1, m.radius, m.stretch_stiffness, m.bending_stiffness,
                robot.totalMass());
  } else {
    std::printf(
        "  robot: %d nodes, %d triangles, %d springs (%d on edges), volume %.6g (exact %.6g), "
        "radius "
        "%.4g, mass %g\n",
        robot.numNodes(), static_cast<int>(robot.faces().rows()),
        static_cast<int>(robot.springs().size()), robot.numEdgeSprings(), robot.restVolume(),
        geometry::exactVolume(robot.surface(robot.restPositions())), robot.characteristicRadius(),
        robot.totalMass());
  }
  std::printf("  resolved: %s\n", experiments::resolvedToJson(e.resolved).dump().c_str());
  for (const auto& w : e.warnings) std::printf("  warning: %s\n", w.c_str());
  return 0;
}

int cmdScenes() {
  const fs::path dir = scenesDir();
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    if (first.rfind("#", 0) == 0)
      first = first.substr(first.find_first_not_of("# "));
    else
      first.clear();
    // Sweep files (docs/sweeps.md) live beside the configs: they name a `base`, configs never do.
    bool sweep = false;
    for (std::string line; !sweep && std::getline(in, line);) sweep = line.rfind("base:", 0) == 0;
    std::printf("%-28s %s%s\n", f.string().c_str(), sweep ? "[sweep] " : "", first.c_str());
  }
  return 0;
}

// OpenBLAS and OpenMP size their thread pools when the libraries load, before main: restart once
// with one thread each unless the user chose otherwise (solvers/ThreadPinning.h).
void pinLibraryThreads(char** argv) {
  if (!solvers::pinThreadsInEnvironment()) return;
  const std::string self = experiments::selfExecutable();
  if (self.empty()) return;
  execv(self.c_str(), argv);  // returns only on failure: then run as we are
}

}  // namespace

// CLI11 reads an unknown first word as an extra argument and says only "A subcommand is
// required": name the word and the subcommands instead.
void checkSubcommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return;
  const std::string word = argv[1];
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == word) return;
    if (sub->get_description().empty()) continue;  // hidden: config-reference
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  throw core::InputError("unknown subcommand '" + word + "'; one of: " + names +
                         " (softpath --help)");
}

// CLI11's own message ("config is required", "The following argument was not expected: b"),
// with the error: prefix of every other message and the subcommand whose --help tells more.
std::string parseErrorMessage(CLI::App& app, int argc, char** argv, const CLI::ParseError& e) {
  std::string what = e.what();
  if (!what.empty()) what[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(what[0])));
  std::string sub;
  if (argc >= 2)
    for (const CLI::App* s : app.get_subcommands({}))
      if (s->get_name() == argv[1]) sub = s->get_name();
  if (sub.empty()) return what + " (softpath --help lists the subcommands)";
  return "softpath " + sub + ": " + what + " (softpath " + sub + " --help)";
}

// An --out or out_dir given as the empty string names no directory (the default is used only
// when the option is absent).
void checkOutGiven(const CLI::App* sub, const std::string& name, const std::string& out) {
  if (sub->parsed() && sub->count(name) > 0 && out.empty())
    throw core::InputError(name + " '': an empty path names no directory");
}

namespace {

// The subcommands, their options and where the parser puts them.
struct CommandLine {
  std::string config_path, out, seed;
  std::vector<std::string> sets;
  bool quiet = false;
  std::string shard;
  int jobs = 1;
  experiments::SlurmOptions slurm;  // docs/cluster.md
  bool serve = false;
  int port = 8000;
  std::string fig_frames = "0,25%,50%,75%,100%", fig_size = "1200x800";
  bool write_reference = false;
  CLI::App *run = nullptr, *validate = nullptr, *sweep = nullptr, *view = nullptr,
           *figures = nullptr, *reference = nullptr;
};

void addRunCommands(CLI::App& app, CommandLine& c) {
  c.run =
      app.add_subcommand("run", "run one experiment: roadmap, path estimate, simulation, output");
  c.run->add_option("config", c.config_path, "experiment config (YAML)")->required();
  c.run->add_option("--out", c.out, "output directory (default out/<name>)");
  c.run->add_option("--seed", c.seed,
                    "random seed in [0, 2147483647] (overrides the config's seed)");
  c.run->add_option("--set", c.sets,
                    "override a config key: --set simulation.dt=0.001 (repeatable)");
  c.run->add_flag("--quiet", c.quiet, "no progress line");

  c.validate =
      app.add_subcommand("validate", "load and check a config and its meshes; run nothing");
  c.validate->add_option("config", c.config_path, "experiment config (YAML)")->required();

  auto* sweep = c.sweep = app.add_subcommand(
      "sweep", "run the cross product of parameter lists over base configs (docs/sweeps.md)");
  sweep->add_option("sweep", c.config_path, "sweep file (YAML)")->required();
  sweep->add_option("--out", c.out, "output directory (default out/<sweep name>)");
  sweep->add_option("--shard", c.shard,
                    "run only shard K of N: the runs i with i % N == K-1 (e.g. 2/4)");
  sweep->add_option("--jobs", c.jobs, "runs at once (default 1)");
  sweep->add_flag("--quiet", c.quiet, "no progress line");
  sweep->add_flag("--slurm", c.slurm.submit,
                  "submit the sweep to Slurm as a job array, one task per shard");
  sweep->add_flag("--merge", c.slurm.merge,
                  "merge the shards' runs in --out into one table, report missing ones");
  sweep->add_option("--shards", c.slurm.shards,
                    "array tasks for --slurm (default one per run, at most 1000)");
  sweep->add_option("--partition", c.slurm.partition, "Slurm partition for --slurm");
  sweep->add_option("--time", c.slurm.time,
                    "Slurm time limit per array task for --slurm (e.g. 2:00:00)");
  sweep->add_option("--array-parallel", c.slurm.array_parallel,
                    "at most M array tasks at once for --slurm");
  sweep->add_flag("--dry-run", c.slurm.dry_run, "print the --slurm job script, submit nothing");

  app.add_subcommand("scenes", "list the built-in experiment configs");
}

void addOutputCommands(CLI::App& app, CommandLine& c) {
  c.view = app.add_subcommand(
      "view", "write OUT_DIR/viewer.html, a self-contained viewer of a run (docs/viewer.md)");
  c.view->add_option("out_dir", c.out, "a run's output directory")->required();
  c.view->add_flag("--serve", c.serve, "also serve viewer.html on 127.0.0.1 until Ctrl-C");
  c.view->add_option("--port", c.port, "port for --serve (0: any free port; default 8000)");

  c.figures = app.add_subcommand(
      "figures", "render PNG snapshots of a run through headless Chromium (docs/viewer.md)");
  c.figures->add_option("out_dir", c.out, "a run's output directory")->required();
  c.figures->add_option(
      "--frames", c.fig_frames,
      "frame indices or percentages along the frames (default 0,25%,50%,75%,100%)");
  c.figures->add_option("--size", c.fig_size, "image size WIDTHxHEIGHT (default 1200x800)");

  // Hidden (no help text): docs/config-reference.md's generated tables, checked or rewritten.
  c.reference = app.add_subcommand("config-reference", "");
  c.reference->add_option("page", c.config_path, "the config reference page")->required();
  c.reference->add_flag("--write", c.write_reference, "regenerate its tables");
}

// Runs the parsed subcommand; its exit code.
int runCommand(CommandLine& c) {
  if (c.run->parsed()) {
    watchStopSignals();
    return cmdRun(c.config_path, c.out, c.seed, c.sets, c.quiet);
  }
  if (!(c.sweep->parsed() && !c.slurm.any()) && !c.view->parsed() && !c.figures->parsed())
    defaultStopSignals();
  if (c.validate->parsed()) return cmdValidate(c.config_path);
  if (c.sweep->parsed() && c.slurm.any())
    return experiments::slurmSweep({c.config_path, c.out, c.shard, c.jobs, "", c.slurm});
  if (c.sweep->parsed()) return cmdSweep(c.config_path, c.out, c.shard, c.jobs, c.quiet);
  if (c.view->parsed()) return cmdView(c.out, c.serve, c.port);
  if (c.figures->parsed()) {
    catchStopSignals(false);  // so that a signal wakes the wait for the renderer
    return experiments::writeFigures(c.out, c.fig_frames, c.fig_size, &g_interrupted);
  }
  if (c.reference->parsed())
    return experiments::configReferenceCommand(c.config_path, c.write_reference);
  return cmdScenes();
}

}  // namespace

int main(int argc, char** argv) {
  const sigset_t stop = stopSignals();
  sigprocmask(SIG_BLOCK, &stop, nullptr);
  pinLibraryThreads(argv);
  // A file size limit (ulimit -f) then fails the write with EFBIG, reported like a full disk,
  // instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"softpath: constraint-based motion planning of deformable robots"};
  app.require_subcommand(1);
  CommandLine c;
  addRunCommands(app, c);
  addOutputCommands(app, c);
  try {
    checkSubcommand(app, argc, argv);
    app.parse(argc, argv);
    checkOutGiven(c.run, "--out", c.out);
    checkOutGiven(c.sweep, "--out", c.out);
    checkOutGiven(c.view, "out_dir", c.out);
    checkOutGiven(c.figures, "out_dir", c.out);
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "error: %s\n", parseErrorMessage(app, argc, argv, e).c_str());
    return 2;
  }
  try {
    return runCommand(c);
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const core::IoError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const core::Interrupted& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    // Not a bug: the input asked for more memory than there is (or than ulimit -v allows).
    std::fprintf(
        stderr,
        "error: out of memory (the limits in docs/failure-modes.md#limits keep most inputs "
        "far below it; a smaller roadmap, robot or scene needs less)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 3;
  }
}
