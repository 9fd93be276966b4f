// `softpath figures`: PNGs of chosen frames, drawn by headless Chromium over viewer.html.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/Error.h"
#include "experiments/Process.h"
#include "experiments/Viewer.h"
#include "experiments/ViewerInternal.h"

extern char** environ;

namespace softpath::experiments {

namespace fs = std::filesystem;
using core::InputError;
using namespace viewer_detail;

namespace {

std::optional<fs::path> findProgram(const std::vector<std::string>& names) {
  const char* path = std::getenv("PATH");
  std::istringstream ps(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(ps, dir, ':');) {
    if (dir.empty()) continue;
    for (const auto& n : names) {
      const fs::path p = fs::path(dir) / n;
      if (access(p.c_str(), X_OK) == 0) return p;
    }
  }
  return std::nullopt;
}

}  // namespace

std::vector<int> parseFrameList(const std::string& text, int frame_count) {
  if (frame_count < 1) throw InputError("--frames: the run has no frames");
  std::vector<int> out;
  std::istringstream ts(text);
  for (std::string tok; std::getline(ts, tok, ',');) {
    tok.erase(0, tok.find_first_not_of(" \t"));
    tok.erase(tok.find_last_not_of(" \t") + 1);
    const std::string where = "--frames '" + text + "': '" + tok + "'";
    if (tok.empty()) throw InputError("--frames '" + text + "': empty entry");
    char* end = nullptr;
    if (tok.back() == '%') {
      const double p = std::strtod(tok.c_str(), &end);
      if (tok.size() < 2 || end != tok.c_str() + tok.size() - 1 || !std::isfinite(p) || p < 0 ||
          p > 100)
        throw InputError(where + ": a percentage must be a number in [0, 100] followed by %");
      out.push_back(static_cast<int>(std::lround(p / 100.0 * (frame_count - 1))));
    } else {
      const long i = std::strtol(tok.c_str(), &end, 10);
      if (end != tok.c_str() + tok.size())
        throw InputError(
            where + ": not a frame index (0-based, negative from the end) or a percentage (50%)");
      const long j = i < 0 ? frame_count + i : i;
      if (j < 0 || j >= frame_count)
        throw InputError(where + ": out of range: the run has " + std::to_string(frame_count) +
                         " frames (0 to " + std::to_string(frame_count - 1) + ")");
      out.push_back(static_cast<int>(j));
    }
  }
  if (out.empty() || text.back() == ',')
    throw InputError("--frames '" + text + "': no frames given, or an empty entry");
  return out;
}

ImageSize parseImageSize(const std::string& text) {
  ImageSize s;
  char x = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &extra) != 3 ||
      (x != 'x' && x != 'X'))
    throw InputError("--size '" + text + "': expected WIDTHxHEIGHT, e.g. 1200x800");
  if (s.width < 16 || s.height < 16 || s.width > 8192 || s.height > 8192)
    throw InputError("--size '" + text + "': each side must be in [16, 8192] pixels");
  return s;
}

int writeFigures(const fs::path& out_dir, const std::string& frames, const std::string& size,
                 const std::atomic<bool>* stop) {
  const ImageSize sz = parseImageSize(size);
  const fs::path html = writeViewer(out_dir);
  const auto frames_found = listFrames(out_dir / "frames");
  const std::vector<int> chosen = parseFrameList(frames, static_cast<int>(frames_found.size()));
  const auto dir = findViewerDir();  // writeViewer found it
  const fs::path script = *dir / "figures.cjs";
  const fs::path modules = *dir / "node_modules";
  std::error_code ec;
  if (!fs::exists(script, ec) || !fs::exists(modules / "playwright-core", ec))
    throw InputError((*dir).string() + ": figures.cjs or node_modules/playwright-core missing; " +
                     kBuildHint);
  const auto node = findProgram({"node", "nodejs"});
  if (!node)
    throw InputError(
        "softpath figures needs Node.js: apt-get install nodejs (or bash scripts/install-deps.sh)");
  std::string chromium;
  if (const char* env = std::getenv("SOFTPATH_CHROMIUM"))
    chromium = env;
  else if (access("/usr/bin/chromium", X_OK) == 0)
    chromium = "/usr/bin/chromium";
  else if (const auto c = findProgram({"chromium", "chromium-browser"}))
    chromium = c->string();
  if (chromium.empty() || access(chromium.c_str(), X_OK) != 0)
    throw InputError(
        "softpath figures needs Chromium: apt-get install chromium (or bash "
        "scripts/install-deps.sh)" +
        std::string(chromium.empty() ? "" : "; not executable: " + chromium));
  const fs::path fig_dir = out_dir / "figures";
  fs::create_directories(fig_dir, ec);
  if (ec) throw InputError(fig_dir.string() + ": cannot create: " + ec.message());
  std::string idx, steps;
  for (int i : chosen) {
    if (!idx.empty()) idx += ',', steps += ',';
    idx += std::to_string(i);
    steps += std::to_string(frames_found[static_cast<std::size_t>(i)].first);
  }
  std::vector<std::string> args = {
      node->string(), script.string(),
      "--html",       fs::absolute(html).string(),
      "--out",        fs::absolute(fig_dir).string(),
      "--frames",     idx,
      "--steps",      steps,
      "--size",       std::to_string(sz.width) + "x" + std::to_string(sz.height),
      "--chromium",   chromium};
  SpawnSpec spec;
  spec.argv = std::move(args);
  spec.stdin_null = false;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "NODE_PATH=", 10) != 0) spec.environment.emplace_back(*e);
  spec.environment.push_back("NODE_PATH=" + modules.string());
  const pid_t pid = spawnProcess(spec);
  if (pid < 0) throw std::runtime_error("cannot start " + node->string());
  const int status = waitForProcess(pid, stop);
  if (stop && stop->load()) {
    std::fprintf(stderr, "interrupted: %s is complete, figures in %s may be missing\n",
                 html.string().c_str(), fig_dir.string().c_str());
    return 1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status) == 0 ? 0 : (WEXITSTATUS(status) == 2 ? 2 : 1);
  return 1;
}

}  // namespace softpath::experiments
