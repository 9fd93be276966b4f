#include "FuzzTargets.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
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
}  // namespace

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
