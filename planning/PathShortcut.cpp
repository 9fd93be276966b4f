#include "planning/PathShortcut.h"

#include <algorithm>
#include <limits>

namespace softpath::planning {

std::vector<int> shortcutPath(Roadmap& roadmap, const std::vector<int>& path,
                              const ShortcutTests& tests) {
  if (path.size() < 3) return path;
  // Clearance of each link of the original path, and the smallest over a stretch of it.
  std::vector<double> link_clearance(path.size() - 1, std::numeric_limits<double>::infinity());
  if (tests.segment_clearance)
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
      link_clearance[k] = tests.segment_clearance(path[k], path[k + 1]);
  auto keepsDistance = [&](std::size_t i, std::size_t j) {
    if (!tests.segment_clearance) return true;
    const double replaced =
        *std::min_element(link_clearance.begin() + i, link_clearance.begin() + j);
    return tests.segment_clearance(path[i], path[j]) >= std::min(replaced, tests.safe_clearance);
  };

  std::vector<int> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t next = i + 1;
    for (std::size_t j = path.size() - 1; j > i + 1; --j) {
      const int a = path[i], b = path[j];
      const bool linked = roadmap.findLink(a, b) >= 0;
      if (!linked && (roadmap.everRemoved(a, b) || !tests.segment_free(a, b))) continue;
      if (!keepsDistance(i, j)) continue;
      if (!linked)
        roadmap.addLink(a, b,
                        (roadmap.milestone(a).position - roadmap.milestone(b).position).norm());
      next = j;
      break;
    }
    out.push_back(path[next]);
    i = next;
  }
  return out;
}

}  // namespace softpath::planning
