#pragma once
// Exact point/segment/box-versus-triangle kernels shared by the obstacle queries, the contact
// resolver and the tests (header-only: they sit in hot loops).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace softpath::geometry {

// The feature of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection 5.1.5):
// a vertex, an edge with its parameter, or the face with barycentric v, w (of b and c).
struct TriangleFeature {
  enum Kind { kA, kB, kC, kAB, kAC, kBC, kFace } kind;
  double v = 0, w = 0;  // kAB: a + v (b - a); kAC: a + w (c - a); kBC: b + w (c - b); kFace: both
};

inline TriangleFeature closestTriangleFeature(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {TriangleFeature::kA};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {TriangleFeature::kB};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {TriangleFeature::kAB, d1 / (d1 - d3)};
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {TriangleFeature::kC};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {TriangleFeature::kAC, 0, d2 / (d2 - d6)};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return {TriangleFeature::kBC, 0, (d4 - d3) / ((d4 - d3) + (d5 - d6))};
  const double denom = 1.0 / (va + vb + vc);
  return {TriangleFeature::kFace, vb * denom, vc * denom};
}

// The closest point as u a + v b + w c, with its barycentric coordinates (the contact resolver
// weighs a face's nodes by them).
inline Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                              Eigen::Vector3d* barycentric = nullptr) {
  const TriangleFeature f = closestTriangleFeature(p, a, b, c);
  double u = 0, v = 0, w = 0;
  switch (f.kind) {
    case TriangleFeature::kA:
      u = 1;
      break;
    case TriangleFeature::kB:
      v = 1;
      break;
    case TriangleFeature::kC:
      w = 1;
      break;
    case TriangleFeature::kAB:
      u = 1 - f.v, v = f.v;
      break;
    case TriangleFeature::kAC:
      u = 1 - f.w, w = f.w;
      break;
    case TriangleFeature::kBC:
      v = 1 - f.w, w = f.w;
      break;
    case TriangleFeature::kFace:
      u = 1 - f.v - f.w, v = f.v, w = f.w;
      break;
  }
  if (barycentric) *barycentric = {u, v, w};
  return Eigen::Vector3d(u * a + v * b + w * c);
}

// The same point as a vertex plus edge offsets (the obstacle queries' form). Both roundings are
// kept: changing either one moves the scenario results in their last digits.
inline Eigen::Vector3d closestPointOnTriangleByEdges(const Eigen::Vector3d& p,
                                                     const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b,
                                                     const Eigen::Vector3d& c) {
  const TriangleFeature f = closestTriangleFeature(p, a, b, c);
  switch (f.kind) {
    case TriangleFeature::kA:
      return a;
    case TriangleFeature::kB:
      return b;
    case TriangleFeature::kC:
      return c;
    case TriangleFeature::kAB:
      return a + f.v * (b - a);
    case TriangleFeature::kAC:
      return a + f.w * (c - a);
    case TriangleFeature::kBC:
      return b + f.w * (c - b);
    case TriangleFeature::kFace:
      break;
  }
  return a + (b - a) * f.v + (c - a) * f.w;
}

// Segment p -> q against triangle (a, b, c) (Moller-Trumbore). Returns the parameter t in [0, 1]
// of the crossing, or a negative number when the segment misses (or is parallel to) the face.
inline double segmentTriangleParameter(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                       const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return -1;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = p - a;
  const double u = inv * s.dot(h);
  if (u < 0 || u > 1) return -1;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = inv * d.dot(qv);
  if (v < 0 || u + v > 1) return -1;
  const double t = inv * e2.dot(qv);
  return (t >= 0 && t <= 1) ? t : -1;
}

// Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom and Strackee 1983);
// the sum over a closed outward surface is 4 pi inside and 0 outside.
inline double solidAngle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double num = x.dot(y.cross(z));
  const double den = lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly;
  return 2.0 * std::atan2(num, den);
}

// Lexicographic order of points: the canonical vertex order of the orientation tests below.
inline bool lexLess(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  if (u.x() != v.x()) return u.x() < v.x();
  if (u.y() != v.y()) return u.y() < v.y();
  return u.z() < v.z();
}

// Orientation of edge (u, v) about the line through r with direction d, computed in a canonical
// vertex order so that the value is exactly antisymmetric in (u, v) whatever the compiler does
// with the arithmetic: a line through an edge shared by two triangles then sees opposite signs
// in the two, and never slips between them.
inline double edgeValue(const Eigen::Vector3d& r, const Eigen::Vector3d& d,
                        const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  if (lexLess(v, u)) return -d.dot((v - r).cross(u - r));
  return d.dot((u - r).cross(v - r));
}

// Strict sign of edgeValue with exact zeros broken by the canonical order (antisymmetric too),
// so that a line through a shared edge crosses exactly one of its two triangles.
inline int edgeSign(const Eigen::Vector3d& r, const Eigen::Vector3d& d, const Eigen::Vector3d& u,
                    const Eigen::Vector3d& v) {
  const double o = edgeValue(r, d, u, v);
  if (o > 0) return 1;
  if (o < 0) return -1;
  return lexLess(u, v) ? 1 : -1;
}

inline Eigen::Vector3d closestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 <= 0) return a;
  return a + std::clamp(ab.dot(p - a) / l2, 0.0, 1.0) * ab;
}

// Squared distance between segments p1-q1 and p2-q2 (Ericson 5.1.9).
inline double segmentSegmentDistance2(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                      const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) return r.squaredNorm();
  if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

// Squared distance from p to the box [lo, hi] (0 inside).
inline double boxDistance2(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                           const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

// Slab test of the closed segment p + s d, s in [0, 1], against the closed box [lo, hi].
inline bool segmentHitsBox(const Eigen::Vector3d& p, const Eigen::Vector3d& d,
                           const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double s0 = 0, s1 = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (p[i] < lo[i] || p[i] > hi[i]) return false;
      continue;
    }
    const double inv = 1.0 / d[i];
    double ta = (lo[i] - p[i]) * inv, tb = (hi[i] - p[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    s0 = std::max(s0, ta);
    s1 = std::min(s1, tb);
    if (s0 > s1) return false;
  }
  return true;
}

// Separating-axis test of triangle (a, b, c) with normal n = (b - a) x (c - a) (any length)
// against the box centre +- half (Akenine-Moller).
inline bool triangleOverlapsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                                const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  const Eigen::Vector3d v0 = a - centre, v1 = b - centre, v2 = c - centre;
  for (int i = 0; i < 3; ++i) {
    if (std::min({v0[i], v1[i], v2[i]}) > half[i]) return false;
    if (std::max({v0[i], v1[i], v2[i]}) < -half[i]) return false;
  }
  if (std::abs(n.dot(v0)) > half.dot(n.cwiseAbs())) return false;
  const std::array<Eigen::Vector3d, 3> edges = {v1 - v0, v2 - v1, v0 - v2};
  for (int i = 0; i < 3; ++i) {
    for (const Eigen::Vector3d& e : edges) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(i).cross(e);
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = half.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

}  // namespace softpath::geometry
