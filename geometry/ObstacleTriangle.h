#pragma once
// Internal to ObstacleSet: a triangle laid out for the hot loops, and the exact tests of one
// triangle that the grid, the creases and the queries share.
#include <Eigen/Core>

#include "geometry/TriangleKernels.h"

namespace softpath::geometry::detail {

using Vec3 = Eigen::Vector3d;

// A triangle with what the hot loops need next to each other in memory.
struct Tri {
  Vec3 a, b, c;
  Vec3 n;       // (b - a) x (c - a), unnormalised: the plane tests use it directly
  Vec3 unit;    // unit outward normal; zero for a degenerate triangle
  Vec3 lo, hi;  // bounding box
  bool degenerate = false;
};

// Signed crossing of segment r -> q with t: +1 when it goes from the front (outside) to the back
// (inside), -1 the other way, 0 when it misses. A point on the plane counts as in front.
inline int crossing(const Tri& t, const Vec3& r, const Vec3& q) {
  const bool fr = t.n.dot(r - t.a) >= 0;
  const bool fq = t.n.dot(q - t.a) >= 0;
  if (fr == fq) return 0;
  const Vec3 d = q - r;
  const int s = edgeSign(r, d, t.a, t.b);
  if (edgeSign(r, d, t.b, t.c) != s || edgeSign(r, d, t.c, t.a) != s) return 0;
  return fr ? 1 : -1;
}

// Parameter of the crossing of a -> b from the front of t to its back, or -1. Edge tests are
// inclusive (a hit on a shared edge is found in at least one of its triangles).
inline double entryParameter(const Tri& t, const Vec3& a, const Vec3& b) {
  const double sa = t.n.dot(a - t.a), sb = t.n.dot(b - t.a);
  if (!(sa >= 0 && sb < 0)) return -1;
  const Vec3 d = b - a;
  const double o0 = edgeValue(a, d, t.a, t.b);
  const double o1 = edgeValue(a, d, t.b, t.c);
  const double o2 = edgeValue(a, d, t.c, t.a);
  const bool through = (o0 >= 0 && o1 >= 0 && o2 >= 0) || (o0 <= 0 && o1 <= 0 && o2 <= 0);
  if (!through) return -1;
  return std::clamp(sa / (sa - sb), 0.0, 1.0);
}

// Closest point of t to p, safe for degenerate triangles (Ericson's barycentric formula divides
// by the area).
inline Vec3 closestOnTri(const Tri& t, const Vec3& p) {
  if (!t.degenerate) return closestPointOnTriangleByEdges(p, t.a, t.b, t.c);
  Vec3 best = closestPointOnSegment(p, t.a, t.b);
  for (const Vec3& x : {closestPointOnSegment(p, t.b, t.c), closestPointOnSegment(p, t.c, t.a)})
    if ((x - p).squaredNorm() < (best - p).squaredNorm()) best = x;
  return best;
}

// True when the closed segment p-q comes within `tol` of the closed triangle: it crosses the
// plane inside the triangle, or the nearest pair is an endpoint to the triangle or the segment to
// an edge (the complete list of cases for a segment and a triangle that do not cross).
inline bool segmentTouches(const Tri& t, const Vec3& p, const Vec3& q, double tol) {
  const double tol2 = tol * tol;
  if (!t.degenerate) {
    const double sp = t.unit.dot(p - t.a), sq = t.unit.dot(q - t.a);
    if ((sp > tol && sq > tol) || (sp < -tol && sq < -tol)) return false;
    if (sp * sq <= 0 && sp != sq) {
      const Vec3 x = p + (sp / (sp - sq)) * (q - p);
      if ((closestPointOnTriangleByEdges(x, t.a, t.b, t.c) - x).squaredNorm() <= tol2) return true;
    }
    if ((closestPointOnTriangleByEdges(p, t.a, t.b, t.c) - p).squaredNorm() <= tol2) return true;
    if ((closestPointOnTriangleByEdges(q, t.a, t.b, t.c) - q).squaredNorm() <= tol2) return true;
  }
  return segmentSegmentDistance2(p, q, t.a, t.b) <= tol2 ||
         segmentSegmentDistance2(p, q, t.b, t.c) <= tol2 ||
         segmentSegmentDistance2(p, q, t.c, t.a) <= tol2;
}

}  // namespace softpath::geometry::detail
