#pragma once
// Pairs of axis-aligned boxes that overlap, found in time about linear in the boxes and the pairs
// (geometry/ObstacleFeatures.cpp's creases). The obstacle grid's cells are sized for the robot
// and list every triangle within the contact margin, so among overlapping obstacles of fine
// triangles one cell held thousands of them and every pair of them was tried: 1000 overlapping
// obstacles took validate 29 s, 100 overlapping spheres 44 s. Here every box goes into a grid
// level whose cells are at least its size (at most 8 cells), and looks for partners in its own
// level and the coarser ones. The pairs are handed to a visitor as they are found, so that memory
// does not grow with them (docs/failure-modes.md#limits).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace softpath::geometry::detail {

// Calls visit(a, b), a < b, once for every pair of boxes [lo, hi] that overlap when grown by tol,
// in a deterministic order (by the finer box of the pair, then by grid cell). Throws
// core::InputError once more than max_pairs pairs have been visited (the obstacles overlap too
// much).
void forEachOverlappingBoxPair(const std::vector<Eigen::Vector3d>& lo,
                               const std::vector<Eigen::Vector3d>& hi, double tol,
                               std::size_t max_pairs, const std::function<void(int, int)>& visit);

// Every such pair, sorted.
std::vector<std::pair<int, int>> overlappingBoxPairs(const std::vector<Eigen::Vector3d>& lo,
                                                     const std::vector<Eigen::Vector3d>& hi,
                                                     double tol, std::size_t max_pairs);

}  // namespace softpath::geometry::detail
