#pragma once
// Internal to ObstacleSet: the uniform grid. Each cell lists the triangles (and, once the
// creases are known, the creases) within `margin` of it, and holds the integer winding number at
// one reference point, so that an inside test or a proximity query costs one cell lookup plus
// exact tests against the few triangles of that cell.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "geometry/ObstacleTriangle.h"

namespace softpath::geometry::detail {

struct ObstacleGrid {
  // Cell (i, j, k) spans lo + [i, i+1] h etc. Lists are CSR arrays, each list sorted.
  Vec3 lo = Vec3::Zero();
  double h = 1, inv_h = 1;
  int nx = 0, ny = 0, nz = 0;
  Vec3 ref_offset = Vec3::Zero();  // reference point = lo + (ijk + 0.5 + ref_offset) h
  std::vector<int> tri_start, tri_items;
  std::vector<int> crease_start, crease_items;
  std::vector<int> wind;  // winding number at each cell's reference point

  // Lays the grid over `box` grown by a cell and `margin`, lists the triangles, and computes the
  // winding numbers (for a closed set; an open set gets winding numbers that mean nothing).
  // Throws core::InputError when the lists would be absurdly large.
  // The cell size build() uses: cell_size, grown until the grid over box (plus a cell and the
  // margin on every side) has at most kMaxCells cells.
  static double cellSizeFor(const Eigen::AlignedBox3d& box, double cell_size, double margin);
  void build(const std::vector<Tri>& tris, const Eigen::AlignedBox3d& box, double cell_size,
             double margin, bool closed);

  int numCells() const { return nx * ny * nz; }
  int index(int i, int j, int k) const { return (k * ny + j) * nx + i; }
  // The cell of p and its (i, j, k), or -1 outside the grid.
  int cellOf(const Vec3& p, int& i, int& j, int& k) const {
    const double fx = (p.x() - lo.x()) * inv_h, fy = (p.y() - lo.y()) * inv_h,
                 fz = (p.z() - lo.z()) * inv_h;
    if (!(fx >= 0 && fx < nx && fy >= 0 && fy < ny && fz >= 0 && fz < nz)) return -1;
    i = std::min(static_cast<int>(fx), nx - 1);
    j = std::min(static_cast<int>(fy), ny - 1);
    k = std::min(static_cast<int>(fz), nz - 1);
    return index(i, j, k);
  }
  Vec3 refPoint(int i, int j, int k) const {
    return lo + (Vec3(i, j, k) + Vec3::Constant(0.5) + ref_offset) * h;
  }
  // Cells (inclusive index ranges, clamped to the grid) that the box [a, b] reaches.
  void cellRange(const Vec3& a, const Vec3& b, std::array<int, 3>& r0,
                 std::array<int, 3>& r1) const {
    const std::array<int, 3> n = {nx, ny, nz};
    for (int d = 0; d < 3; ++d) {
      r0[d] = std::clamp(static_cast<int>(std::floor((a[d] - lo[d]) * inv_h)), 0, n[d] - 1);
      r1[d] = std::clamp(static_cast<int>(std::floor((b[d] - lo[d]) * inv_h)), 0, n[d] - 1);
    }
  }

  // Winding number about p: the cell's, plus the crossings of reference point -> p.
  int winding(const std::vector<Tri>& tris, const Vec3& p) const {
    int i, j, k;
    const int cell = cellOf(p, i, j, k);
    if (cell < 0) return 0;
    return windingInCell(tris, p, cell, i, j, k);
  }
  int windingInCell(const std::vector<Tri>& tris, const Vec3& p, int cell, int i, int j,
                    int k) const {
    int w = wind[cell];
    const int b = tri_start[cell], e = tri_start[cell + 1];
    if (b == e) return w;
    const Vec3 r = refPoint(i, j, k);
    for (int s = b; s < e; ++s) w += crossing(tris[tri_items[s]], r, p);
    return w;
  }

 private:
  int crossingsBetween(const std::vector<Tri>& tris, int c0, int c1, const Vec3& r0,
                       const Vec3& r1) const;
  bool propagateWinding(const std::vector<Tri>& tris);
};

}  // namespace softpath::geometry::detail
