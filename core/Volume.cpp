#include "core/Volume.h"

namespace softpath::core {

namespace {
// Prism of one face and, optionally, its gradient with respect to the three vertices.
inline double facePrism(const double* a, const double* b, const double* c, double* ga, double* gb,
                        double* gc) {
  const double Az = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  const double h = (a[2] + b[2] + c[2]) / 3.0;
  if (ga) {
    ga[0] += 0.5 * (b[1] - c[1]) * h;
    ga[1] += 0.5 * (c[0] - b[0]) * h;
    ga[2] += Az / 3.0;
    gb[0] += 0.5 * (c[1] - a[1]) * h;
    gb[1] += 0.5 * (a[0] - c[0]) * h;
    gb[2] += Az / 3.0;
    gc[0] += 0.5 * (a[1] - b[1]) * h;
    gc[1] += 0.5 * (b[0] - a[0]) * h;
    gc[2] += Az / 3.0;
  }
  return Az * h;
}
}  // namespace

double prismVolume(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F) {
  double V = 0;
  const double* x = X.data();
  for (int f = 0; f < F.rows(); ++f)
    V += facePrism(x + 3 * F(f, 0), x + 3 * F(f, 1), x + 3 * F(f, 2), nullptr, nullptr, nullptr);
  return V;
}

double prismVolumeAndGradient(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F,
                              Eigen::Ref<Eigen::VectorXd> g) {
  g.setZero();
  double V = 0;
  const double* x = X.data();
  double* gp = g.data();
  for (int f = 0; f < F.rows(); ++f) {
    const int a = 3 * F(f, 0), b = 3 * F(f, 1), c = 3 * F(f, 2);
    V += facePrism(x + a, x + b, x + c, gp + a, gp + b, gp + c);
  }
  return V;
}

Eigen::VectorXd prismVolumeGradient(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F) {
  Eigen::VectorXd g(X.size());
  prismVolumeAndGradient(X, F, g);
  return g;
}

Eigen::VectorXd stackPositions(const TriangleMesh& mesh) {
  Eigen::VectorXd X(3 * mesh.numVertices());
  for (int i = 0; i < mesh.numVertices(); ++i) X.segment<3>(3 * i) = mesh.vertex(i);
  return X;
}

TriangleMesh unstackPositions(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F) {
  TriangleMesh m;
  m.V.resize(X.size() / 3, 3);
  for (int i = 0; i < m.V.rows(); ++i) m.V.row(i) = X.segment<3>(3 * i).transpose();
  m.F = F;
  return m;
}

}  // namespace softpath::core
