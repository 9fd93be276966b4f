#include "experiments/ConfigReference.h"

#include <climits>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/Error.h"
#include "core/Files.h"
#include "experiments/ConfigSections.h"

namespace softpath::experiments {
namespace {

const char* const kEnd = "<!-- end generated -->";

}  // namespace

std::vector<std::string> referenceSections() {
  std::vector<std::string> names;
  for (const auto& s : config_detail::configSections()) names.push_back(s.reference_name);
  return names;
}

std::string referenceTable(const std::string& path) {
  for (const auto& s : config_detail::configSections())
    if (s.reference_name == path) return s.reference();
  throw core::InputError("config-reference: no table for '" + path + "'");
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
