#pragma once
// Extension point: how the roadmap draws its milestones (roadmap.sampler), registered by name:
//   uniform         uniform over the free workspace
//   obstacle_based  the last free point of the segment from a free sample to a blocked one: on
//                   the obstacle surfaces
//   gaussian        a pair roadmap.sampler_distance apart (per axis, normal) of which exactly one
//                   is free, that one: within about that distance of a surface
//   bridge          the free midpoint of a blocked pair about that distance apart: in passages
//                   narrower than the distance, and almost nowhere else
//   uniform_bridge  uniform and bridge draws in turn: open space and narrow passages both
// The OMPL valid state samplers behind them stay in the .cpp.
#include <string>
#include <vector>

namespace softpath::planning {

std::vector<std::string> milestoneSamplerNames();
// Throws core::InputError naming roadmap.sampler and the known names.
void checkMilestoneSampler(const std::string& name);

}  // namespace softpath::planning
