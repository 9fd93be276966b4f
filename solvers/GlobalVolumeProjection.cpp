#include "solvers/GlobalVolumeProjection.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "core/Error.h"
#include "core/Volume.h"
#include "solvers/ConfigFields.h"
#include "solvers/VolumeMethod.h"

namespace softpath::solvers {

// ------------------------------------------------------------------------------------- problem
ProjectionProblem::ProjectionProblem(const core::SpringNetwork& net, const Eigen::VectorXd& mass3,
                                     double h, const Eigen::VectorXd& X_tilde,
                                     const std::vector<NodeContact>& contacts, double eps)
    : net_(net),
      X_tilde_(X_tilde),
      contacts_(contacts),
      V0_(net.restVolume()),
      R_(net.characteristicRadius()),
      eps_(eps) {
  const double scale = net.totalMass() * R_ * R_;
  kinetic_weight_ = mass3 / scale;
  energy_scale_ = h * h / scale;
  volume_gradient_.resize(X_tilde.size());
}

double ProjectionProblem::objective(const Eigen::Ref<const Eigen::VectorXd>& X,
                                    Eigen::Ref<Eigen::VectorXd> gradient) const {
  const bool want_gradient = gradient.size() > 0;
  if (want_gradient) gradient = kinetic_weight_.cwiseProduct(X - X_tilde_);
  double E = 0;
  // Energy and gradient of every spring in one pass (SpringNetwork's elasticEnergy and
  // addElasticGradient each take the square root once more): the optimisers evaluate both
  // together, and this is most of an evaluation's cost.
  for (const core::Spring& s : net_.springs()) {
    const Eigen::Vector3d d = X.segment<3>(3 * s.j) - X.segment<3>(3 * s.i);
    const double l = d.norm(), stretch = l - s.rest_length;
    E += 0.5 * s.stiffness * stretch * stretch;
    if (want_gradient && l > 0) {
      const Eigen::Vector3d g = (energy_scale_ * s.stiffness * stretch / l) * d;  // dE/dx_j, scaled
      gradient.segment<3>(3 * s.j) += g;
      gradient.segment<3>(3 * s.i) -= g;
    }
  }
  const double kinetic = 0.5 * (X - X_tilde_).dot(kinetic_weight_.cwiseProduct(X - X_tilde_));
  return energy_scale_ * E + kinetic;
}

void ProjectionProblem::volumeConstraints(const Eigen::Ref<const Eigen::VectorXd>& X,
                                          Eigen::Ref<Eigen::VectorXd> values,
                                          Eigen::Ref<Jacobian> jacobian) const {
  const bool want_jacobian = jacobian.size() > 0;
  const double V = want_jacobian ? core::prismVolumeAndGradient(X, net_.faces(), volume_gradient_)
                                 : core::prismVolume(X, net_.faces());
  values[0] = V / V0_ - (1 + eps_);
  values[1] = (1 - eps_) - V / V0_;
  if (want_jacobian) {
    jacobian.row(0) = volume_gradient_.transpose() / V0_;
    jacobian.row(1) = -jacobian.row(0);
  }
}

void ProjectionProblem::contactConstraints(const Eigen::Ref<const Eigen::VectorXd>& X,
                                           Eigen::Ref<Eigen::VectorXd> values,
                                           Eigen::Ref<Jacobian> jacobian) const {
  const bool want_jacobian = jacobian.size() > 0;
  if (want_jacobian) jacobian.setZero();
  for (int c = 0; c < numContacts(); ++c) {
    const NodeContact& k = contacts_[c];
    values[c] = -k.normal.dot(X.segment<3>(3 * k.node) - k.point) / R_;
    if (want_jacobian) jacobian.row(c).segment<3>(3 * k.node) = -k.normal.transpose() / R_;
  }
}

double ProjectionProblem::relativeVolumeError(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  return std::abs(core::prismVolume(X, net_.faces()) - V0_) / V0_;
}

double ProjectionProblem::contactViolation(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  double worst = 0;
  for (const NodeContact& k : contacts_)
    worst = std::max(worst, k.normal.dot(k.point - X.segment<3>(3 * k.node)));
  return worst;
}

// -------------------------------------------------------------------------------------- method
namespace {

// The band handed to NLopt is this fraction of volume.tolerance, so that a solution within
// NLopt's constraint tolerance (kVolumeSlack eps) still lies strictly inside the user's band.
constexpr double kBandFraction = 0.99;
constexpr double kVolumeSlack = 0.005;
// Contact rows (units of R): NLopt's tolerance, and the largest violation accepted afterwards
// (also the early-exit test: the resolver leaves contact nodes on their planes to round-off).
constexpr double kContactSlack = 1e-7, kContactAccept = 1e-6;
// Every coordinate stays within this fraction of R of the prediction (NLopt bounds): the
// projection is a correction of the step, the contact planes (linearised at the resolver's
// closest points) stay valid, and CCSA's initial trust region gets a length scale. Moving the
// whole surface by 0.05 R along its normal changes the volume by about 15%, far more than any
// step needs.
constexpr double kTrustRadius = 0.05;

struct Algorithm {
  const char* name;
  nlopt::algorithm id;
};
constexpr Algorithm kAlgorithms[] = {
    {"slsqp", nlopt::LD_SLSQP}, {"auglag_lbfgs", nlopt::AUGLAG}, {"ccsaq", nlopt::LD_CCSAQ}};

// NLopt callbacks: the data pointer is the ProjectionProblem; a null gradient pointer means
// NLopt does not want it (an empty map).
double objectiveCallback(unsigned n, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const ProjectionProblem*>(data);
  Eigen::Map<Eigen::VectorXd> g(grad, grad ? n : 0);
  return p.objective(Eigen::Map<const Eigen::VectorXd>(x, n), g);
}

// NLopt's vector-constraint callback for one of the problem's constraint sets.
template <void (ProjectionProblem::*constraints)(const Eigen::Ref<const Eigen::VectorXd>&,
                                                 Eigen::Ref<Eigen::VectorXd>,
                                                 Eigen::Ref<ProjectionProblem::Jacobian>) const>
void constraintCallback(unsigned m, double* result, unsigned n, const double* x, double* grad,
                        void* data) {
  const auto& p = *static_cast<const ProjectionProblem*>(data);
  Eigen::Map<ProjectionProblem::Jacobian> J(grad, grad ? m : 0, grad ? n : 0);
  (p.*constraints)(Eigen::Map<const Eigen::VectorXd>(x, n), Eigen::Map<Eigen::VectorXd>(result, m),
                   J);
}

std::string format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

class GlobalNlopt final : public VolumeMethod {
 public:
  GlobalNlopt(const Algorithm& algorithm, const core::VolumeConfig& c)
      : algorithm_(algorithm.id),
        algorithm_name_(algorithm.name),
        eps_(c.tolerance),
        xtol_rel_(c.xtol_rel),
        max_evaluations_(c.max_iterations) {}

  std::string name() const override { return "global_nlopt"; }

  VolumeStepResult apply(const RobotDynamics& dynamics, const std::vector<NodeContact>& contacts,
                         double h, const Eigen::VectorXd&, Eigen::VectorXd& X,
                         Eigen::VectorXd& V) override {
    const core::SpringNetwork& net = dynamics.network();
    const double R = net.characteristicRadius();
    ProjectionProblem problem(net, dynamics.massDiagonal(), h, X, contacts, kBandFraction * eps_);
    // Most steps (free flight, light contact) already satisfy everything: no solve.
    if (problem.relativeVolumeError(X) <= eps_ && problem.contactViolation(X) <= kContactAccept * R)
      return {};

    const unsigned n = static_cast<unsigned>(X.size());
    nlopt::opt opt(algorithm_, n);
    if (algorithm_ == nlopt::AUGLAG) {
      // The penalised subproblems are bound-constrained and smooth: L-BFGS with the same
      // tolerances; AUGLAG hands it the evaluations left of the overall cap.
      nlopt::opt local(nlopt::LD_LBFGS, n);
      local.set_xtol_rel(xtol_rel_);
      local.set_xtol_abs(xtol_rel_ * R);
      opt.set_local_optimizer(local);
    }
    opt.set_min_objective(objectiveCallback, &problem);
    opt.add_inequality_mconstraint(constraintCallback<&ProjectionProblem::volumeConstraints>,
                                   &problem, std::vector<double>(2, kVolumeSlack * eps_));
    if (!contacts.empty())
      opt.add_inequality_mconstraint(constraintCallback<&ProjectionProblem::contactConstraints>,
                                     &problem, std::vector<double>(contacts.size(), kContactSlack));
    std::vector<double> x(X.data(), X.data() + n), lower(n), upper(n);
    for (unsigned i = 0; i < n; ++i)
      lower[i] = X[i] - kTrustRadius * R, upper[i] = X[i] + kTrustRadius * R;
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    // xtol_rel on world coordinates alone would never be met by a coordinate near zero; the
    // same fraction of R is the absolute floor.
    opt.set_xtol_rel(xtol_rel_);
    opt.set_xtol_abs(xtol_rel_ * R);
    opt.set_maxeval(max_evaluations_);

    VolumeStepResult out;
    std::string failure;
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
      // NLopt: the point is usually still useful; it is accepted below if it is feasible.
    } catch (const std::exception& e) {
      failure = "NLopt " + algorithm_name_ + " failed: " + e.what();
    }
    out.iterations = opt.get_numevals();
    const Eigen::Map<const Eigen::VectorXd> Xn(x.data(), n);
    if (failure.empty()) {
      const double error = problem.relativeVolumeError(Xn),
                   violation = problem.contactViolation(Xn);
      if (error > eps_)
        failure = format("volume error %.4g above the tolerance %.4g", error, eps_);
      else if (violation > kContactAccept * R)
        failure =
            format("contact violated by %.3g (accepted: %.3g)", violation, kContactAccept * R);
      if (!failure.empty())
        failure += " after " + std::to_string(out.iterations) + " evaluations of NLopt " +
                   algorithm_name_ + " (result code " +
                   std::to_string(static_cast<int>(opt.last_optimize_result())) + ")";
    }
    if (!failure.empty()) {
      out.ok = false;
      out.message = failure;
      return out;  // X and V as predicted; the path query undoes the step
    }
    V += (Xn - X) / h;
    X = Xn;
    return out;
  }

 private:
  nlopt::algorithm algorithm_;
  std::string algorithm_name_;
  double eps_, xtol_rel_;
  int max_evaluations_;
};

}  // namespace

std::vector<std::string> globalNloptAlgorithms() {
  std::vector<std::string> names;
  for (const auto& a : kAlgorithms) names.push_back(a.name);
  return names;
}

std::unique_ptr<VolumeMethod> makeGlobalNlopt(const core::VolumeConfig& config) {
  core::checkFields(config, volumeFields());  // the bounds the config loader applies
  for (const auto& a : kAlgorithms)
    if (config.algorithm == a.name) return std::make_unique<GlobalNlopt>(a, config);
  std::string known;
  for (const auto& a : kAlgorithms) known += (known.empty() ? "" : ", ") + std::string(a.name);
  throw core::InputError("volume.algorithm: unknown algorithm '" + config.algorithm +
                         "' (known: " + known + ")");
}

}  // namespace softpath::solvers
