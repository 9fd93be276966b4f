#pragma once
// A triangle surface: #V by 3 vertex positions and #F by 3 vertex indices, counter-clockwise
// seen from outside (outward normals) for closed solids.
#include <Eigen/Core>

namespace softpath::core {

struct TriangleMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V;  // #V by 3
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> F;     // #F by 3

  int numVertices() const { return static_cast<int>(V.rows()); }
  int numFaces() const { return static_cast<int>(F.rows()); }
  Eigen::Vector3d vertex(int i) const { return V.row(i).transpose(); }

  // Appends `other`, re-indexing its faces.
  void append(const TriangleMesh& other);
  // Applies x -> R * (s * x) + t to every vertex.
  void transform(double scale, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
  Eigen::Vector3d boundsMin() const;
  Eigen::Vector3d boundsMax() const;
};

}  // namespace softpath::core
