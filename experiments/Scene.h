#pragma once
// The physical scene of an experiment: the obstacles in world coordinates and the robot's rest
// surface, built from the config (meshes loaded and cleaned, primitives generated). The runner
// places the robot with its mass centroid at robot.start.
#include <string>
#include <vector>

#include "core/Config.h"
#include "core/Rod.h"
#include "core/TriangleMesh.h"
#include "geometry/MeshIO.h"

namespace softpath::experiments {

struct SceneParts {
  std::vector<core::TriangleMesh> obstacles;  // one per config entry, world coordinates
  std::vector<std::string> obstacle_labels;   // "obstacles[0] (cup)", for messages
  core::TriangleMesh robot;  // rest shape as generated or loaded; a rod's nodes, no faces
  std::vector<geometry::MeshLoadReport> reports;  // of every mesh file loaded
  int obstacleTriangles() const;
};

// Throws core::InputError naming the key (obstacles[i].mesh, robot.shape...) on bad input.
SceneParts buildScene(const core::ExperimentConfig& cfg);

// robot.shape.rod as a straight rod whose mass centroid (its midpoint) is at `centre`.
core::RodParams rodParams(const core::ExperimentConfig& cfg, const Eigen::Vector3d& centre);

// Rotation from XYZ Euler angles in degrees (x first).
Eigen::Matrix3d eulerXyzDegrees(const Eigen::Vector3d& deg);

}  // namespace softpath::experiments
