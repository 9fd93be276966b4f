#pragma once
// The key tables of the config sections geometry owns (core/ConfigFields.h): the obstacle kinds
// (a mesh file, or a sphere, box or cup made here) and the robot's rest shapes (an icosphere, a
// cylinder, a mesh file, or an open rod). Each alternative is a table of its own; which
// alternatives a section holds is listed in experiments/ConfigAlternatives.cpp.
#include "core/ConfigFields.h"

namespace softpath::geometry {

// Keeps generated meshes to a size that fits in memory and time (a typo such as 24000 segments
// would otherwise look like a hang).
constexpr long long kMaxSegments = 1000;

// A mesh obstacle's keys sit in the obstacle itself (obstacles[].mesh, .scale, ...).
const core::FieldTable<core::MeshObstacleConfig>& meshObstacleFields();
const core::FieldTable<core::SphereObstacleConfig>& sphereObstacleFields();
const core::FieldTable<core::BoxObstacleConfig>& boxObstacleFields();
const core::FieldTable<core::CupObstacleConfig>& cupObstacleFields();

// The shapes share RobotShapeConfig (radius is the icosphere's and the cylinder's); a mesh
// shape's one key sits in robot.shape itself.
const core::FieldTable<core::RobotShapeConfig>& icosphereShapeFields();
const core::FieldTable<core::RobotShapeConfig>& cylinderShapeFields();
const core::FieldTable<core::RobotShapeConfig>& meshShapeFields();
// An open rod (core/Rod.h), its keys under robot.shape.rod.
const core::FieldTable<core::RodShapeConfig>& rodShapeFields();

// obstacles[].motion: a constant velocity motion's keys and a keyframed one's (period), and the
// keys of each item of its `keyframes` list. Parsed and checked in experiments/ConfigLoader.cpp.
const core::FieldTable<core::MotionConfig>& velocityMotionFields();
const core::FieldTable<core::MotionConfig>& keyframedMotionFields();
const core::FieldTable<core::MotionKeyframe>& keyframeFields();

}  // namespace softpath::geometry
