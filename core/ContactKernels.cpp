#include "core/ContactKernels.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace softpath::core {

namespace {

// The closest point of one side as barycentric weights over 1, 2 or 3 of the four vertices.
// The free parameters are the weights but the first: w = (1 - sum t_j, t_1, ..., t_{n-1}).
struct Simplex {
  int n = 1;
  std::array<int, 3> idx{0, 0, 0};
  std::array<double, 3> w{1, 0, 0};
};

Simplex vertexSimplex(int i) { return {1, {i, 0, 0}, {1, 0, 0}}; }

// The closest point of segment x[i] x[j] to q, and its squared distance.
Simplex closestOnSegment(const Eigen::Vector3d& q, const ContactPoints& x, int i, int j,
                         double& d2) {
  const Eigen::Vector3d e = x[j] - x[i];
  const double length2 = e.squaredNorm();
  const double u = length2 > 0 ? (q - x[i]).dot(e) / length2 : 0.0;
  if (u <= 0) {
    d2 = (q - x[i]).squaredNorm();
    return vertexSimplex(i);
  }
  if (u >= 1) {
    d2 = (q - x[j]).squaredNorm();
    return vertexSimplex(j);
  }
  d2 = (q - x[i] - u * e).squaredNorm();
  return {2, {i, j, 0}, {1 - u, u, 0}};
}

// D(x) = min_t |r(x, t)|^2 with r = sum_A w x - sum_B w x, evaluated at the minimiser t*, which
// is interior to the two simplices. r is linear in x and affine in t, so with f = |r|^2
//   grad D = f_x (envelope theorem),  hess D = f_xx - f_xt f_tt^-1 f_tx
// (the implicit function theorem on f_t(x, t*(x)) = 0), exact and free of any case analysis
// beyond which simplices are active.
SquaredDistance assemble(const ContactPoints& x, const Simplex& A, const Simplex& B) {
  Eigen::Vector4d c = Eigen::Vector4d::Zero();                          // dr/dx_k = c_k I
  Eigen::Matrix<double, 4, 2> C = Eigen::Matrix<double, 4, 2>::Zero();  // dc_k/dt_j
  int m = 0;
  auto add = [&](const Simplex& s, double sign) {
    for (int k = 0; k < s.n; ++k) c[s.idx[k]] += sign * s.w[k];
    for (int j = 1; j < s.n; ++j, ++m) {
      C(s.idx[0], m) -= sign;
      C(s.idx[j], m) += sign;
    }
  };
  add(A, 1.0);
  add(B, -1.0);
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) r += c[k] * x[k];
  SquaredDistance out;
  out.value = r.squaredNorm();
  out.type = m == 0 ? DistanceType::kPointPoint
                    : (m == 1 ? DistanceType::kPointEdge : DistanceType::kInterior);
  for (int k = 0; k < 4; ++k) {
    out.gradient.segment<3>(3 * k) = 2 * c[k] * r;
    for (int l = 0; l < 4; ++l)
      out.hessian.block<3, 3>(3 * k, 3 * l) = 2 * c[k] * c[l] * Eigen::Matrix3d::Identity();
  }
  if (m == 0) return out;
  Eigen::Matrix<double, 3, 2> J = Eigen::Matrix<double, 3, 2>::Zero();  // dr/dt
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < 4; ++k) J.col(j) += C(k, j) * x[k];
  Eigen::Matrix<double, 12, 2> Fxt = Eigen::Matrix<double, 12, 2>::Zero();
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < 4; ++k) Fxt.block<3, 1>(3 * k, j) = 2 * (C(k, j) * r + c[k] * J.col(j));
  if (m == 1) {
    out.hessian -= Fxt.col(0) * Fxt.col(0).transpose() / (2 * J.col(0).squaredNorm());
  } else {
    const Eigen::Matrix2d Ftt = 2 * J.transpose() * J;
    out.hessian -= Fxt * Ftt.inverse() * Fxt.transpose();
  }
  out.hessian = 0.5 * (out.hessian + out.hessian.transpose());
  return out;
}

// The closest of the point x[p] against the segments listed, as a pair of simplices.
struct Closest {
  double d2 = std::numeric_limits<double>::infinity();
  Simplex a, b;
};
void considerPointSegment(const ContactPoints& x, int p, int i, int j, bool point_first,
                          Closest& best) {
  double d2 = 0;
  const Simplex s = closestOnSegment(x[p], x, i, j, d2);
  if (d2 >= best.d2) return;
  best.d2 = d2;
  best.a = point_first ? vertexSimplex(p) : s;
  best.b = point_first ? s : vertexSimplex(p);
}

// The closest features of a point x[0] and the triangle x[1] x[2] x[3].
Closest pointTriangleClosest(const ContactPoints& x) {
  const Eigen::Vector3d e1 = x[2] - x[1], e2 = x[3] - x[1], w = x[0] - x[1];
  const double a = e1.squaredNorm(), b = e1.dot(e2), c = e2.squaredNorm();
  const double det = a * c - b * b;
  // A triangle too thin to have a plane of its own is its edges (the boundary case below).
  if (det > 1e-12 * a * c) {
    const double s = (c * w.dot(e1) - b * w.dot(e2)) / det;
    const double t = (a * w.dot(e2) - b * w.dot(e1)) / det;
    if (s >= 0 && t >= 0 && s + t <= 1)
      return {(w - s * e1 - t * e2).squaredNorm(), vertexSimplex(0),
              Simplex{3, {1, 2, 3}, {1 - s - t, s, t}}};
  }
  Closest best;
  considerPointSegment(x, 0, 1, 2, true, best);
  considerPointSegment(x, 0, 2, 3, true, best);
  considerPointSegment(x, 0, 3, 1, true, best);
  return best;
}

// The closest features of the segments x[0] x[1] and x[2] x[3].
Closest edgeEdgeClosest(const ContactPoints& x) {
  const Eigen::Vector3d e0 = x[1] - x[0], e1 = x[3] - x[2], w = x[0] - x[2];
  const double a = e0.squaredNorm(), b = e0.dot(e1), c = e1.squaredNorm();
  const double d = e0.dot(w), e = e1.dot(w);
  const double det = a * c - b * b;  // |e0 x e1|^2
  if (det > 1e-10 * a * c) {
    // Minimiser of |w + s e0 - t e1|^2 over the two lines.
    const double s = (b * e - c * d) / det, t = (a * e - b * d) / det;
    if (s > 0 && s < 1 && t > 0 && t < 1)
      return {(w + s * e0 - t * e1).squaredNorm(), Simplex{2, {0, 1, 0}, {1 - s, s, 0}},
              Simplex{2, {2, 3, 0}, {1 - t, t, 0}}};
  }
  // Outside the square (or parallel) the convex quadratic's minimum is on its boundary: one
  // segment's end against the other segment.
  Closest best;
  considerPointSegment(x, 0, 2, 3, true, best);
  considerPointSegment(x, 1, 2, 3, true, best);
  considerPointSegment(x, 2, 0, 1, false, best);
  considerPointSegment(x, 3, 0, 1, false, best);
  return best;
}

}  // namespace

SquaredDistance pointTriangleDistance(const ContactPoints& x) {
  const Closest k = pointTriangleClosest(x);
  return assemble(x, k.a, k.b);
}

SquaredDistance edgeEdgeDistance(const ContactPoints& x) {
  const Closest k = edgeEdgeClosest(x);
  return assemble(x, k.a, k.b);
}

double pointTriangleSquaredDistance(const ContactPoints& x) { return pointTriangleClosest(x).d2; }

double edgeEdgeSquaredDistance(const ContactPoints& x, double* s) {
  const Closest k = edgeEdgeClosest(x);
  if (s) {
    *s = 0;
    for (int j = 0; j < k.a.n; ++j)
      if (k.a.idx[j] == 1) *s += k.a.w[j];
  }
  return k.d2;
}

BarrierProfile barrierProfile(double d, double dhat) {
  if (!(d < dhat)) return {};
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!(d > 0)) return {inf, -inf, inf};
  const double r = d - dhat, l = std::log(d / dhat);
  return {-r * r * l, -2 * r * l - r * r / d, -2 * l - 4 * r / d + r * r / (d * d)};
}

double edgeEdgeMollifierThreshold(double rest_length0, double rest_length1) {
  return 1e-3 * rest_length0 * rest_length0 * rest_length1 * rest_length1;
}

namespace {

// b(d) with d = sqrt(D): grad d = grad D / (2 d), hess d = hess D / (2 d) - grad D grad D^T /
// (4 d^3).
ContactEnergy barrierOfDistance(const SquaredDistance& D, double dhat) {
  ContactEnergy out;
  if (!(D.value < dhat * dhat)) return out;
  const double d = std::sqrt(D.value);
  const BarrierProfile b = barrierProfile(d, dhat);
  if (!(d > 0)) {
    out.value = b.value;
    return out;
  }
  const Vec12 grad_d = D.gradient / (2 * d);
  const Mat12 hess_d = D.hessian / (2 * d) - D.gradient * D.gradient.transpose() / (4 * d * d * d);
  out.value = b.value;
  out.gradient = b.slope * grad_d;
  out.hessian = b.curvature * grad_d * grad_d.transpose() + b.slope * hess_d;
  return out;
}

// c = |e0 x e1|^2 = |e0|^2 |e1|^2 - (e0 . e1)^2 with e0 = x1 - x0, e1 = x3 - x2.
struct CrossNorm {
  double value = 0;
  Vec12 gradient = Vec12::Zero();
  Mat12 hessian = Mat12::Zero();
};
CrossNorm crossNorm(const ContactPoints& x) {
  const Eigen::Vector3d e0 = x[1] - x[0], e1 = x[3] - x[2];
  const double a = e0.squaredNorm(), b = e0.dot(e1), c = e1.squaredNorm();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 1> g;  // in (e0, e1)
  g << 2 * c * e0 - 2 * b * e1, 2 * a * e1 - 2 * b * e0;
  Eigen::Matrix<double, 6, 6> H;
  H.block<3, 3>(0, 0) = 2 * c * I - 2 * e1 * e1.transpose();
  H.block<3, 3>(3, 3) = 2 * a * I - 2 * e0 * e0.transpose();
  H.block<3, 3>(0, 3) = 4 * e0 * e1.transpose() - 2 * e1 * e0.transpose() - 2 * b * I;
  H.block<3, 3>(3, 0) = H.block<3, 3>(0, 3).transpose();
  // e = S x with S = [[-I, I, 0, 0], [0, 0, -I, I]].
  Eigen::Matrix<double, 6, 12> S = Eigen::Matrix<double, 6, 12>::Zero();
  S.block<3, 3>(0, 0) = -I;
  S.block<3, 3>(0, 3) = I;
  S.block<3, 3>(3, 6) = -I;
  S.block<3, 3>(3, 9) = I;
  CrossNorm out;
  out.value = e0.cross(e1).squaredNorm();
  out.gradient = S.transpose() * g;
  out.hessian = S.transpose() * H * S;
  return out;
}

}  // namespace

ContactEnergy pointTriangleBarrier(const ContactPoints& x, double dhat) {
  return barrierOfDistance(pointTriangleDistance(x), dhat);
}

ContactEnergy edgeEdgeBarrier(const ContactPoints& x, double dhat, double mollifier_eps) {
  const ContactEnergy b = barrierOfDistance(edgeEdgeDistance(x), dhat);
  if (b.value == 0 || !std::isfinite(b.value)) return b;
  const CrossNorm c = crossNorm(x);
  if (!(c.value < mollifier_eps)) return b;
  const double s = c.value / mollifier_eps;
  const double m = (2 - s) * s, dm = (2 - 2 * s) / mollifier_eps;
  const double d2m = -2 / (mollifier_eps * mollifier_eps);
  ContactEnergy out;
  out.value = m * b.value;
  out.gradient = m * b.gradient + b.value * dm * c.gradient;
  out.hessian = m * b.hessian +
                b.value * (d2m * c.gradient * c.gradient.transpose() + dm * c.hessian) +
                dm * (c.gradient * b.gradient.transpose() + b.gradient * c.gradient.transpose());
  return out;
}

namespace {

constexpr int kMaxStepBoundIterations = 1000;

// ACCD (Li, Kaufman and Jiang 2021, algorithm 1) without thickness: vertices [0, split) are one
// side, [split, 4) the other. Each advance moves by 0.9 of the current distance over l_p, the
// largest speed at which the two sides' relative motion can close the distance, so the distance
// stays positive along every advance; it stops before the advance that brings the distance
// below keep * d0.
template <class Closest>
double additiveStepBound(ContactPoints x, ContactPoints p, int split, double keep,
                         Closest closest) {
  const Eigen::Vector3d mean = 0.25 * (p[0] + p[1] + p[2] + p[3]);
  double la = 0, lb = 0;
  for (int k = 0; k < 4; ++k) {
    p[k] -= mean;
    double& side = k < split ? la : lb;
    side = std::max(side, p[k].norm());
  }
  const double lp = la + lb;
  if (!(lp > 0)) return 1.0;
  double d = std::sqrt(closest(x).d2);
  if (!(d > 0)) return 0.0;
  const double floor = keep * d;
  double t = 0, advance = (1 - keep) * d / lp;
  for (int it = 0; it < kMaxStepBoundIterations; ++it) {
    for (int k = 0; k < 4; ++k) x[k] += advance * p[k];
    d = std::sqrt(closest(x).d2);
    if (t > 0 && d < floor) return t;
    t += advance;
    if (t >= 1) return 1.0;
    advance = 0.9 * d / lp;
  }
  return t;  // safe, if short: every advance so far kept the distance positive
}

}  // namespace

double pointTriangleStepBound(const ContactPoints& x, const ContactPoints& p, double keep) {
  return additiveStepBound(x, p, 1, keep, pointTriangleClosest);
}

double edgeEdgeStepBound(const ContactPoints& x, const ContactPoints& p, double keep) {
  return additiveStepBound(x, p, 2, keep, edgeEdgeClosest);
}

}  // namespace softpath::core
