// contact.model: barrier (solvers/ContactModel.h, BarrierEnergy.h). The barrier assembled over
// the whole robot against finite differences of its total energy, with pairs of all three kinds
// (robot node and obstacle face, obstacle vertex and robot face, robot edge and obstacle edge),
// near a box's corner and near a smooth sphere (whose edges, none sharp, take edge-edge pairs),
// and entering the dynamics' forces, energy and stiffness; a ball thrown at dt 0.05 onto a plate
// 0.002 thick stays above it in every step; a post's top vertices pressing into the ball's
// underside stay outside it in every step (checked by the frame check's winding numbers).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <utility>
#include <vector>

#include "core/Error.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "planning/StepPipeline.h"
#include "solvers/BarrierEnergy.h"
#include "solvers/ContactModel.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "support/FrameCheck.h"
#include "support/TestRobots.h"

namespace softpath {
namespace {

using test_support::Mesh;

geometry::ObstacleSet finalized(const core::TriangleMesh& mesh, const core::SpringNetwork& net) {
  geometry::ObstacleSet o;
  o.add(mesh);
  o.finalize(net.longestRestEdge(), 2 * net.longestRestEdge());
  return o;
}

Mesh toMesh(const core::TriangleMesh& m) {
  Mesh out;
  for (int v = 0; v < m.numVertices(); ++v) {
    const Eigen::Vector3d p = m.vertex(v);
    out.v.push_back({p.x(), p.y(), p.z()});
  }
  for (int f = 0; f < m.numFaces(); ++f) out.f.push_back({m.F(f, 0), m.F(f, 1), m.F(f, 2)});
  return out;
}

struct PairCounts {
  int node_face = 0, vertex_face = 0, edge_edge = 0;
};

// The barrier over the ball (nodes jittered: no ties between features) near `scene`, checked
// against central differences of its total energy; returns its pairs by kind. The projected
// Hessian is PSD; `indefinite`: the exact one is not (so the projection is needed).
PairCounts checkAssembledAgainstFiniteDifferences(const core::TriangleMesh& scene,
                                                  bool indefinite) {
  test_support::PressureBall ball(200.0, 2.0, 2);
  const geometry::ObstacleSet obstacles = finalized(scene, ball.net);
  const double dhat = 0.1, dt = 0.01;
  auto model = solvers::ContactModel::create("barrier", {obstacles, ball.net, dhat, dt});
  Eigen::VectorXd X = ball.net.restPositions();
  X += 0.003 * Eigen::VectorXd::Random(X.size());
  model->beforeStep(ball.dyn, X);
  const solvers::BarrierEnergy* barrier = ball.dyn.barrier();
  PairCounts count;
  if (barrier == nullptr) {
    ADD_FAILURE() << "no barrier set";
    return count;
  }
  for (const solvers::BarrierPair& p : barrier->pairs())
    (p.edge_edge ? count.edge_edge : p.nodes[0] >= 0 ? count.node_face : count.vertex_face) += 1;
  EXPECT_DOUBLE_EQ(barrier->kappa(), ball.net.totalMass() / ball.net.numNodes() / (dt * dt));

  const int n = static_cast<int>(X.size());
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  barrier->addGradient(X, g);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n), P = Eigen::MatrixXd::Zero(n, n);
  barrier->forEachHessianBlock(
      X, false, [&](int a, int b, const Eigen::Matrix3d& h) { H.block<3, 3>(3 * a, 3 * b) += h; });
  barrier->forEachHessianBlock(
      X, true, [&](int a, int b, const Eigen::Matrix3d& h) { P.block<3, 3>(3 * a, 3 * b) += h; });
  const double step = 1e-6;
  Eigen::MatrixXd Hfd(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd Xp = X, Xm = X;
    Xp[i] += step, Xm[i] -= step;
    const double fd = (barrier->energy(Xp) - barrier->energy(Xm)) / (2 * step);
    EXPECT_NEAR(g[i], fd, 1e-5 * (1 + g.lpNorm<Eigen::Infinity>())) << "dof " << i;
    Eigen::VectorXd gp = Eigen::VectorXd::Zero(n), gm = Eigen::VectorXd::Zero(n);
    barrier->addGradient(Xp, gp);
    barrier->addGradient(Xm, gm);
    Hfd.col(i) = (gp - gm) / (2 * step);
  }
  EXPECT_GT(g.norm(), 0);
  EXPECT_LT((H - Hfd).norm(), 1e-4 * H.norm());
  // The projected Hessian is PSD and differs from the exact one (which is indefinite).
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues().minCoeff(),
            -1e-9 * P.norm());
  if (indefinite) {
    EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff(),
              -1e-6 * H.norm());
  }

  // In the dynamics: force, potential and stiffness carry exactly the barrier's share.
  const Eigen::VectorXd V = Eigen::VectorXd::Zero(n);
  solvers::ForceEvaluation with, without;
  solvers::SparseMatrix K_with, K_without;
  ball.dyn.evaluate(X, V, Eigen::VectorXd(), with);
  ball.dyn.assembleSpringStiffness(X, K_with);
  const double e_with = ball.dyn.potentialEnergy(X), e_barrier = barrier->energy(X);
  EXPECT_GT(e_barrier, 0);
  Eigen::VectorXd X_after = X, V_after = V;
  model->afterStep(ball.dyn, X, X_after, V_after);  // takes the barrier off
  EXPECT_EQ(ball.dyn.barrier(), nullptr);
  ball.dyn.evaluate(X, V, Eigen::VectorXd(), without);
  ball.dyn.assembleSpringStiffness(X, K_without);
  EXPECT_LT((without.force - with.force - g).norm(), 1e-9 * (1 + g.norm()));
  EXPECT_NEAR(e_with - ball.dyn.potentialEnergy(X), e_barrier, 1e-9 * (1 + std::abs(e_with)));
  EXPECT_LT((Eigen::MatrixXd(K_with - K_without) - P).norm(), 1e-9 * (1 + P.norm()));
  return count;
}

// The ball's underside just above a post's top corner: every kind of pair within dhat.
TEST(BarrierContact, AssembledOverTheRobotMatchesFiniteDifferencesOfTheTotalEnergy) {
  const PairCounts c = checkAssembledAgainstFiniteDifferences(
      geometry::box({-0.6, -0.6, -3.0}, {0.0, 0.0, -1.02}), true);
  EXPECT_GT(c.node_face, 0);
  EXPECT_GT(c.vertex_face, 0);
  EXPECT_GT(c.edge_edge, 0);
}

// A smooth obstacle, a coarser sphere just under the ball: its edges, none of them sharp, take
// edge-edge pairs with the ball's edges as well.
TEST(BarrierContact, SmoothObstacleEdgesTakeEdgeEdgePairs) {
  const core::TriangleMesh sphere = geometry::icosphere(0.9, 2, {0.05, 0.03, -1.94});
  geometry::ObstacleSet smooth;
  smooth.add(sphere);
  smooth.finalize(0.1, 0.2);
  std::vector<int> sharp_vertices;
  std::vector<std::pair<int, int>> sharp_edges;
  smooth.sharpFeaturesIn(smooth.bounds(), sharp_vertices, sharp_edges);
  ASSERT_TRUE(sharp_edges.empty());  // no edge of it is sharp
  const PairCounts c = checkAssembledAgainstFiniteDifferences(sphere, false);
  EXPECT_GT(c.node_face, 0);
  EXPECT_GT(c.edge_edge, 0);
}

struct Drop {
  test_support::PressureBall ball{200.0, 2.0, 2};
  geometry::ObstacleSet obstacles;
  solvers::ContactResolver contact;
  std::unique_ptr<solvers::Integrator> integrator = solvers::Integrator::create("implicit_euler");
  std::unique_ptr<solvers::ContactModel> model;
  planning::StepPipeline pipeline;
  Eigen::VectorXd X, V;
  Drop(const core::TriangleMesh& scene, double dt, double tolerance)
      : obstacles(finalized(scene, ball.net)),
        contact(obstacles, ball.net, tolerance),
        model(solvers::ContactModel::create("barrier", {obstacles, ball.net, tolerance, dt})),
        pipeline(ball.dyn, *integrator, contact, nullptr, params(dt)),
        X(ball.net.restPositions()),
        V(Eigen::VectorXd::Zero(X.size())) {
    pipeline.setContactModel(model.get());
  }
  static planning::StepPipelineParams params(double dt) {
    planning::StepPipelineParams p;
    p.dt = dt;
    p.limits.max_strain = 0.5;
    p.limits.max_pressure_change = 0.5;
    p.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5));
    return p;
  }
};

TEST(BarrierContact, ABallThrownAtALargeStepStaysAboveAThinPlate) {
  const double top = -1.3;
  Drop d(geometry::box({-3, -3, top - 0.002}, {3, 3, top}), 0.05, 0.01);
  for (int i = 0; i < d.ball.net.numNodes(); ++i) d.V[3 * i + 2] = -8;  // 0.4 per step
  double lowest = 1e9;
  for (int step = 1; step <= 30; ++step) {
    const planning::StepResult r = d.pipeline.step({0, 0, -20}, step, d.X, d.V);
    ASSERT_NE(r.status, planning::StepStatus::Diverged) << r.detail;
    for (int i = 0; i < d.ball.net.numNodes(); ++i) {
      lowest = std::min(lowest, d.X[3 * i + 2]);
      ASSERT_GT(d.X[3 * i + 2], top) << "step " << step << " node " << i;
    }
  }
  EXPECT_LT(lowest, top + 0.01);  // it did reach the plate
  const planning::StepCounters& c = d.pipeline.counters();
  // The CCD stopped the fall, the barrier held the ball, the projection had nothing to do.
  EXPECT_GT(c.limited_steps, 0);
  EXPECT_GT(c.barrier_pairs, 0);
  EXPECT_EQ(c.guard_corrections, 0);
}

// A post 0.1 wide under the ball, which is pulled down onto it: the post's top vertices press
// on the ball's faces between its nodes.
TEST(BarrierContact, APostPressingIntoTheRobotStaysOutOfIt) {
  const core::TriangleMesh post = geometry::box({-0.05, -0.05, -3}, {0.05, 0.05, -1.02});
  const double tolerance = 0.01;
  Drop d(post, 0.01, tolerance);
  const test_support::SceneIndex scene(toMesh(post), d.ball.net.longestRestEdge());
  test_support::FrameContacts worst;
  for (int step = 1; step <= 60; ++step) {
    const planning::StepResult r = d.pipeline.step({0, 0, -20}, step, d.X, d.V);
    ASSERT_NE(r.status, planning::StepStatus::Diverged) << r.detail;
    worst.merge(test_support::checkFrame(scene, toMesh(d.ball.net.surface(d.X)), tolerance));
  }
  EXPECT_EQ(worst.obstacle_vertices_over, 0) << worst.obstacle_vertex_depth;
  EXPECT_EQ(worst.nodes_over, 0) << worst.node_depth;
  const planning::StepCounters& c = d.pipeline.counters();
  EXPECT_LT(worst.robot_edge_depth, tolerance);
  EXPECT_LT(worst.obstacle_edge_depth, tolerance);
  // The barrier kept the post out: the projection pushed no feature point back.
  EXPECT_GT(c.barrier_pairs, 0);
  EXPECT_EQ(c.guard_corrections, 0);
}

TEST(BarrierContact, NeedsALinearisedImplicitStep) {
  Drop d(geometry::box({-3, -3, -2}, {3, 3, -1.5}), 0.01, 0.01);
  auto explicit_step = solvers::Integrator::create("explicit");
  planning::StepPipeline pipeline(d.ball.dyn, *explicit_step, d.contact, nullptr,
                                  Drop::params(0.01));
  EXPECT_THROW(pipeline.setContactModel(d.model.get()), core::InputError);
  EXPECT_THROW(solvers::ContactModel::create("nonsense", {d.obstacles, d.ball.net, 0.01, 0.01}),
               core::InputError);
}

}  // namespace
}  // namespace softpath
