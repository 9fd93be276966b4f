// Config loader: the contract example, defaults, every rejection with its key and line, --set
// overrides, the JSON/YAML round trip and the key reference staying in sync with the docs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/JsonForms.h"

namespace fs = std::filesystem;
using softpath::core::ExperimentConfig;
using softpath::core::InputError;
using softpath::core::isAuto;
using softpath::core::ObstacleConfig;
using softpath::core::RobotShapeConfig;
using namespace softpath::experiments;

namespace {

void writeFile(const fs::path& p, const std::string& text) {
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

const fs::path& scratch() {
  static Scratch s;
  return s.dir();
}

// The example config of docs/design.md#the-config-file, verbatim.
const char* const kContractExample = R"(name: ball_in_cup                  # required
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
const std::string kMinimal =
    "name: t\n"
    "workspace:\n"
    "  min: [-5, -5, -5]\n"
    "  max: [5, 5, 5]\n"
    "robot:\n"
    "  start: [0, 0, 0]\n"
    "  goal: [1, 1, 1]\n";

ExperimentConfig parse(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return parseConfig(yaml, "t.yaml", scratch().string(), overrides);
}

// The InputError message, or a marker that makes every expectation on it fail.
std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse(yaml, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<accepted>";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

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

// ---------------------------------------------------------------------------------- rejections

struct Rejection {
  const char* label;
  std::string yaml;
  std::vector<std::string> overrides;
  std::vector<std::string> expected;  // substrings of the message
};

std::ostream& operator<<(std::ostream& os, const Rejection& r) { return os << r.label; }

class ConfigRejects : public ::testing::TestWithParam<Rejection> {};

TEST_P(ConfigRejects, WithKeyAndLine) {
  const Rejection& r = GetParam();
  const std::string msg = errorOf(r.yaml, r.overrides);
  for (const auto& part : r.expected)
    EXPECT_TRUE(contains(msg, part)) << "message: " << msg << "\nexpected: " << part;
}

const std::string kShort = "name: t\nworkspace: {min: [-5, -5, -5], max: [5, 5, 5]}\n";

INSTANTIATE_TEST_SUITE_P(
    ConfigLoader, ConfigRejects,
    ::testing::Values(
        Rejection{"NegativeDt",
                  kMinimal + "simulation:\n  dt: -0.1\n",
                  {},
                  {"t.yaml:9: simulation.dt: must be a positive number, got -0.1"}},
        Rejection{"NegativeFriction",
                  kMinimal + "contact:\n  friction: {static: -0.3}\n",
                  {},
                  {"t.yaml:9: contact.friction.static: must be a number >= 0, got -0.3"}},
        Rejection{"KineticFrictionAboveStatic",
                  kMinimal + "contact:\n  friction: {static: 0.3, kinetic: 0.5}\n",
                  {},
                  {"t.yaml:9: contact.friction.kinetic: must be at most contact.friction.static",
                   "got 0.5"}},
        Rejection{
            "FrictionSlipSpeedZero",
            kMinimal + "contact:\n  friction: {static: 0.3, slip_speed: 0}\n",
            {},
            {"t.yaml:9: contact.friction.slip_speed: must be a positive number or 'auto', got 0"}},
        Rejection{
            "FrictionWithCvode",
            kMinimal + "simulation: {integrator: cvode}\ncontact:\n  friction: {static: 0.3}\n",
            {},
            {"contact.friction.static: needs simulation.integrator: implicit_euler", "got cvode"}},
        Rejection{
            "FrictionWithRefactorNever",
            kMinimal,
            {"simulation.refactor=never", "contact.friction.static=0.1"},
            {"contact.friction.static: needs simulation.integrator: implicit_euler", "with never"}},
        Rejection{"FrictionNotANumber",
                  kMinimal + "contact:\n  friction: {static: high}\n",
                  {},
                  {"contact.friction.static"}},
        Rejection{"ZeroDt",
                  kMinimal + "simulation: {dt: 0}\n",
                  {},
                  {"t.yaml:8: simulation.dt", "positive"}},
        Rejection{"NanDt",
                  kMinimal + "simulation:\n  dt: .nan\n",
                  {},
                  {"t.yaml:9: simulation.dt", "finite"}},
        Rejection{"InfMass", kMinimal + "  mass: .inf\n", {}, {"t.yaml:8: robot.mass", "finite"}},
        Rejection{"NegInfCoordinate",
                  kShort + "robot: {start: [0, -.inf, 0], goal: [0, 0, 0]}\n",
                  {},
                  {"t.yaml:3: robot.start[1]", "finite"}},
        Rejection{"ZeroMass", kMinimal + "  mass: 0\n", {}, {"t.yaml:8: robot.mass", "positive"}},
        Rejection{"NegativeStiffness",
                  kMinimal + "  springs: {stiffness: -200}\n",
                  {},
                  {"t.yaml:8: robot.springs.stiffness", "positive"}},
        Rejection{"NegativeDamping",
                  kMinimal + "  springs:\n    damping: -1\n",
                  {},
                  {"t.yaml:9: robot.springs.damping", ">= 0"}},
        Rejection{"NegativeBending",
                  kMinimal + "  springs: {bending: -0.5}\n",
                  {},
                  {"t.yaml:8: robot.springs.bending"}},
        Rejection{"NegativeNRT",
                  kMinimal + "  pressure: {nRT: -3}\n",
                  {},
                  {"t.yaml:8: robot.pressure.nRT", "'auto'"}},
        Rejection{"ZeroBulkRatio",
                  kMinimal + "  pressure: {bulk_ratio: 0}\n",
                  {},
                  {"t.yaml:8: robot.pressure.bulk_ratio"}},
        Rejection{"NegativeStrainLimit",
                  kMinimal + "  limits: {max_strain: -0.1}\n",
                  {},
                  {"t.yaml:8: robot.limits.max_strain"}},
        Rejection{"ZeroPressureLimit",
                  kMinimal + "  limits: {max_pressure_change: 0}\n",
                  {},
                  {"t.yaml:8: robot.limits.max_pressure_change"}},
        Rejection{"StartTwoNumbers",
                  kShort + "robot:\n  start: [0, 0]\n  goal: [1, 1, 1]\n",
                  {},
                  {"t.yaml:4: robot.start", "expected a list of 3 numbers", "a list of 2 items"}},
        Rejection{"GoalScalar",
                  kShort + "robot:\n  start: [0, 0, 0]\n  goal: up\n",
                  {},
                  {"t.yaml:5: robot.goal", "expected a list of 3 numbers", "'up'"}},
        Rejection{"StartElementNotNumber",
                  kShort + "robot:\n  start: [0, x, 0]\n  goal: [1, 1, 1]\n",
                  {},
                  {"t.yaml:4: robot.start[1]", "expected a number, got 'x'"}},
        Rejection{"BoolAsNumber",
                  kMinimal + "simulation: {dt: true}\n",
                  {},
                  {"t.yaml:8: simulation.dt", "expected a positive number, got 'true'"}},
        Rejection{"MissingName",
                  "workspace: {min: [0, 0, 0], max: [1, 1, 1]}\nrobot: {start: [0, 0, 0], goal: "
                  "[0, 0, 0]}\n",
                  {},
                  {"t.yaml: missing required key 'name'"}},
        Rejection{"MissingWorkspace",
                  "name: t\nrobot: {start: [0, 0, 0], goal: [0, 0, 0]}\n",
                  {},
                  {"t.yaml: missing required key 'workspace'"}},
        Rejection{"MissingWorkspaceMax",
                  "name: t\nworkspace: {min: [0, 0, 0]}\n",
                  {},
                  {"missing required key 'workspace.max'"}},
        Rejection{"MissingStart",
                  kShort + "robot: {goal: [0, 0, 0]}\n",
                  {},
                  {"t.yaml: missing required key 'robot.start'"}},
        Rejection{"MissingRobot", kShort, {}, {"t.yaml: missing required key 'robot.start'"}},
        Rejection{"MissingGoal",
                  kShort + "robot: {start: [0, 0, 0]}\n",
                  {},
                  {"t.yaml: missing required key 'robot.goal'"}},
        Rejection{"EmptyConfig", "# nothing here\n", {}, {"t.yaml", "empty", "robot.start"}},
        Rejection{"TopLevelNotMap", "- a\n- b\n", {}, {"t.yaml:1", "expected a map"}},
        Rejection{"UnknownTopKey",
                  kMinimal + "simulaton:\n  dt: 0.1\n",
                  {},
                  {"t.yaml:8: unknown key 'simulaton' (did you mean 'simulation'?)"}},
        Rejection{"UnknownNestedKey",
                  kMinimal + "simulation:\n  dtt: 0.1\n",
                  {},
                  {"t.yaml:9: unknown key 'simulation.dtt' (did you mean 'simulation.dt'?)"}},
        Rejection{"UnknownKeyNoSuggestion",
                  kMinimal + "  wobble: 3\n",
                  {},
                  {"t.yaml:8: unknown key 'robot.wobble'", "valid keys here", "springs"}},
        Rejection{"DuplicateKey",
                  kMinimal + "simulation:\n  dt: 0.1\n  dt: 0.2\n",
                  {},
                  {"t.yaml:10: duplicate key 'simulation.dt'"}},
        Rejection{"SectionNotMap",
                  kMinimal + "simulation: 5\n",
                  {},
                  {"t.yaml:8: simulation: expected a map", "integrator"}},
        Rejection{"IcosphereSubdivisionsTooHigh",
                  kMinimal + "  shape: {icosphere: {radius: 1, subdivisions: 7}}\n",
                  {},
                  {"t.yaml:8: robot.shape.icosphere.subdivisions", "0..6", "got 7"}},
        Rejection{"SphereSubdivisionsNegative",
                  kMinimal + "obstacles:\n  - sphere: {center: [3, 3, 3], subdivisions: -1}\n",
                  {},
                  {"t.yaml:9: obstacles[0].sphere.subdivisions", "0..6"}},
        Rejection{"SphereRadiusZero",
                  kMinimal + "obstacles:\n  - sphere: {radius: 0}\n",
                  {},
                  {"t.yaml:9: obstacles[0].sphere.radius", "positive"}},
        Rejection{"IcosphereRadiusNegative",
                  kMinimal + "  shape:\n    icosphere:\n      radius: -1\n",
                  {},
                  {"t.yaml:10: robot.shape.icosphere.radius", "positive"}},
        Rejection{"CylinderSegments",
                  kMinimal + "  shape: {cylinder: {segments: 2}}\n",
                  {},
                  {"t.yaml:8: robot.shape.cylinder.segments", "3..", "got 2"}},
        Rejection{"CylinderRings",
                  kMinimal + "  shape: {cylinder: {rings: 1}}\n",
                  {},
                  {"t.yaml:8: robot.shape.cylinder.rings", "2..", "got 1"}},
        Rejection{"CylinderZeroAxis",
                  kMinimal + "  shape: {cylinder: {axis: [0, 0, 0]}}\n",
                  {},
                  {"t.yaml:8: robot.shape.cylinder.axis", "zero"}},
        Rejection{"TwoShapes",
                  kMinimal + "  shape:\n    icosphere: {radius: 1}\n    mesh: meshes/robot.obj\n",
                  {},
                  {"t.yaml:9: robot.shape", "both 'icosphere' and 'mesh'"}},
        Rejection{"NoShape",
                  kMinimal + "  shape: {}\n",
                  {},
                  {"t.yaml:8: robot.shape", "icosphere, cylinder, mesh"}},
        Rejection{"WorkspaceMinGeMaxY",
                  "name: t\nworkspace:\n  min: [0, 3, 0]\n  max: [1, 2, 1]\n",
                  {},
                  {"t.yaml:4: workspace", "min.y = 3 must be less than max.y = 2"}},
        Rejection{"WorkspaceMinEqMaxZ",
                  "name: t\nworkspace: {min: [0, 0, 1], max: [1, 1, 1]}\n",
                  {},
                  {"t.yaml:2: workspace", "min.z"}},
        Rejection{"BoxMinGeMax",
                  kMinimal + "obstacles:\n  - box: {min: [2, 0, 0], max: [1, 1, 1]}\n",
                  {},
                  {"t.yaml:9: obstacles[0].box", "min.x"}},
        Rejection{"CupRimWiderThanCavity",
                  kMinimal + "obstacles:\n  - cup: {rim_radius: 1.4, cavity_radius: 1.3}\n",
                  {},
                  {"t.yaml:9: obstacles[0].cup.rim_radius", "cavity_radius"}},
        Rejection{"CupSegments",
                  kMinimal + "obstacles:\n  - cup: {segments: 2}\n",
                  {},
                  {"t.yaml:9: obstacles[0].cup.segments"}},
        Rejection{"UnknownIntegrator",
                  kMinimal + "simulation: {integrator: rk4}\n",
                  {},
                  {"t.yaml:8: simulation.integrator", "unknown value 'rk4'", "explicit",
                   "implicit_euler", "cvode"}},
        Rejection{"KluNeedsCvode",
                  kMinimal + "simulation: {integrator: implicit_euler, linear_solver: klu}\n",
                  {},
                  {"t.yaml:8: simulation.linear_solver",
                   "'klu' works only with simulation.integrator: cvode",
                   "implicit_euler takes cholmod, ldlt or cg"}},
        Rejection{
            "KluNeedsCvodeFromSet",
            kMinimal,
            {"simulation.linear_solver=klu"},
            {"t.yaml: --set simulation.linear_solver=klu: simulation.linear_solver", "cvode"}},
        Rejection{
            "RefactorNeverNeedsADirectSolver",
            kMinimal + "simulation: {refactor: never, linear_solver: cg}\n",
            {},
            {"t.yaml:8: simulation.refactor", "'never' needs a direct solver", "cholmod or ldlt"}},
        Rejection{"UnknownRefactorPolicy",
                  kMinimal + "simulation: {refactor: sometimes}\n",
                  {},
                  {"t.yaml:8: simulation.refactor", "unknown value 'sometimes'", "every_step",
                   "when_needed", "never"}},
        Rejection{"RtolNotBelowOne",
                  kMinimal + "simulation: {integrator: cvode, rtol: 1}\n",
                  {},
                  {"t.yaml:8: simulation.rtol", "strictly between 0 and 1"}},
        Rejection{"AtolNotPositive",
                  kMinimal + "simulation: {atol: 0}\n",
                  {},
                  {"t.yaml:8: simulation.atol", "positive number or 'auto'"}},
        Rejection{"UnknownLinearSolver",
                  kMinimal + "simulation: {linear_solver: lu}\n",
                  {},
                  {"t.yaml:8: simulation.linear_solver", "cholmod, ldlt, cg"}},
        Rejection{
            "UnknownVolumeAlgorithm",
            kMinimal + "volume: {method: global_nlopt, algorithm: cobyla}\n",
            {},
            {"t.yaml:8: volume.algorithm", "unknown value 'cobyla'", "slsqp, auglag_lbfgs, ccsaq"}},
        Rejection{"VolumeIterationsPositive",
                  kMinimal + "volume: {max_iterations: 0}\n",
                  {},
                  {"t.yaml:8: volume.max_iterations", "positive integer"}},
        Rejection{"UnknownPlanner",
                  kMinimal + "roadmap:\n  planner: prm*\n",
                  {},
                  {"t.yaml:9: roadmap.planner", "prm, prm_star, lazy_prm"}},
        Rejection{"MalformedYaml",
                  kMinimal + "simulation: {dt: 0.1\n",
                  {},
                  {"t.yaml:", "malformed YAML"}},
        Rejection{"MalformedYamlLine",
                  "name: t\nseed: 1\nworkspace: a: b\n",
                  {},
                  {"t.yaml:3: malformed YAML"}},
        Rejection{"TwoDocuments", kMinimal + "---\nname: u\n", {}, {"t.yaml", "2 YAML documents"}},
        Rejection{"EmptyName",
                  "name: ''\nworkspace: {min: [0, 0, 0], max: [1, 1, 1]}\n",
                  {},
                  {"t.yaml:1: name", "empty"}},
        Rejection{"NameWithSlash", "name: a/b\n", {}, {"t.yaml:1: name", "folder name"}},
        Rejection{"NameWithSpace", "name: ball in cup\n", {}, {"t.yaml:1: name", "folder name"}},
        Rejection{"NameDotDot", "name: ..\n", {}, {"t.yaml:1: name"}},
        Rejection{"NameIsList", "name: [a]\n", {}, {"t.yaml:1: name", "expected a string"}},
        Rejection{"MissingObstacleMesh",
                  kMinimal + "obstacles:\n  - mesh: meshes/nothing.obj\n",
                  {},
                  {"t.yaml:9: obstacles[0].mesh", "not found",
                   (scratch() / "meshes" / "nothing.obj").string()}},
        Rejection{"MeshIsDirectory",
                  kMinimal + "obstacles:\n  - mesh: meshes\n",
                  {},
                  {"t.yaml:9: obstacles[0].mesh", "directory"}},
        Rejection{"MissingRobotMesh",
                  kMinimal + "  shape: {mesh: robot.stl}\n",
                  {},
                  {"t.yaml:8: robot.shape.mesh", (scratch() / "robot.stl").string()}},
        Rejection{"ObstacleTwoKinds",
                  kMinimal + "obstacles:\n  - sphere: {radius: 1}\n    box: {}\n",
                  {},
                  {"t.yaml:9: obstacles[0]", "both 'sphere' and 'box'"}},
        Rejection{"ObstacleNoKind",
                  kMinimal + "obstacles:\n  - box: {}\n  - scale: 2\n",
                  {},
                  {"t.yaml:10: obstacles[1]", "needs exactly one of mesh, sphere, box, cup"}},
        Rejection{"ScaleOnSphere",
                  kMinimal + "obstacles:\n  - sphere: {}\n    scale: 2\n",
                  {},
                  {"t.yaml:10: obstacles[0].scale", "only applies to mesh"}},
        Rejection{"MeshScaleZero",
                  kMinimal + "obstacles:\n  - mesh: meshes/cup.obj\n    scale: 0\n",
                  {},
                  {"t.yaml:10: obstacles[0].scale", "positive"}},
        Rejection{"ObstaclesNotList",
                  kMinimal + "obstacles: {box: {}}\n",
                  {},
                  {"t.yaml:8: obstacles", "expected a list"}},
        Rejection{"ObstacleUnknownKey",
                  kMinimal + "obstacles:\n  - sphere: {radius: 1, centre: [0, 0, 0]}\n",
                  {},
                  {"t.yaml:9: unknown key 'obstacles[0].sphere.centre' (did you mean "
                   "'obstacles[0].sphere.center'?)"}},
        Rejection{
            "StartOutsideWorkspace",
            kShort + "robot:\n  start: [0, 0, 6]\n  goal: [0, 0, 0]\n",
            {},
            {"t.yaml:4: robot.start", "outside the workspace", "z = 6 > workspace.max.z = 5"}},
        Rejection{"GoalOutsideWorkspace",
                  kShort + "robot:\n  start: [0, 0, 0]\n  goal: [-7, 0, 0]\n",
                  {},
                  {"t.yaml:5: robot.goal", "x = -7 < workspace.min.x = -5"}},
        Rejection{"ZeroMilestones",
                  kMinimal + "roadmap: {milestones: 0}\n",
                  {},
                  {"t.yaml:8: roadmap.milestones", "positive integer"}},
        Rejection{"NegativeNeighbors",
                  kMinimal + "roadmap: {neighbors: -3}\n",
                  {},
                  {"t.yaml:8: roadmap.neighbors"}},
        Rejection{"ZeroMaxMilestones",
                  kMinimal + "roadmap: {max_milestones: 0}\n",
                  {},
                  {"t.yaml:8: roadmap.max_milestones"}},
        Rejection{"NegativeRoadmapBudget",
                  kMinimal + "roadmap: {max_time_s: -1}\n",
                  {},
                  {"t.yaml:8: roadmap.max_time_s", "positive number"}},
        Rejection{"UnknownSampler",
                  kMinimal + "roadmap: {sampler: brigde}\n",
                  {},
                  {"t.yaml:8: roadmap.sampler", "did you mean 'bridge'",
                   "uniform, obstacle_based, gaussian, bridge, uniform_bridge"}},
        Rejection{"ZeroRetractDistance",
                  kMinimal + "roadmap: {retract_distance: 0}\n",
                  {},
                  {"t.yaml:8: roadmap.retract_distance"}},
        Rejection{"RetractNotABoolean",
                  kMinimal + "roadmap: {retract: yes please}\n",
                  {},
                  {"t.yaml:8: roadmap.retract", "true or false"}},
        Rejection{"NegativeClearanceWeight",
                  kMinimal + "roadmap: {clearance_weight: -1}\n",
                  {},
                  {"t.yaml:8: roadmap.clearance_weight"}},
        Rejection{"ZeroMaxSteps",
                  kMinimal + "simulation: {max_steps: 0}\n",
                  {},
                  {"t.yaml:8: simulation.max_steps"}},
        Rejection{"FractionalMaxSteps",
                  kMinimal + "simulation: {max_steps: 2.5}\n",
                  {},
                  {"t.yaml:8: simulation.max_steps", "expected a positive integer, got 2.5"}},
        Rejection{"GoalToleranceWord",
                  kMinimal + "simulation: {goal_tolerance: big}\n",
                  {},
                  {"t.yaml:8: simulation.goal_tolerance", "or 'auto'"}},
        Rejection{"NegativePathGain",
                  kMinimal + "simulation: {path_gain: -1}\n",
                  {},
                  {"t.yaml:8: simulation.path_gain"}},
        Rejection{"NegativePathDamping",
                  kMinimal + "simulation: {path_damping: -1}\n",
                  {},
                  {"t.yaml:8: simulation.path_damping"}},
        Rejection{"ZeroLookahead",
                  kMinimal + "simulation: {lookahead: 0}\n",
                  {},
                  {"t.yaml:8: simulation.lookahead"}},
        Rejection{"ZeroStallTime",
                  kMinimal + "simulation: {stall_time: 0}\n",
                  {},
                  {"t.yaml:8: simulation.stall_time"}},
        Rejection{"ZeroWallTime",
                  kMinimal + "simulation: {max_wall_s: 0}\n",
                  {},
                  {"t.yaml:8: simulation.max_wall_s"}},
        Rejection{"VolumeToleranceOne",
                  kMinimal + "volume: {tolerance: 1}\n",
                  {},
                  {"t.yaml:8: volume.tolerance", "between 0 and 1"}},
        Rejection{"NegativeContactTolerance",
                  kMinimal + "contact: {tolerance: -0.01}\n",
                  {},
                  {"t.yaml:8: contact.tolerance"}},
        Rejection{"NegativeFramesEvery",
                  kMinimal + "output: {frames_every: -1}\n",
                  {},
                  {"t.yaml:8: output.frames_every", ">= 0"}},
        Rejection{"NegativeSeed", kMinimal + "seed: -1\n", {}, {"t.yaml:8: seed", ">= 0"}},
        Rejection{"HugeSeed", kMinimal + "seed: 99999999999\n", {}, {"t.yaml:8: seed", "at most"}},
        Rejection{"EmptyValue",
                  kMinimal + "simulation:\n  dt:\n",
                  {},
                  {"t.yaml:9: simulation.dt", "nothing (empty value)"}},
        Rejection{"SetWithoutEquals",
                  kMinimal,
                  {"simulation.dt"},
                  {"t.yaml: --set simulation.dt:", "key.path=value"}},
        Rejection{"SetUnknownKey",
                  kMinimal,
                  {"simulation.dtt=0.1"},
                  {"--set simulation.dtt=0.1",
                   "unknown key 'simulation.dtt' (did you mean 'simulation.dt'?)"}},
        Rejection{"SetUnknownSection",
                  kMinimal,
                  {"simulaton.dt=0.1"},
                  {"unknown key 'simulaton.dt' (did you mean 'simulation.dt'?)"}},
        Rejection{
            "SetBadValue",
            kMinimal,
            {"simulation.dt=-1"},
            {"t.yaml: --set simulation.dt=-1: simulation.dt: must be a positive number, got -1"}},
        Rejection{"SetMissingValue",
                  kMinimal,
                  {"simulation.dt="},
                  {"--set simulation.dt=", "missing value"}},
        Rejection{"SetMalformedPath",
                  kMinimal,
                  {"simulation..dt=1"},
                  {"--set simulation..dt=1", "malformed key path"}},
        Rejection{"SetListWithoutIndex", kMinimal, {"obstacles.mesh=a.obj"}, {"obstacles[N]"}},
        Rejection{"SetIndexOutOfRange",
                  kMinimal,
                  {"obstacles[3].box.min=[0, 0, 0]"},
                  {"--set obstacles[3]", "0 items", "out of range"}},
        Rejection{"SetIntoScalar",
                  kMinimal + "  springs: 5\n",
                  {"robot.springs.stiffness=3"},
                  {"--set robot.springs.stiffness=3", "'robot.springs'", "not a map"}},
        Rejection{"SetUnparsableValue",
                  kMinimal,
                  {"robot.start=[0, 0"},
                  {"--set robot.start=[0, 0", "cannot parse"}},
        Rejection{
            "SetMapWithUnknownKey",
            kMinimal,
            {"robot.springs={stifness: 3}"},
            {"--set robot.springs={stifness: 3}",
             "unknown key 'robot.springs.stifness' (did you mean 'robot.springs.stiffness'?)"}},
        Rejection{"SetWorkspaceMakesStartOutside",
                  kMinimal,
                  {"workspace.max=[0.5, 5, 5]"},
                  {"--set workspace.max=[0.5, 5, 5]", "robot.goal", "outside"}}),
    [](const ::testing::TestParamInfo<Rejection>& info) { return std::string(info.param.label); });

TEST(ConfigLoader, MissingFileAndDirectoryAreRejected) {
  const std::string missing = (scratch() / "nope.yaml").string();
  try {
    loadConfig(missing);
    FAIL() << "accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), missing)) << e.what();
    EXPECT_TRUE(contains(e.what(), "not found")) << e.what();
  }
  EXPECT_THROW(loadConfig(scratch().string()), InputError);
  EXPECT_THROW(loadConfig(""), InputError);
}

TEST(ConfigLoader, MalformedYamlReportsTheLine) {
  const std::string msg = errorOf(kMinimal + "simulation:\n  dt: [0.1\n  max_steps: 3\n");
  EXPECT_TRUE(contains(msg, "t.yaml:")) << msg;
  EXPECT_TRUE(contains(msg, "malformed YAML")) << msg;
  // yaml-cpp reports where it gave up; it must be a line of the text, not 0.
  const auto colon = msg.find(':');
  const int line = std::stoi(msg.substr(colon + 1));
  EXPECT_GE(line, 9) << msg;
  EXPECT_LE(line, 11) << msg;
}

// --------------------------------------------------------------------------------- did you mean

TEST(ConfigLoader, DidYouMeanSuggestsTheRightKey) {
  EXPECT_TRUE(
      contains(errorOf(kMinimal + "  sprngs: {stiffness: 1}\n"), "did you mean 'robot.springs'?"));
  EXPECT_TRUE(contains(errorOf(kMinimal + "  springs: {stifness: 1}\n"),
                       "did you mean 'robot.springs.stiffness'?"));
  EXPECT_TRUE(
      contains(errorOf(kMinimal + "  pressure: {nrt: 1}\n"), "did you mean 'robot.pressure.nRT'?"));
  EXPECT_TRUE(contains(errorOf(kMinimal + "simulation: {intergator: explicit}\n"),
                       "did you mean 'simulation.integrator'?"));
  EXPECT_TRUE(contains(errorOf(kMinimal + "roadmap: {milestone: 10}\n"),
                       "did you mean 'roadmap.milestones'?"));
  EXPECT_TRUE(contains(errorOf(kMinimal + "obstacle: []\n"), "did you mean 'obstacles'?"));
  EXPECT_TRUE(
      contains(errorOf(kMinimal + "roadmap: {planner: lazyprm}\n"), "did you mean 'lazy_prm'?"));
  EXPECT_TRUE(contains(errorOf(kMinimal, {"robot.shape.icosphere.radios=2"}),
                       "did you mean 'robot.shape.icosphere.radius'?"));
  EXPECT_FALSE(contains(errorOf(kMinimal + "zzzzzzzz: 1\n"), "did you mean"));
}

// ------------------------------------------------------------------------------------- --set

TEST(ConfigLoader, OverridesScalarListNestedAndEnum) {
  const ExperimentConfig c =
      parse(kMinimal, {"simulation.dt=0.001", "robot.start=[0,0,5]", "robot.springs.stiffness=50",
                       "simulation.integrator=explicit", "seed = 7", "name=other_name",
                       "robot.pressure.nRT=auto", "contact.tolerance=0.5"});
  EXPECT_EQ(c.simulation.dt, 0.001);
  EXPECT_EQ(c.robot.start, Eigen::Vector3d(0, 0, 5));
  EXPECT_EQ(c.robot.springs.stiffness, 50.0);
  EXPECT_EQ(c.robot.springs.damping, 2.0);  // siblings keep their values
  EXPECT_EQ(c.simulation.integrator, "explicit");
  EXPECT_EQ(c.seed, 7);
  EXPECT_EQ(c.name, "other_name");
  EXPECT_TRUE(isAuto(c.robot.pressure.nRT));
  EXPECT_EQ(c.contact.tolerance, 0.5);
}

TEST(ConfigLoader, OverridesReplaceFileValuesAndLaterOnesWin) {
  const ExperimentConfig c = parse(kMinimal + "simulation: {dt: 0.01, max_steps: 5}\n",
                                   {"simulation.dt=0.002", "simulation.dt=0.003",
                                    "robot={start: [1, 1, 1], goal: [2, 2, 2], mass: 3}"});
  EXPECT_EQ(c.simulation.dt, 0.003);
  EXPECT_EQ(c.simulation.max_steps, 5);
  EXPECT_EQ(c.robot.start, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(c.robot.mass, 3.0);
}

TEST(ConfigLoader, OverridesAddressListItemsAndSwitchKinds) {
  const std::string yaml = kMinimal +
                           "obstacles:\n"
                           "  - sphere: {center: [3, 3, 3], radius: 0.5}\n"
                           "  - mesh: meshes/cup.obj\n"
                           "    scale: 2\n";
  const ExperimentConfig c = parse(
      yaml, {"obstacles[0].sphere.radius=0.25", "obstacles[1].box={min: [0, 0, 0], max: [1, 2, 3]}",
             "obstacles[2]={cup: {segments: 12}}", "obstacles[3].sphere.radius=4",
             "robot.shape.cylinder.radius=0.4"});
  ASSERT_EQ(c.obstacles.size(), 4u);
  EXPECT_EQ(c.obstacles[0].sphere.radius, 0.25);
  EXPECT_EQ(c.obstacles[0].sphere.center, Eigen::Vector3d(3, 3, 3));
  // Setting the box of a mesh item replaces the mesh and its scale.
  EXPECT_EQ(c.obstacles[1].kind, ObstacleConfig::Kind::Box);
  EXPECT_EQ(c.obstacles[1].box.max, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(c.obstacles[2].kind, ObstacleConfig::Kind::Cup);
  EXPECT_EQ(c.obstacles[2].cup.segments, 12);
  EXPECT_EQ(c.obstacles[3].kind, ObstacleConfig::Kind::Sphere);
  EXPECT_EQ(c.obstacles[3].sphere.radius, 4.0);
  EXPECT_EQ(c.robot.shape.kind, RobotShapeConfig::Kind::Cylinder);
  EXPECT_EQ(c.robot.shape.radius, 0.4);
}

TEST(ConfigLoader, OverridesCreateMissingSectionsAndCompleteAConfig) {
  const ExperimentConfig c =
      parse("name: t\n", {"workspace.min=[0,0,0]", "workspace.max=[2,2,2]", "robot.start=[1,1,1]",
                          "robot.goal=[1,1,1.5]", "volume.tolerance=0.5"});
  EXPECT_EQ(c.workspace.max, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(c.robot.goal, Eigen::Vector3d(1, 1, 1.5));
  EXPECT_EQ(c.volume.tolerance, 0.5);
}

TEST(ConfigLoader, OverridesApplyToLoadConfigToo) {
  const fs::path file = scratch() / "sub" / "scene.yaml";
  writeFile(file, kMinimal + "obstacles:\n  - mesh: ../meshes/cup.obj\n");
  const ExperimentConfig c = loadConfig(file.string(), {"simulation.max_steps=12"});
  EXPECT_EQ(c.simulation.max_steps, 12);
  EXPECT_EQ(fs::path(c.base_dir), scratch() / "sub");
  EXPECT_EQ(fs::path(c.obstacles[0].mesh.mesh), scratch() / "meshes" / "cup.obj");
  try {
    loadConfig(file.string(), {"simulation.max_step=12"});
    FAIL() << "accepted an unknown --set key";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), file.string() + ": --set simulation.max_step=12")) << e.what();
    EXPECT_TRUE(contains(e.what(), "did you mean 'simulation.max_steps'?")) << e.what();
  }
}

// --------------------------------------------------------------------------------- round trip

ExperimentConfig richConfig() {
  return parse(
      kContractExample,
      {"obstacles[3]={cup: {base_center: [1, 1, 1], rim_radius: 0.7}}",
       "robot.shape={cylinder: {radius: 0.3, length: 2.5, axis: [0, 0.6, 0.8]}}",
       "simulation.path_damping=12.5", "simulation.lookahead=auto", "robot.springs.bending=0.1",
       "simulation.dt=0.1234567890123", "roadmap.planner=lazy_prm", "seed=2147483647"});
}

TEST(ConfigLoader, JsonRoundTripGivesTheSameConfig) {
  for (const ExperimentConfig& original : {richConfig(), parse(kMinimal)}) {
    const nlohmann::json j = configToJson(original);
    const ExperimentConfig again =
        parseConfig(j.dump(2), "resolved.json", "/nonexistent/elsewhere");
    EXPECT_EQ(configToJson(again), j);
  }
}

TEST(ConfigLoader, YamlRoundTripGivesTheSameConfig) {
  for (const ExperimentConfig& original : {richConfig(), parse(kMinimal)}) {
    const std::string yaml = configToYaml(original);
    const ExperimentConfig again = parseConfig(yaml, "resolved.yaml", "/nonexistent/elsewhere");
    EXPECT_EQ(configToJson(again), configToJson(original)) << yaml;
  }
}

TEST(ConfigLoader, AutoValuesSurviveTheRoundTrip) {
  const ExperimentConfig c = richConfig();
  const nlohmann::json j = configToJson(c);
  EXPECT_EQ(j["robot"]["pressure"]["nRT"], "auto");
  EXPECT_EQ(j["simulation"]["lookahead"], "auto");
  EXPECT_EQ(j["simulation"]["path_damping"], 12.5);
  EXPECT_EQ(j["simulation"]["goal_tolerance"], 0.1);
  EXPECT_EQ(j["contact"]["tolerance"], 0.01);
  const ExperimentConfig again = parseConfig(j.dump(), "r.json", "/");
  EXPECT_TRUE(isAuto(again.robot.pressure.nRT));
  EXPECT_TRUE(isAuto(again.simulation.lookahead));
  EXPECT_EQ(again.simulation.path_damping, 12.5);
  const ExperimentConfig defaults = parseConfig(configToYaml(parse(kMinimal)), "r.yaml", "/");
  EXPECT_TRUE(isAuto(defaults.simulation.goal_tolerance));
  EXPECT_TRUE(isAuto(defaults.contact.tolerance));
}

TEST(ConfigLoader, JsonHasTheContractStructure) {
  const nlohmann::json j = configToJson(richConfig());
  EXPECT_EQ(j["name"], "ball_in_cup");
  ASSERT_EQ(j["obstacles"].size(), 4u);
  EXPECT_TRUE(j["obstacles"][0].contains("mesh"));
  EXPECT_EQ(j["obstacles"][1]["sphere"]["radius"], 0.5);
  EXPECT_EQ(j["obstacles"][2]["box"]["max"], nlohmann::json::array({2.0, 2.0, 1.0}));
  EXPECT_EQ(j["obstacles"][3]["cup"]["rim_radius"], 0.7);
  EXPECT_EQ(j["robot"]["shape"].size(), 1u);  // only the chosen alternative
  EXPECT_EQ(j["robot"]["shape"]["cylinder"]["axis"], nlohmann::json::array({0.0, 0.6, 0.8}));
  EXPECT_EQ(j["simulation"]["dt"], 0.1234567890123);
  EXPECT_EQ(j["seed"], 2147483647);
  EXPECT_FALSE(j.contains("base_dir"));
}

// ------------------------------------------------------------------------------- key reference

void leafPaths(const nlohmann::json& j, const std::string& path, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) leafPaths(v, path.empty() ? k : path + "." + k, out);
  } else if (j.is_array() && !j.empty() && j[0].is_object()) {
    for (const auto& item : j) leafPaths(item, path + "[]", out);
  } else {
    out.insert(path);
  }
}

TEST(ConfigLoader, KnownKeysMatchWhatTheLoaderWrites) {
  const std::vector<std::string> keys = knownKeys();
  const std::set<std::string> key_set(keys.begin(), keys.end());
  EXPECT_EQ(key_set.size(), keys.size()) << "duplicate keys";
  for (const char* k : {"name",
                        "seed",
                        "workspace.min",
                        "obstacles",
                        "obstacles[]",
                        "obstacles[].mesh",
                        "obstacles[].rotate_deg",
                        "obstacles[].cup.wall",
                        "robot.shape.cylinder.axis",
                        "robot.shape.mesh",
                        "robot.pressure.nRT",
                        "robot.pressure.bulk_ratio",
                        "roadmap.max_milestones",
                        "simulation.path_damping",
                        "simulation.lookahead",
                        "simulation.stall_time",
                        "simulation.max_wall_s",
                        "volume.tolerance",
                        "contact.tolerance",
                        "output.frames_every"})
    EXPECT_TRUE(key_set.count(k)) << k;

  // Every value configToJson writes (all obstacle kinds, all shape kinds) is a known key, and
  // every known leaf is written by some config.
  std::set<std::string> written;
  leafPaths(configToJson(richConfig()), "", written);
  leafPaths(configToJson(parse(kMinimal)), "", written);
  leafPaths(configToJson(parse(kMinimal + "  shape: {mesh: meshes/robot.obj}\n")), "", written);
  for (const auto& w : written) EXPECT_TRUE(key_set.count(w)) << "written but unknown: " << w;
  for (const auto& k : keys) {
    const bool is_leaf = std::none_of(keys.begin(), keys.end(), [&](const std::string& o) {
      return o.size() > k.size() && o.compare(0, k.size(), k) == 0 &&
             (o[k.size()] == '.' || o[k.size()] == '[');
    });
    if (is_leaf) {
      EXPECT_TRUE(written.count(k)) << "known but never written: " << k;
    }
  }
}

TEST(ConfigLoader, EveryKnownKeyCanBeSet) {
  // --set accepts every documented path (the value may still be rejected, but not the key).
  for (std::string k : knownKeys()) {
    for (std::size_t p; (p = k.find("[]")) != std::string::npos;) k.replace(p, 2, "[0]");
    const std::string msg = errorOf(kMinimal, {k + "=~"});
    EXPECT_FALSE(contains(msg, "unknown key")) << k << ": " << msg;
    EXPECT_FALSE(contains(msg, "malformed key path")) << k << ": " << msg;
  }
}

TEST(ConfigLoader, EveryKnownKeyIsDocumented) {
  const std::string path = std::string(SOFTPATH_SOURCE_DIR) + "/docs/config-reference.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot read " << path;
  std::stringstream text;
  text << in.rdbuf();
  for (const auto& k : knownKeys())
    EXPECT_TRUE(contains(text.str(), "`" + k + "`"))
        << "docs/config-reference.md does not document `" << k << "`";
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
