// The OMPL space of a 3D point robot in the workspace box, shared by the roadmap builders
// (OmplRoadmapBuilders.cpp) and the tree builders (OmplTreeBuilders.cpp).
//
// Determinism: OMPL seeds every ompl::RNG from one process-wide seed sequence, which
// RNG::setSeed can only fix before the first RNG exists (later calls log an error and the
// sequence depends on what ran before). So the space's state sampler allocator hands out
// samplers that re-seed their RNG locally from the build seed (RNG::setLocalSeed), in allocation
// order.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <memory>

#include "planning/RoadmapBuilder.h"

namespace softpath::planning {

namespace ob = ompl::base;

Eigen::Vector3d toPoint(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return {v[0], v[1], v[2]};
}

// splitmix64: well-spread, reproducible per-sampler seeds from (build seed, sampler index).
std::uint32_t deriveSeed(std::uint32_t seed, std::uint32_t index) {
  std::uint64_t z = (std::uint64_t{seed} << 32 | index) + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<std::uint32_t>(z ^ (z >> 31));
}

// True when the segment between two points may not be a link (it crosses an obstacle, or more).
using SegmentBlocked = std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>;

namespace {

// Exact segment test; the last valid point of a blocked motion is found by bisection.
class SegmentMotionValidator : public ob::MotionValidator {
 public:
  SegmentMotionValidator(ob::SpaceInformation* si, SegmentBlocked blocked)
      : ob::MotionValidator(si), blocked_(std::move(blocked)) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = !blocked_(toPoint(s1), toPoint(s2));
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override {
    if (checkMotion(s1, s2)) return true;
    const Eigen::Vector3d a = toPoint(s1), b = toPoint(s2);
    double lo = 0, hi = 1;  // a..a+lo(b-a) is free, a..a+hi(b-a) is not
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (blocked_(a, a + mid * (b - a)) ? hi : lo) = mid;
    }
    if (lastValid.first) si_->getStateSpace()->interpolate(s1, s2, lo, lastValid.first);
    lastValid.second = lo;
    return false;
  }

 private:
  SegmentBlocked blocked_;
};

// Uniform in the box, seeded locally; counts its draws in `draws` (shared by every sampler of a
// build), which is how tree planners' growth is measured and capped.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed,
                std::shared_ptr<unsigned long> draws)
      : ob::RealVectorStateSampler(space), draws_(std::move(draws)) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    ++*draws_;
    ob::RealVectorStateSampler::sampleUniform(state);
  }

 private:
  std::shared_ptr<unsigned long> draws_;
};

}  // namespace

// The space of a point robot in `workspace`: states inside an obstacle are invalid, motions are
// the exact segment test (or `blocked` when given), state samplers are seeded from `seed` in
// allocation order and count their uniform draws in `draws`. Not set up yet: the caller may set
// a valid state sampler allocator first.
ob::SpaceInformationPtr pointRobotSpace(const geometry::ObstacleSet& obstacles,
                                        const core::WorkspaceConfig& workspace, std::uint32_t seed,
                                        std::shared_ptr<unsigned long> draws,
                                        SegmentBlocked blocked) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, workspace.min[i]);
    bounds.setHigh(i, workspace.max[i]);
  }
  space->setBounds(bounds);
  auto allocated = std::make_shared<std::uint32_t>(0);
  space->setStateSamplerAllocator([seed, allocated, draws](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, deriveSeed(seed, (*allocated)++), draws);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [&obstacles](const ob::State* s) { return !obstacles.isInside(toPoint(s)); });
  if (!blocked)
    blocked = [&obstacles](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return obstacles.segmentCollides(a, b);
    };
  si->setMotionValidator(std::make_shared<SegmentMotionValidator>(si.get(), std::move(blocked)));
  return si;
}

}  // namespace softpath::planning
