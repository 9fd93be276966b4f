#pragma once
// Limits on YAML text (configs and sweep files), checked before yaml-cpp builds anything from it
// (docs/failure-modes.md#limits): a NUL byte, nesting deeper than kMaxYamlDepth (yaml-cpp
// recurses per level), and aliases that expand to more than kMaxYamlNodes nodes (an alias bomb:
// a few kilobytes that expand to billions; the config is walked expanded).
#include <cstdint>
#include <string>

namespace softpath::experiments {

constexpr int kMaxYamlDepth = 64;
constexpr std::uint64_t kMaxYamlNodes = 1000000;
constexpr std::uintmax_t kMaxYamlBytes = 8 * 1024 * 1024;

// Throws core::InputError naming `source`, the line and the limit.
void checkYamlText(const std::string& source, const std::string& text);

// The file's text after core::readInputFile's checks (a regular file of at most kMaxYamlBytes)
// and checkYamlText. `what` names the file's role: "config file", "sweep file".
std::string readYamlFile(const std::string& path, const std::string& what);

}  // namespace softpath::experiments
