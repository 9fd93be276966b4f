#include "planning/Roadmap.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace softpath::planning {

namespace {

bool usable(const Link& l) { return !l.pruned && !l.invalid; }

// Union-find with path halving; ranks are unnecessary at roadmap sizes.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

int Roadmap::addMilestone(const Eigen::Vector3d& p, double clearance) {
  milestones_.push_back({p, clearance});
  adjacency_.emplace_back();
  return numMilestones() - 1;
}

int Roadmap::addLink(int a, int b, double weight, bool checked) {
  if (a < 0 || b < 0 || a >= numMilestones() || b >= numMilestones() || a == b)
    throw std::invalid_argument("Roadmap::addLink: bad milestone pair " + std::to_string(a) + ", " +
                                std::to_string(b));
  Link l;
  l.a = a;
  l.b = b;
  l.length = (milestones_[a].position - milestones_[b].position).norm();
  l.weight = weight;
  l.checked = checked;
  links_.push_back(l);
  const int id = numLinks() - 1;
  adjacency_[a].push_back(id);
  adjacency_[b].push_back(id);
  return id;
}

int Roadmap::findLink(int a, int b) const {
  if (a < 0 || b < 0 || a >= numMilestones() || b >= numMilestones()) return -1;
  const int from = adjacency_[a].size() <= adjacency_[b].size() ? a : b;
  const int other = from == a ? b : a;
  for (int id : adjacency_[from]) {
    const Link& l = links_[id];
    if (usable(l) && (l.a == other || l.b == other)) return id;
  }
  return -1;
}

bool Roadmap::connected(int a, int b) const {
  if (a < 0 || b < 0 || a >= numMilestones() || b >= numMilestones()) return false;
  std::vector<int> parent(milestones_.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Link& l : links_)
    if (usable(l)) parent[findRoot(parent, l.a)] = findRoot(parent, l.b);
  return findRoot(parent, a) == findRoot(parent, b);
}

int Roadmap::componentSize(int a) const {
  if (a < 0 || a >= numMilestones()) return 0;
  std::vector<int> parent(milestones_.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Link& l : links_)
    if (usable(l)) parent[findRoot(parent, l.a)] = findRoot(parent, l.b);
  const int root = findRoot(parent, a);
  int size = 0;
  for (int i = 0; i < numMilestones(); ++i) size += findRoot(parent, i) == root;
  return size;
}

bool Roadmap::everRemoved(int a, int b) const {
  if (a < 0 || b < 0 || a >= numMilestones() || b >= numMilestones()) return false;
  for (int id : adjacency_[a]) {
    const Link& l = links_[id];
    if ((l.pruned || l.invalid) && ((l.a == a && l.b == b) || (l.a == b && l.b == a))) return true;
  }
  return false;
}

bool Roadmap::prune(int a, int b) {
  if (a < 0 || b < 0 || a >= numMilestones() || b >= numMilestones()) return false;
  bool any = false;
  for (int id : adjacency_[a]) {
    Link& l = links_[id];
    if (!l.pruned && ((l.a == a && l.b == b) || (l.a == b && l.b == a))) {
      l.pruned = true;
      any = true;
    }
  }
  return any;
}

std::vector<std::pair<int, int>> Roadmap::pruneNear(const Eigen::Vector3d& p, double radius,
                                                    int origin) {
  std::vector<std::pair<int, int>> pruned;
  for (Link& l : links_) {
    if (l.pruned || l.invalid) continue;
    const Eigen::Vector3d a = milestones_[l.a].position, ab = milestones_[l.b].position - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if ((a + t * ab - p).norm() >= radius) continue;
    if ((t == 0.0 && l.a == origin) || (t == 1.0 && l.b == origin)) continue;
    l.pruned = true;
    pruned.emplace_back(l.a, l.b);
  }
  return pruned;
}

void Roadmap::unprune(const std::vector<std::pair<int, int>>& pairs) {
  for (const auto& [a, b] : pairs)
    for (int id : adjacency_[a]) {
      Link& l = links_[id];
      if ((l.a == a && l.b == b) || (l.a == b && l.b == a)) l.pruned = false;
    }
}

int Roadmap::numPruned() const {
  return static_cast<int>(
      std::count_if(links_.begin(), links_.end(), [](const Link& l) { return l.pruned; }));
}

std::vector<int> Roadmap::shortestPath(int from, int to,
                                       const std::function<bool(int, int)>& validate) {
  const int n = numMilestones();
  if (from < 0 || to < 0 || from >= n || to >= n)
    throw std::out_of_range("Roadmap::shortestPath: milestone id out of range");
  if (from == to) return {from};

  constexpr double kInf = std::numeric_limits<double>::infinity();
  using Entry = std::pair<double, int>;  // (distance, milestone): ties pop the smaller id
  std::vector<double> dist(n);
  std::vector<int> via(n);  // link id that reached each milestone
  std::vector<char> done(n);
  for (;;) {
    std::fill(dist.begin(), dist.end(), kInf);
    std::fill(via.begin(), via.end(), -1);
    std::fill(done.begin(), done.end(), 0);
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
    dist[from] = 0;
    heap.push({0.0, from});
    while (!heap.empty()) {
      const auto [d, u] = heap.top();
      heap.pop();
      if (done[u]) continue;
      done[u] = 1;
      if (u == to) break;
      for (int id : adjacency_[u]) {
        const Link& l = links_[id];
        if (!usable(l)) continue;
        const int v = l.a == u ? l.b : l.a;
        const double nd = d + l.weight;
        if (nd < dist[v]) {
          dist[v] = nd;
          via[v] = id;
          heap.push({nd, v});
        }
      }
    }
    if (!done[to]) return {};

    std::vector<int> path{to};
    std::vector<int> path_links;
    for (int v = to; v != from;) {
      const Link& l = links_[via[v]];
      path_links.push_back(via[v]);
      v = l.a == v ? l.b : l.a;
      path.push_back(v);
    }
    std::reverse(path.begin(), path.end());
    std::reverse(path_links.begin(), path_links.end());
    if (!validate) return path;

    // Lazy checks along the path from the start; stop at the first rejected link and re-plan.
    bool rejected = false;
    for (std::size_t i = 0; i < path_links.size() && !rejected; ++i) {
      Link& l = links_[path_links[i]];
      if (l.checked) continue;
      if (validate(path[i], path[i + 1])) {
        l.checked = true;
      } else {
        l.invalid = true;
        rejected = true;
      }
    }
    if (!rejected) return path;
  }
}

}  // namespace softpath::planning
