#include "experiments/RobotSetup.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/Error.h"
#include "core/InputLimits.h"
#include "core/Rod.h"

namespace softpath::experiments {

namespace {

// The network's parameters: the springs of robot.springs and, for robot.material.model:
// membrane, the moduli per unit area of its triangles (resolved.stretch_modulus).
core::SpringNetworkParams networkParams(const core::ExperimentConfig& cfg, ResolvedParameters& r) {
  const core::RobotConfig& rc = cfg.robot;
  core::SpringNetworkParams p;
  p.mass = r.mass;
  p.edge_stiffness = r.edge_stiffness;
  p.bending_fraction = rc.springs.bending;
  const core::MaterialConfig& m = rc.material;
  if (m.model != core::MaterialModel::kMembrane) return p;
  if (!(m.poisson < 0.5))
    throw core::InputError(cfg.where("robot.material.poisson") + ": must be below 0.5, got " +
                           std::to_string(m.poisson));
  if (cfg.simulation.integrator == "explicit")
    throw core::InputError(cfg.where("robot.material.model") +
                           ": membrane needs an implicit integrator (simulation.integrator: "
                           "implicit_euler or cvode): the explicit stability estimate is the "
                           "springs'");
  if (cfg.simulation.refactor == core::RefactorPolicy::kNever)
    throw core::InputError(cfg.where("robot.material.model") +
                           ": membrane cannot use simulation.refactor: never, whose constant "
                           "matrix bounds the springs' stiffness only");
  const double thickness = core::isAuto(m.thickness) ? 1.0 : m.thickness;
  const double youngs = core::isAuto(m.youngs_modulus)
                            ? 2.0 * r.edge_stiffness / std::sqrt(3.0) / thickness
                            : m.youngs_modulus;
  r.stretch_modulus = youngs * thickness;
  if (!(r.stretch_modulus > 0 && r.stretch_modulus <= std::numeric_limits<double>::max()))
    throw core::InputError(cfg.where("robot.material.youngs_modulus") +
                           ": youngs_modulus x thickness is not a finite positive number");
  p.membrane = true;
  p.membrane_lame = core::membraneLame(youngs, m.poisson, thickness);
  return p;
}

double surfaceArea(const core::TriangleMesh& m) {
  double area = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

// robot.mass, or for auto the skin's: density x thickness x rest surface area.
double robotMass(const core::ExperimentConfig& cfg, const core::TriangleMesh& surface) {
  const core::RobotConfig& rc = cfg.robot;
  if (!core::isAuto(rc.mass)) return rc.mass;
  const auto require = [&](double value, const char* key) {
    if (core::isAuto(value))
      throw core::InputError(cfg.where("robot.mass") + ": auto needs robot.material." + key +
                             " (give it, or a robot.material.preset)");
  };
  require(rc.material.density, "density");
  require(rc.material.thickness, "thickness");
  const double mass = rc.material.density * rc.material.thickness * surfaceArea(surface);
  if (!(mass >= core::kMinMass && mass <= core::kMaxMass))
    throw core::InputError(cfg.where("robot.mass") + ": auto gives " + std::to_string(mass) +
                           " (density x thickness x area), outside 1e-12 .. 1e12");
  return mass;
}

// A closed robot: the network of its surface placed with its mass centroid at the start, and
// its gas.
void buildClosedRobot(PreparedExperiment& e) {
  const core::ExperimentConfig& cfg = e.config;
  const core::RobotConfig& rc = cfg.robot;
  e.resolved.mass = robotMass(cfg, e.scene.robot);
  e.resolved.edge_stiffness = rc.springs.stiffness * e.resolved.mass;
  if (!(e.resolved.edge_stiffness <= std::numeric_limits<double>::max()))
    throw core::InputError(cfg.where("robot.springs.stiffness") +
                           ": robot.springs.stiffness x robot.mass overflows (" +
                           std::to_string(rc.springs.stiffness) + " x " +
                           std::to_string(e.resolved.mass) + ")");
  const core::SpringNetworkParams params = networkParams(cfg, e.resolved);
  core::SpringNetwork rest(e.scene.robot, params);
  // Place the robot with its mass centroid at the start.
  core::TriangleMesh placed = e.scene.robot;
  placed.transform(1.0, Eigen::Matrix3d::Identity(),
                   rc.start - rest.centroid(rest.restPositions()));
  e.robot = std::make_unique<core::SpringNetwork>(placed, params);
  const double R = e.robot->characteristicRadius();
  e.resolved.radius = R;
  e.resolved.nRT =
      core::isAuto(rc.pressure.nRT)
          ? core::PressureModel::autoNRT(rc.pressure.bulk_ratio, e.resolved.edge_stiffness, R,
                                         e.robot->restVolume())
          : rc.pressure.nRT;
  e.gas = std::make_unique<core::PressureModel>(e.resolved.nRT, e.robot->restVolume());
}

// An open rod (robot.shape.rod): no volume, so no gas (nRT 0), and none of the settings that
// exist for a volume or a surface.
void buildRod(PreparedExperiment& e) {
  const core::ExperimentConfig& cfg = e.config;
  const core::RobotConfig& rc = cfg.robot;
  auto refuse = [&](const std::string& key, const std::string& why) {
    throw core::InputError(cfg.where(key) + ": " + why + " (robot.shape.rod, docs/rods.md)");
  };
  if (cfg.volume.method == "global_nlopt")
    refuse("volume.method",
           "global_nlopt keeps the volume of a closed robot and a rod has none; use "
           "local_pressure, which is off for a rod");
  if (cfg.simulation.refactor == core::RefactorPolicy::kNever)
    refuse("simulation.refactor",
           "never cannot be used with a rod: its constant matrix is the springs' Laplacian, "
           "which does not bound the bending hinges' Hessians; use when_needed or every_step");
  if (cfg.simulation.integrator == "explicit")
    refuse("simulation.integrator",
           "a rod needs an implicit integrator (implicit_euler or cvode): the explicit "
           "stability estimate is the springs' and leaves out the bending hinges");
  if (rc.material.model != core::MaterialModel::kSprings)
    refuse("robot.material.model", "a rod has no surface for a membrane");
  if (!core::isAuto(rc.pressure.nRT)) refuse("robot.pressure.nRT", "a rod holds no gas");
  if (core::isAuto(rc.mass)) refuse("robot.mass", "auto needs a surface, and a rod has none");
  e.resolved.mass = rc.mass;
  const core::RodParams p = rodParams(cfg, rc.start);
  e.robot = std::make_unique<core::SpringNetwork>(core::makeRod(p));
  e.resolved.radius = p.material.radius;
  e.resolved.edge_stiffness = p.material.stretch_stiffness * p.segments / p.length;
  e.resolved.nRT = 0;
  e.gas = std::make_unique<core::PressureModel>(0.0, 1.0);
}

}  // namespace

void buildRobot(PreparedExperiment& e) {
  if (e.config.robot.shape.kind == core::RobotShapeConfig::Kind::Rod)
    buildRod(e);
  else
    buildClosedRobot(e);
}

}  // namespace softpath::experiments
