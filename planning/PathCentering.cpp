#include "planning/PathCentering.h"

#include <algorithm>
#include <cmath>

namespace softpath::planning {

namespace {

// Distance to the obstacles averaged into a gradient over a stencil of half-width h: central
// differences with a step as wide as the path spacing see both sides of an opening, so the
// gradient vanishes on its axis instead of flipping there.
Eigen::Vector3d smoothedGradient(const geometry::ObstacleSet& obstacles, const Eigen::Vector3d& p,
                                 double h) {
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = h;
    g[a] = (obstacles.surfaceDistance(p + e) - obstacles.surfaceDistance(p - e)) / (2 * h);
  }
  return g;
}

}  // namespace

bool segmentFree(const geometry::ObstacleSet& obstacles, const Eigen::Vector3d& a, double da,
                 const Eigen::Vector3d& b, double db) {
  // Every point q of the segment has |q - a| + |q - b| = |ab|: when da + db > |ab| it is nearer
  // than da to a or nearer than db to b, so inside one of the two free balls.
  if (da + db > (b - a).norm()) return true;
  return !obstacles.segmentCollides(a, b);
}

CenteredPath centerPath(const std::vector<Eigen::Vector3d>& path,
                        const geometry::ObstacleSet& obstacles, const CenteringParams& params) {
  CenteredPath out;
  if (path.empty()) return out;
  out.points.push_back(path.front());
  out.segment.push_back(0);
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d a = path[k], b = path[k + 1];
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / params.spacing)));
    for (int i = 1; i <= pieces; ++i) {
      out.points.push_back(a + (b - a) * (double(i) / pieces));
      out.segment.push_back(static_cast<int>(k));
    }
  }
  const int n = static_cast<int>(out.points.size());
  if (n < 3 || obstacles.empty()) return out;

  std::vector<Eigen::Vector3d>& p = out.points;
  std::vector<double> dist(n);
  for (int j = 0; j < n; ++j) dist[j] = obstacles.clearance(p[j]);
  const double h = 0.5 * params.spacing;
  for (int it = 0; it < params.max_iterations; ++it) {
    // The step shrinks as the band settles, so that points near an axis stop instead of
    // hopping across it.
    const double max_move = params.spacing * (0.1 - 0.08 * it / params.max_iterations);
    double largest = 0;
    for (int j = 1; j + 1 < n; ++j) {
      // Contraction: toward the neighbours' midpoint (straightens and evens the spacing).
      Eigen::Vector3d move = 0.5 * (0.5 * (p[j - 1] + p[j + 1]) - p[j]);
      if (dist[j] < params.influence) {
        // Repulsion across the path only: along it the contraction keeps the spacing.
        Eigen::Vector3d push = (params.influence - dist[j]) * smoothedGradient(obstacles, p[j], h);
        const Eigen::Vector3d tangent = (p[j + 1] - p[j - 1]).normalized();
        push -= push.dot(tangent) * tangent;
        move += 0.5 * push;
      }
      const double len = move.norm();
      if (len > max_move) move *= max_move / len;
      if (len < 1e-9) continue;
      const Eigen::Vector3d q = p[j] + move;
      // A move shorter than the clearance stays in the free ball around p[j]: no inside test.
      const double dq =
          move.norm() < dist[j] ? obstacles.surfaceDistance(q) : obstacles.clearance(q);
      if (dq <= 0) continue;
      if (!segmentFree(obstacles, p[j - 1], dist[j - 1], q, dq) ||
          !segmentFree(obstacles, q, dq, p[j + 1], dist[j + 1]))
        continue;
      p[j] = q;
      dist[j] = dq;
      largest = std::max(largest, move.norm());
    }
    out.iterations = it + 1;
    if (largest < 2e-3 * params.spacing) break;
  }
  return out;
}

}  // namespace softpath::planning
