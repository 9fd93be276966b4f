#include "planning/MilestoneSamplers.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/samplers/BridgeTestValidStateSampler.h>
#include <ompl/base/samplers/GaussianValidStateSampler.h>
#include <ompl/base/samplers/ObstacleBasedValidStateSampler.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>

#include <memory>
#include <utility>

#include "core/Registry.h"

namespace softpath::planning {

namespace {

namespace ob = ompl::base;

// Every sampler draws through si->allocStateSampler(), so through the build's seeded state
// samplers; none of OMPL's valid state samplers has a random generator of its own.
using MakeSampler = ob::ValidStateSamplerPtr (*)(const ob::SpaceInformation*, double distance);

ob::ValidStateSamplerPtr makeUniform(const ob::SpaceInformation* si, double) {
  return std::make_shared<ob::UniformValidStateSampler>(si);
}

ob::ValidStateSamplerPtr makeObstacleBased(const ob::SpaceInformation* si, double) {
  return std::make_shared<ob::ObstacleBasedValidStateSampler>(si);
}

ob::ValidStateSamplerPtr makeGaussian(const ob::SpaceInformation* si, double distance) {
  auto s = std::make_shared<ob::GaussianValidStateSampler>(si);
  s->setStdDev(distance);
  return s;
}

ob::ValidStateSamplerPtr makeBridge(const ob::SpaceInformation* si, double distance) {
  auto s = std::make_shared<ob::BridgeTestValidStateSampler>(si);
  s->setStdDev(distance);
  return s;
}

// Draws from its parts in turn, one call each, so that a part that rarely succeeds (bridge in
// open space) still leaves the others their share of the calls.
class AlternatingSampler final : public ob::ValidStateSampler {
 public:
  AlternatingSampler(const ob::SpaceInformation* si, std::vector<ob::ValidStateSamplerPtr> parts)
      : ob::ValidStateSampler(si), parts_(std::move(parts)) {
    name_ = "alternating";
  }
  bool sample(ob::State* state) override { return next().sample(state); }
  bool sampleNear(ob::State* state, const ob::State* near, double distance) override {
    return next().sampleNear(state, near, distance);
  }

 private:
  ob::ValidStateSampler& next() { return *parts_[calls_++ % parts_.size()]; }
  std::vector<ob::ValidStateSamplerPtr> parts_;
  std::size_t calls_ = 0;
};

ob::ValidStateSamplerPtr makeUniformBridge(const ob::SpaceInformation* si, double distance) {
  return std::make_shared<AlternatingSampler>(
      si,
      std::vector<ob::ValidStateSamplerPtr>{makeUniform(si, distance), makeBridge(si, distance)});
}

const core::Registry<MakeSampler>& registry() {
  static const core::Registry<MakeSampler> r("roadmap.sampler", "sampler",
                                             {
                                                 {"uniform", makeUniform},
                                                 {"obstacle_based", makeObstacleBased},
                                                 {"gaussian", makeGaussian},
                                                 {"bridge", makeBridge},
                                                 {"uniform_bridge", makeUniformBridge},
                                             });
  return r;
}

}  // namespace

std::vector<std::string> milestoneSamplerNames() { return registry().names(); }

void checkMilestoneSampler(const std::string& name) { registry().find(name); }

// Used by OmplRoadmapBuilders.cpp. `distance` is the resolved roadmap.sampler_distance.
ob::ValidStateSamplerAllocator milestoneSamplerAllocator(const std::string& name, double distance) {
  const MakeSampler make = registry().find(name);
  return [make, distance](const ob::SpaceInformation* si) { return make(si, distance); };
}

}  // namespace softpath::planning
