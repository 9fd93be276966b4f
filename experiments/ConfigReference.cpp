#include "experiments/ConfigReference.h"

#include <climits>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/ConfigFields.h"
#include "core/Error.h"
#include "core/Files.h"
#include "experiments/ConfigAlternatives.h"
#include "experiments/ConfigFields.h"
#include "experiments/ConfigInternal.h"
#include "experiments/ConfigTableRows.h"
#include "planning/ConfigFields.h"
#include "solvers/ConfigFields.h"

namespace softpath::experiments {
namespace {

using config_detail::alternativeRows;
using config_detail::kTableHeader;
using config_detail::sectionRow;
using config_detail::tableRows;

template <class S>
std::string table(const core::FieldTable<S>& t) {
  return kTableHeader + tableRows(t);
}

const std::map<std::string, std::function<std::string()>>& generators() {
  static const std::map<std::string, std::function<std::string()>> g = {
      {"top level", [] { return kTableHeader + tableRows(topLevelFields(), false); }},
      {"workspace", [] { return table(planning::workspaceFields()); }},
      {"obstacles",
       [] {
         return kTableHeader + sectionRow("obstacles", "list", "`[]`", "The obstacles.") +
                alternativeRows(config_detail::obstacleAlternatives());
       }},
      {"robot", [] { return table(core::robotFields()); }},
      {"robot.shape",
       [] { return kTableHeader + alternativeRows(config_detail::shapeAlternatives()); }},
      {"robot.springs", [] { return table(core::springsFields()); }},
      {"robot.material", [] { return table(core::materialFields()); }},
      {"robot.pressure", [] { return table(core::pressureFields()); }},
      {"robot.limits", [] { return table(core::limitsFields()); }},
      {"roadmap", [] { return table(planning::roadmapFields()); }},
      {"simulation", [] { return table(planning::simulationFields()); }},
      {"volume", [] { return table(solvers::volumeFields()); }},
      {"contact", [] { return table(solvers::contactFields()); }},
      {"contact.friction", [] { return table(solvers::frictionFields()); }},
      {"output", [] { return table(core::outputFields()); }},
  };
  return g;
}

const char* const kEnd = "<!-- end generated -->";

}  // namespace

std::vector<std::string> referenceSections() {
  return {"top level",    "workspace",        "obstacles",      "robot",
          "robot.shape",  "robot.springs",    "robot.material", "robot.pressure",
          "robot.limits", "roadmap",          "simulation",     "volume",
          "contact",      "contact.friction", "output"};
}

std::string referenceTable(const std::string& path) {
  const auto it = generators().find(path);
  if (it == generators().end())
    throw core::InputError("config-reference: no table for '" + path + "'");
  return it->second();
}

std::string updateReference(const std::string& page, std::vector<std::string>& stale) {
  std::string out = page;
  stale.clear();
  for (const auto& path : referenceSections()) {
    const std::string begin = "<!-- generated: " + path + " -->\n";
    const std::size_t a = out.find(begin);
    const std::size_t b = a == std::string::npos ? a : out.find(kEnd, a);
    if (a == std::string::npos || b == std::string::npos)
      throw core::InputError("config-reference: no '" + begin.substr(0, begin.size() - 1) +
                             "' ... '" + kEnd + "' block");
    const std::size_t from = a + begin.size();
    const std::string current = out.substr(from, b - from), fresh = referenceTable(path);
    if (current != fresh) {
      stale.push_back(path);
      out.replace(from, b - from, fresh);
    }
  }
  return out;
}

int configReferenceCommand(const std::string& page_path, bool write) {
  std::ifstream in(page_path, std::ios::binary);
  if (!in) throw core::InputError(page_path + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<std::string> stale;
  const std::string updated = updateReference(text.str(), stale);
  if (stale.empty()) return 0;
  if (write) {
    core::writeFileAtomically(page_path, updated);
    std::printf("%s: regenerated %zu section(s)\n", page_path.c_str(), stale.size());
    return 0;
  }
  for (const auto& s : stale)
    std::fprintf(stderr,
                 "%s: the table of `%s` differs from the field tables; run softpath "
                 "config-reference %s --write\n",
                 page_path.c_str(), s.c_str(), page_path.c_str());
  return 1;
}

}  // namespace softpath::experiments
