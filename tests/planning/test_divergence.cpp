// Divergence detection of the path query: a state with a NaN, a node far outside the workspace
// or an energy growing without bound ends the run as "diverged" within the step it appears in,
// with the last good state kept. Faults are injected into a real integrator's step.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "geometry/ObstacleSet.h"
#include "planning/PathQuery.h"
#include "planning/Roadmap.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "support/TestRobots.h"

namespace softpath {
namespace {

// Implicit Euler, then `fault(step, X, V)` on its result.
class FaultyIntegrator final : public solvers::Integrator {
 public:
  explicit FaultyIntegrator(std::function<void(int, Eigen::VectorXd&, Eigen::VectorXd&)> fault)
      : inner_(solvers::Integrator::create("implicit_euler")), fault_(std::move(fault)) {}
  std::string name() const override { return "faulty"; }
  solvers::IntegratorCaps caps() const override { return inner_->caps(); }

 protected:
  solvers::StepStats doStep(const solvers::RobotDynamics& dyn,
                            const Eigen::Ref<const Eigen::VectorXd>& external, double h,
                            Eigen::VectorXd& X, Eigen::VectorXd& V) override {
    const solvers::StepStats s = inner_->step(dyn, external, h, X, V);
    fault_(++steps_, X, V);
    return s;
  }

 private:
  std::unique_ptr<solvers::Integrator> inner_;
  std::function<void(int, Eigen::VectorXd&, Eigen::VectorXd&)> fault_;
  int steps_ = 0;
};

// A ball in free space following a straight link from the origin to (3, 0, 0).
planning::PathQueryOutcome runWith(
    std::function<void(int, Eigen::VectorXd&, Eigen::VectorXd&)> fault) {
  test_support::PressureBall ball(200.0, 2.0);
  geometry::ObstacleSet obstacles;
  obstacles.finalize(ball.net.longestRestEdge(), 2 * ball.net.longestRestEdge());
  solvers::ContactResolver contact(obstacles, ball.net, 0.01);
  planning::Roadmap roadmap;
  const int a = roadmap.addMilestone(Eigen::Vector3d::Zero()),
            b = roadmap.addMilestone(Eigen::Vector3d(3, 0, 0));
  roadmap.addLink(a, b, 3.0);
  planning::PathQueryParams p;
  p.dt = 0.0025;
  p.max_steps = 400;
  p.lookahead = 1.0;
  p.limits.max_strain = 0.5;
  p.limits.max_pressure_change = 0.25;
  p.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-4, -4, -4), Eigen::Vector3d(6, 4, 4));
  FaultyIntegrator integrator(std::move(fault));
  planning::PathQuery query(roadmap, {a, b, true}, ball.dyn, integrator, contact, p);
  const Eigen::VectorXd X0 = ball.net.restPositions();
  return query.run(X0, Eigen::VectorXd::Zero(X0.size()));
}

void expectStoppedAtStep(const planning::PathQueryOutcome& r, int bad_step,
                         const std::string& reason) {
  EXPECT_EQ(planning::toString(r.stopped), "diverged");
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.steps, bad_step - 1) << "the last good step";
  EXPECT_NE(r.stop_reason.find("step " + std::to_string(bad_step) + ":"), std::string::npos)
      << r.stop_reason;
  EXPECT_NE(r.stop_reason.find(reason), std::string::npos) << r.stop_reason;
  EXPECT_TRUE(r.X.allFinite());
  EXPECT_TRUE(r.V.allFinite());
  EXPECT_LT(r.X.cwiseAbs().maxCoeff(), 10.0) << "the state of the last good step, not the bad one";
}

TEST(Divergence, CleanRunReachesTheGoal) {
  const planning::PathQueryOutcome r = runWith([](int, Eigen::VectorXd&, Eigen::VectorXd&) {});
  EXPECT_EQ(planning::toString(r.stopped), "goal");
  EXPECT_TRUE(r.stop_reason.empty());
}

TEST(Divergence, NanInThePositionsStopsTheRunAtThatStep) {
  const auto r = runWith([](int step, Eigen::VectorXd& X, Eigen::VectorXd&) {
    if (step == 7) X[5] = std::numeric_limits<double>::quiet_NaN();
  });
  expectStoppedAtStep(r, 7, "non-finite");
}

TEST(Divergence, InfiniteVelocityStopsTheRunAtThatStep) {
  const auto r = runWith([](int step, Eigen::VectorXd&, Eigen::VectorXd& V) {
    if (step == 12) V[0] = std::numeric_limits<double>::infinity();
  });
  expectStoppedAtStep(r, 12, "non-finite");
}

TEST(Divergence, NodeFarOutsideTheWorkspaceStopsTheRun) {
  // The workspace's diagonal is about 12.8: a node 100 beyond it is garbage.
  const auto r = runWith([](int step, Eigen::VectorXd& X, Eigen::VectorXd&) {
    if (step == 9) X[3 * 4 + 1] += 100.0;
  });
  expectStoppedAtStep(r, 9, "node 4 is");
}

TEST(Divergence, EnergyGrowingWithoutBoundStopsTheRun) {
  // Velocities ten times larger every step from step 5 on: some metres per second become
  // thousands within three steps and the energy passes the bound (1/2 M (diagonal / dt)^2, about
  // 1.3e7 J here) while the positions are still inside the workspace.
  const auto r = runWith([](int step, Eigen::VectorXd&, Eigen::VectorXd& V) {
    if (step >= 5) V *= 10.0;
  });
  EXPECT_EQ(planning::toString(r.stopped), "diverged");
  EXPECT_NE(r.stop_reason.find("energy"), std::string::npos) << r.stop_reason;
  EXPECT_GE(r.steps, 5);
  EXPECT_LE(r.steps, 9);
  EXPECT_TRUE(r.X.allFinite());
}

}  // namespace
}  // namespace softpath
