#include "core/TriangleMesh.h"

namespace softpath::core {

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = numVertices();
  const auto nv = V.rows(), nf = F.rows();
  V.conservativeResize(nv + other.V.rows(), 3);
  F.conservativeResize(nf + other.F.rows(), 3);
  V.bottomRows(other.V.rows()) = other.V;
  F.bottomRows(other.F.rows()) = other.F.array() + offset;
}

void TriangleMesh::transform(double scale, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  for (int i = 0; i < numVertices(); ++i) V.row(i) = (R * (scale * vertex(i)) + t).transpose();
}

Eigen::Vector3d TriangleMesh::boundsMin() const { return V.colwise().minCoeff().transpose(); }
Eigen::Vector3d TriangleMesh::boundsMax() const { return V.colwise().maxCoeff().transpose(); }

}  // namespace softpath::core
