#include "geometry/ObstacleGrid.h"

#include <cstdint>
#include <string>

#include "core/Error.h"

namespace softpath::geometry::detail {
namespace {

// Offsets of the cell reference points from the cell centres, in cells: far from simple
// fractions, so that reference points and the axis-aligned segments between them never lie on
// the planes or edges of ordinary obstacles. The later ones are used if the first fails the
// grid's consistency check.
constexpr std::array<std::array<double, 3>, 3> kReferenceOffsets = {{
    {0.1234567, 0.2345678, 0.3456789},
    {0.2718281, -0.1414213, 0.3141592},
    {-0.3819660, 0.1732050, -0.2236067},
}};

// Caps memory (a few ints per cell) for absurdly small cells; the cell grows to fit.
constexpr std::int64_t kMaxCells = std::int64_t{1} << 23;
// Bounds the cell lists (a margin of many cells puts each triangle in many cells).
constexpr std::int64_t kMaxListEntries = std::int64_t{1} << 28;

}  // namespace

double ObstacleGrid::cellSizeFor(const Eigen::AlignedBox3d& box, double cell_size, double margin) {
  double h = cell_size;
  for (;;) {
    const Vec3 extent = box.sizes() + 2 * Vec3::Constant(h + margin);
    const double cells = std::max(1.0, std::ceil(extent.x() / h)) *
                         std::max(1.0, std::ceil(extent.y() / h)) *
                         std::max(1.0, std::ceil(extent.z() / h));
    if (cells <= static_cast<double>(kMaxCells)) return h;
    h *= std::cbrt(cells / static_cast<double>(kMaxCells)) * 1.01;
  }
}

void ObstacleGrid::build(const std::vector<Tri>& tris, const Eigen::AlignedBox3d& box,
                         double cell_size, double margin, bool closed) {
  if (tris.empty()) {
    nx = ny = nz = 0;
    h = cell_size;
    inv_h = 1 / h;
    tri_start.assign(1, 0);
    tri_items.clear();
    wind.clear();
    return;
  }
  h = cellSizeFor(box, cell_size, margin);
  lo = box.min() - Vec3::Constant(h + margin);
  const Vec3 extent = box.sizes() + 2 * Vec3::Constant(h + margin);
  nx = static_cast<int>(std::max(1.0, std::ceil(extent.x() / h)));
  ny = static_cast<int>(std::max(1.0, std::ceil(extent.y() / h)));
  nz = static_cast<int>(std::max(1.0, std::ceil(extent.z() / h)));
  inv_h = 1 / h;
  const int ncells = numCells();

  // Bucket each triangle into the cells whose box, inflated by margin, it reaches (a slack of
  // 1e-9 cells keeps the test conservative under rounding). The separating-axis test keeps only
  // triangles that reach the inflated cell, not everything their bounding box touches, so that
  // cells near a large slanted face stay empty.
  const double inflate = margin + 1e-9 * h;
  const Vec3 half = Vec3::Constant(0.5 * h + inflate);
  auto visitCells = [&](const Tri& t, auto&& f) {
    std::array<int, 3> r0, r1;
    cellRange((t.lo.array() - inflate).matrix(), (t.hi.array() + inflate).matrix(), r0, r1);
    for (int k = r0[2]; k <= r1[2]; ++k)
      for (int j = r0[1]; j <= r1[1]; ++j)
        for (int i = r0[0]; i <= r1[0]; ++i) {
          const Vec3 centre = lo + (Vec3(i, j, k) + Vec3::Constant(0.5)) * h;
          if (triangleOverlapsBox(t.a, t.b, t.c, t.n, centre, half)) f(index(i, j, k));
        }
  };
  tri_start.assign(ncells + 1, 0);
  std::int64_t entries = 0;
  for (const Tri& t : tris)
    visitCells(t, [&](int c) {
      ++tri_start[c + 1];
      ++entries;
    });
  if (entries > kMaxListEntries)
    throw core::InputError("ObstacleSet::finalize: the cell lists would hold " +
                           std::to_string(entries) + " entries (margin " + std::to_string(margin) +
                           " against cell " + std::to_string(h) +
                           "); use a larger cell_size or a smaller margin");
  for (int c = 0; c < ncells; ++c) tri_start[c + 1] += tri_start[c];
  tri_items.assign(tri_start[ncells], 0);
  {
    std::vector<int> fill(tri_start.begin(), tri_start.end() - 1);
    for (int t = 0; t < static_cast<int>(tris.size()); ++t)
      visitCells(tris[t], [&](int c) { tri_items[fill[c]++] = t; });
  }

  for (const auto& off : kReferenceOffsets) {
    ref_offset = Vec3(off[0], off[1], off[2]);
    if (propagateWinding(tris) || !closed) break;
  }
}

// Crossings of ref(c0) -> ref(c1) with the triangles listed in either cell, each once.
int ObstacleGrid::crossingsBetween(const std::vector<Tri>& tris, int c0, int c1, const Vec3& r0,
                                   const Vec3& r1) const {
  int w = 0;
  int s0 = tri_start[c0], e0 = tri_start[c0 + 1], s1 = tri_start[c1], e1 = tri_start[c1 + 1];
  while (s0 < e0 || s1 < e1) {
    int t;
    if (s1 >= e1 || (s0 < e0 && tri_items[s0] < tri_items[s1])) {
      t = tri_items[s0++];
    } else if (s0 >= e0 || tri_items[s1] < tri_items[s0]) {
      t = tri_items[s1++];
    } else {
      t = tri_items[s0++];
      ++s1;
    }
    w += crossing(tris[t], r0, r1);
  }
  return w;
}

// Winding numbers at the reference points: along each x row from the first cell, which lies
// outside the obstacles' bounds (winding 0), adding the signed crossings between neighbouring
// reference points. Then every y and z neighbour pair and the last cell of every row are checked
// against the same rule; a mismatch means a reference segment hit a degenerate configuration
// (for a closed set), and the caller retries with other offsets.
bool ObstacleGrid::propagateWinding(const std::vector<Tri>& tris) {
  wind.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      int w = 0;
      Vec3 r0 = refPoint(0, j, k);
      wind[index(0, j, k)] = 0;
      for (int i = 1; i < nx; ++i) {
        const Vec3 r1 = refPoint(i, j, k);
        w += crossingsBetween(tris, index(i - 1, j, k), index(i, j, k), r0, r1);
        wind[index(i, j, k)] = w;
        r0 = r1;
      }
      if (w != 0) return false;
    }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = index(i, j, k);
        const Vec3 r = refPoint(i, j, k);
        if (j + 1 < ny) {
          const int n = index(i, j + 1, k);
          if (wind[n] != wind[c] + crossingsBetween(tris, c, n, r, refPoint(i, j + 1, k)))
            return false;
        }
        if (k + 1 < nz) {
          const int n = index(i, j, k + 1);
          if (wind[n] != wind[c] + crossingsBetween(tris, c, n, r, refPoint(i, j, k + 1)))
            return false;
        }
      }
  return true;
}

}  // namespace softpath::geometry::detail
