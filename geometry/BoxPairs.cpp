#include "geometry/BoxPairs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/Error.h"

namespace softpath::geometry::detail {

namespace {

// A box's entry in one cell of its level. The cell's coordinates are packed into one key, 21 bits
// each (wrapping): two cells that share a key only bring extra candidates, which the exact box
// test drops, so the packing costs no pair and halves the entries against three int64.
struct Entry {
  std::uint64_t key;
  int id;
  bool operator<(const Entry& o) const { return key != o.key ? key < o.key : id < o.id; }
};

std::int64_t cellOf(double x, double origin, double cell) {
  return static_cast<std::int64_t>(std::floor((x - origin) / cell));
}

std::uint64_t cellKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  return (static_cast<std::uint64_t>(i) & kMask) | ((static_cast<std::uint64_t>(j) & kMask) << 21) |
         ((static_cast<std::uint64_t>(k) & kMask) << 42);
}

}  // namespace

void forEachOverlappingBoxPair(const std::vector<Eigen::Vector3d>& lo,
                               const std::vector<Eigen::Vector3d>& hi, double tol,
                               std::size_t max_pairs, const std::function<void(int, int)>& visit) {
  const int n = static_cast<int>(lo.size());
  if (n < 2) return;
  // Level 0 has cells of the median box size; level L cells 2^L times that, the first at least
  // as large as the box (grown by tol), so that a box meets at most two cells along each axis.
  std::vector<double> ext(n);
  Eigen::Vector3d origin = lo[0];
  for (int b = 0; b < n; ++b) {
    ext[b] = (hi[b] - lo[b]).maxCoeff() + 2 * tol;
    origin = origin.cwiseMin(lo[b]);
  }
  origin.array() -= tol;
  std::vector<double> sorted = ext;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  double base = sorted[n / 2];
  if (!(base > 0) || !std::isfinite(base))
    base = std::max(*std::max_element(ext.begin(), ext.end()), 1e-300);
  constexpr int kLevels = 64;
  std::vector<int> level(n);
  std::array<std::vector<Entry>, kLevels> grid;
  for (int b = 0; b < n; ++b) {
    int L = 0;
    while (L + 1 < kLevels && std::ldexp(base, L) < ext[b]) ++L;
    level[b] = L;
    const double cell = std::ldexp(base, L);
    for (std::int64_t k = cellOf(lo[b].z(), origin.z(), cell);
         k <= cellOf(hi[b].z(), origin.z(), cell); ++k)
      for (std::int64_t j = cellOf(lo[b].y(), origin.y(), cell);
           j <= cellOf(hi[b].y(), origin.y(), cell); ++j)
        for (std::int64_t i = cellOf(lo[b].x(), origin.x(), cell);
             i <= cellOf(hi[b].x(), origin.x(), cell); ++i)
          grid[L].push_back({cellKey(i, j, k), b});
  }
  for (auto& g : grid) std::sort(g.begin(), g.end());

  // Each box looks in its own level (for partners of a higher index) and in the coarser ones (for
  // all): every pair is found once, from the side of its finer box.
  std::vector<int> seen(n, -1);
  std::size_t visited = 0;
  for (int a = 0; a < n; ++a) {
    const Eigen::Vector3d qlo = lo[a].array() - tol, qhi = hi[a].array() + tol;
    for (int L = level[a]; L < kLevels; ++L) {
      const auto& g = grid[L];
      if (g.empty()) continue;
      const double cell = std::ldexp(base, L);
      for (std::int64_t k = cellOf(qlo.z(), origin.z(), cell);
           k <= cellOf(qhi.z(), origin.z(), cell); ++k)
        for (std::int64_t j = cellOf(qlo.y(), origin.y(), cell);
             j <= cellOf(qhi.y(), origin.y(), cell); ++j)
          for (std::int64_t i = cellOf(qlo.x(), origin.x(), cell);
               i <= cellOf(qhi.x(), origin.x(), cell); ++i) {
            const std::uint64_t key = cellKey(i, j, k);
            for (auto it = std::lower_bound(g.begin(), g.end(), Entry{key, -1});
                 it != g.end() && it->key == key; ++it) {
              const int b = it->id;
              if (b == a || seen[b] == a || (level[b] == level[a] && b < a)) continue;
              seen[b] = a;
              if ((lo[a].array() > hi[b].array() + tol).any() ||
                  (lo[b].array() > hi[a].array() + tol).any())
                continue;
              if (++visited > max_pairs)
                throw core::InputError(
                    "obstacles: more than " + std::to_string(max_pairs) +
                    " pairs of obstacle triangles overlap, the limit: the obstacles overlap too "
                    "much (merge overlapping ones into one closed mesh, or use coarser ones)");
              visit(std::min(a, b), std::max(a, b));
            }
          }
    }
  }
}

std::vector<std::pair<int, int>> overlappingBoxPairs(const std::vector<Eigen::Vector3d>& lo,
                                                     const std::vector<Eigen::Vector3d>& hi,
                                                     double tol, std::size_t max_pairs) {
  std::vector<std::pair<int, int>> pairs;
  forEachOverlappingBoxPair(lo, hi, tol, max_pairs,
                            [&](int a, int b) { pairs.emplace_back(a, b); });
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace softpath::geometry::detail
