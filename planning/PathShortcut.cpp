#include "planning/PathShortcut.h"

namespace softpath::planning {

std::vector<int> shortcutPath(Roadmap& roadmap, const std::vector<int>& path,
                              const std::function<bool(int, int)>& segment_free) {
  if (path.size() < 3) return path;
  std::vector<int> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t next = i + 1;
    for (std::size_t j = path.size() - 1; j > i + 1; --j) {
      const int a = path[i], b = path[j];
      if (roadmap.findLink(a, b) >= 0) {
        next = j;
        break;
      }
      if (roadmap.everRemoved(a, b) || !segment_free(a, b)) continue;
      roadmap.addLink(a, b, (roadmap.milestone(a).position - roadmap.milestone(b).position).norm());
      next = j;
      break;
    }
    out.push_back(path[next]);
    i = next;
  }
  return out;
}

}  // namespace softpath::planning
