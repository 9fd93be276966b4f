#pragma once
// The roadmap G = {milestones, links} of a point robot (paper IV.A), owned by the project so
// that links can be weighted by clearance, validated lazily and pruned during the path query.
#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

namespace softpath::planning {

struct Milestone {
  Eigen::Vector3d position;
  double clearance = 0;  // distance to the nearest obstacle (filled when clearance_weight > 0)
};

struct Link {
  int a = -1, b = -1;
  double length = 0;
  // Dijkstra cost. Builders set weight = (length + q) * (1 + w * s / (c + 1e-3 * s)), where q
  // = RoadmapBuilder::squeezeCost (roadmap.squeeze_weight times the integral of
  // squeeze_radius / clearance - 1 where the clearance is below roadmap.squeeze_radius),
  // w = roadmap.clearance_weight, s = workspace diagonal / 100 (so w is scale free), and c is the
  // smallest obstacle clearance at 5 evenly spaced points of the link, ends included; the 1e-3 s
  // keeps links that graze an obstacle finite. With both weights 0 the weight is the length.
  double weight = 0;
  bool checked = true;   // false for lazy planners until validated
  bool pruned = false;   // removed during the path query (constraints failed along it)
  bool invalid = false;  // found to cross an obstacle when validated lazily
};

class Roadmap {
 public:
  int addMilestone(const Eigen::Vector3d& p, double clearance = 0);
  int addLink(int a, int b, double weight, bool checked = true);  // returns link id
  int numMilestones() const { return static_cast<int>(milestones_.size()); }
  int numLinks() const { return static_cast<int>(links_.size()); }
  const Milestone& milestone(int i) const { return milestones_[i]; }
  const Link& link(int i) const { return links_[i]; }
  const std::vector<Milestone>& milestones() const { return milestones_; }
  const std::vector<Link>& links() const { return links_; }
  // Link id joining a and b that is usable (neither pruned nor invalid), or -1.
  int findLink(int a, int b) const;
  // True when a link between a and b was pruned (or found invalid) during the run.
  bool everRemoved(int a, int b) const;
  // True if a path of usable links joins a and b (unchecked links count, as in lazy planning).
  bool connected(int a, int b) const;
  // Milestones joined to a by usable links, a included (0 for a bad id).
  int componentSize(int a) const;

  // Marks the link between a and b pruned (both directions). Returns false if no link joins
  // them that was not pruned already.
  bool prune(int a, int b);
  // Prunes every usable link whose segment passes within `radius` of p, except the links of
  // milestone `origin` that come nearest to p at `origin` itself (they lead away from p).
  // Returns the (a, b) pairs pruned.
  std::vector<std::pair<int, int>> pruneNear(const Eigen::Vector3d& p, double radius, int origin);
  // Makes the pruned links joining each pair usable again (undoes pruneNear).
  void unprune(const std::vector<std::pair<int, int>>& pairs);
  int numPruned() const;

  // Dijkstra over usable links from `from` to `to`: the milestone ids, or empty if none.
  // `validate(a, b)` is asked for every unchecked link on a candidate path, from `from` on; links
  // it accepts are marked checked, the first one it rejects is marked invalid and the search
  // repeats (lazy PRM). Without `validate`, unchecked links are used as they are. Deterministic:
  // the heap is ordered by (distance, milestone id) and only strict improvements relax.
  std::vector<int> shortestPath(int from, int to,
                                const std::function<bool(int, int)>& validate = {});

 private:
  std::vector<Milestone> milestones_;
  std::vector<Link> links_;
  std::vector<std::vector<int>> adjacency_;  // per milestone: link ids
};

}  // namespace softpath::planning
