#pragma once
// Coulomb friction at node contacts, smoothed and lagged as in IPC (Li et al. 2020), written on
// velocities for the implicit Euler step. Per contact node, with the lagged unit normal n, the
// tangent projector T = I - n n^T, the lagged normal force lambda and the slip u = T v, y = |u|:
//   friction force  f(v) = -lambda mu(y) f1(y) u / y,
//   f1(y) = 2 y / eps - y^2 / eps^2 for y < eps, 1 beyond (IPC's C1 stick-slip mollifier),
//   mu(y) = mu_s up to eps, a smoothstep down to mu_k at 2 eps, mu_k beyond,
// eps = contact.friction.slip_speed. f = -grad D of the dissipation potential
// D(v) = lambda integral_0^y mu(s) f1(s) ds, so the force is conservative in v and its Hessian
// is analytic. Below eps the node sticks: the force is a stiff viscous drag 2 lambda mu_s / eps
// that holds it against any tangential load up to mu_s lambda, at a creep speed below eps.
// The implicit step linearises f by its secant, f(v') ~= -S(v) v' with S = lambda mu(y) f1(y) / y T
// (see docs/friction.md for why not the Hessian).
#include <Eigen/Core>

namespace softpath::solvers {

struct FrictionParams {
  double static_coefficient = 0;   // mu_s
  double kinetic_coefficient = 0;  // mu_k <= mu_s
  double slip_speed = 0;           // eps [L/T]: below it a contact sticks
  bool active() const { return static_coefficient > 0 || kinetic_coefficient > 0; }
};

// A node pressed on an obstacle in the last step: the lagged normal and normal force.
struct FrictionContact {
  int node = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, out of the obstacle
  double normal_force = 0;                            // lambda >= 0
  // The obstacle's velocity at the contact: friction acts on the slip relative to it.
  Eigen::Vector3d surface_velocity = Eigen::Vector3d::Zero();
};

// The scalar profile in the slip speed y >= 0, for normal force 1: mu(y) f1(y), its derivative
// and its integral from 0 (the potential), and mu(y) f1(y) / y (finite at y = 0).
struct FrictionProfile {
  double force, slope, potential, secant;
};
FrictionProfile frictionProfile(const FrictionParams& p, double y);

// One contact's dissipation potential D, its gradient (= -force) and its exact Hessian in the
// node's velocity v, and the secant matrix S with S v = gradient.
double frictionPotential(const FrictionParams& p, const FrictionContact& c,
                         const Eigen::Vector3d& v);
Eigen::Vector3d frictionGradient(const FrictionParams& p, const FrictionContact& c,
                                 const Eigen::Vector3d& v);
Eigen::Matrix3d frictionHessian(const FrictionParams& p, const FrictionContact& c,
                                const Eigen::Vector3d& v);
Eigen::Matrix3d frictionSecant(const FrictionParams& p, const FrictionContact& c,
                               const Eigen::Vector3d& v);

}  // namespace softpath::solvers
