// The global volume projection (volume.method: global_nlopt): its objective and constraint
// gradients against finite differences, the volume band and the contact planes after the
// projection on a ball squeezed onto a floor (where the local pressure method lets the volume
// go), every NLopt algorithm reaching the same minimum, and failure on infeasible problems.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/Error.h"
#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "core/Volume.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "solvers/ContactResolver.h"
#include "solvers/GlobalVolumeProjection.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"
#include "solvers/VolumeMethod.h"

using namespace softpath;

namespace {

constexpr double kH = 0.0025;

core::VolumeConfig globalConfig(double eps,
                                const std::string& algorithm = core::VolumeConfig().algorithm) {
  core::VolumeConfig c;
  c.method = "global_nlopt";
  c.tolerance = eps;
  c.algorithm = algorithm;
  return c;
}

// A 162-node ball (radius 1) with a soft gas resting just above a floor (the box z < 0), driven
// down onto it by a strong body force: the gas alone lets the volume drop by several percent.
struct Squeeze {
  core::SpringNetwork net;
  core::PressureModel gas;
  solvers::RobotDynamics dyn;
  geometry::ObstacleSet obstacles;
  Eigen::VectorXd body_force;

  explicit Squeeze(int subdivisions = 2)
      : net(geometry::icosphere(1.0, subdivisions, {0, 0, 1.02}), {1.0, 200.0, 0.0}),
        gas(core::PressureModel::autoNRT(0.5, 200.0, net.characteristicRadius(), net.restVolume()),
            net.restVolume()),
        dyn(net, gas, 2.0) {
    obstacles.add(geometry::box({-5, -5, -1}, {5, 5, 0}));
    obstacles.finalize(net.longestRestEdge(), 2 * net.longestRestEdge());
    body_force.resize(net.numDofs());
    for (int i = 0; i < net.numNodes(); ++i)
      body_force.segment<3>(3 * i) = net.masses()[i] * Eigen::Vector3d(0, 0, -150);
  }
};

struct RunStats {
  double max_volume_error = 0;       // |V - V0| / V0 after the volume method, over the steps
  double max_contact_violation = 0;  // of the step's contact planes, after the volume method
  double max_penetration = 0;        // deepest node inside the floor after the volume method
  int projections = 0;               // steps on which the optimiser ran
  int failures = 0;
  int max_contacts = 0;
};

RunStats run(Squeeze& s, solvers::VolumeMethod& method, int steps) {
  solvers::ContactResolver contact(s.obstacles, s.net, 0.01);
  auto integ = solvers::Integrator::create("implicit_euler");
  Eigen::VectorXd X = s.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  RunStats r;
  for (int step = 0; step < steps; ++step) {
    const Eigen::VectorXd Xp = X;
    EXPECT_TRUE(integ->step(s.dyn, s.body_force, kH, X, V).ok);
    contact.resolve(Xp, X, V);
    const std::vector<solvers::NodeContact> contacts = contact.contacts();
    const solvers::VolumeStepResult v = method.apply(s.dyn, contacts, kH, Xp, X, V);
    r.failures += !v.ok;
    r.projections += v.iterations > 0;
    r.max_contacts = std::max<int>(r.max_contacts, contacts.size());
    r.max_volume_error = std::max(
        r.max_volume_error, std::abs(core::prismVolume(X, s.net.faces()) / s.net.restVolume() - 1));
    for (const auto& c : contacts)
      r.max_contact_violation =
          std::max(r.max_contact_violation, c.normal.dot(c.point - X.segment<3>(3 * c.node)));
    r.max_penetration = std::max(r.max_penetration, contact.nodePenetration(X));
  }
  return r;
}

// A deformed ball (random displacements of 0.05) with a few contact planes through its nodes.
struct Deformed {
  core::SpringNetwork net{geometry::icosphere(1.0, 2), {1.0, 200.0, 0.0}};
  Eigen::VectorXd mass3, X_tilde, X;
  std::vector<solvers::NodeContact> contacts;
  Deformed() {
    mass3.resize(net.numDofs());
    for (int i = 0; i < net.numNodes(); ++i) mass3.segment<3>(3 * i).setConstant(net.masses()[i]);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    X_tilde = net.restPositions();
    for (int k = 0; k < X_tilde.size(); ++k) X_tilde[k] += u(rng);
    X = X_tilde;
    for (int k = 0; k < X.size(); ++k) X[k] += u(rng);
    for (int node : {3, 40, 41, 100}) {
      const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), 1).normalized();
      contacts.push_back({node, X_tilde.segment<3>(3 * node) - 0.01 * n, n});
    }
  }
};

}  // namespace

TEST(GlobalVolume, ObjectiveAndConstraintGradientsMatchFiniteDifferences) {
  Deformed d;
  const solvers::ProjectionProblem p(d.net, d.mass3, kH, d.X_tilde, d.contacts, 0.01);
  const int n = p.numVariables(), m = p.numContacts();
  Eigen::VectorXd g(n);
  p.objective(d.X, g);
  solvers::ProjectionProblem::Jacobian Jv(2, n), Jc(m, n);
  Eigen::VectorXd v(2), c(m);
  p.volumeConstraints(d.X, v, Jv);
  p.contactConstraints(d.X, c, Jc);
  const double step = 1e-6;
  Eigen::VectorXd empty, vp(2), vm(2), cp(m), cm(m);
  solvers::ProjectionProblem::Jacobian none;
  double worst_f = 0, worst_v = 0, worst_c = 0;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd Xp = d.X, Xm = d.X;
    Xp[k] += step;
    Xm[k] -= step;
    const double fd = (p.objective(Xp, empty) - p.objective(Xm, empty)) / (2 * step);
    worst_f = std::max(worst_f, std::abs(fd - g[k]));
    p.volumeConstraints(Xp, vp, none);
    p.volumeConstraints(Xm, vm, none);
    worst_v = std::max(worst_v, ((vp - vm) / (2 * step) - Jv.col(k)).cwiseAbs().maxCoeff());
    p.contactConstraints(Xp, cp, none);
    p.contactConstraints(Xm, cm, none);
    worst_c = std::max(worst_c, ((cp - cm) / (2 * step) - Jc.col(k)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_f, 1e-6 * std::max(1.0, g.cwiseAbs().maxCoeff()));
  EXPECT_LT(worst_v, 1e-6 * Jv.cwiseAbs().maxCoeff());
  EXPECT_LT(worst_c, 1e-6 * Jc.cwiseAbs().maxCoeff());
  // The scaling: at X~ only the springs count, E h^2 / (m R^2).
  const double R = d.net.characteristicRadius();
  EXPECT_NEAR(p.objective(d.X_tilde, empty),
              d.net.elasticEnergy(d.X_tilde) * kH * kH / (d.net.totalMass() * R * R), 1e-15);
  // The values: the volume rows straddle the band, the contacts' planes sit 0.01 below X~.
  const double rel = core::prismVolume(d.X, d.net.faces()) / d.net.restVolume();
  EXPECT_NEAR(v[0], rel - 1.01, 1e-12);
  EXPECT_NEAR(v[1], 0.99 - rel, 1e-12);
  Eigen::VectorXd c_tilde(m);
  p.contactConstraints(d.X_tilde, c_tilde, none);
  for (int k = 0; k < m; ++k) EXPECT_NEAR(c_tilde[k], -0.01 / d.net.characteristicRadius(), 1e-12);
}

TEST(GlobalVolume, LocalPressureLetsTheSqueezedBallLoseVolume) {
  Squeeze s;
  auto local = solvers::VolumeMethod::create({});
  const RunStats r = run(s, *local, 200);
  EXPECT_EQ(r.failures, 0);
  EXPECT_GT(r.max_contacts, 10);  // it is pressed onto the floor
  EXPECT_GT(r.max_volume_error, 0.02)
      << "choose a harder squeeze: the tightest tolerance tested is 0.005";
}

class GlobalVolumeBand : public ::testing::TestWithParam<double> {};

TEST_P(GlobalVolumeBand, HoldsTheBandAndTheContactPlanesOnTheSqueezedBall) {
  const double eps = GetParam();
  Squeeze s;
  auto global = solvers::VolumeMethod::create(globalConfig(eps));
  ASSERT_EQ(global->name(), "global_nlopt");
  const RunStats r = run(s, *global, 200);
  EXPECT_EQ(r.failures, 0);
  EXPECT_GT(r.projections, 10);
  EXPECT_LE(r.max_volume_error, eps);
  EXPECT_LE(r.max_contact_violation, 1e-6);
  // Nodes off the contact list stay out of the floor too (the projection moves little).
  EXPECT_LE(r.max_penetration, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Tolerances, GlobalVolumeBand, ::testing::Values(0.005, 0.01, 0.02));

TEST(GlobalVolume, EveryAlgorithmReachesTheSameProjection) {
  // A 42-node ball (SLSQP is dense) compressed to 0.9 of its radius, two nodes on contact planes.
  core::SpringNetwork net(geometry::icosphere(1.0, 1), {1.0, 200.0, 0.0});
  core::PressureModel gas(
      core::PressureModel::autoNRT(4.0, 200.0, net.characteristicRadius(), net.restVolume()),
      net.restVolume());
  solvers::RobotDynamics dyn(net, gas, 2.0);
  const Eigen::VectorXd X_tilde = 0.95 * net.restPositions();
  const std::vector<solvers::NodeContact> contacts = {
      {0, X_tilde.segment<3>(0), -X_tilde.segment<3>(0).normalized()},
      {5, X_tilde.segment<3>(15), -X_tilde.segment<3>(15).normalized()}};
  Eigen::VectorXd mass3(net.numDofs());
  for (int i = 0; i < net.numNodes(); ++i) mass3.segment<3>(3 * i).setConstant(net.masses()[i]);
  const solvers::ProjectionProblem p(net, mass3, kH, X_tilde, contacts, 0.01);
  std::vector<double> minima;
  for (const char* algorithm : {"slsqp", "auglag_lbfgs", "ccsaq"}) {
    auto method = solvers::VolumeMethod::create(globalConfig(0.01, algorithm));
    Eigen::VectorXd X = X_tilde, V = Eigen::VectorXd::Zero(X.size());
    const solvers::VolumeStepResult r = method->apply(dyn, contacts, kH, X_tilde, X, V);
    ASSERT_TRUE(r.ok) << algorithm << ": " << r.message;
    EXPECT_GT(r.iterations, 0) << algorithm;
    EXPECT_LE(p.relativeVolumeError(X), 0.01) << algorithm;
    EXPECT_LE(p.contactViolation(X), 1e-6) << algorithm;
    // The velocity follows the projection.
    EXPECT_LT((V - (X - X_tilde) / kH).cwiseAbs().maxCoeff(), 1e-9) << algorithm;
    Eigen::VectorXd no_gradient;
    minima.push_back(p.objective(X, no_gradient));
  }
  const double best = *std::min_element(minima.begin(), minima.end());
  for (double f : minima) EXPECT_LT(f, best * (1 + 1e-3));
}

TEST(GlobalVolume, FeasiblePredictionIsLeftAsIsWithoutASolve) {
  Squeeze s;
  auto global = solvers::VolumeMethod::create(globalConfig(0.01));
  Eigen::VectorXd X = s.net.restPositions(), V = Eigen::VectorXd::Constant(X.size(), 0.3);
  const Eigen::VectorXd X0 = X, V0 = V;
  const solvers::VolumeStepResult r = global->apply(s.dyn, {}, kH, X0, X, V);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(X, X0);
  EXPECT_EQ(V, V0);
}

TEST(GlobalVolume, IterationCapOfOneOnALargeViolationFails) {
  Squeeze s;
  core::VolumeConfig c = globalConfig(0.01);
  c.max_iterations = 1;
  auto global = solvers::VolumeMethod::create(c);
  Eigen::VectorXd X = 0.97 * s.net.restPositions(),
                  V = Eigen::VectorXd::Zero(X.size());  // 9% volume lost
  const Eigen::VectorXd X0 = X;
  const solvers::VolumeStepResult r = global->apply(s.dyn, {}, kH, X0, X, V);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("volume error"), std::string::npos) << r.message;
  EXPECT_EQ(X, X0);  // a failed projection leaves the prediction alone
  EXPECT_EQ(V, Eigen::VectorXd::Zero(X.size()));
}

TEST(GlobalVolume, ContactsThatForbidReinflatingMakeItInfeasible) {
  // Every node of a ball shrunk to 0.97 of its radius (9% of the volume lost, within reach of
  // the projection's trust region) may only move inwards (a contact plane through it facing the
  // centre): the volume cannot come back within any tolerance.
  core::SpringNetwork net(geometry::icosphere(1.0, 1), {1.0, 200.0, 0.0});
  core::PressureModel gas(
      core::PressureModel::autoNRT(4.0, 200.0, net.characteristicRadius(), net.restVolume()),
      net.restVolume());
  solvers::RobotDynamics dyn(net, gas, 2.0);
  Eigen::VectorXd X = 0.97 * net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  std::vector<solvers::NodeContact> contacts;
  for (int i = 0; i < net.numNodes(); ++i)
    contacts.push_back({i, X.segment<3>(3 * i), -X.segment<3>(3 * i).normalized()});
  for (const char* algorithm : {"slsqp", "auglag_lbfgs", "ccsaq"}) {
    auto global = solvers::VolumeMethod::create(globalConfig(0.005, algorithm));
    Eigen::VectorXd Xa = X, Va = V;
    const solvers::VolumeStepResult r = global->apply(dyn, contacts, kH, X, Xa, Va);
    EXPECT_FALSE(r.ok) << algorithm;
    EXPECT_FALSE(r.message.empty()) << algorithm;
    EXPECT_EQ(Xa, X) << algorithm;
  }
}

TEST(GlobalVolume, BadOptimiserSettingsAreInputErrors) {
  core::VolumeConfig c = globalConfig(0.01, "cobyla");
  EXPECT_THROW(solvers::VolumeMethod::create(c), core::InputError);
  c = globalConfig(0.01);
  c.max_iterations = 0;
  EXPECT_THROW(solvers::VolumeMethod::create(c), core::InputError);
  c = globalConfig(0.01);
  c.xtol_rel = 0;
  EXPECT_THROW(solvers::VolumeMethod::create(c), core::InputError);
  EXPECT_EQ(solvers::VolumeMethod::names(),
            (std::vector<std::string>{"local_pressure", "global_nlopt"}));
}
