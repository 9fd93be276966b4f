#include "core/Rod.h"

#include <cmath>
#include <stdexcept>

namespace softpath::core {

namespace {

void checkRodParams(const RodParams& p) {
  if (!(p.length > 0) || !std::isfinite(p.length))
    throw std::invalid_argument("rod: length must be positive");
  if (p.segments < 2) throw std::invalid_argument("rod: needs at least 2 segments");
  if (!(p.mass > 0) || !std::isfinite(p.mass))
    throw std::invalid_argument("rod: mass must be positive");
  if (!(p.direction.norm() > 0) || !p.direction.allFinite() || !p.base.allFinite())
    throw std::invalid_argument("rod: base must be finite and direction non-zero");
}

}  // namespace

Eigen::VectorXd rodRestPositions(const RodParams& p) {
  checkRodParams(p);
  const Eigen::Vector3d d = p.direction.normalized();
  Eigen::VectorXd X(3 * (p.segments + 1));
  for (int i = 0; i <= p.segments; ++i)
    X.segment<3>(3 * i) = p.base + (p.length * i / p.segments) * d;
  return X;
}

Eigen::VectorXd rodVoronoiMasses(const RodParams& p) {
  checkRodParams(p);
  Eigen::VectorXd m = Eigen::VectorXd::Constant(p.segments + 1, p.mass / p.segments);
  m[0] *= 0.5;
  m[p.segments] *= 0.5;
  return m;
}

SpringNetwork makeRod(const RodParams& p) {
  return SpringNetwork(rodRestPositions(p), rodVoronoiMasses(p), p.material);
}

}  // namespace softpath::core
