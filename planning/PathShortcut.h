#pragma once
// Shortcutting of a roadmap path: from each milestone, jump to the farthest later milestone that
// is directly visible (exact segment test), adding that link to the roadmap so that it can be
// pruned like any other. A PRM path zig-zags between random milestones; every turn makes the
// deformable robot press sideways on the obstacles, so a straighter guide strains it less.
// Links removed earlier in the run are never re-added.
#include <functional>
#include <vector>

#include "planning/Roadmap.h"

namespace softpath::planning {

std::vector<int> shortcutPath(Roadmap& roadmap, const std::vector<int>& path,
                              const std::function<bool(int, int)>& segment_free);

}  // namespace softpath::planning
