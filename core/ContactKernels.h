#pragma once
// Pure kernels of mesh-mesh contact (docs/contact.md#contact-energies): the unsigned distance
// between a point and a triangle and between two segments, IPC's log barrier on it (Li et al.
// 2020), with gradients and Hessians in the 12 coordinates of the pair's four vertices, and the
// additive continuous collision detection (ACCD, Li et al. 2021) that bounds a step so that no
// pair's distance reaches zero along it. Free of any mesh or solver state so that each kernel is
// checked against finite differences (tests/core/test_contact_kernels.cpp).
//
// The four vertices are x0..x3: point-triangle is (point, a, b, c), edge-edge (p0, p1, q0, q1).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>

namespace softpath::core {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using ContactPoints = std::array<Eigen::Vector3d, 4>;

// Which features of the pair are closest: vertex-vertex, vertex-edge, or the interior case
// (point-face, edge-edge). The distance is C1 across types; its Hessian jumps.
enum class DistanceType { kPointPoint, kPointEdge, kInterior };

// D = d^2, its gradient and exact Hessian in x0..x3 (vertex-major: 3 k + axis).
struct SquaredDistance {
  double value = 0;
  Vec12 gradient = Vec12::Zero();
  Mat12 hessian = Mat12::Zero();
  DistanceType type = DistanceType::kPointPoint;
};

// Point x[0] against the triangle x[1], x[2], x[3] (a degenerate triangle is its edges).
SquaredDistance pointTriangleDistance(const ContactPoints& x);
// Segment x[0] x[1] against segment x[2] x[3]. Parallel (and nearly parallel, |e0 x e1|^2 below
// 1e-10 |e0|^2 |e1|^2) segments take the closest of their four vertex-segment distances, which
// is exact for parallel segments; the mollifier below removes the jump this leaves.
SquaredDistance edgeEdgeDistance(const ContactPoints& x);

// The same squared distances alone, without derivatives: for broad phases, which test many
// candidate pairs and keep few. `s`, when given, receives where on the first segment the closest
// point lies: (1 - s) x[0] + s x[1].
double pointTriangleSquaredDistance(const ContactPoints& x);
double edgeEdgeSquaredDistance(const ContactPoints& x, double* s = nullptr);

// IPC's barrier b(d) = -(d - dhat)^2 ln(d / dhat) for 0 < d < dhat, 0 beyond: C2 at dhat and
// infinite at contact, so a step that keeps the energy finite keeps the surfaces apart.
struct BarrierProfile {
  double value = 0, slope = 0, curvature = 0;  // b, b', b''
};
BarrierProfile barrierProfile(double d, double dhat);

// IPC's edge-edge mollifier: m(c) = (2 - c / eps) c / eps for c = |e0 x e1|^2 < eps, 1 beyond,
// with eps = 1e-3 |e0_rest|^2 |e1_rest|^2. It takes the energy of nearly parallel edges smoothly
// to zero, where the edge-edge distance is only C0; their vertices' point-triangle pairs carry
// the contact there.
double edgeEdgeMollifierThreshold(double rest_length0, double rest_length1);

// A pair's barrier energy b(d), or m(c) b(d) for edge-edge, its gradient and exact Hessian in
// the 12 coordinates. value is +infinity at d = 0 (gradient and Hessian zero): a bug upstream,
// since the step bound keeps every pair apart.
struct ContactEnergy {
  double value = 0;
  Vec12 gradient = Vec12::Zero();
  Mat12 hessian = Mat12::Zero();
};
ContactEnergy pointTriangleBarrier(const ContactPoints& x, double dhat);
ContactEnergy edgeEdgeBarrier(const ContactPoints& x, double dhat, double mollifier_eps);

// The nearest positive semi-definite matrix (Frobenius norm): negative eigenvalues set to zero.
// The implicit solve needs each pair's Hessian PSD on the coordinates that move.
template <int N>
Eigen::Matrix<double, N, N> projectPsd(const Eigen::Matrix<double, N, N>& H) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(0.5 * (H + H.transpose()));
  const Eigen::Matrix<double, N, 1> clamped = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
}

// Additive CCD: the vertices move x_k + t p_k for t in [0, 1]. Returns t_safe in [0, 1] such
// that the pair's distance stays positive along [0, t_safe] and is at least `keep` times its
// distance at t = 0 there (1 when the pair does not get that close within the step).
// Conservative: each advance is the current distance over a bound on how fast the distance can
// shrink, |p_A|max + |p_B|max. A robot step scaled by the minimum over its pairs cannot carry a
// vertex through a face or an edge through an edge.
double pointTriangleStepBound(const ContactPoints& x, const ContactPoints& p, double keep = 0.1);
double edgeEdgeStepBound(const ContactPoints& x, const ContactPoints& p, double keep = 0.1);

}  // namespace softpath::core
