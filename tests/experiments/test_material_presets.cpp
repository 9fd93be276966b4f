// robot.material.preset: a measured material fills the section in SI units, the section's own
// keys override it, an unknown name is refused naming the key, and robot.mass: auto is the
// skin's density x thickness x rest surface area.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/Error.h"
#include "core/MaterialPresets.h"
#include "experiments/ConfigLoader.h"
#include "experiments/Experiment.h"
#include "support/ConfigTestInputs.h"

using softpath::core::ExperimentConfig;
using softpath::core::InputError;
using softpath::core::MaterialModel;
using namespace softpath::experiments;
using namespace softpath::config_test;

namespace {

std::string withMaterial(const std::string& material_lines) {
  return kMinimal + "  material:\n" + material_lines;
}

}  // namespace

TEST(MaterialPreset, FillsTheMembraneInSiUnits) {
  const ExperimentConfig c = parse(withMaterial("    preset: ecoflex_00_30\n"));
  EXPECT_EQ(c.robot.material.preset, "ecoflex_00_30");
  EXPECT_EQ(c.robot.material.model, MaterialModel::kMembrane);
  // Smooth-On's datasheet: 100 % modulus 10 psi, specific gravity 1.07 (docs/materials.md).
  EXPECT_DOUBLE_EQ(c.robot.material.youngs_modulus, 69e3);
  EXPECT_DOUBLE_EQ(c.robot.material.density, 1070.0);
  EXPECT_DOUBLE_EQ(c.robot.material.thickness, 1e-3);
  EXPECT_DOUBLE_EQ(c.robot.material.poisson, 0.49);
  // Every preset is a usable membrane: finite positive values, Poisson's ratio below 0.5.
  for (const std::string& name : softpath::core::materialPresets().names()) {
    const ExperimentConfig p = parse(kMinimal, {"robot.material.preset=" + name});
    EXPECT_EQ(p.robot.material.model, MaterialModel::kMembrane) << name;
    for (double v : {p.robot.material.youngs_modulus, p.robot.material.density,
                     p.robot.material.thickness, p.robot.material.poisson})
      EXPECT_TRUE(std::isfinite(v) && v > 0) << name;
    EXPECT_LT(p.robot.material.poisson, 0.5) << name;
  }
}

TEST(MaterialPreset, ExplicitKeysOverrideItWhereverTheyAre) {
  // A key before the preset in the file, one after it, and one from --set all win.
  const ExperimentConfig c = parse(withMaterial("    youngs_modulus: 1.0e5\n"
                                                "    preset: dragon_skin_10\n"
                                                "    density: 1200\n"),
                                   {"robot.material.thickness=0.002"});
  EXPECT_DOUBLE_EQ(c.robot.material.youngs_modulus, 1e5);
  EXPECT_DOUBLE_EQ(c.robot.material.density, 1200.0);
  EXPECT_DOUBLE_EQ(c.robot.material.thickness, 0.002);
  EXPECT_DOUBLE_EQ(c.robot.material.poisson, 0.49);  // the preset's
  EXPECT_EQ(c.robot.material.model, MaterialModel::kMembrane);
  const ExperimentConfig s = parse(withMaterial("    preset: latex\n    model: springs\n"));
  EXPECT_EQ(s.robot.material.model, MaterialModel::kSprings);
  // The written config reads back to the same values.
  const ExperimentConfig again = parseConfig(configToYaml(c), "again.yaml", scratch().string());
  EXPECT_EQ(again.robot.material.preset, "dragon_skin_10");
  EXPECT_DOUBLE_EQ(again.robot.material.youngs_modulus, 1e5);
  EXPECT_DOUBLE_EQ(again.robot.material.thickness, 0.002);
  EXPECT_DOUBLE_EQ(again.robot.material.density, 1200.0);
}

TEST(MaterialPreset, AnUnknownNameIsRefusedNamingTheKey) {
  const std::string e = errorOf(withMaterial("    preset: dragonskin_10\n"));
  EXPECT_TRUE(contains(e, "t.yaml:9")) << e;
  EXPECT_TRUE(contains(e, "robot.material.preset")) << e;
  EXPECT_TRUE(contains(e, "did you mean 'dragon_skin_10'")) << e;
  EXPECT_TRUE(
      contains(errorOf(kMinimal, {"robot.material.preset=rubber"}), "robot.material.preset"));
}

TEST(MaterialPreset, AutoMassIsDensityTimesThicknessTimesArea) {
  // A flat-capped cylinder's mesh has a closed-form area: n side rectangles of chord
  // 2 r sin(pi/n) by the length, and two caps of n triangles of area r^2 sin(2 pi/n) / 2.
  const double r = 0.02, length = 0.06;
  const int n = 16;
  const ExperimentConfig c = parse(
      "name: t\nworkspace: {min: [-1, -1, -1], max: [1, 1, 1]}\nrobot:\n"
      "  shape:\n    cylinder: {radius: 0.02, length: 0.06, segments: 16, rings: 4}\n"
      "  start: [0, 0, 0]\n  goal: [0.5, 0, 0]\n  mass: auto\n  material: {preset: nitrile}\n");
  const double pi = std::numbers::pi;
  const double area = n * 2 * r * std::sin(pi / n) * length + n * r * r * std::sin(2 * pi / n);
  const double expected = 1000.0 * 0.08e-3 * area;
  const PreparedExperiment e = prepareExperiment(c);
  EXPECT_NEAR(e.resolved.mass, expected, 1e-12 * expected);
  EXPECT_NEAR(e.robot->masses().sum(), expected, 1e-12 * expected);
  EXPECT_NEAR(e.resolved.edge_stiffness, c.robot.springs.stiffness * expected, 1e-9);
  // Without a density there is nothing to take the mass from.
  ExperimentConfig bare = parse(kMinimal + "  mass: auto\n");
  try {
    prepareExperiment(bare);
    ADD_FAILURE() << "auto mass without density accepted";
  } catch (const InputError& err) {
    EXPECT_TRUE(contains(err.what(), "robot.mass")) << err.what();
    EXPECT_TRUE(contains(err.what(), "robot.material.density")) << err.what();
  }
}
