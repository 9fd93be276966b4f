#pragma once
// One experiment, prepared from its config: the scene built, the robot's network and gas set up,
// every "auto" parameter resolved against the robot's size and mass, and the start and goal
// checked against the obstacles. Shared by `softpath run` and `softpath validate`.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "core/Config.h"
#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "experiments/Scene.h"
#include "geometry/ObstacleMotion.h"
#include "geometry/ObstacleSet.h"
#include "planning/PathQuery.h"

namespace softpath::experiments {

// The numbers the simulation actually uses, after "auto" is resolved (written to result.json;
// resolvedToJson in experiments/JsonForms.h).
struct ResolvedParameters {
  double mass = 0;            // robot.mass (auto: density x thickness x surface area)
  double radius = 0;          // characteristic radius R of the robot (sphere of its volume)
  double edge_stiffness = 0;  // springs.stiffness * mass
  double nRT = 0;
  double goal_tolerance = 0, contact_tolerance = 0, lookahead = 0, path_damping = 0;
  double explicit_dt_limit = 0;    // largest stable dt of the explicit integrator (estimate)
  double atol = 0;                 // cvode's absolute position tolerance (simulation.atol)
  double centering_distance = 0;   // roadmap.centering_distance
  double prune_radius = 0;         // simulation.prune_radius
  double sampler_distance = 0;     // roadmap.sampler_distance
  double retract_distance = 0;     // roadmap.retract_distance
  double squeeze_radius = 0;       // roadmap.squeeze_radius (auto: the robot's half thickness)
  double stretch_modulus = 0;      // membrane model: Young's modulus x thickness [N/L]; 0: springs
  double friction_kinetic = 0;     // contact.friction.kinetic (auto: the static coefficient)
  double friction_slip_speed = 0;  // contact.friction.slip_speed (auto: 0.01 R/s); 0: no friction
};

struct PreparedExperiment {
  core::ExperimentConfig config;
  SceneParts scene;
  geometry::ObstacleSet obstacles;               // the static ones (the roadmap's)
  std::vector<geometry::MovingObstacle> moving;  // those with a motion, in their rest frames
  std::unique_ptr<core::SpringNetwork> robot;    // rest positions placed at robot.start
  std::unique_ptr<core::PressureModel> gas;
  ResolvedParameters resolved;
  std::vector<std::string> warnings;
  planning::PathQueryParams pathQueryParams() const;
};

// Throws core::InputError on bad input (names the key).
PreparedExperiment prepareExperiment(const core::ExperimentConfig& cfg);

struct RunOptions {
  std::string out_dir;
  bool progress = false;  // a progress line on the terminal
  const std::atomic<bool>* interrupt = nullptr;
  // Called after each step's log row and frame are written, on the thread that runs; to stop the
  // run, set *interrupt (it ends as a signal does: "interrupted", output written).
  std::function<void(const planning::StepRecord&)> on_step;
};

struct RunSummary {
  int exit_code = 1;        // 0 goal reached, 1 honest failure
  std::string result_json;  // result.json's text
  std::string line;         // one-line summary
};

// Runs roadmap, path estimate, simulation; writes the output directory
// (docs/design.md#output).
RunSummary runExperiment(PreparedExperiment& experiment, const RunOptions& options);

}  // namespace softpath::experiments
