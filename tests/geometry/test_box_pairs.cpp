// overlappingBoxPairs (geometry/BoxPairs.h) finds exactly the pairs a brute-force test finds, in
// the same order, for boxes of mixed sizes (so findCreases keeps its creases and their order), and
// its time grows with the pairs, not with the square of the boxes.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "core/Error.h"
#include "geometry/BoxPairs.h"

namespace {

using softpath::geometry::detail::overlappingBoxPairs;
using Vec3 = Eigen::Vector3d;

std::vector<std::pair<int, int>> bruteForce(const std::vector<Vec3>& lo,
                                            const std::vector<Vec3>& hi, double tol) {
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < static_cast<int>(lo.size()); ++a)
    for (int b = a + 1; b < static_cast<int>(lo.size()); ++b)
      if (!(lo[a].array() > hi[b].array() + tol).any() &&
          !(lo[b].array() > hi[a].array() + tol).any())
        out.emplace_back(a, b);
  return out;
}

TEST(BoxPairs, SameAsBruteForceForBoxesOfMixedSizesPointsAndTouchingFaces) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-5, 5), logsize(-4, 1.5);
  std::vector<Vec3> lo, hi;
  for (int i = 0; i < 1500; ++i) {
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    const Vec3 h(std::pow(10, logsize(rng)), std::pow(10, logsize(rng)),
                 i % 17 == 0 ? 0.0 : std::pow(10, logsize(rng)));
    lo.push_back(c - h), hi.push_back(c + h);
  }
  lo.push_back(Vec3(0, 0, 0)), hi.push_back(Vec3(1, 1, 1));  // two boxes sharing a face exactly
  lo.push_back(Vec3(1, 0, 0)), hi.push_back(Vec3(2, 1, 1));
  lo.push_back(Vec3(3, 3, 3)), hi.push_back(Vec3(3, 3, 3));  // a point
  for (double tol : {0.0, 1e-9, 0.01})
    EXPECT_EQ(overlappingBoxPairs(lo, hi, tol, 1u << 30), bruteForce(lo, hi, tol));
}

TEST(BoxPairs, ManySmallBoxesInOneRegionTakeTimeByTheirPairsAndTheLimitHolds) {
  // 40 000 small boxes along a line: few pairs, though a brute force would try 8e8.
  std::vector<Vec3> lo, hi;
  for (int i = 0; i < 40000; ++i)
    lo.emplace_back(0.01 * i, 0, 0), hi.emplace_back(0.01 * i + 0.015, 0.01, 0.01);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(overlappingBoxPairs(lo, hi, 0.0, 1u << 30).size(), 39999u);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  // 2000 identical boxes: 1 999 000 pairs, above a limit of a million.
  std::vector<Vec3> same_lo(2000, Vec3::Zero()), same_hi(2000, Vec3::Ones());
  EXPECT_THROW(overlappingBoxPairs(same_lo, same_hi, 0.0, 1000000), softpath::core::InputError);
}

}  // namespace
