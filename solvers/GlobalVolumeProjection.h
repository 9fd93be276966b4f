#pragma once
// The problem behind volume.method: global_nlopt (docs/design.md#volume-preservation-two-ways):
// after the dynamic step and contact resolution, the predicted positions X~ are projected onto
// the hard constraints by
//   min_X  E(X) + 1/2 (X - X~)^T (M / h^2) (X - X~)
//   s.t.   |V(X) - V0| <= eps V0,   n_c . (x_c - p_c) >= 0 for every contact c,
// E the springs' elastic energy (the paper's "min E(X) subject to |dV| <= eps"), the kinetic term
// keeping X close to the dynamics' prediction. The gas potential is left out: inside the band
// the constraint, not the gas, is the volume mechanism, and U(V) would only pull V toward V0 a
// second time.
// GlobalVolumeProjection.cpp solves it with NLopt (whose headers stay in that file); this
// header exposes the scaled objective and constraints so that tests can check their gradients.
#include <Eigen/Core>
#include <vector>

#include "core/SpringNetwork.h"
#include "solvers/ContactResolver.h"

namespace softpath::solvers {

// All quantities are made dimensionless so that the optimiser's tolerances mean the same for
// any robot size and mass: the objective is divided by m_total R^2 / h^2 (the kinetic term
// becomes the mass-weighted mean squared displacement in units of R^2), the volume rows are in
// units of V0 and the contact rows in units of R. Feasible means every constraint value <= 0.
class ProjectionProblem {
 public:
  // mass3: the 3N diagonal of M; X_tilde: the prediction; eps: the band actually imposed.
  ProjectionProblem(const core::SpringNetwork& net, const Eigen::VectorXd& mass3, double h,
                    const Eigen::VectorXd& X_tilde, const std::vector<NodeContact>& contacts,
                    double eps);

  int numVariables() const { return static_cast<int>(X_tilde_.size()); }
  int numContacts() const { return static_cast<int>(contacts_.size()); }
  const Eigen::VectorXd& prediction() const { return X_tilde_; }

  // The constraint Jacobians use NLopt's layout: one row per constraint, row-major.
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // The objective at X (3N); `gradient` (3N) receives its gradient unless it is empty.
  double objective(const Eigen::Ref<const Eigen::VectorXd>& X,
                   Eigen::Ref<Eigen::VectorXd> gradient) const;
  // Two rows: V/V0 - (1 + eps) and (1 - eps) - V/V0; `jacobian` (2 x 3N) unless it is empty.
  void volumeConstraints(const Eigen::Ref<const Eigen::VectorXd>& X,
                         Eigen::Ref<Eigen::VectorXd> values, Eigen::Ref<Jacobian> jacobian) const;
  // One row per contact: -n . (x_i - p) / R; `jacobian` (numContacts() x 3N) unless it is empty.
  void contactConstraints(const Eigen::Ref<const Eigen::VectorXd>& X,
                          Eigen::Ref<Eigen::VectorXd> values, Eigen::Ref<Jacobian> jacobian) const;

  // Measurements in physical units, for the acceptance test after the solve.
  double relativeVolumeError(const Eigen::Ref<const Eigen::VectorXd>& X) const;  // |V - V0| / V0
  double contactViolation(const Eigen::Ref<const Eigen::VectorXd>& X) const;  // max n.(p - x), >= 0

 private:
  const core::SpringNetwork& net_;
  Eigen::VectorXd X_tilde_;
  Eigen::VectorXd kinetic_weight_;  // m_i / (m_total R^2), per coordinate
  std::vector<NodeContact> contacts_;
  double energy_scale_;  // h^2 / (m_total R^2)
  double V0_, R_, eps_;
  mutable Eigen::VectorXd volume_gradient_;
};

}  // namespace softpath::solvers
