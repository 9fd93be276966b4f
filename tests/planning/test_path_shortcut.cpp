// Path shortcuts: straighter where the way is free and keeps its distance, never through
// obstacles, never closer to them than the path they replace, never over a pruned link.
#include <gtest/gtest.h>

#include "planning/PathShortcut.h"

using namespace softpath::planning;

namespace {
// A dog-leg 0 -> 1 -> 2 -> 3 with an obstacle near the straight line 0-3 at its middle.
Roadmap dogLeg() {
  Roadmap r;
  r.addMilestone({0, 0, 0});
  r.addMilestone({1, 1, 0});
  r.addMilestone({2, 1, 0});
  r.addMilestone({3, 0, 0});
  r.addLink(0, 1, 1.41);
  r.addLink(1, 2, 1.0);
  r.addLink(2, 3, 1.41);
  return r;
}
}  // namespace

TEST(PathShortcut, StraightensAFreePath) {
  Roadmap r = dogLeg();
  ShortcutTests t{[](int, int) { return true; }, {}, 0.0};
  EXPECT_EQ(shortcutPath(r, {0, 1, 2, 3}, t), (std::vector<int>{0, 3}));
  EXPECT_GE(r.findLink(0, 3), 0);  // the shortcut is a roadmap link now, prunable like any other
}

TEST(PathShortcut, NeverCrossesAnObstacleNorReusesAPrunedLink) {
  Roadmap r = dogLeg();
  ShortcutTests t{
      [](int a, int b) { return !((a == 0 && b == 3) || (a == 3 && b == 0)); }, {}, 0.0};
  EXPECT_EQ(shortcutPath(r, {0, 1, 2, 3}, t), (std::vector<int>{0, 2, 3}));
  r.prune(0, 2);
  EXPECT_EQ(shortcutPath(r, {0, 1, 2, 3}, t), (std::vector<int>{0, 1, 3}));
}

TEST(PathShortcut, KeepsItsDistanceFromObstacles) {
  Roadmap r = dogLeg();
  // The straight line 0-3 passes 0.1 from an obstacle; the dog-leg keeps 0.6 everywhere.
  auto clearance = [](int a, int b) {
    return (std::min(a, b) == 0 && std::max(a, b) == 3) ? 0.1 : 0.6;
  };
  ShortcutTests robot_of_radius_half{[](int, int) { return true; }, clearance, 0.5};
  EXPECT_EQ(shortcutPath(r, {0, 1, 2, 3}, robot_of_radius_half), (std::vector<int>{0, 2, 3}));
  // A robot that needs only 0.05 may take the straight line.
  ShortcutTests thin{[](int, int) { return true; }, clearance, 0.05};
  EXPECT_EQ(shortcutPath(r, {0, 1, 2, 3}, thin), (std::vector<int>{0, 3}));
}
