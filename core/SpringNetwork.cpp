#include "core/SpringNetwork.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/RodKernels.h"
#include "core/SpringKernels.h"

namespace softpath::core {

SpringNetwork::SpringNetwork(const TriangleMesh& rest, const SpringNetworkParams& p)
    : faces_(rest.F) {
  const int n = rest.numVertices();
  if (n < 4 || rest.numFaces() < 4) throw std::invalid_argument("SpringNetwork: mesh too small");
  if (!(p.mass > 0) || !(p.edge_stiffness > 0) || !(p.bending_fraction >= 0))
    throw std::invalid_argument("SpringNetwork: mass and stiffness must be positive");
  if (p.membrane && !(p.membrane_lame.mu > 0 && p.membrane_lame.lambda >= 0))
    throw std::invalid_argument("SpringNetwork: membrane moduli must be positive");
  rest_ = stackPositions(rest);

  // Lumped masses: each vertex takes a third of the area of its faces.
  Eigen::VectorXd area = Eigen::VectorXd::Zero(n);
  // Edge -> the vertices opposite it in its (two) faces, for the bending springs.
  std::map<std::pair<int, int>, std::vector<int>> opposite;
  for (int f = 0; f < faces_.rows(); ++f) {
    const Eigen::Vector3d a = rest.vertex(faces_(f, 0)), b = rest.vertex(faces_(f, 1)),
                          c = rest.vertex(faces_(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) {
      area[faces_(f, k)] += A / 3.0;
      const int u = faces_(f, k), v = faces_(f, (k + 1) % 3);
      opposite[{std::min(u, v), std::max(u, v)}].push_back(faces_(f, (k + 2) % 3));
    }
  }
  if (!(area.sum() > 0)) throw std::invalid_argument("SpringNetwork: mesh has no area");
  masses_ = p.mass * area / area.sum();
  // A vertex in no face would get zero mass and a singular system.
  for (int i = 0; i < n; ++i)
    if (!(masses_[i] > 0)) throw std::invalid_argument("SpringNetwork: vertex without faces");

  auto restLength = [&](int i, int j) {
    return (rest_.segment<3>(3 * j) - rest_.segment<3>(3 * i)).norm();
  };
  for (const auto& [edge, opp] : opposite) {
    const double L = restLength(edge.first, edge.second);
    springs_.push_back({edge.first, edge.second, L, p.membrane ? 0.0 : p.edge_stiffness, false});
    longest_edge_ = std::max(longest_edge_, L);
  }
  num_edge_springs_ = static_cast<int>(springs_.size());
  if (p.bending_fraction > 0) {
    for (const auto& [edge, opp] : opposite) {
      if (opp.size() != 2) continue;
      springs_.push_back({std::min(opp[0], opp[1]), std::max(opp[0], opp[1]),
                          restLength(opp[0], opp[1]), p.bending_fraction * p.edge_stiffness, true});
    }
  }
  if (p.membrane) {
    lame_ = p.membrane_lame;
    membrane_.reserve(faces_.rows());
    for (int f = 0; f < faces_.rows(); ++f)
      membrane_.push_back(membraneRest(rest.vertex(faces_(f, 0)), rest.vertex(faces_(f, 1)),
                                       rest.vertex(faces_(f, 2))));
  }
  rest_volume_ = prismVolume(rest_, faces_);
  if (!(rest_volume_ > 0))
    throw std::invalid_argument("SpringNetwork: rest volume is not positive (inward faces?)");
  radius_ = std::cbrt(3.0 * rest_volume_ / (4.0 * std::numbers::pi));
}

SpringNetwork::SpringNetwork(const Eigen::VectorXd& rest_positions, const Eigen::VectorXd& masses,
                             const std::vector<std::pair<int, int>>& edges, double k)
    : faces_(0, 3), masses_(masses), rest_(rest_positions) {
  const int n = static_cast<int>(masses.size());
  if (n < 2 || rest_positions.size() != 3 * n)
    throw std::invalid_argument("SpringNetwork: need 3N positions for N >= 2 masses");
  if (!rest_positions.allFinite())
    throw std::invalid_argument("SpringNetwork: positions must be finite");
  if (!(k > 0)) throw std::invalid_argument("SpringNetwork: stiffness must be positive");
  for (int i = 0; i < n; ++i)
    if (!(masses[i] > 0)) throw std::invalid_argument("SpringNetwork: masses must be positive");
  for (const auto& [a, b] : edges) {
    if (a < 0 || b < 0 || a >= n || b >= n || a == b)
      throw std::invalid_argument("SpringNetwork: bad spring nodes");
    const double L = (rest_.segment<3>(3 * b) - rest_.segment<3>(3 * a)).norm();
    if (!(L > 0)) throw std::invalid_argument("SpringNetwork: spring of zero rest length");
    springs_.push_back({std::min(a, b), std::max(a, b), L, k, false});
    longest_edge_ = std::max(longest_edge_, L);
  }
  num_edge_springs_ = static_cast<int>(springs_.size());
}

SpringNetwork::SpringNetwork(const Eigen::VectorXd& rest_positions, const Eigen::VectorXd& masses,
                             const RodMaterial& material)
    : faces_(0, 3), rod_(material), masses_(masses), rest_(rest_positions) {
  const int n = static_cast<int>(masses.size());
  if (n < 3 || rest_positions.size() != 3 * n)
    throw std::invalid_argument("SpringNetwork: a rod needs 3N positions for N >= 3 nodes");
  if (!rest_positions.allFinite())
    throw std::invalid_argument("SpringNetwork: positions must be finite");
  if (!(material.stretch_stiffness > 0) || !(material.bending_stiffness > 0) ||
      !(material.radius > 0) || !std::isfinite(material.stretch_stiffness) ||
      !std::isfinite(material.bending_stiffness) || !std::isfinite(material.radius))
    throw std::invalid_argument("SpringNetwork: rod stiffnesses and radius must be positive");
  for (int i = 0; i < n; ++i)
    if (!(masses[i] > 0)) throw std::invalid_argument("SpringNetwork: masses must be positive");
  std::vector<double> L(n - 1);
  for (int i = 0; i + 1 < n; ++i) {
    L[i] = (rest_.segment<3>(3 * (i + 1)) - rest_.segment<3>(3 * i)).norm();
    if (!(L[i] > 0)) throw std::invalid_argument("SpringNetwork: rod segment of zero length");
    springs_.push_back({i, i + 1, L[i], material.stretch_stiffness / L[i], false});
    longest_edge_ = std::max(longest_edge_, L[i]);
  }
  num_edge_springs_ = n - 1;
  for (int b = 1; b + 1 < n; ++b) {
    const Eigen::Vector3d x0 = rest_.segment<3>(3 * (b - 1)), x1 = rest_.segment<3>(3 * b),
                          x2 = rest_.segment<3>(3 * (b + 1));
    // The hinges measure bending from straight: a bent rest shape would be a bent rest state.
    if (rodBendingEnergy(x0, x1, x2, 1.0) > 1e-12)
      throw std::invalid_argument("SpringNetwork: a rod's rest nodes must lie on a straight line");
    const double l = 0.5 * (L[b - 1] + L[b]);
    hinges_.push_back({b - 1, b, b + 1, l, material.bending_stiffness / (2 * l)});
  }
}

double SpringNetwork::elasticEnergy(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  double E = 0;
  for (const Spring& s : springs_)
    E += springEnergy(X.segment<3>(3 * s.i), X.segment<3>(3 * s.j), s.rest_length, s.stiffness);
  for (std::size_t f = 0; f < membrane_.size(); ++f)
    E += membraneEnergy(membrane_[f], lame_, X.segment<3>(3 * faces_(f, 0)),
                        X.segment<3>(3 * faces_(f, 1)), X.segment<3>(3 * faces_(f, 2)));
  for (const RodHinge& h : hinges_)
    E += rodBendingEnergy(X.segment<3>(3 * h.a), X.segment<3>(3 * h.b), X.segment<3>(3 * h.c),
                          h.coefficient);
  return E;
}

void SpringNetwork::addElasticGradient(const Eigen::Ref<const Eigen::VectorXd>& X,
                                       Eigen::Ref<Eigen::VectorXd> g) const {
  for (const Spring& s : springs_) {
    const Eigen::Vector3d fj =
        springForceOnJ(X.segment<3>(3 * s.i), X.segment<3>(3 * s.j), s.rest_length, s.stiffness);
    g.segment<3>(3 * s.j) -= fj;
    g.segment<3>(3 * s.i) += fj;
  }
  for (std::size_t f = 0; f < membrane_.size(); ++f) {
    const auto ge =
        membraneGradient(membrane_[f], lame_, X.segment<3>(3 * faces_(f, 0)),
                         X.segment<3>(3 * faces_(f, 1)), X.segment<3>(3 * faces_(f, 2)));
    for (int a = 0; a < 3; ++a) g.segment<3>(3 * faces_(f, a)) += ge[a];
  }
  for (const RodHinge& h : hinges_) {
    const auto gh = rodBendingGradient(X.segment<3>(3 * h.a), X.segment<3>(3 * h.b),
                                       X.segment<3>(3 * h.c), h.coefficient);
    g.segment<3>(3 * h.a) += gh[0];
    g.segment<3>(3 * h.b) += gh[1];
    g.segment<3>(3 * h.c) += gh[2];
  }
}

double SpringNetwork::maxRodCurvature(const Eigen::Ref<const Eigen::VectorXd>& X,
                                      int* which) const {
  double best = 0;
  int arg = -1;
  for (std::size_t k = 0; k < hinges_.size(); ++k) {
    const RodHinge& h = hinges_[k];
    const double kappa = rodCurvature(X.segment<3>(3 * h.a), X.segment<3>(3 * h.b),
                                      X.segment<3>(3 * h.c), h.voronoi_length);
    if (kappa > best) best = kappa, arg = static_cast<int>(k);
  }
  if (which) *which = arg;
  return best;
}

double SpringNetwork::maxEdgeStrain(const Eigen::Ref<const Eigen::VectorXd>& X, int* which) const {
  double best = 0;
  int arg = -1;
  for (int k = 0; k < num_edge_springs_; ++k) {
    const Spring& s = springs_[k];
    const double e = springStrain(X.segment<3>(3 * s.i), X.segment<3>(3 * s.j), s.rest_length);
    if (e > best) best = e, arg = k;
  }
  if (which) *which = arg;
  return best;
}

Eigen::Vector3d SpringNetwork::centroid(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < numNodes(); ++i) c += masses_[i] * X.segment<3>(3 * i);
  return c / masses_.sum();
}

double SpringNetwork::halfThickness() const {
  const int n = numNodes();
  if (n == 0) return 0;
  const Eigen::Vector3d c = centroid(rest_);
  const double total = totalMass();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = rest_.segment<3>(3 * i) - c;
    cov += (masses_[i] / total) * d * d.transpose();  // mass fractions: no overflow for any mass
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d thinnest = eig.eigenvectors().col(0);  // eigenvalues ascend
  double lo = 0, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double t = (rest_.segment<3>(3 * i) - c).dot(thinnest);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  return 0.5 * (hi - lo);
}

}  // namespace softpath::core
