// Roadmap growth within roadmap.max_time_s, the milestone samplers (roadmap.sampler) and the
// retraction of milestones toward the medial axis (roadmap.retract), through the builder API on
// scenes of axis-aligned boxes whose distances are known analytically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/Error.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "planning/MedialRetraction.h"
#include "planning/MilestoneSamplers.h"
#include "planning/Roadmap.h"
#include "planning/RoadmapBuilder.h"
#include "support/BoxScenes.h"

namespace softpath::planning {
namespace {

using Eigen::Vector3d;

using test_support::Box;
using test_support::BoxScene;
using test_support::sealedGoal;

// experiments/narrow_passages/bug_trap.yaml: the start inside a closed box whose only opening
// is a 2 x 2 duct reaching 7.5 units inward from the +x wall.
BoxScene bugTrap() {
  return BoxScene(Vector3d::Constant(-14), Vector3d::Constant(14),
                  {{{-6, -6, -6}, {-5.5, 6, 6}},
                   {{-6, -6, -6}, {6, -5.5, 6}},
                   {{-6, 5.5, -6}, {6, 6, 6}},
                   {{-6, -6, -6}, {6, 6, -5.5}},
                   {{-6, -6, 5.5}, {6, 6, 6}},
                   {{5.5, -6, -6}, {6, -1, 6}},
                   {{5.5, 1, -6}, {6, 6, 6}},
                   {{5.5, -1, -6}, {6, 1, -1}},
                   {{5.5, -1, 1}, {6, 1, 6}},
                   {{-2, -1.25, -1.25}, {5.5, -1, 1.25}},
                   {{-2, 1, -1.25}, {5.5, 1.25, 1.25}},
                   {{-2, -1, -1.25}, {5.5, 1, -1}},
                   {{-2, -1, 1}, {5.5, 1, 1.25}}},
                  {-3, 3, 3}, {10, 0, 0});
}

// A wall across x in [4.5, 5.5] with one slot 0.6 wide (y in [4.7, 5.3], all z).
BoxScene thinSlot() {
  return BoxScene(Vector3d::Zero(), Vector3d::Constant(10),
                  {{{4.5, -1, -1}, {5.5, 4.7, 11}}, {{4.5, 5.3, -1}, {5.5, 11, 11}}}, {2, 2, 5},
                  {8, 8, 5});
}

// Two parallel plates, z in [3, 4] and [6, 7], beyond the workspace in x and y: a slot of
// half-gap 1 round the mid-plane z = 5.
BoxScene parallelPlates() {
  return BoxScene(Vector3d::Zero(), Vector3d::Constant(10),
                  {{{-1, -1, 3}, {11, 11, 4}}, {{-1, -1, 6}, {11, 11, 7}}}, {5, 5, 1}, {5, 5, 9});
}

// No growth past `milestones` unless a test asks for it.
core::RoadmapConfig config(const std::string& sampler, bool retract, int milestones = 400) {
  core::RoadmapConfig c;
  c.milestones = milestones;
  c.max_milestones = milestones;
  c.sampler = sampler;
  c.retract = retract;
  c.sampler_distance = 1.0;
  c.retract_distance = 3.0;
  return c;
}

RoadmapQuery build(const BoxScene& s, const core::RoadmapConfig& cfg, std::uint32_t seed,
                   Roadmap& out) {
  return RoadmapBuilder::create(cfg.planner)
      ->build(s.obstacles, s.workspace, cfg, s.start, s.goal, seed, out);
}

// The sampled milestones, start and goal (the last two) left out.
std::vector<Vector3d> sampled(const Roadmap& r) {
  std::vector<Vector3d> p;
  for (int i = 0; i + 2 < r.numMilestones(); ++i) p.push_back(r.milestone(i).position);
  return p;
}

// --- Growth within the time budget -------------------------------------------------------------

TEST(RoadmapGrowth, BugTrapUnconnectedAtTheOldCapConnectsWithTheDefaultBudget) {
  const BoxScene s = bugTrap();
  Roadmap r;
  auto old = config("uniform", false);  // the former defaults: uniform, no retraction, cap 4000
  old.max_milestones = 4000;
  const RoadmapQuery q_old = build(s, old, 2, r);
  EXPECT_FALSE(q_old.connected);
  EXPECT_EQ(r.numMilestones(), 4002);
  EXPECT_FALSE(q_old.budget_exhausted);  // stopped by the cap

  core::RoadmapConfig defaults;
  const RoadmapQuery q = build(s, defaults, 2, r);
  EXPECT_TRUE(q.connected);
  EXPECT_FALSE(q.budget_exhausted);
  EXPECT_GT(r.numMilestones(), 4002);
  EXPECT_EQ(q.start_component, q.goal_component);
  EXPECT_LT(q.seconds, defaults.max_time_s);
}

TEST(RoadmapGrowth, ATinyBudgetReportsTheComponentsOfStartAndGoal) {
  const BoxScene s = sealedGoal();
  auto cfg = config("uniform", true, 200);
  cfg.max_milestones = 100000000;
  cfg.max_time_s = 0.3;
  Roadmap r;
  const RoadmapQuery q = build(s, cfg, 4, r);
  EXPECT_FALSE(q.connected);
  EXPECT_TRUE(q.budget_exhausted);
  EXPECT_FALSE(q.stopped);
  EXPECT_GE(q.seconds, 0.3);
  EXPECT_LT(q.seconds, 0.3 + 20.0);  // the last round's export and query come after the budget
  EXPECT_GT(r.numMilestones(), 202);
  EXPECT_EQ(q.start_component, r.componentSize(q.start));
  EXPECT_EQ(q.goal_component, r.componentSize(q.goal));
  EXPECT_GT(q.start_component, 10 * q.goal_component);  // the cavity holds 8 of the 1000 units
  EXPECT_GE(q.goal_component, 1);
  EXPECT_LE(q.start_component + q.goal_component, r.numMilestones());
}

TEST(RoadmapGrowth, RejectsABadBudgetAndAnUnknownSampler) {
  const BoxScene s = thinSlot();
  const auto message = [&](const core::RoadmapConfig& cfg) {
    Roadmap r;
    try {
      build(s, cfg, 1, r);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto cfg = config("uniform", true, 20);
  cfg.max_time_s = -1;
  EXPECT_NE(message(cfg).find("roadmap.max_time_s"), std::string::npos);
  cfg = config("brigde", true, 20);
  EXPECT_NE(message(cfg).find("roadmap.sampler: unknown sampler 'brigde'"), std::string::npos);
  cfg = config("uniform", true, 20);
  cfg.retract_distance = 0;
  EXPECT_NE(message(cfg).find("roadmap.retract_distance"), std::string::npos);
  EXPECT_EQ(message(config("uniform", true, 20)), "");
}

// --- Samplers ----------------------------------------------------------------------------------

TEST(MilestoneSamplers, TheRegistryListsThemInOrder) {
  EXPECT_EQ(milestoneSamplerNames(),
            (std::vector<std::string>{"uniform", "obstacle_based", "gaussian", "bridge",
                                      "uniform_bridge"}));
  EXPECT_THROW(checkMilestoneSampler("x"), core::InputError);
}

class EverySampler : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(EverySampler, SameSeedSameMilestonesOtherSeedOthers) {
  const auto& [planner, sampler] = GetParam();
  const BoxScene s = thinSlot();
  auto cfg = config(sampler, true, 120);
  cfg.planner = planner;
  Roadmap a, b, c;
  build(s, cfg, 7, a);
  build(s, cfg, 8, b);  // a build in between must not disturb the next one
  build(s, cfg, 7, c);
  ASSERT_EQ(a.numMilestones(), c.numMilestones());
  ASSERT_EQ(a.numLinks(), c.numLinks());
  for (int i = 0; i < a.numMilestones(); ++i)
    EXPECT_EQ(a.milestone(i).position, c.milestone(i).position);
  for (int i = 0; i < a.numLinks(); ++i)
    EXPECT_TRUE(a.link(i).a == c.link(i).a && a.link(i).b == c.link(i).b);
  int moved = 0;
  for (int i = 0; i + 2 < std::min(a.numMilestones(), b.numMilestones()); ++i)
    moved += a.milestone(i).position != b.milestone(i).position;
  EXPECT_GT(moved, 100);
  for (const Vector3d& p : sampled(a)) EXPECT_FALSE(s.insideSolid(p)) << p.transpose();
}

INSTANTIATE_TEST_SUITE_P(PlannersAndSamplers, EverySampler,
                         ::testing::Combine(::testing::Values("prm", "lazy_prm"),
                                            ::testing::ValuesIn(milestoneSamplerNames())));

TEST(MilestoneSamplers, NarrowPassageSamplersPutMoreMilestonesNearTheObstacles) {
  const BoxScene s = thinSlot();
  const auto nearFraction = [&](const std::string& sampler) {
    Roadmap r;
    build(s, config(sampler, false, 300), 3, r);
    const std::vector<Vector3d> p = sampled(r);
    const auto near = std::count_if(p.begin(), p.end(),
                                    [&](const Vector3d& q) { return s.distanceToSolids(q) < 0.5; });
    return static_cast<double>(near) / static_cast<double>(p.size());
  };
  const double uniform = nearFraction("uniform");
  EXPECT_GT(uniform, 0.02);
  for (const std::string name : {"obstacle_based", "gaussian", "bridge", "uniform_bridge"}) {
    const double f = nearFraction(name);
    EXPECT_GT(f, uniform + 0.05) << name << ": " << f << " near the wall, uniform " << uniform;
  }
}

// --- Retraction ----------------------------------------------------------------------------------

TEST(MedialRetraction, MilestonesInASlotLieNearItsMidPlane) {
  const BoxScene s = parallelPlates();
  Roadmap retracted, plain;
  build(s, config("uniform", true, 400), 5, retracted);
  build(s, config("uniform", false, 400), 5, plain);
  int in_slot = 0, plain_off_middle = 0;
  for (const Vector3d& p : sampled(retracted)) {
    EXPECT_FALSE(s.insideSolid(p)) << p.transpose();
    EXPECT_FALSE(s.obstacles.isInside(p)) << p.transpose();
    if (p.z() <= 4 || p.z() >= 6) continue;
    ++in_slot;
    EXPECT_GE(s.distanceToSolids(p), 0.9) << p.transpose();
  }
  for (const Vector3d& p : sampled(plain))
    plain_off_middle += p.z() > 4 && p.z() < 6 && s.distanceToSolids(p) < 0.9;
  EXPECT_GT(in_slot, 40);  // the slot is a fifth of the workspace
  EXPECT_GT(plain_off_middle, 40) << "without retraction most slot milestones are off the middle";
}

TEST(MedialRetraction, MovesOnlyMilestonesNearerThanTheCapAndNoFartherThanIt) {
  // One small box in a large workspace: the same seed draws the same samples with and without
  // retraction, so each retracted milestone can be compared with the one it came from.
  const BoxScene s(Vector3d::Zero(), Vector3d::Constant(20), {{{9, 9, 9}, {11, 11, 11}}}, {1, 1, 1},
                   {19, 19, 19});
  auto cfg = config("uniform", true, 300);
  cfg.retract_distance = 2.0;
  Roadmap retracted, plain;
  build(s, cfg, 6, retracted);
  cfg.retract = false;
  build(s, cfg, 6, plain);
  ASSERT_EQ(retracted.numMilestones(), plain.numMilestones());
  int moved = 0;
  for (int i = 0; i + 2 < plain.numMilestones(); ++i) {
    const Vector3d p = plain.milestone(i).position, q = retracted.milestone(i).position;
    const double c = s.distanceToSolids(p);
    if (c >= 2.0) {
      EXPECT_EQ(p, q);
      continue;
    }
    ++moved;
    EXPECT_LE((q - p).norm(), 2.0 - c + 1e-9);
    EXPECT_GT(s.distanceToSolids(q), c);
    EXPECT_NEAR(s.distanceToSolids(q), std::min(2.0, c + (q - p).norm()), 1e-6);
  }
  EXPECT_GT(moved, 0);
}

TEST(MedialRetraction, StopsAtTheMedialAxisAndAtTheWorkspace) {
  const BoxScene s = parallelPlates();
  const Eigen::AlignedBox3d ws(s.workspace.min, s.workspace.max);
  // From 0.1 above the lower plate: up to the mid-plane within the bisection's tolerance.
  const Vector3d q = retractTowardMedialAxis(s.obstacles, ws, {2, 3, 4.1}, 3.0);
  EXPECT_NEAR(q.z(), 5.0, 3.0 / 128);
  EXPECT_NEAR(q.x(), 2, 1e-9);
  EXPECT_NEAR(q.y(), 3, 1e-9);
  // Below the lower plate the ray points down and ends at the workspace floor.
  EXPECT_NEAR(retractTowardMedialAxis(s.obstacles, ws, {2, 3, 2.5}, 5.0).z(), 0.0, 1e-9);
  // Already clear enough, or inside: unchanged.
  EXPECT_EQ(retractTowardMedialAxis(s.obstacles, ws, {2, 3, 1.5}, 1.0), Vector3d(2, 3, 1.5));
  EXPECT_EQ(retractTowardMedialAxis(s.obstacles, ws, {2, 3, 3.5}, 3.0), Vector3d(2, 3, 3.5));
}

}  // namespace
}  // namespace softpath::planning
