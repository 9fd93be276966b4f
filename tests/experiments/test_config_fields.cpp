// The field tables (core/ConfigFields.h) behind the config loader and docs/config-reference.md:
// every implementation name of every registry is accepted by the loader and documented, the
// page's generated tables are current, and the drift check notices a changed row.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/ConfigFields.h"
#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/ConfigReference.h"
#include "experiments/JsonForms.h"
#include "geometry/ConfigFields.h"
#include "planning/ConfigFields.h"
#include "planning/MilestoneSamplers.h"
#include "planning/RoadmapBuilder.h"
#include "solvers/ConfigFields.h"
#include "solvers/Integrator.h"
#include "solvers/LinearSolver.h"
#include "solvers/VolumeMethod.h"

namespace softpath::experiments {
namespace {

const std::string kConfig = R"(name: t
workspace: {min: [-5, -5, -5], max: [5, 5, 5]}
robot: {start: [0, 0, 0], goal: [1, 0, 0]}
)";

std::string page() {
  std::ifstream in(std::string(SOFTPATH_SOURCE_DIR) + "/docs/config-reference.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The page's row of `key`.
std::string rowOf(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("| `" + key + "` |");
  if (at == std::string::npos) return "";
  return text.substr(at, text.find('\n', at) - at);
}

struct Choice {
  std::string key;
  std::vector<std::string> names;
  std::vector<std::string> with;  // other --set values a name needs
};

std::vector<Choice> registryChoices() {
  return {
      {"simulation.integrator", solvers::Integrator::names(), {"simulation.linear_solver=cholmod"}},
      {"simulation.linear_solver", solvers::LinearSolver::names(), {}},
      {"simulation.linear_solver", {"klu"}, {"simulation.integrator=cvode"}},
      {"volume.method", solvers::VolumeMethod::names(), {}},
      {"roadmap.planner", planning::RoadmapBuilder::names(), {}},
      {"roadmap.sampler", planning::milestoneSamplerNames(), {}},
  };
}

TEST(ConfigFields, EveryRegistryNameIsAcceptedAndDocumented) {
  const std::string text = page();
  int checked = 0;
  for (const Choice& c : registryChoices()) {
    ASSERT_FALSE(c.names.empty()) << c.key;
    const std::string row = rowOf(text, c.key);
    ASSERT_FALSE(row.empty()) << "docs/config-reference.md has no row for " << c.key;
    for (const std::string& name : c.names) {
      std::vector<std::string> sets = c.with;
      sets.push_back(c.key + "=" + name);
      EXPECT_NO_THROW(parseConfig(kConfig, "t.yaml", ".", sets)) << c.key << "=" << name;
      EXPECT_NE(row.find("`" + name + "`"), std::string::npos)
          << c.key << ": `" << name << "` undocumented";
      ++checked;
    }
  }
  EXPECT_GE(checked, 12);
}

TEST(ConfigFields, ANameNoRegistryHasIsRejected) {
  for (const Choice& c : registryChoices()) {
    std::vector<std::string> sets = c.with;
    sets.push_back(c.key + "=no_such_thing");
    EXPECT_THROW(parseConfig(kConfig, "t.yaml", ".", sets), core::InputError) << c.key;
  }
}

TEST(ConfigFields, ThePageIsCurrent) {
  std::vector<std::string> stale;
  updateReference(page(), stale);
  EXPECT_TRUE(stale.empty())
      << "docs/config-reference.md is stale in `" << (stale.empty() ? "" : stale[0])
      << "`: run build/experiments/softpath config-reference docs/config-reference.md --write";
}

TEST(ConfigFields, TheDriftCheckSeesAChangedRow) {
  std::string text = page();
  const std::string row = rowOf(text, "simulation.dt");
  ASSERT_FALSE(row.empty());
  text.replace(text.find(row), row.size(),
               "| `simulation.dt` | number > 0 [s] | `0.005` | Time step. |");
  std::vector<std::string> stale;
  const std::string fixed = updateReference(text, stale);
  ASSERT_EQ(stale, std::vector<std::string>{"simulation"});
  EXPECT_EQ(fixed, page());
  EXPECT_THROW(updateReference("no markers here", stale), core::InputError);
}

TEST(ConfigFields, DefaultsAndOutputComeFromTheTables) {
  // The loader writes every table row back, with the struct's default when the file has none.
  const nlohmann::json j = configToJson(parseConfig(kConfig, "t.yaml", "."));
  for (const auto& f : planning::simulationFields().fields)
    EXPECT_TRUE(j["simulation"].contains(f.name)) << f.name;
  for (const auto& f : planning::roadmapFields().fields)
    EXPECT_TRUE(j["roadmap"].contains(f.name)) << f.name;
  EXPECT_EQ(j["simulation"]["dt"].get<double>(), core::SimulationConfig{}.dt);
  EXPECT_EQ(j["contact"]["tolerance"], "auto");
}

TEST(ConfigFields, LibraryCallersGetTheLoadersBounds) {
  core::RoadmapConfig cfg;
  EXPECT_NO_THROW(core::checkFields(cfg, planning::roadmapFields()));
  cfg.milestones = 0;
  try {
    core::checkFields(cfg, planning::roadmapFields());
    FAIL() << "milestones 0 accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("roadmap.milestones: must be a positive integer, got 0"),
              std::string::npos)
        << e.what();
  }
  core::VolumeConfig vol;
  vol.tolerance = 1.5;
  EXPECT_THROW(core::checkFields(vol, solvers::volumeFields()), core::InputError);
}

// The structured sections come from their tables too: every key of every obstacle kind and robot
// shape is read, written back under its alternative (a mesh obstacle's keys in the item itself)
// and has its row on the page.
TEST(ConfigFields, EveryAlternativeKeyIsReadWrittenAndDocumented) {
  const std::string mesh = std::string(SOFTPATH_SOURCE_DIR) + "/tests/fuzz/corpus/obj/tetra.obj";
  const std::string text = kConfig + "obstacles:\n  - sphere: {radius: 0.25}\n" +
                           "  - box: {min: [2, 2, 2], max: [3, 3, 4]}\n" +
                           "  - cup: {base_center: [-3, -3, 0]}\n" + "  - mesh: '" + mesh +
                           "'\n    scale: 0.5\n";
  const nlohmann::json j =
      configToJson(parseConfig(text, "t.yaml", ".", {"robot.shape.cylinder.length=2.5"}));
  const std::string doc = page();
  auto expectAll = [&](const nlohmann::json& at, const auto& table, const std::string& path) {
    for (const auto& f : table.fields) {
      EXPECT_TRUE(at.contains(f.name)) << path << "." << f.name << " not written back";
      EXPECT_FALSE(rowOf(doc, path + "." + f.name).empty()) << path << "." << f.name;
    }
  };
  expectAll(j["obstacles"][0]["sphere"], geometry::sphereObstacleFields(), "obstacles[].sphere");
  expectAll(j["obstacles"][1]["box"], geometry::boxObstacleFields(), "obstacles[].box");
  expectAll(j["obstacles"][2]["cup"], geometry::cupObstacleFields(), "obstacles[].cup");
  expectAll(j["obstacles"][3], geometry::meshObstacleFields(), "obstacles[]");
  expectAll(j["robot"]["shape"]["cylinder"], geometry::cylinderShapeFields(),
            "robot.shape.cylinder");
  expectAll(j["robot"], core::robotFields(), "robot");
  expectAll(j["workspace"], planning::workspaceFields(), "workspace");
  EXPECT_EQ(j["obstacles"][0]["sphere"]["radius"].get<double>(), 0.25);
  EXPECT_EQ(j["obstacles"][3]["scale"].get<double>(), 0.5);
  EXPECT_EQ(j["robot"]["shape"]["cylinder"]["length"].get<double>(), 2.5);
  EXPECT_EQ(j["obstacles"][0].size(), 1u) << "a sphere holds only its own map";
  // A mesh obstacle's own keys belong to mesh obstacles only.
  EXPECT_THROW(parseConfig(kConfig + "obstacles:\n  - sphere: {}\n    scale: 2\n", "t.yaml", "."),
               core::InputError);
}

}  // namespace
}  // namespace softpath::experiments
