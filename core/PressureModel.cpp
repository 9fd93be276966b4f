#include "core/PressureModel.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace softpath::core {

PressureModel::PressureModel(double nRT, double rest_volume) : nRT_(nRT), V0_(rest_volume) {
  if (!(nRT >= 0) || !(rest_volume > 0))
    throw std::invalid_argument("PressureModel: nRT >= 0 and V0 > 0 required");
}

double PressureModel::autoNRT(double bulk_ratio, double edge_stiffness, double radius,
                              double rest_volume) {
  return bulk_ratio * edge_stiffness / radius * rest_volume;
}

double PressureModel::potential(double V) const {
  const double r = V / V0_;
  return nRT_ * (r - 1.0 - std::log(r));
}

double PressureModel::addForces(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F,
                                Eigen::Ref<Eigen::VectorXd> forces,
                                Eigen::Ref<Eigen::VectorXd> g) const {
  // Per face, A n = (b - a) x (c - a) / 2; a third of P A n goes to each vertex. The same loop
  // sums the face's prism (core/Volume.h): A_base h = (A n)_z (a_z + b_z + c_z) / 3.
  g.setZero();
  double V = 0;
  for (int f = 0; f < F.rows(); ++f) {
    const int ia = 3 * F(f, 0), ib = 3 * F(f, 1), ic = 3 * F(f, 2);
    const Eigen::Vector3d a = X.segment<3>(ia), b = X.segment<3>(ib), c = X.segment<3>(ic);
    const Eigen::Vector3d An3 = (b - a).cross(c - a) / 6.0;
    g.segment<3>(ia) += An3;
    g.segment<3>(ib) += An3;
    g.segment<3>(ic) += An3;
    V += An3.z() * (a.z() + b.z() + c.z());
  }
  if (!(V > 0)) return V;  // inverted robot: the caller reports the failed constraint
  forces += gaugePressure(V) * g;
  return V;
}

}  // namespace softpath::core
