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
#include "experiments/ConfigInternal.h"
#include "planning/ConfigFields.h"
#include "solvers/ConfigFields.h"

namespace softpath::experiments {
namespace {

std::string integerType(long long lo, long long hi) {
  if (hi == INT_MAX && lo == 1) return "integer > 0";
  if (hi == INT_MAX && lo == 0) return "integer ≥ 0";
  return "integer " + std::to_string(lo) + " .. " + std::to_string(hi);
}

std::string code(const std::string& s) { return "`" + s + "`"; }

// A default as the page writes it: names, numbers and booleans in code spans.
std::string defaultText(const config_detail::OrderedJson& v) {
  return code(v.is_string() ? v.get<std::string>() : v.dump());
}

template <class S>
std::string table(const core::FieldTable<S>& t) {
  // The defaults as the loader writes them back (core/Config.h's initial values).
  const config_detail::OrderedJson defaults = config_detail::tableJson(S{}, t);
  std::string out = "| key | type | default | meaning |\n|---|---|---|---|\n";
  out += "| " + code(t.path) + " | map | | " + t.doc + " |\n";
  for (const core::Field<S>& f : t.fields) {
    std::string type;
    const std::string unit = f.unit.empty() ? "" : " [" + f.unit + "]";
    if (std::holds_alternative<double S::*>(f.member)) {
      type = core::boundWords(f.bound).reference + unit + (f.allow_auto ? " or `auto`" : "");
    } else if (std::holds_alternative<int S::*>(f.member)) {
      type = integerType(f.lo, f.hi) + unit;
    } else if (std::holds_alternative<bool S::*>(f.member)) {
      type = "boolean";
    } else if (f.choices) {
      for (const auto& name : f.choices()) type += (type.empty() ? "" : " \\| ") + code(name);
    } else {
      type = "string";
    }
    out += "| " + code(t.path + "." + f.name) + " | " + type + " | " +
           defaultText(defaults[f.name]) + " | " + f.doc + " |\n";
  }
  return out;
}

const std::map<std::string, std::function<std::string()>>& generators() {
  static const std::map<std::string, std::function<std::string()>> g = {
      {"robot.springs", [] { return table(core::springsFields()); }},
      {"robot.pressure", [] { return table(core::pressureFields()); }},
      {"robot.limits", [] { return table(core::limitsFields()); }},
      {"roadmap", [] { return table(planning::roadmapFields()); }},
      {"simulation", [] { return table(planning::simulationFields()); }},
      {"volume", [] { return table(solvers::volumeFields()); }},
      {"contact", [] { return table(solvers::contactFields()); }},
      {"output", [] { return table(core::outputFields()); }},
  };
  return g;
}

const char* const kEnd = "<!-- end generated -->";

}  // namespace

std::vector<std::string> referenceSections() {
  return {"robot.springs", "robot.pressure", "robot.limits", "roadmap",
          "simulation",    "volume",         "contact",      "output"};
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
