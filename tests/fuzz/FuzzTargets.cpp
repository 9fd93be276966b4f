#include "FuzzTargets.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/Sweep.h"
#include "experiments/Viewer.h"
#include "geometry/MeshIO.h"

namespace softpath::fuzz {

namespace {
namespace fs = std::filesystem;

// One scratch folder per process: fuzzers run one input at a time per process.
const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("softpath_fuzz_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}
void write(const fs::path& p, const std::uint8_t* data, std::size_t size) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}
void write(const fs::path& p, const std::string& text) {
  write(p, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

const char* const kTetra =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

bool viewer(const fs::path& run) {
  try {
    experiments::viewerData(run);
    return true;
  } catch (const core::InputError&) {
    return false;
  }
}
}  // namespace

bool loadViewerJsonBytes(const std::uint8_t* data, std::size_t size) {
  const fs::path run = scratch() / "run_json";
  write(run / "rest.obj", kTetra);
  write(run / "frames" / "frame_000000.obj", kTetra);
  write(run / "result.json", data, size);
  write(run / "roadmap.json", data, size);
  return viewer(run);
}

bool loadViewerObjBytes(const std::uint8_t* data, std::size_t size) {
  const fs::path run = scratch() / "run_obj";
  for (const char* name : {"rest.obj", "frames/frame_000000.obj", "scene.obj"})
    write(run / name, data, size);
  return viewer(run);
}

bool loadSweepBytes(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = scratch() / "sweep";
  write(dir / "base.yaml",
        "name: base\nworkspace: {min: [-2, -2, -2], max: [2, 2, 2]}\nrobot:\n  start: [0, 0, 1]\n  "
        "goal: [0, 0, -1]\n"
        "  shape:\n    icosphere: {radius: 0.3, subdivisions: 0}\n");
  write(dir / "sweep.yaml", data, size);
  try {
    experiments::loadSweep((dir / "sweep.yaml").string());
    return true;
  } catch (const core::InputError&) {
    return false;
  }
}

bool loadConfigBytes(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    experiments::parseConfig(text, "fuzz.yaml", scratch().string());
    return true;
  } catch (const core::InputError&) {
    return false;
  }
}

bool loadMeshBytes(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const fs::path path = scratch() / ("input" + ext);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  bool accepted = true;
  for (geometry::MeshRole role : {geometry::MeshRole::Obstacle, geometry::MeshRole::Robot}) {
    try {
      geometry::loadMesh(path.string(), role);
    } catch (const core::InputError&) {
      accepted = false;
    }
  }
  return accepted;
}

}  // namespace softpath::fuzz
