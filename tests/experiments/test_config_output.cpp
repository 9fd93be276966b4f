// Config loader: --set overrides, the JSON and YAML round trip, and the key reference staying
// in sync with the loader and the docs.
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

TEST(ConfigLoader, ObstacleMotionRoundTripsWithOnlyItsKindsKeys) {
  const ExperimentConfig c =
      parse(kMinimal +
            "obstacles:\n  - box: {min: [0, 0, 0], max: [1, 1, 1]}\n"
            "    motion: {period: 4, keyframes: [{t: 0}, {t: 2, translation: [0, 2, 0], "
            "rotation: [0, 0, 45]}]}\n  - sphere: {}\n"
            "    motion: {angular_velocity: [0, 0, 30], pivot: [1, 0, 0]}\n"
            "  - sphere: {}\n");
  ASSERT_TRUE(c.obstacles[0].motion && c.obstacles[1].motion);
  EXPECT_FALSE(c.obstacles[2].motion);
  ASSERT_EQ(c.obstacles[0].motion->keyframes.size(), 2u);
  EXPECT_EQ(c.obstacles[0].motion->keyframes[1].rotation_deg, Eigen::Vector3d(0, 0, 45));
  EXPECT_EQ(c.obstacles[0].motion->period, 4);
  EXPECT_EQ(c.obstacles[1].motion->pivot, Eigen::Vector3d(1, 0, 0));
  const nlohmann::json j = configToJson(c);
  EXPECT_FALSE(j["obstacles"][0]["motion"].contains("velocity"));
  EXPECT_FALSE(j["obstacles"][1]["motion"].contains("keyframes"));
  EXPECT_FALSE(j["obstacles"][2].contains("motion"));
  EXPECT_EQ(configToJson(parseConfig(j.dump(), "r.json", "/")), j);
  EXPECT_EQ(configToJson(parseConfig(configToYaml(c), "r.yaml", "/")), j);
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
  leafPaths(configToJson(parse(kMinimal + "  shape: {rod: {length: 2}}\n")), "", written);
  // Both kinds of obstacle motion.
  leafPaths(configToJson(parse(kMinimal +
                               "obstacles:\n  - sphere: {}\n    motion: {velocity: [1, 0, 0]}\n"
                               "  - sphere: {}\n    motion: {period: 2, keyframes: [{t: 0}, "
                               "{t: 1, translation: [1, 0, 0], rotation: [0, 0, 90]}]}\n")),
            "", written);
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
