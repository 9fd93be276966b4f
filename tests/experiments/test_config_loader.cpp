// Config loader: the contract example, defaults and the cross-checked choices (refactor,
// friction, CVODE, the global volume method).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/JsonForms.h"
#include "support/ConfigTestInputs.h"

namespace fs = std::filesystem;
using softpath::core::ExperimentConfig;
using softpath::core::InputError;
using softpath::core::isAuto;
using softpath::core::ObstacleConfig;
using softpath::core::RobotShapeConfig;
using namespace softpath::experiments;
using namespace softpath::config_test;

// ------------------------------------------------------------------------------ contract example

TEST(ConfigLoader, ContractExampleParsesWithExpectedValues) {
  const fs::path file = scratch() / "ball_in_cup.yaml";
  writeFile(file, kContractExample);
  const ExperimentConfig c = loadConfig(file.string());

  EXPECT_EQ(c.name, "ball_in_cup");
  EXPECT_EQ(c.seed, 1);
  EXPECT_EQ(c.workspace.min, Eigen::Vector3d(-5, -5, -1));
  EXPECT_EQ(c.workspace.max, Eigen::Vector3d(5, 5, 8));
  EXPECT_EQ(fs::path(c.base_dir), scratch());
  ASSERT_EQ(c.obstacles.size(), 3u);
  EXPECT_EQ(c.obstacles[0].kind, ObstacleConfig::Kind::Mesh);
  EXPECT_EQ(fs::path(c.obstacles[0].mesh.mesh), scratch() / "meshes" / "cup.obj");
  EXPECT_TRUE(fs::path(c.obstacles[0].mesh.mesh).is_absolute());
  EXPECT_EQ(c.obstacles[0].mesh.scale, 1.0);
  EXPECT_EQ(c.obstacles[0].mesh.translate, Eigen::Vector3d::Zero());
  EXPECT_EQ(c.obstacles[0].mesh.rotate_deg, Eigen::Vector3d::Zero());
  EXPECT_EQ(c.obstacles[1].kind, ObstacleConfig::Kind::Sphere);
  EXPECT_EQ(c.obstacles[1].sphere.center, Eigen::Vector3d(0, 0, 3));
  EXPECT_EQ(c.obstacles[1].sphere.radius, 0.5);
  EXPECT_EQ(c.obstacles[1].sphere.subdivisions, 3);
  EXPECT_EQ(c.obstacles[2].kind, ObstacleConfig::Kind::Box);
  EXPECT_EQ(c.obstacles[2].box.min, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(c.obstacles[2].box.max, Eigen::Vector3d(2, 2, 1));

  EXPECT_EQ(c.robot.shape.kind, RobotShapeConfig::Kind::Icosphere);
  EXPECT_EQ(c.robot.shape.radius, 1.0);
  EXPECT_EQ(c.robot.shape.subdivisions, 2);
  EXPECT_EQ(c.robot.start, Eigen::Vector3d(0, 0, 6));
  EXPECT_EQ(c.robot.goal, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.robot.mass, 1.0);
  EXPECT_EQ(c.robot.springs.stiffness, 200.0);
  EXPECT_EQ(c.robot.springs.damping, 2.0);
  EXPECT_TRUE(isAuto(c.robot.pressure.nRT));
  EXPECT_EQ(c.robot.limits.max_strain, 0.35);
  EXPECT_EQ(c.robot.limits.max_pressure_change, 0.25);

  EXPECT_EQ(c.roadmap.planner, "prm");
  EXPECT_EQ(c.roadmap.milestones, 400);
  EXPECT_EQ(c.roadmap.neighbors, 10);
  EXPECT_EQ(c.roadmap.clearance_weight, 0.0);

  EXPECT_EQ(c.simulation.integrator, "implicit_euler");
  EXPECT_EQ(c.simulation.linear_solver, "cholmod");
  EXPECT_EQ(c.simulation.dt, 0.005);
  EXPECT_EQ(c.simulation.max_steps, 20000);
  EXPECT_EQ(c.simulation.goal_tolerance, 0.1);
  EXPECT_EQ(c.simulation.path_gain, 40.0);
  EXPECT_EQ(c.volume.method, "local_pressure");
  EXPECT_EQ(c.volume.tolerance, 0.02);
  EXPECT_EQ(c.contact.tolerance, 0.01);
  EXPECT_EQ(c.output.frames_every, 10);
}

TEST(ConfigLoader, AlternativeShapesAndCup) {
  const ExperimentConfig cyl = parse(kMinimal +
                                     "  shape: {cylinder: {radius: 0.5, length: 3.0, segments: 24,"
                                     " rings: 14, axis: [0, 1, 0]}}\n"
                                     "obstacles:\n"
                                     "  - cup: {base_center: [1, 2, -4], outer_radius: 2,"
                                     " rim_radius: 1, cavity_radius: 1.5, height: 3, wall: 0.2,"
                                     " segments: 30}\n");
  EXPECT_EQ(cyl.robot.shape.kind, RobotShapeConfig::Kind::Cylinder);
  EXPECT_EQ(cyl.robot.shape.radius, 0.5);
  EXPECT_EQ(cyl.robot.shape.length, 3.0);
  EXPECT_EQ(cyl.robot.shape.segments, 24);
  EXPECT_EQ(cyl.robot.shape.rings, 14);
  EXPECT_EQ(cyl.robot.shape.axis, Eigen::Vector3d(0, 1, 0));
  ASSERT_EQ(cyl.obstacles.size(), 1u);
  EXPECT_EQ(cyl.obstacles[0].kind, ObstacleConfig::Kind::Cup);
  EXPECT_EQ(cyl.obstacles[0].cup.base_center, Eigen::Vector3d(1, 2, -4));
  EXPECT_EQ(cyl.obstacles[0].cup.outer_radius, 2.0);
  EXPECT_EQ(cyl.obstacles[0].cup.rim_radius, 1.0);
  EXPECT_EQ(cyl.obstacles[0].cup.cavity_radius, 1.5);
  EXPECT_EQ(cyl.obstacles[0].cup.height, 3.0);
  EXPECT_EQ(cyl.obstacles[0].cup.wall, 0.2);
  EXPECT_EQ(cyl.obstacles[0].cup.segments, 30);

  const ExperimentConfig mesh = parse(kMinimal + "  shape: {mesh: meshes/robot.obj}\n");
  EXPECT_EQ(mesh.robot.shape.kind, RobotShapeConfig::Kind::Mesh);
  EXPECT_EQ(fs::path(mesh.robot.shape.mesh), scratch() / "meshes" / "robot.obj");
}

TEST(ConfigLoader, DefaultsFilledWhenKeysAbsent) {
  const ExperimentConfig c = parse(kMinimal);
  const ExperimentConfig d;
  EXPECT_TRUE(c.obstacles.empty());
  EXPECT_EQ(c.seed, d.seed);
  EXPECT_EQ(c.robot.shape.kind, RobotShapeConfig::Kind::Icosphere);
  EXPECT_EQ(c.robot.shape.radius, d.robot.shape.radius);
  EXPECT_EQ(c.robot.shape.subdivisions, d.robot.shape.subdivisions);
  EXPECT_EQ(c.robot.mass, d.robot.mass);
  EXPECT_EQ(c.robot.springs.stiffness, d.robot.springs.stiffness);
  EXPECT_EQ(c.robot.springs.bending, d.robot.springs.bending);
  EXPECT_TRUE(isAuto(c.robot.pressure.nRT));
  EXPECT_EQ(c.robot.pressure.bulk_ratio, d.robot.pressure.bulk_ratio);
  EXPECT_EQ(c.roadmap.planner, "prm");
  EXPECT_EQ(c.roadmap.max_milestones, d.roadmap.max_milestones);
  EXPECT_EQ(c.simulation.integrator, "implicit_euler");
  EXPECT_EQ(c.simulation.dt, d.simulation.dt);
  EXPECT_TRUE(isAuto(c.simulation.goal_tolerance));
  EXPECT_TRUE(isAuto(c.simulation.path_damping));
  EXPECT_TRUE(isAuto(c.simulation.lookahead));
  EXPECT_TRUE(isAuto(c.contact.tolerance));
  EXPECT_EQ(c.simulation.stall_time, d.simulation.stall_time);
  EXPECT_EQ(c.volume.method, "local_pressure");
  EXPECT_EQ(c.output.frames_every, d.output.frames_every);
  // Everything but the required keys equals the struct defaults.
  nlohmann::json got = configToJson(c), want = configToJson(d);
  for (auto* j : {&got, &want}) {
    j->erase("name");
    j->erase("workspace");
    (*j)["robot"].erase("start");
    (*j)["robot"].erase("goal");
  }
  EXPECT_EQ(got, want);
}

TEST(ConfigLoader, RefactorPolicies) {
  using softpath::core::enumWord;
  EXPECT_EQ(enumWord(parse(kMinimal).simulation.refactor), "when_needed");
  for (const std::string policy : {"every_step", "when_needed", "never"})
    EXPECT_EQ(
        enumWord(parse(kMinimal + "simulation: {refactor: " + policy + "}\n").simulation.refactor),
        policy);
  EXPECT_EQ(enumWord(parse(kMinimal + "simulation: {refactor: never, linear_solver: ldlt}\n")
                         .simulation.refactor),
            "never");
  // cvode and explicit do not use the policy, so any value passes with them.
  EXPECT_EQ(enumWord(parse(kMinimal +
                           "simulation: {integrator: cvode, refactor: never, linear_solver: cg}\n")
                         .simulation.refactor),
            "never");
}

TEST(ConfigLoader, FrictionDefaultsToNoneAndKineticToStatic) {
  const ExperimentConfig d = parse(kMinimal);
  EXPECT_EQ(d.contact.friction.static_coefficient, 0.0);
  EXPECT_TRUE(isAuto(d.contact.friction.kinetic_coefficient));
  EXPECT_TRUE(isAuto(d.contact.friction.slip_speed));
  const ExperimentConfig c =
      parse(kMinimal + "contact:\n  friction: {static: 0.6, kinetic: 0.4}\n");
  EXPECT_EQ(c.contact.friction.static_coefficient, 0.6);
  EXPECT_EQ(c.contact.friction.kinetic_coefficient, 0.4);
  const nlohmann::json j = configToJson(c);
  EXPECT_EQ(j["contact"]["friction"]["static"], 0.6);
  EXPECT_EQ(j["contact"]["friction"]["slip_speed"], "auto");
  EXPECT_EQ(parse(kMinimal, {"contact.friction.static=0.3"}).contact.friction.static_coefficient,
            0.3);
}

TEST(ConfigLoader, CvodeWithItsSolversAndTolerances) {
  const ExperimentConfig d = parse(kMinimal + "simulation: {integrator: cvode}\n");
  EXPECT_EQ(d.simulation.integrator, "cvode");
  EXPECT_EQ(d.simulation.linear_solver, "cholmod");
  EXPECT_EQ(d.simulation.rtol, 1e-4);
  EXPECT_TRUE(isAuto(d.simulation.atol));
  const ExperimentConfig c = parse(
      kMinimal + "simulation: {integrator: cvode, linear_solver: klu, rtol: 1e-6, atol: 2e-7}\n");
  EXPECT_EQ(c.simulation.linear_solver, "klu");
  EXPECT_EQ(c.simulation.rtol, 1e-6);
  EXPECT_EQ(c.simulation.atol, 2e-7);
  const nlohmann::json j = configToJson(c);
  EXPECT_EQ(j["simulation"]["rtol"], 1e-6);
  EXPECT_EQ(j["simulation"]["atol"], 2e-7);
  EXPECT_EQ(configToJson(d)["simulation"]["atol"], "auto");
  // ldlt and cg solve CVODE's reduced systems as they do implicit Euler's.
  EXPECT_EQ(parse(kMinimal + "simulation: {integrator: cvode, linear_solver: cg}\n")
                .simulation.linear_solver,
            "cg");
}

TEST(ConfigLoader, EmptySectionsAndNumberSpellings) {
  const ExperimentConfig c =
      parse(kMinimal +
            "  springs:\n"
            "  pressure: {nRT: 12.5}\n"
            "obstacles:\n"
            "simulation: {max_steps: 2e4, dt: +1e-3, goal_tolerance: auto}\n");
  EXPECT_TRUE(c.obstacles.empty());
  EXPECT_EQ(c.robot.springs.stiffness, 200.0);
  EXPECT_EQ(c.robot.pressure.nRT, 12.5);
  EXPECT_EQ(c.simulation.max_steps, 20000);
  EXPECT_EQ(c.simulation.dt, 1e-3);
  EXPECT_TRUE(isAuto(c.simulation.goal_tolerance));
}

TEST(ConfigLoader, StartAndGoalOnTheWorkspaceBoundaryAreInside) {
  EXPECT_NO_THROW(
      parse("name: t\nworkspace: {min: [0, 0, 0], max: [1, 1, 1]}\n"
            "robot: {start: [0, 0, 0], goal: [1, 1, 1]}\n"));
}

TEST(ConfigLoader, GlobalVolumeMethodAndItsOptimiser) {
  const ExperimentConfig c =
      parse(kMinimal +
            "volume: {method: global_nlopt, tolerance: 0.01, algorithm: slsqp,"
            " xtol_rel: 1e-5, max_iterations: 50}\n");
  EXPECT_EQ(c.volume.method, "global_nlopt");
  EXPECT_EQ(c.volume.tolerance, 0.01);
  EXPECT_EQ(c.volume.algorithm, "slsqp");
  EXPECT_EQ(c.volume.xtol_rel, 1e-5);
  EXPECT_EQ(c.volume.max_iterations, 50);
  const nlohmann::json j = configToJson(c);
  EXPECT_EQ(j["volume"]["algorithm"], "slsqp");
  EXPECT_EQ(j["volume"]["max_iterations"], 50);
}
