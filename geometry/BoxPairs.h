#pragma once
// Pairs of axis-aligned boxes that overlap, found in time about linear in the boxes and the pairs
// (geometry/ObstacleFeatures.cpp's creases). The obstacle grid's cells are sized for the robot
// and list every triangle within the contact margin, so among overlapping obstacles of fine
// triangles one cell held thousands of them and every pair of them was tried: 1000 overlapping
// obstacles took validate 29 s, 100 overlapping spheres 44 s. Here every box goes into a grid
// level whose cells are at least its size (at most 8 cells), and looks for partners in its own
// level and the coarser ones.
#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace softpath::geometry::detail {

// Every pair (a, b), a < b, of boxes [lo, hi] that overlap when grown by tol, sorted. Throws
// core::InputError when there are more than max_pairs (the obstacles overlap too much).
std::vector<std::pair<int, int>> overlappingBoxPairs(const std::vector<Eigen::Vector3d>& lo,
                                                     const std::vector<Eigen::Vector3d>& hi,
                                                     double tol, std::size_t max_pairs);

}  // namespace softpath::geometry::detail
