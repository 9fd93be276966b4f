#include "experiments/Scene.h"

#include <Eigen/Geometry>
#include <numbers>

#include "core/Error.h"
#include "core/Rod.h"
#include "geometry/Primitives.h"

namespace softpath::experiments {

int SceneParts::obstacleTriangles() const {
  int n = 0;
  for (const auto& m : obstacles) n += m.numFaces();
  return n;
}

Eigen::Matrix3d eulerXyzDegrees(const Eigen::Vector3d& deg) {
  const Eigen::Vector3d r = deg * std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

core::RodParams rodParams(const core::ExperimentConfig& cfg, const Eigen::Vector3d& centre) {
  const core::RodShapeConfig& r = cfg.robot.shape.rod;
  core::RodParams p;
  p.direction = r.axis.normalized();
  p.base = centre - 0.5 * r.length * p.direction;
  p.length = r.length;
  p.segments = r.segments;
  p.mass = cfg.robot.mass;
  p.material = {r.stretch_stiffness, r.bending_stiffness, r.radius};
  return p;
}

SceneParts buildScene(const core::ExperimentConfig& cfg) {
  SceneParts s;
  for (std::size_t i = 0; i < cfg.obstacles.size(); ++i) {
    const core::ObstacleConfig& o = cfg.obstacles[i];
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    try {
      switch (o.kind) {
        case core::ObstacleConfig::Kind::Mesh: {
          geometry::MeshLoadReport report;
          core::TriangleMesh m =
              geometry::loadMesh(o.mesh.mesh, geometry::MeshRole::Obstacle, &report);
          m.transform(o.mesh.scale, eulerXyzDegrees(o.mesh.rotate_deg), o.mesh.translate);
          s.reports.push_back(report);
          s.obstacles.push_back(std::move(m));
          s.obstacle_labels.push_back(key + " (" + o.mesh.mesh + ")");
          break;
        }
        case core::ObstacleConfig::Kind::Sphere:
          s.obstacles.push_back(
              geometry::icosphere(o.sphere.radius, o.sphere.subdivisions, o.sphere.center));
          s.obstacle_labels.push_back(key + " (sphere)");
          break;
        case core::ObstacleConfig::Kind::Box:
          s.obstacles.push_back(geometry::box(o.box.min, o.box.max));
          s.obstacle_labels.push_back(key + " (box)");
          break;
        case core::ObstacleConfig::Kind::Cup:
          s.obstacles.push_back(geometry::cup(o.cup));
          s.obstacle_labels.push_back(key + " (cup)");
          break;
      }
    } catch (const core::InputError& e) {
      throw core::InputError(
          cfg.where(o.kind == core::ObstacleConfig::Kind::Mesh ? key + ".mesh" : key) + ": " +
          e.what());
    }
  }

  const core::RobotShapeConfig& shape = cfg.robot.shape;
  try {
    switch (shape.kind) {
      case core::RobotShapeConfig::Kind::Icosphere:
        s.robot = geometry::icosphere(shape.radius, shape.subdivisions);
        break;
      case core::RobotShapeConfig::Kind::Cylinder:
        s.robot = geometry::cylinder(shape.radius, shape.length, shape.segments, shape.rings,
                                     shape.axis, shape.round_ends);
        break;
      case core::RobotShapeConfig::Kind::Mesh: {
        geometry::MeshLoadReport report;
        s.robot = geometry::loadMesh(shape.mesh, geometry::MeshRole::Robot, &report);
        s.reports.push_back(report);
        break;
      }
      case core::RobotShapeConfig::Kind::Rod: {
        // The nodes alone (no faces), centred on the origin like the generated meshes.
        const Eigen::VectorXd X = core::rodRestPositions(rodParams(cfg, Eigen::Vector3d::Zero()));
        s.robot.V = X.reshaped(3, X.size() / 3).transpose();
        break;
      }
    }
  } catch (const core::InputError& e) {
    throw core::InputError(cfg.where(shape.kind == core::RobotShapeConfig::Kind::Mesh
                                         ? "robot.shape.mesh"
                                         : "robot.shape") +
                           ": " + e.what());
  }
  return s;
}

}  // namespace softpath::experiments
