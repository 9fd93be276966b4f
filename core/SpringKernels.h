#pragma once
// Pure kernels of one linear spring between nodes xi and xj with rest length L and stiffness k:
//   E = k/2 (|d| - L)^2,  d = xj - xi.
// Kept free of any network state so that each can be checked against finite differences.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace softpath::core {

inline double springEnergy(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double L,
                           double k) {
  const double s = (xj - xi).norm() - L;
  return 0.5 * k * s * s;
}

// Force on node j (the force on node i is its negative): -dE/dxj = -k (|d| - L) d / |d|.
inline Eigen::Vector3d springForceOnJ(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                                      double L, double k) {
  const Eigen::Vector3d d = xj - xi;
  const double l = d.norm();
  if (l <= 0) return Eigen::Vector3d::Zero();
  return -k * (l - L) / l * d;
}

// d^2E/dxj^2 = k [u u^T + (1 - L/|d|)(I - u u^T)], u = d/|d|. With `projectSpd`, the transverse
// factor is clamped at 0 (compressed springs would make it negative), which keeps the assembled
// stiffness matrix positive semi-definite for the implicit solve.
inline Eigen::Matrix3d springHessian(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double L,
                                     double k, bool projectSpd) {
  const Eigen::Vector3d d = xj - xi;
  const double l = d.norm();
  if (l <= 0) return k * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d u = d / l;
  const Eigen::Matrix3d uu = u * u.transpose();
  double transverse = 1.0 - L / l;
  if (projectSpd) transverse = std::max(transverse, 0.0);
  return k * (uu + transverse * (Eigen::Matrix3d::Identity() - uu));
}

inline double springStrain(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double L) {
  return std::abs((xj - xi).norm() - L) / L;
}

}  // namespace softpath::core
