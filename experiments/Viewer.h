#pragma once
// `softpath view` and `softpath figures` (docs/viewer.md). view reads a run's output directory
// (result.json, log.csv, rest.obj, frames/, scene.obj, roadmap.json) and writes
// OUT_DIR/viewer.html: one self-contained page with the bundled viewer script (viewer/, built by
// CMake with npm and esbuild) and the run's data inlined, so that it opens from file:// with no
// server. figures drives headless Chromium over that page (viewer/figures.cjs, playwright-core) to
// write PNGs.
#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace softpath::experiments {

// Where the viewer's build products live: softpath-viewer.js (the bundle), figures.cjs and
// node_modules/playwright-core. Looked for in $SOFTPATH_VIEWER_DIR, then beside an installed
// executable (<prefix>/share/softpath, the executable in <prefix>/bin), then in the build tree
// the executable was built in. Empty when none holds the bundle.
std::optional<std::filesystem::path> findViewerDir();

// The run's data as inlined into viewer.html (format 1, docs/viewer.md). Throws core::InputError
// when out_dir is not a run's output directory (missing, no rest.obj, no frames, frames that do
// not match rest.obj, malformed files).
nlohmann::json viewerData(const std::filesystem::path& out_dir);

// viewer.html's text: the page, the data and the bundle (a classic script, inlined).
std::string viewerHtml(const nlohmann::json& data, const std::string& bundle_js);

// Writes out_dir/viewer.html (temporary name, then rename) and returns its path. Throws
// core::InputError for bad input, and when the bundle is missing (saying how to build it).
std::filesystem::path writeViewer(const std::filesystem::path& out_dir);

// Serves file on 127.0.0.1:port (0: a free port), printing the URL, until *stop is set. Throws
// core::InputError when the port cannot be bound.
void serveFile(const std::filesystem::path& file, int port, const std::atomic<bool>* stop);

// --frames: comma-separated frame indices (0-based, negative from the end: -1 the last) or
// percentages of the way along the frames (0%, 50%, 100%). Returns indices into [0, frame_count).
std::vector<int> parseFrameList(const std::string& text, int frame_count);

struct ImageSize {
  int width = 0, height = 0;
};
// --size: WIDTHxHEIGHT, each in [16, 8192].
ImageSize parseImageSize(const std::string& text);

// `softpath figures`: writes viewer.html, then OUT_DIR/figures/frame_<step>.png for each chosen
// frame and OUT_DIR/figures/sequence.png with the robot at all of them. Returns the exit code.
// When *stop is set meanwhile, the renderer gets SIGTERM and the exit code is 1.
int writeFigures(const std::filesystem::path& out_dir, const std::string& frames,
                 const std::string& size, const std::atomic<bool>* stop = nullptr);

}  // namespace softpath::experiments
