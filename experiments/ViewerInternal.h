#pragma once
// Internal to `softpath view` and `softpath figures` (Viewer.cpp, ViewerServe.cpp,
// ViewerFigures.cpp): what the page builder shares with the server and the figure renderer.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace softpath::experiments::viewer_detail {

// How to build the viewer bundle, for the messages that find it missing.
extern const char* const kBuildHint;

// A file's bytes; throws core::InputError naming it when it cannot be read.
std::string readFile(const std::filesystem::path& p);

// A run's frames/frame_<step>.obj files, sorted by step; throws core::InputError for a step no
// run can write.
std::vector<std::pair<int, std::filesystem::path>> listFrames(const std::filesystem::path& dir);

}  // namespace softpath::experiments::viewer_detail
