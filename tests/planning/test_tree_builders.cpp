// The tree planners (rrt, rrt_connect, rrt_star, bit_star) as roadmap builders, and their
// regrowth after a prune, through the builder API on scenes of axis-aligned boxes
// (support/BoxScenes.h): milestones are checked analytically and links by a slab test against
// the boxes, independently of ObstacleSet.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "planning/Roadmap.h"
#include "planning/RoadmapBuilder.h"
#include "support/BoxScenes.h"

namespace softpath::planning {
namespace {

using Eigen::Vector3d;

using test_support::BoxScene;
using test_support::sameRoadmap;
using test_support::sealedGoal;

BoxScene inTenCube(std::vector<test_support::Box> parts, const Vector3d& start,
                   const Vector3d& goal) {
  return BoxScene(Vector3d::Zero(), Vector3d::Constant(10), std::move(parts), start, goal);
}

// A wall across x in [4.5, 5.5] with a 2 x 2 hole at y, z in [4, 6]; start and goal on either
// side, their straight segment blocked by the wall.
BoxScene wallWithHole() {
  return inTenCube({{{4.5, -1, -1}, {5.5, 11, 4}},
                    {{4.5, -1, 6}, {5.5, 11, 11}},
                    {{4.5, -1, 4}, {5.5, 4, 6}},
                    {{4.5, 6, 4}, {5.5, 11, 6}}},
                   {1.5, 2, 2}, {8.5, 2, 8});
}

// The same wall with two holes, y in [1, 3] and [7, 9] (z in [4, 6]), start and goal in front of
// the first.
BoxScene wallWithTwoHoles() {
  return inTenCube({{{4.5, -1, -1}, {5.5, 11, 4}},
                    {{4.5, -1, 6}, {5.5, 11, 11}},
                    {{4.5, -1, 4}, {5.5, 1, 6}},
                    {{4.5, 3, 4}, {5.5, 7, 6}},
                    {{4.5, 9, 4}, {5.5, 11, 6}}},
                   {1.5, 2, 5}, {8.5, 2, 5});
}

core::RoadmapConfig treeConfig(const std::string& planner, int milestones = 400) {
  core::RoadmapConfig c;
  c.planner = planner;
  c.milestones = milestones;
  c.max_milestones = 100 * milestones;
  return c;
}

RoadmapQuery build(RoadmapBuilder& builder, const BoxScene& s, const core::RoadmapConfig& cfg,
                   std::uint32_t seed, Roadmap& out, const StopRequest& stop = {}) {
  return builder.build(s.obstacles, s.workspace, cfg, s.start, s.goal, seed, out, stop);
}

// Where the segment a-b crosses the plane x = 5, if it does.
bool crossesWallAt(const Vector3d& a, const Vector3d& b, Vector3d& at) {
  if ((a.x() - 5) * (b.x() - 5) >= 0) return false;
  at = a + (5 - a.x()) / (b.x() - a.x()) * (b - a);
  return true;
}

TEST(TreeBuilders, TheRegistryListsTheTreesAfterThePrmFamilyAndOnlyTheyRegrow) {
  EXPECT_EQ(RoadmapBuilder::names(),
            (std::vector<std::string>{"prm", "prm_star", "lazy_prm", "rrt", "rrt_connect",
                                      "rrt_star", "bit_star"}));
  for (const auto& n : RoadmapBuilder::names()) {
    const auto b = RoadmapBuilder::create(n);
    EXPECT_EQ(b->regrows(), n.rfind("rrt", 0) == 0 || n == "bit_star") << n;
    EXPECT_FALSE(b->lazy() && b->regrows()) << n;
  }
}

class EveryTree : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTree, GrowsOneCollisionFreeTreeFromStartToGoalThroughTheHole) {
  const BoxScene s = wallWithHole();
  const auto builder = RoadmapBuilder::create(GetParam());
  Roadmap r;
  const RoadmapQuery q = build(*builder, s, treeConfig(GetParam()), 3, r);
  ASSERT_TRUE(q.connected);
  EXPECT_FALSE(q.budget_exhausted);
  EXPECT_EQ(r.milestone(q.start).position, s.start);
  EXPECT_EQ(r.milestone(q.goal).position, s.goal);
  // One tree: every milestone joined to the start, one link fewer than milestones.
  EXPECT_EQ(q.start_component, r.numMilestones());
  EXPECT_EQ(r.numLinks(), r.numMilestones() - 1);
  for (const Milestone& m : r.milestones()) {
    EXPECT_FALSE(s.insideSolid(m.position)) << m.position.transpose();
    EXPECT_TRUE((m.position.array() >= 0).all() && (m.position.array() <= 10).all());
  }
  for (const Link& l : r.links()) {
    EXPECT_TRUE(l.checked);
    EXPECT_FALSE(s.segmentBlocked(r.milestone(l.a).position, r.milestone(l.b).position))
        << "link " << l.a << "-" << l.b;
  }
  const std::vector<int> path = r.shortestPath(q.start, q.goal);
  ASSERT_GE(path.size(), 3u);
  int crossings = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    Vector3d at;
    if (!crossesWallAt(r.milestone(path[i]).position, r.milestone(path[i + 1]).position, at))
      continue;
    EXPECT_TRUE(at.y() > 4 && at.y() < 6 && at.z() > 4 && at.z() < 6) << at.transpose();
    ++crossings;
  }
  EXPECT_EQ(crossings % 2, 1);
}

TEST_P(EveryTree, SameSeedSameTreeOtherSeedOtherTree) {
  const BoxScene s = wallWithHole();
  const auto cfg = treeConfig(GetParam(), 150);
  Roadmap a, b, c;
  build(*RoadmapBuilder::create(GetParam()), s, cfg, 11, a);
  build(*RoadmapBuilder::create(GetParam()), s, cfg, 12, b);  // must not disturb the next one
  build(*RoadmapBuilder::create(GetParam()), s, cfg, 11, c);
  EXPECT_TRUE(sameRoadmap(a, c));
  EXPECT_FALSE(sameRoadmap(a, b));
}

TEST_P(EveryTree, ASealedGoalStopsAtTheSampleCapAndAStopRequestEndsTheGrowth) {
  const BoxScene s = sealedGoal();
  auto cfg = treeConfig(GetParam(), 50);
  cfg.max_milestones = 300;
  const auto builder = RoadmapBuilder::create(GetParam());
  Roadmap r;
  const RoadmapQuery q = build(*builder, s, cfg, 2, r);
  EXPECT_FALSE(q.connected);
  EXPECT_FALSE(q.budget_exhausted);  // the cap, not the time, ended it
  EXPECT_FALSE(q.stopped);
  EXPECT_GT(q.start_component, 1);
  EXPECT_LE(q.start_component + q.goal_component, r.numMilestones());  // rrt_connect: two trees
  EXPECT_LE(r.numMilestones(), 302);
  for (const Link& l : r.links())
    EXPECT_FALSE(s.segmentBlocked(r.milestone(l.a).position, r.milestone(l.b).position));

  std::atomic<int> asked{0};
  Roadmap stopped;
  const RoadmapQuery qs =
      build(*builder, s, treeConfig(GetParam(), 50), 2, stopped, [&] { return ++asked > 20; });
  EXPECT_TRUE(qs.stopped);
  EXPECT_FALSE(qs.connected);

  cfg.max_milestones = 100000000;
  cfg.max_time_s = 0.05;
  Roadmap timed;
  EXPECT_TRUE(build(*builder, s, cfg, 2, timed).budget_exhausted);
}

// The link of `path` that crosses the wall, as (a, b).
std::pair<int, int> crossingLink(const Roadmap& r, const std::vector<int>& path, Vector3d& at) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (crossesWallAt(r.milestone(path[i]).position, r.milestone(path[i + 1]).position, at))
      return {path[i], path[i + 1]};
  return {-1, -1};
}

TEST_P(EveryTree, RegrowsFromTheLastValidMilestoneAroundThePlaceOfTheFailure) {
  const BoxScene s = wallWithTwoHoles();
  const auto builder = RoadmapBuilder::create(GetParam());
  Roadmap r;
  const RoadmapQuery q = build(*builder, s, treeConfig(GetParam()), 1, r);
  ASSERT_TRUE(q.connected);
  std::vector<int> path = r.shortestPath(q.start, q.goal);
  Vector3d at;
  const auto [a, b] = crossingLink(r, path, at);
  ASSERT_GE(a, 0);
  const bool first_hole = at.y() < 5;
  // The robot failed in the first hole: the link is pruned and the tree leaves no other path.
  ASSERT_TRUE(r.prune(a, b));
  ASSERT_TRUE(r.shortestPath(q.start, q.goal).empty());
  const int milestones = r.numMilestones();

  RegrowRequest request{a, q.goal, {at}, 1.5};
  const int added = builder->regrow(r, request);
  ASSERT_GT(added, 0);
  EXPECT_GT(r.numMilestones(), milestones);
  path = r.shortestPath(a, q.goal);
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.back(), q.goal);
  Vector3d through;
  crossingLink(r, path, through);
  EXPECT_EQ(through.y() < 5, !first_hole) << "the regrown path takes the other hole";
  EXPECT_EQ(r.findLink(a, b), -1);  // the pruned link was not grown again
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    EXPECT_FALSE(
        s.segmentBlocked(r.milestone(path[i]).position, r.milestone(path[i + 1]).position));
  // The PRM family keeps its behaviour: a roadmap with no path left ends the run.
  Roadmap prm;
  const auto prm_builder = RoadmapBuilder::create("prm");
  const RoadmapQuery pq = build(*prm_builder, s, treeConfig("prm"), 1, prm);
  EXPECT_EQ(prm_builder->regrow(prm, {pq.start, pq.goal, {at}, 1.5}), 0);
}

INSTANTIATE_TEST_SUITE_P(Trees, EveryTree,
                         ::testing::Values("rrt", "rrt_connect", "rrt_star", "bit_star"));

}  // namespace
}  // namespace softpath::planning
