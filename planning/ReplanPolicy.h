#pragma once
// What the path query does when a link fails (paper IV.B, extended). The robot never drives
// back through the squeeze it failed in: the state recorded when it reached the link's first
// milestone (the last valid one) is restored, as a search backtracks, and from there
//   - a link that broke a hard limit or the volume tolerance is retried with a gentler drive, up
//     to `gentle_retries` times (each halves the drive's cap), since a slower push through the
//     same opening strains the robot less;
//   - after that, or after a stall, the link is pruned and the path replanned from the milestone.
// Driving back, as the paper does, leaves a robot that is still squeezed where it failed, and
// the way back can fail too (it is as narrow as the way in); a recorded state is valid by
// construction.
#include <Eigen/Core>
#include <map>
#include <utility>

namespace softpath::planning {

enum class LinkFailureKind { Limit, Volume, Stall };

struct MilestoneArrival {
  Eigen::VectorXd X, V;
  double t = 0;
};

class ReplanPolicy {
 public:
  enum class Decision { RetryGentler, Prune, GiveUp };

  ReplanPolicy(int gentle_retries, int max_replans)
      : gentle_retries_(gentle_retries), max_replans_(max_replans) {}

  // The robot's state when it reached milestone `id` (the start's: the initial state).
  void recordArrival(int id, const Eigen::VectorXd& X, const Eigen::VectorXd& V, double t);
  const MilestoneArrival* arrival(int id) const;

  // The link (a, b), followed from a, failed.
  Decision decide(int a, int b, LinkFailureKind kind);

  int replans() const { return replans_; }
  int gentleRetries() const { return retries_; }

 private:
  int gentle_retries_, max_replans_;
  int replans_ = 0, retries_ = 0;
  std::map<std::pair<int, int>, int> retries_of_link_;
  std::map<int, MilestoneArrival> arrivals_;
};

}  // namespace softpath::planning
