#pragma once
// Robots shared by the solver tests and benchmarks: a pressure ball (icosphere of radius 1, total
// mass 1, edge springs of stiffness k) with its gas and dynamics, and a deformation to start from.
#include <cmath>
#include <limits>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "geometry/Primitives.h"
#include "solvers/RobotDynamics.h"

namespace softpath::test_support {

struct GasSpec {
  double bulk_ratio = 4.0;                                // nRT = bulk_ratio * k / R * V0 ...
  double nRT = std::numeric_limits<double>::quiet_NaN();  // ... unless given here
  double rest_volume = 0;                                 // 0: the network's rest volume
};

struct PressureBall {
  core::SpringNetwork net;
  core::PressureModel gas;
  solvers::RobotDynamics dyn;
  PressureBall(double k, double damping, int subdivisions = 1, GasSpec g = {})
      : net(geometry::icosphere(1.0, subdivisions), {1.0, k, 0.0}),
        gas(std::isnan(g.nRT) ? core::PressureModel::autoNRT(
                                    g.bulk_ratio, k, net.characteristicRadius(), net.restVolume())
                              : g.nRT,
            g.rest_volume > 0 ? g.rest_volume : net.restVolume()),
        dyn(net, gas, damping) {}
  PressureBall(const PressureBall&) = delete;  // dyn refers to net and gas
  PressureBall& operator=(const PressureBall&) = delete;
};

// Two point masses m joined by one spring of stiffness k and rest length L0 along x, no gas
// (nRT = 0), no damping unless asked: the separation oscillates harmonically about L0 with
// omega = sqrt(2 k / m) (reduced mass m / 2).
struct TwoNodeSpring {
  core::SpringNetwork net;
  core::PressureModel gas;
  solvers::RobotDynamics dyn;
  double m, k, L0;
  TwoNodeSpring(double mass, double stiffness, double rest_length, double damping = 0.0)
      : net((Eigen::VectorXd(6) << 0, 0, 0, rest_length, 0, 0).finished(),
            Eigen::Vector2d(mass, mass), {{0, 1}}, stiffness),
        gas(0.0, 1.0),
        dyn(net, gas, damping),
        m(mass),
        k(stiffness),
        L0(rest_length) {}
  TwoNodeSpring(const TwoNodeSpring&) = delete;
  TwoNodeSpring& operator=(const TwoNodeSpring&) = delete;
  double omega() const { return std::sqrt(2.0 * k / m); }
  // Released at rest with separation L0 + a: the exact positions at time t.
  Eigen::VectorXd exact(double a, double t) const {
    const double s = L0 + a * std::cos(omega() * t);
    const double c = 0.5 * L0;  // the centre of mass stays put
    return (Eigen::VectorXd(6) << c - 0.5 * s, 0, 0, c + 0.5 * s, 0, 0).finished();
  }
};

// Kinetic plus potential energy of the robot at (X, V).
inline double totalEnergy(const solvers::RobotDynamics& d, const Eigen::VectorXd& X,
                          const Eigen::VectorXd& V) {
  return d.potentialEnergy(X) + 0.5 * V.dot(d.massDiagonal().cwiseProduct(V));
}

// Stretched along x by `stretch` at constant volume, and sheared: a deformation with every kind
// of mode in it.
inline Eigen::VectorXd deformed(const core::SpringNetwork& net, double stretch) {
  Eigen::VectorXd X = net.restPositions();
  for (int i = 0; i < net.numNodes(); ++i) {
    const Eigen::Vector3d p = X.segment<3>(3 * i);
    X.segment<3>(3 * i) =
        Eigen::Vector3d(p.x() * stretch, p.y() / std::sqrt(stretch), p.z() + 0.05 * p.x() * p.y());
  }
  return X;
}

}  // namespace softpath::test_support
