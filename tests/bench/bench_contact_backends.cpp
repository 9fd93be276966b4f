// The contact phase's proximity queries against the per-node FCL queries they replace, on the
// squeezed Ball in Cup state (same process, same nodes): report the ratio, not the times.
#include <benchmark/benchmark.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "experiments/ConfigLoader.h"
#include "experiments/Experiment.h"

using namespace softpath;

namespace {

struct Setup {
  experiments::PreparedExperiment e;
  Eigen::VectorXd X;  // nodes of the ball pressed into the rim: centred in the rim, squashed
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> cup;
  Setup() {
    e = experiments::prepareExperiment(experiments::loadConfig(std::string(SOFTPATH_SOURCE_DIR) +
                                                               "/experiments/ball_in_cup.yaml"));
    X = e.robot->restPositions();
    const Eigen::Vector3d c = e.robot->centroid(X);
    for (int i = 0; i < e.robot->numNodes(); ++i) {
      Eigen::Vector3d p = X.segment<3>(3 * i) - c;
      p = Eigen::Vector3d(0.88 * p.x(), 0.88 * p.y(), 1.25 * p.z());
      X.segment<3>(3 * i) = p + Eigen::Vector3d(0, 0, 2.5);
    }
    cup = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    const auto& m = e.obstacles.merged();
    cup->beginModel();
    for (int f = 0; f < m.numFaces(); ++f)
      cup->addTriangle(m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)), m.vertex(m.F(f, 2)));
    cup->endModel();
  }
};

Setup& setup() {
  static Setup s;
  return s;
}

void BM_GridProximityPerNode(benchmark::State& state) {
  Setup& s = setup();
  const double margin = s.e.resolved.contact_tolerance;
  for (auto _ : state)
    for (int i = 0; i < s.e.robot->numNodes(); ++i)
      benchmark::DoNotOptimize(s.e.obstacles.proximity(s.X.segment<3>(3 * i), margin));
}

void BM_FclSphereCollidePerNode(benchmark::State& state) {
  Setup& s = setup();
  auto sphere = std::make_shared<fcl::Sphered>(s.e.resolved.contact_tolerance);
  fcl::CollisionObjectd cup(s.cup);
  for (auto _ : state)
    for (int i = 0; i < s.e.robot->numNodes(); ++i) {
      fcl::CollisionObjectd node(sphere,
                                 fcl::Transform3d(Eigen::Translation3d(s.X.segment<3>(3 * i))));
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      benchmark::DoNotOptimize(fcl::collide(&node, &cup, request, result));
    }
}

void BM_FclDistancePerNode(benchmark::State& state) {
  Setup& s = setup();
  auto sphere = std::make_shared<fcl::Sphered>(s.e.resolved.contact_tolerance);
  fcl::CollisionObjectd cup(s.cup);
  for (auto _ : state)
    for (int i = 0; i < s.e.robot->numNodes(); ++i) {
      fcl::CollisionObjectd node(sphere,
                                 fcl::Transform3d(Eigen::Translation3d(s.X.segment<3>(3 * i))));
      fcl::DistanceRequestd request(true);
      fcl::DistanceResultd result;
      benchmark::DoNotOptimize(fcl::distance(&node, &cup, request, result));
    }
}

}  // namespace

BENCHMARK(BM_GridProximityPerNode);
BENCHMARK(BM_FclSphereCollidePerNode);
BENCHMARK(BM_FclDistancePerNode);
