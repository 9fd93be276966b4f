// The adaptive drive and the replanning policy on their own: the drive eases as the robot nears
// its limits and recovers at a bounded rate, boosts while the robot stalls, halves at each gentle
// retry; the policy retries a link that broke a limit before it prunes it, never a stall.
#include <gtest/gtest.h>

#include <cmath>

#include "planning/AdaptiveDrive.h"
#include "planning/ReplanPolicy.h"

using namespace softpath;

namespace {
core::LimitCheck strained(double strain) {
  core::LimitCheck c;
  c.max_strain = strain;
  return c;
}
core::LimitsConfig limits() {
  core::LimitsConfig l;
  l.max_strain = 0.5;
  l.max_pressure_change = 0.25;
  return l;
}
}  // namespace

TEST(AdaptiveDrive, EaseIsOneBelowItsStartAndTheFloorBeyondItsEnd) {
  planning::AdaptiveDriveParams p;
  EXPECT_EQ(planning::easeFactor(0.0, p), 1.0);
  EXPECT_EQ(planning::easeFactor(p.ease_start, p), 1.0);
  EXPECT_NEAR(planning::easeFactor(0.5 * (p.ease_start + p.ease_end), p), 0.5 * (1 + p.floor),
              1e-12);
  EXPECT_EQ(planning::easeFactor(p.ease_end, p), p.floor);
  EXPECT_EQ(planning::easeFactor(3.0, p), p.floor);
  // Monotone in between.
  double last = 1;
  for (double u = 0; u <= 1.2; u += 0.01) {
    EXPECT_LE(planning::easeFactor(u, p), last + 1e-15);
    last = planning::easeFactor(u, p);
  }
}

TEST(AdaptiveDrive, EasesAtOnceNearTheStrainLimitAndRecoversAtABoundedRate) {
  planning::AdaptiveDrive drive(300, 2 * std::sqrt(300.0), 1.0, {});
  const double dt = 0.0025;
  drive.observe(strained(0.1), limits(), 0, 0, dt);
  EXPECT_EQ(drive.gain(), 300);
  drive.observe(strained(0.49), limits(), 0, 0, dt);  // 98 % of the limit: the floor
  EXPECT_NEAR(drive.gain(), 30, 1e-9);
  EXPECT_NEAR(drive.damping(), 2 * std::sqrt(300.0), 1e-12) << "easing keeps the full damping";
  drive.observe(strained(0.0), limits(), 0, 0, dt);
  EXPECT_NEAR(drive.scale(), 0.1 + 2.0 * dt, 1e-12) << "recovery is rate-limited";
  for (int k = 0; k < 1000; ++k) drive.observe(strained(0.0), limits(), 0, 0, dt);
  EXPECT_EQ(drive.scale(), 1.0);
}

TEST(AdaptiveDrive, PressureAndPenetrationCountAsLimitUse) {
  planning::AdaptiveDriveParams p;
  p.penetration_scale = 0.01;
  planning::AdaptiveDrive drive(300, 34, 1.0, p);
  core::LimitCheck c;
  c.pressure_change = 0.25;  // at the pressure limit
  drive.observe(c, limits(), 0, 0, 0.0025);
  EXPECT_NEAR(drive.scale(), p.floor, 1e-12);
  planning::AdaptiveDrive pressed(300, 34, 1.0, p);
  pressed.observe(core::LimitCheck{}, limits(), 0.02, 0, 0.0025);  // twice the contact tolerance
  EXPECT_NEAR(pressed.scale(), p.floor, 1e-12);
}

TEST(AdaptiveDrive, BoostsWhileStalledAndHalvesAtEachGentleRetry) {
  planning::AdaptiveDrive drive(300, 34, 1.0, {});
  drive.observe(strained(0), limits(), 0.2, 0, 0.0025);
  EXPECT_EQ(drive.scale(), 1.0) << "no boost before a quarter of stall_time";
  drive.observe(strained(0), limits(), 0, 0.5, 0.0025);
  EXPECT_NEAR(drive.scale(), 2.5, 1e-12) << "half-way to the largest boost";
  EXPECT_NEAR(drive.damping(), 34 * std::sqrt(2.5), 1e-9);
  drive.observe(strained(0), limits(), 0, 0.9, 0.0025);
  EXPECT_NEAR(drive.scale(), 4.0, 1e-12);
  drive.soften();
  EXPECT_NEAR(drive.scale(), 0.5, 1e-12);
  drive.soften();
  EXPECT_NEAR(drive.gain(), 75, 1e-9);
  drive.restore();
  EXPECT_EQ(drive.scale(), 1.0);
}

TEST(AdaptiveDrive, DisabledItIsTheConfiguredGain) {
  planning::AdaptiveDriveParams p;
  p.enabled = false;
  planning::AdaptiveDrive drive(600, 49, 1.0, p);
  drive.observe(strained(0.49), limits(), 0, 0.9, 0.0025);
  drive.soften();
  EXPECT_EQ(drive.gain(), 600);
  EXPECT_EQ(drive.damping(), 49);
}

TEST(ReplanPolicy, RetriesALinkThatBrokeALimitBeforeItPrunesIt) {
  planning::ReplanPolicy policy(2, 100);
  using D = planning::ReplanPolicy::Decision;
  EXPECT_EQ(policy.decide(3, 7, planning::LinkFailureKind::Limit), D::RetryGentler);
  EXPECT_EQ(policy.decide(7, 3, planning::LinkFailureKind::Volume), D::RetryGentler)
      << "a link in either direction";
  EXPECT_EQ(policy.decide(3, 7, planning::LinkFailureKind::Limit), D::Prune);
  EXPECT_EQ(policy.decide(3, 8, planning::LinkFailureKind::Stall), D::Prune)
      << "a stall is not retried";
  EXPECT_EQ(policy.gentleRetries(), 2);
  EXPECT_EQ(policy.replans(), 2);
}

TEST(ReplanPolicy, GivesUpAfterMaxReplansAndKeepsEveryArrival) {
  planning::ReplanPolicy policy(0, 1);
  using D = planning::ReplanPolicy::Decision;
  EXPECT_EQ(policy.decide(0, 1, planning::LinkFailureKind::Limit), D::Prune);
  EXPECT_EQ(policy.decide(1, 2, planning::LinkFailureKind::Stall), D::GiveUp);
  EXPECT_EQ(policy.arrival(4), nullptr);
  policy.recordArrival(4, Eigen::VectorXd::Constant(6, 2.0), Eigen::VectorXd::Zero(6), 1.5);
  policy.recordArrival(4, Eigen::VectorXd::Constant(6, 3.0), Eigen::VectorXd::Zero(6),
                       2.5);  // the latest wins
  ASSERT_NE(policy.arrival(4), nullptr);
  EXPECT_EQ(policy.arrival(4)->X[0], 3.0);
  EXPECT_EQ(policy.arrival(4)->t, 2.5);
}
