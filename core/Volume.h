#pragma once
// Enclosed volume of a closed surface by signed triangular prisms (paper V.C): each face sweeps a
// prism down to the XY plane, V = sum A_base * h with A_base = ((p2 - p1) x (p3 - p1))_z / 2 and
// h the mean height of the face. X is the 3N stacked node positions (x0 y0 z0 x1 ...),
// F the #F by 3 faces (outward CCW).
#include <Eigen/Core>

#include "core/TriangleMesh.h"

namespace softpath::core {

using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

double prismVolume(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F);
// dV/dX, 3N. For a closed surface this equals sum over faces of A_f n_f / 3 at each vertex.
Eigen::VectorXd prismVolumeGradient(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F);
// Both at once (the per-step path).
double prismVolumeAndGradient(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F,
                              Eigen::Ref<Eigen::VectorXd> gradient);

// Stacks mesh.V into a 3N vector and back.
Eigen::VectorXd stackPositions(const TriangleMesh& mesh);
TriangleMesh unstackPositions(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F);

}  // namespace softpath::core
