#include "solvers/RodContact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace softpath::solvers {

namespace {

// Capsule passes per step: a push of one segment moves a node its neighbour shares.
constexpr int kCapsulePasses = 4;

int samplesOf(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  return std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * radius))));
}

void removeInward(Eigen::Ref<Eigen::Vector3d> v, const Eigen::Vector3d& outward) {
  const double vn = v.dot(outward);
  if (vn < 0) v -= vn * outward;
}

// One pass over the segments: each pushes out its deepest sample point, exactly to the radius
// (pushing every sample in turn would overshoot: a push moves the points after it too). Returns
// the deepest point found before its push.
double capsulePass(const geometry::ObstacleSet& obstacles, double r, double reach, int segments,
                   Eigen::VectorXd& X, Eigen::VectorXd& V, RodContactStats& stats) {
  double deepest = 0;
  for (int k = 0; k < segments; ++k) {
    auto a = X.segment<3>(3 * k);
    auto b = X.segment<3>(3 * (k + 1));
    const int n = samplesOf(a, b, r);
    double worst = 0, at = 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (int j = 0; j <= n; ++j) {
      const double t = double(j) / n;
      const auto prox = obstacles.proximity((1 - t) * a + t * b, reach);
      if (!prox) continue;
      const double d = prox->inside ? -prox->distance : prox->distance;
      stats.min_clearance = std::min(stats.min_clearance, std::max(d, 0.0));
      if (r - d > worst) worst = r - d, at = t, normal = prox->normal;
    }
    if (worst <= 0) continue;
    deepest = std::max(deepest, worst);
    // Moving a by wa s n and b by wb s n moves the point by s (wa^2 + wb^2) n.
    const double wa = 1 - at, wb = at, s = worst / (wa * wa + wb * wb);
    a += wa * s * normal;
    b += wb * s * normal;
    removeInward(V.segment<3>(3 * k), normal);
    removeInward(V.segment<3>(3 * (k + 1)), normal);
    ++stats.capsule_pushes;
  }
  return deepest;
}

}  // namespace

RodContactStats resolveRodSegments(const geometry::ObstacleSet& obstacles,
                                   const core::SpringNetwork& rod, double tolerance,
                                   const Eigen::VectorXd& X_prev, Eigen::VectorXd& X,
                                   Eigen::VectorXd& V) {
  RodContactStats stats;
  stats.min_clearance = std::numeric_limits<double>::infinity();
  if (obstacles.empty()) return stats;
  const double r = rod.rodMaterial().radius;
  const int segments = rod.numNodes() - 1;
  for (int pass = 0; pass < kCapsulePasses; ++pass)
    if (capsulePass(obstacles, r, r + tolerance, segments, X, V, stats) <= tolerance) break;

  // Crossings: restoring nodes to the step's start can make a neighbouring segment cross, so
  // the check runs until nothing changes; every node restored at most once, it ends.
  std::vector<char> restored(rod.numNodes(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (int k = 0; k < segments; ++k) {
      if (restored[k] && restored[k + 1]) continue;
      if (!obstacles.segmentCollides(X.segment<3>(3 * k), X.segment<3>(3 * (k + 1)))) continue;
      for (int i : {k, k + 1}) {
        if (restored[i]) continue;
        restored[i] = 1;
        X.segment<3>(3 * i) = X_prev.segment<3>(3 * i);
        V.segment<3>(3 * i).setZero();
        ++stats.restored_nodes;
      }
      changed = true;
    }
  }
  stats.capsule_depth = rodCapsuleDepth(obstacles, rod, X);
  return stats;
}

double rodCapsuleDepth(const geometry::ObstacleSet& obstacles, const core::SpringNetwork& rod,
                       const Eigen::VectorXd& X) {
  if (obstacles.empty()) return 0;
  const double r = rod.rodMaterial().radius;
  double deepest = 0;
  for (int k = 0; k + 1 < rod.numNodes(); ++k) {
    const Eigen::Vector3d a = X.segment<3>(3 * k), b = X.segment<3>(3 * (k + 1));
    const int n = samplesOf(a, b, r);
    for (int j = 0; j <= n; ++j) {
      const double t = double(j) / n;
      const auto prox = obstacles.proximity((1 - t) * a + t * b, r);
      if (!prox) continue;
      deepest = std::max(deepest, prox->inside ? r + prox->distance : r - prox->distance);
    }
  }
  return deepest;
}

}  // namespace softpath::solvers
