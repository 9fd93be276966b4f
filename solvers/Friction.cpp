#include "solvers/Friction.h"

namespace softpath::solvers {

FrictionProfile frictionProfile(const FrictionParams& p, double y) {
  const double eps = p.slip_speed, ms = p.static_coefficient, mk = p.kinetic_coefficient;
  if (y < eps) {  // sticking: IPC's mollifier f1 at the static coefficient
    const double a = y / eps;
    return {ms * a * (2.0 - a), ms * 2.0 * (1.0 - a) / eps, ms * y * a * (1.0 - a / 3.0),
            ms * (2.0 - a) / eps};
  }
  const double at_eps = ms * 2.0 * eps / 3.0;  // the potential at y = eps
  if (y < 2.0 * eps) {  // slipping: mu falls from mu_s to mu_k by a smoothstep
    const double t = (y - eps) / eps;
    const double mu = ms - (ms - mk) * t * t * (3.0 - 2.0 * t);
    const double slope = -(ms - mk) * 6.0 * t * (1.0 - t) / eps;
    const double potential = at_eps + ms * (y - eps) - (ms - mk) * eps * t * t * t * (1.0 - t / 2);
    return {mu, slope, potential, mu / y};
  }
  const double at_2eps = at_eps + 0.5 * (ms + mk) * eps;
  return {mk, 0.0, at_2eps + mk * (y - 2.0 * eps), mk / y};
}

namespace {
Eigen::Vector3d slip(const FrictionContact& c, const Eigen::Vector3d& v) {
  return v - c.normal.dot(v) * c.normal;
}
Eigen::Matrix3d tangentProjector(const FrictionContact& c) {
  return Eigen::Matrix3d::Identity() - c.normal * c.normal.transpose();
}
}  // namespace

double frictionPotential(const FrictionParams& p, const FrictionContact& c,
                         const Eigen::Vector3d& v) {
  return c.normal_force * frictionProfile(p, slip(c, v).norm()).potential;
}

Eigen::Vector3d frictionGradient(const FrictionParams& p, const FrictionContact& c,
                                 const Eigen::Vector3d& v) {
  const Eigen::Vector3d u = slip(c, v);
  return c.normal_force * frictionProfile(p, u.norm()).secant * u;
}

Eigen::Matrix3d frictionHessian(const FrictionParams& p, const FrictionContact& c,
                                const Eigen::Vector3d& v) {
  const Eigen::Vector3d u = slip(c, v);
  const double y = u.norm();
  const FrictionProfile f = frictionProfile(p, y);
  const Eigen::Matrix3d T = tangentProjector(c);
  // At y = 0 the slope and the secant agree (2 mu_s / eps): the Hessian is isotropic in the plane.
  if (y <= 1e-12 * p.slip_speed) return c.normal_force * f.secant * T;
  const Eigen::Vector3d d = u / y;
  return c.normal_force * (f.slope * d * d.transpose() + f.secant * (T - d * d.transpose()));
}

Eigen::Matrix3d frictionSecant(const FrictionParams& p, const FrictionContact& c,
                               const Eigen::Vector3d& v) {
  return c.normal_force * frictionProfile(p, slip(c, v).norm()).secant * tangentProjector(c);
}

}  // namespace softpath::solvers
