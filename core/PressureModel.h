#pragma once
// Ideal gas inside the robot (paper V.B): P V = nRT. The pressure is taken as gauge pressure
// against the rest state, P = nRT/V - nRT/V0, so that the rest shape is an equilibrium (with
// the absolute nRT/V alone the ball inflates until the springs balance it). Each face carries
// the force P A n along its outward normal, split equally over its three vertices; summed per
// vertex this is exactly P dV/dX, so the pressure is conservative with potential
//   U(V) = nRT (V/V0 - 1 - ln(V/V0)) >= 0,  dU/dV = -P.
#include <Eigen/Core>

#include "core/Volume.h"

namespace softpath::core {

class PressureModel {
 public:
  PressureModel(double nRT, double rest_volume);

  // nRT that gives the gas a bulk modulus of bulk_ratio * k / R (k the per-edge stiffness,
  // R the characteristic radius): stiffness of the gas and of the springs scale together.
  static double autoNRT(double bulk_ratio, double edge_stiffness, double radius,
                        double rest_volume);

  double nRT() const { return nRT_; }
  double restVolume() const { return V0_; }
  double gaugePressure(double V) const { return nRT_ / V - nRT_ / V0_; }
  // |P| relative to the rest (absolute) pressure nRT/V0: the paper's "pressure fluctuation".
  double relativePressureChange(double V) const {
    return std::abs(gaugePressure(V)) / (nRT_ / V0_);
  }
  double potential(double V) const;
  // -d P / dV: the coefficient of the rank-one stiffness (nRT/V^2) g g^T, g = dV/dX.
  double volumeStiffness(double V) const { return nRT_ / (V * V); }

  // Adds the face forces P A n / 3 of every face to `forces` (3N); returns V. `gradient` (3N)
  // receives dV/dX for the caller's implicit terms.
  double addForces(const Eigen::Ref<const Eigen::VectorXd>& X, const Faces& F,
                   Eigen::Ref<Eigen::VectorXd> forces, Eigen::Ref<Eigen::VectorXd> gradient) const;

 private:
  double nRT_, V0_;
};

}  // namespace softpath::core
