#include "experiments/InputLimits.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/Error.h"
#include "core/InputLimits.h"

namespace softpath::experiments {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void checkPoint(const core::ExperimentConfig& cfg, const std::string& key, const Eigen::Vector3d& p) {
  if (p.cwiseAbs().maxCoeff() <= core::kMaxCoordinate) return;
  throw core::InputError(cfg.where(key) + ": [" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) +
                         "] has a coordinate beyond the limit of 1e12; use a smaller length unit");
}

double largestCoordinate(const core::TriangleMesh& m) { return m.V.size() == 0 ? 0.0 : m.V.cwiseAbs().maxCoeff(); }

}  // namespace

void checkConfigMagnitudes(const core::ExperimentConfig& cfg) {
  checkPoint(cfg, "workspace", cfg.workspace.min);
  checkPoint(cfg, "workspace", cfg.workspace.max);
  checkPoint(cfg, "robot.start", cfg.robot.start);
  checkPoint(cfg, "robot.goal", cfg.robot.goal);
  // Within the limit the extent (at most 2e12) and its volume (8e36) are finite.
}

void checkSceneMagnitudes(const core::ExperimentConfig& cfg, const SceneParts& scene) {
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const double m = largestCoordinate(scene.obstacles[i]);
    if (m <= core::kMaxCoordinate) continue;  // NaN compares false: a non-finite one is refused
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    throw core::InputError(cfg.where(key) + ": " + scene.obstacle_labels[i] + " as placed reaches a coordinate of " +
                           num(m) + ", beyond the limit of 1e12; check its scale, translate and size");
  }
  if (!(largestCoordinate(scene.robot) <= core::kMaxCoordinate))
    throw core::InputError(cfg.where("robot.shape") + ": the robot reaches a coordinate of " +
                           num(largestCoordinate(scene.robot)) + ", beyond the limit of 1e12");
}

void checkRobotFitsWorkspace(const core::ExperimentConfig& cfg, const Eigen::Vector3d& robot_extent) {
  const Eigen::Vector3d ws = cfg.workspace.max - cfg.workspace.min;
  for (int k = 0; k < 3; ++k)
    if (robot_extent[k] > ws[k])
      throw core::InputError(cfg.where("robot.shape") + ": the robot is " + num(robot_extent.x()) + " x " +
                             num(robot_extent.y()) + " x " + num(robot_extent.z()) + ", wider than the workspace (" +
                             num(ws.x()) + " x " + num(ws.y()) + " x " + num(ws.z()) + ") along " +
                             std::string(1, "xyz"[k]) + ": it fits nowhere in it; make the robot smaller or the "
                             "workspace larger");
}

}  // namespace softpath::experiments
