// Symplectic (semi-implicit) Euler: V += h M^-1 F(X, V); X += h V. The explicit baseline: cheap
// per step, stable only for h below about 2 / omega_max (omega_max^2 ~ 4 k_max / m_min with
// pressure and several springs per node; experiments::prepareExperiment warns above its estimate).
#include "solvers/Integrator.h"

namespace softpath::solvers {

namespace {

class SymplecticEuler final : public Integrator {
 public:
  std::string name() const override { return "explicit"; }
  IntegratorCaps caps() const override { return {false, false}; }

 protected:
  StepStats doStep(const RobotDynamics& dyn, const Eigen::Ref<const Eigen::VectorXd>& external,
                   double h, Eigen::VectorXd& X, Eigen::VectorXd& V) override {
    dyn.evaluate(X, V, external, eval_);
    V += h * eval_.force.cwiseQuotient(dyn.massDiagonal());
    X += h * V;
    return {};
  }

 private:
  ForceEvaluation eval_;
};

}  // namespace

std::unique_ptr<Integrator> makeSymplecticEuler(const IntegratorOptions&) {
  return std::make_unique<SymplecticEuler>();
}

}  // namespace softpath::solvers
