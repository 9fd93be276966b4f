// The step pipeline on its own: a free ball under a uniform acceleration takes an ok step and
// keeps its shape; a ball driven into a wall hard enough breaks a limit, with the
// stepped state handed back for the caller to judge; a failing volume method and a NaN each end
// the step with their own outcome, the latter with the state as it was before the step.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "planning/StepPipeline.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "solvers/VolumeMethod.h"
#include "support/TestRobots.h"

namespace softpath {
namespace {

planning::StepPipelineParams params() {
  planning::StepPipelineParams p;
  p.dt = 0.0025;
  p.limits.max_strain = 0.5;
  p.limits.max_pressure_change = 0.25;
  p.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5));
  return p;
}

class FailingVolume final : public solvers::VolumeMethod {
 public:
  std::string name() const override { return "failing"; }
  solvers::VolumeStepResult apply(const solvers::RobotDynamics&,
                                  const std::vector<solvers::NodeContact>&, double,
                                  const Eigen::VectorXd&, Eigen::VectorXd&,
                                  Eigen::VectorXd&) override {
    return {false, 3, "cannot meet the band"};
  }
};

TEST(StepPipeline, AFreeBallTakesOkStepsWithoutDeforming) {
  test_support::PressureBall ball(200.0, 2.0);
  geometry::ObstacleSet none;
  none.finalize(ball.net.longestRestEdge(), 2 * ball.net.longestRestEdge());
  solvers::ContactResolver contact(none, ball.net, 0.01);
  auto integrator = solvers::Integrator::create("implicit_euler");
  planning::StepPipeline pipeline(ball.dyn, *integrator, contact, nullptr, params());
  Eigen::VectorXd X = ball.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  for (int step = 1; step <= 40; ++step) {
    const planning::StepResult r = pipeline.step(Eigen::Vector3d(10, 0, 0), step, X, V);
    ASSERT_EQ(r.status, planning::StepStatus::Ok) << r.detail;
    EXPECT_LT(r.limits.max_strain, 1e-6);
  }
  // Uniformly accelerated (damped by C = 2 M): the centroid has moved along +x only.
  const Eigen::Vector3d c = ball.net.centroid(X);
  EXPECT_GT(c.x(), 0.02);
  EXPECT_NEAR(c.y(), 0, 1e-9);
  EXPECT_GT(pipeline.counters().factorizations + pipeline.counters().solver_iterations, 0);
}

TEST(StepPipeline, ABallDrivenHardIntoAWallBreaksALimit) {
  test_support::PressureBall ball(200.0, 2.0);
  geometry::ObstacleSet wall;
  wall.add(geometry::box(Eigen::Vector3d(1.05, -3, -3), Eigen::Vector3d(1.5, 3, 3)));
  wall.finalize(ball.net.longestRestEdge(), 2 * ball.net.longestRestEdge());
  solvers::ContactResolver contact(wall, ball.net, 0.01);
  auto integrator = solvers::Integrator::create("implicit_euler");
  planning::StepPipeline pipeline(ball.dyn, *integrator, contact, nullptr, params());
  Eigen::VectorXd X = ball.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  planning::StepResult r;
  int step = 0;
  while (++step < 2000) {
    r = pipeline.step(Eigen::Vector3d(3000, 0, 0), step, X, V);
    if (r.status != planning::StepStatus::Ok) break;
  }
  ASSERT_EQ(r.status, planning::StepStatus::LimitBroken) << r.detail;
  EXPECT_TRUE(r.limits.max_strain > 0.5 || r.limits.pressure_change > 0.25 ||
              r.limits.violation == core::LimitViolation::Inverted)
      << r.limits.max_strain << " " << r.limits.pressure_change;
  EXPECT_EQ(r.detail, core::toString(r.limits.violation));
  EXPECT_GT(r.contact.nodes_in_contact, 0);
  // The stepped state is handed back as it is: the strain the check saw.
  EXPECT_NEAR(core::checkLimits(ball.net, ball.gas, X, params().limits).max_strain,
              r.limits.max_strain, 1e-12);
}

TEST(StepPipeline, AFailedVolumeMethodAndANanEachHaveTheirOutcome) {
  test_support::PressureBall ball(200.0, 2.0);
  geometry::ObstacleSet none;
  none.finalize(ball.net.longestRestEdge(), 2 * ball.net.longestRestEdge());
  solvers::ContactResolver contact(none, ball.net, 0.01);
  auto integrator = solvers::Integrator::create("implicit_euler");
  FailingVolume volume;
  planning::StepPipeline with_volume(ball.dyn, *integrator, contact, &volume, params());
  Eigen::VectorXd X = ball.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  const planning::StepResult r = with_volume.step(Eigen::Vector3d(1, 0, 0), 1, X, V);
  EXPECT_EQ(r.status, planning::StepStatus::VolumeFailed);
  EXPECT_EQ(r.detail, "volume: cannot meet the band");
  EXPECT_EQ(with_volume.counters().volume_iterations, 3);

  planning::StepPipeline plain(ball.dyn, *integrator, contact, nullptr, params());
  const Eigen::VectorXd X_before = X, V_before = V;
  const planning::StepResult bad =
      plain.step(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), 2, X, V);
  EXPECT_EQ(bad.status, planning::StepStatus::Diverged);
  EXPECT_EQ(bad.detail.rfind("step 2: ", 0), 0u) << bad.detail;
  EXPECT_EQ(X, X_before) << "the state before the step";
  EXPECT_EQ(V, V_before);
}

}  // namespace
}  // namespace softpath
