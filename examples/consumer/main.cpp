// consumer CONFIG OUT_DIR [key.path=value ...]: loads a softpath config with overrides, runs it
// into OUT_DIR as `softpath run` does, and prints the run's summary line and the number of steps
// its per-step callback saw. Exit code 0 goal reached, 1 failed, 2 bad input.
#include <cstdio>
#include <string>
#include <vector>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/Experiment.h"

int main(int argc, char** argv) {
  namespace sx = softpath::experiments;
  if (argc < 3) {
    std::fprintf(stderr, "usage: consumer CONFIG OUT_DIR [key.path=value ...]\n");
    return 2;
  }
  try {
    sx::PreparedExperiment experiment = sx::prepareExperiment(
        sx::loadConfig(argv[1], std::vector<std::string>(argv + 3, argv + argc)));
    sx::RunOptions options;
    options.out_dir = argv[2];
    int steps = 0;
    options.on_step = [&steps](const softpath::planning::StepRecord&) { ++steps; };
    const sx::RunSummary summary = sx::runExperiment(experiment, options);
    std::printf("%s\ncallback steps %d\n", summary.line.c_str(), steps);
    return summary.exit_code;
  } catch (const softpath::core::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
