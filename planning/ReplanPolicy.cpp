#include "planning/ReplanPolicy.h"

#include <algorithm>

namespace softpath::planning {

void ReplanPolicy::recordArrival(int id, const Eigen::VectorXd& X, const Eigen::VectorXd& V,
                                 double t) {
  arrivals_[id] = {X, V, t};
}

const MilestoneArrival* ReplanPolicy::arrival(int id) const {
  auto it = arrivals_.find(id);
  return it == arrivals_.end() ? nullptr : &it->second;
}

ReplanPolicy::Decision ReplanPolicy::decide(int a, int b, LinkFailureKind kind) {
  if (kind != LinkFailureKind::Stall) {
    int& n = retries_of_link_[{std::min(a, b), std::max(a, b)}];
    if (n < gentle_retries_) {
      ++n;
      ++retries_;
      return Decision::RetryGentler;
    }
  }
  return ++replans_ > max_replans_ ? Decision::GiveUp : Decision::Prune;
}

}  // namespace softpath::planning
