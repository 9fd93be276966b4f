// Sliding against sticking on an incline (contact.friction, solvers/Friction.h), through the step
// pipeline that carries each step's contacts and normal forces into the next implicit step: a
// pressurised block (a cylinder standing on its flat end, so that it slides rather than rolls)
// at rest on a plane tilted below atan(mu_s) stays, its centre moving less than twice the slip
// speed times the second simulated; tilted above it, it slides, and its acceleration down the
// plane over the second half-second is g (sin theta - mu_k cos theta) within 0.02 g.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "planning/StepPipeline.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"

namespace softpath {
namespace {

constexpr double kG = 9.81;
constexpr double kDt = 0.005;
constexpr double kTolerance = 0.01;
constexpr double kSlipSpeed = 0.005;

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }
double radians(double deg) { return deg * std::numbers::pi / 180.0; }

struct InclineRun {
  double displacement = 0;  // of the centroid down the plane after one second
  double acceleration = 0;  // down the plane, mean over the second half-second
  double max_strain = 0;
};

// The block on the plane z = 0, settled under vertical gravity for half a second (so that it
// is at rest in contact, with the contacts' normal forces of a resting block), then gravity
// tilted by theta about y over the next half-second: in the block's frame, the plane tilted by
// theta. Measured over the second after that.
InclineRun slideOnIncline(double theta, double mu_s, double mu_k) {
  // The robots' default drag C = 2 M, which also damps the block's own vibrations; the
  // centroid's drag, -2 M v_c, is added back to the measured acceleration below.
  const double damping = 2.0;
  core::TriangleMesh plane = geometry::box(Eigen::Vector3d(-12, -4, -1), Eigen::Vector3d(12, 4, 0));
  // Standing on its end, just inside the contact band (half the tolerance above the plane).
  core::TriangleMesh block = geometry::cylinder(0.5, 1.0, 12, 4, Eigen::Vector3d::UnitZ());
  block.transform(1.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d(-6, 0, 0.5 + 0.5 * kTolerance));
  core::SpringNetworkParams np;
  np.mass = 1.0;
  np.edge_stiffness = 400;
  const core::SpringNetwork net(block, np);
  const core::PressureModel gas(
      core::PressureModel::autoNRT(4.0, np.edge_stiffness, net.characteristicRadius(),
                                   net.restVolume()),
      net.restVolume());
  solvers::RobotDynamics dynamics(net, gas, damping);
  geometry::ObstacleSet obstacles;
  obstacles.add(plane);
  obstacles.finalize(net.longestRestEdge(), 2 * net.longestRestEdge());
  solvers::ContactResolver contact(obstacles, net, kTolerance);
  auto integrator = solvers::Integrator::create("implicit_euler");
  planning::StepPipelineParams p;
  p.dt = kDt;
  p.limits.max_strain = 0.5;
  p.limits.max_pressure_change = 0.25;
  p.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-15, -15, -15), Eigen::Vector3d(15, 15, 15));
  p.friction = {mu_s, mu_k, kSlipSpeed};
  planning::StepPipeline pipeline(dynamics, *integrator, contact, nullptr, p);

  Eigen::VectorXd X = net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  const Eigen::VectorXd& m = dynamics.massDiagonal();
  const Eigen::Vector3d down_slope = Eigen::Vector3d::UnitX();
  const auto slope_speed = [&] {
    Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
    for (int i = 0; i < net.numNodes(); ++i)
      momentum += m[3 * i] * Eigen::Vector3d(V.segment<3>(3 * i));
    return momentum.dot(down_slope) / net.totalMass();
  };
  InclineRun run;
  const int settle = static_cast<int>(std::lround(1.0 / kDt));
  const int steps = static_cast<int>(std::lround(1.0 / kDt));
  Eigen::Vector3d start = net.centroid(X);
  double v_half = 0;
  Eigen::Vector3d x_half = start;
  for (int s = 1; s <= settle + steps; ++s) {
    // Tilted slowly (a smoothstep over the settling), so that the undamped block is not set
    // swinging: a sudden tilt overshoots the shear load on the contacts twofold.
    const double ramp = std::min(1.0, 2.0 * s / settle);
    const double tilt =
        ramp <= 0.5 ? 0.0 : theta * (3 - 2 * (2 * ramp - 1)) * std::pow(2 * ramp - 1, 2);
    const Eigen::Vector3d gravity = kG * Eigen::Vector3d(std::sin(tilt), 0, -std::cos(tilt));
    const planning::StepResult r = pipeline.step(gravity, s, X, V);
    EXPECT_EQ(r.status, planning::StepStatus::Ok) << "step " << s << ": " << r.detail;
    if (r.status != planning::StepStatus::Ok) return run;
    run.max_strain = std::max(run.max_strain, r.limits.max_strain);
    if (s == settle) start = net.centroid(X);
    if (s == settle + steps / 2) v_half = slope_speed(), x_half = net.centroid(X);
  }
  run.displacement = (net.centroid(X) - start).dot(down_slope);
  // d v_c / dt = g (sin theta - mu_k cos theta) - damping v_c, averaged over the half-second.
  const double half = 0.5 * steps * kDt;
  run.acceleration =
      (slope_speed() - v_half) / half + damping * (net.centroid(X) - x_half).dot(down_slope) / half;
  return run;
}

void expectSticksBelowAndSlidesAbove(double mu_s, double mu_k) {
  const double limit = std::atan(mu_s);
  // Between atan(mu_k) and atan(mu_s) a block with mu_s > mu_k breaks loose here (a slip front:
  // docs/friction.md), so it is held below atan(mu_k) only.
  const double hold = std::atan(mu_k);
  for (const double theta : {hold - radians(6), hold - radians(2)}) {
    const InclineRun run = slideOnIncline(theta, mu_s, mu_k);
    std::printf("mu_s %.2f theta %.1f deg: displacement %.5f\n", mu_s, degrees(theta),
                run.displacement);
    EXPECT_LT(std::abs(run.displacement), 2 * kSlipSpeed * 1.0)
        << "mu_s " << mu_s << " at " << degrees(theta) << " deg (atan mu_s = " << degrees(limit)
        << ") should stick";
    EXPECT_LT(run.max_strain, 0.5);
  }
  for (const double theta : {limit + radians(4), limit + radians(10)}) {
    const InclineRun run = slideOnIncline(theta, mu_s, mu_k);
    const double expected = kG * (std::sin(theta) - mu_k * std::cos(theta));
    std::printf("mu_s %.2f mu_k %.2f theta %.1f deg: acceleration %.4f, expected %.4f\n", mu_s,
                mu_k, degrees(theta), run.acceleration, expected);
    EXPECT_NEAR(run.acceleration, expected, 0.02 * kG)
        << "mu_s " << mu_s << ", mu_k " << mu_k << " at " << degrees(theta) << " deg";
    EXPECT_GT(run.displacement, 0.4 * 0.5 * expected) << "slides";
  }
}

TEST(FrictionIncline, MuPoint3SticksBelowAtanMuAndSlidesAtTheKineticRateAbove) {
  expectSticksBelowAndSlidesAbove(0.3, 0.3);
}

TEST(FrictionIncline, MuPoint6SticksBelowAtanMuAndSlidesAtTheKineticRateAbove) {
  expectSticksBelowAndSlidesAbove(0.6, 0.6);
}

// Static 0.6, kinetic 0.4: held below atan 0.4, sliding at the kinetic rate above atan 0.6.
TEST(FrictionIncline, StaticAboveKineticHoldsBelowAtanMuKineticAndSlidesAtMuKineticAbove) {
  expectSticksBelowAndSlidesAbove(0.6, 0.4);
}

// Frictionless, the same block accelerates at g sin theta: the friction, not the contact, holds it.
TEST(FrictionIncline, WithoutFrictionItSlidesAtGSinTheta) {
  const double theta = radians(10);
  const planning::StepPipelineParams none;
  ASSERT_FALSE(none.friction.active());
  const InclineRun run = slideOnIncline(theta, 0.0, 0.0);
  EXPECT_NEAR(run.acceleration, kG * std::sin(theta), 0.05 * kG * std::sin(theta));
}

}  // namespace
}  // namespace softpath
