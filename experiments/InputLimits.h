#pragma once
// Checks of a config against what a run can compute with, made where `run` and `validate` share
// them (prepareExperiment), so that validate refuses what run could not do
// (docs/failure-modes.md#limits).
#include <Eigen/Core>

#include "core/Config.h"
#include "experiments/Scene.h"

namespace softpath::experiments {

// What a config asks to allocate, estimated before anything is: the roadmap's first milestones and
// neighbours, the obstacles' count and triangles (meshes estimated from their file size), the
// robot's nodes. Throws core::InputError naming the key and the limit.
void checkConfigSize(const core::ExperimentConfig& cfg);

// Workspace corners, start and goal within +-core::kMaxCoordinate, and a workspace whose extent
// and volume are finite. Throws core::InputError naming the key.
void checkConfigMagnitudes(const core::ExperimentConfig& cfg);

// Every obstacle as placed (scaled, moved) and the robot within +-core::kMaxCoordinate.
void checkSceneMagnitudes(const core::ExperimentConfig& cfg, const SceneParts& scene);

// A robot wider than the workspace along some axis fits nowhere in it: the run could only report
// it as diverged at its first step.
void checkRobotFitsWorkspace(const core::ExperimentConfig& cfg,
                             const Eigen::Vector3d& robot_extent);

}  // namespace softpath::experiments
