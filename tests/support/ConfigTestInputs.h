#pragma once
// The config loader tests' inputs: a scratch folder with the mesh files their configs name, the
// example config of docs/design.md, a minimal config, and parsing helpers.
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"

namespace softpath::config_test {

namespace fs = std::filesystem;
using core::ExperimentConfig;
using core::InputError;

inline void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A scratch folder for the whole test program with the mesh files the configs refer to (the
// loader only checks that they exist).
class Scratch {
 public:
  Scratch() {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("softpath_cfg_test_" + std::to_string(rd()));
    fs::create_directories(dir_);
    writeFile(dir_ / "meshes" / "cup.obj", "v 0 0 0\n");
    writeFile(dir_ / "meshes" / "robot.obj", "v 0 0 0\n");
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

inline const fs::path& scratch() {
  static Scratch s;
  return s.dir();
}

// The example config of docs/design.md#the-config-file, verbatim.
inline const char* const kContractExample = R"(name: ball_in_cup                  # required
seed: 1
workspace: {min: [-5, -5, -1], max: [5, 5, 8]}    # required: roadmap sampling bounds
obstacles:                          # rigid and static, any number, in world coordinates
  - mesh: meshes/cup.obj            # OBJ, OFF, STL or PLY
    scale: 1.0
    translate: [0, 0, 0]
    rotate_deg: [0, 0, 0]           # XYZ Euler angles
  - sphere: {center: [0, 0, 3], radius: 0.5, subdivisions: 3}
  - box: {min: [1, 1, 0], max: [2, 2, 1]}
robot:
  shape:                            # one of: icosphere, cylinder, mesh (closed, oriented)
    icosphere: {radius: 1.0, subdivisions: 2}
    # cylinder: {radius: 0.5, length: 3.0, segments: 24, rings: 14, axis: [1, 0, 0]}
    # mesh: meshes/robot.obj
  start: [0, 0, 6]                  # required: centroid at the start
  goal: [0, 0, 1]                   # required: centroid at the goal
  mass: 1.0                         # total, spread over the nodes by lumped area
  springs: {stiffness: 200.0, damping: 2.0}
  pressure: {nRT: auto}             # gauge pressure nRT/V - nRT/V0: the rest shape is in
                                    # equilibrium; auto picks nRT from the spring stiffness and size
  limits: {max_strain: 0.35, max_pressure_change: 0.25}
roadmap:
  planner: prm                      # prm | prm_star | lazy_prm (and more as added)
  milestones: 400
  neighbors: 10
  clearance_weight: 0.0             # >0 weights links by distance to obstacles (minimal-energy paths)
simulation:
  integrator: implicit_euler        # explicit | implicit_euler | cvode
  linear_solver: cholmod            # cholmod | ldlt | cg | klu (cvode)
  dt: 0.005
  max_steps: 20000
  goal_tolerance: 0.1
  path_gain: 40.0                   # soft path-following constraint
volume:
  method: local_pressure            # local_pressure | global_nlopt
  tolerance: 0.02                   # relative |V - V0| / V0 for global_nlopt
contact:
  tolerance: 0.01                   # within this distance counts as contact
output:
  frames_every: 10                  # 0: no frames
)";

// Seven lines; lines appended after it start at line 8, and indented ones continue `robot`.
inline const std::string kMinimal =
    "name: t\n"
    "workspace:\n"
    "  min: [-5, -5, -5]\n"
    "  max: [5, 5, 5]\n"
    "robot:\n"
    "  start: [0, 0, 0]\n"
    "  goal: [1, 1, 1]\n";

inline ExperimentConfig parse(const std::string& yaml,
                              const std::vector<std::string>& overrides = {}) {
  return experiments::parseConfig(yaml, "t.yaml", scratch().string(), overrides);
}

// The InputError message, or a marker that makes every expectation on it fail.
inline std::string errorOf(const std::string& yaml,
                           const std::vector<std::string>& overrides = {}) {
  try {
    parse(yaml, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<accepted>";
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace softpath::config_test
