#pragma once
// Shortcutting of a roadmap path: from each milestone, jump to the farthest later milestone that
// is directly visible (exact segment test), adding that link to the roadmap so that it can be
// pruned like any other. A PRM path zig-zags between random milestones; every turn makes the
// deformable robot press sideways on the obstacles, so a straighter guide strains it less.
// A shortcut must also keep its distance: it may not pass closer to the obstacles than the part
// of the path it replaces, unless it stays `safe_clearance` (the robot's radius) away anyway, so
// that a path through the middle of an opening is not traded for one that grazes its edge.
// Links removed earlier in the run are never re-added.
#include <functional>
#include <vector>

#include "planning/Roadmap.h"

namespace softpath::planning {

struct ShortcutTests {
  std::function<bool(int, int)> segment_free;  // exact: the segment a-b misses every obstacle
  std::function<double(int, int)>
      segment_clearance;  // smallest obstacle distance along a-b; empty: not checked
  double safe_clearance = 0;
};

std::vector<int> shortcutPath(Roadmap& roadmap, const std::vector<int>& path,
                              const ShortcutTests& tests);

}  // namespace softpath::planning
