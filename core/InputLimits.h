#pragma once
// Limits on what a user's file or key can make big (docs/failure-modes.md#limits).
//
// Files whose size and kind the user controls (configs, meshes, a run's output read back by the
// viewer): a path that is not a regular file (a FIFO would hang, /dev/zero never ends) or
// is larger than its limit is refused before anything is read, with a message naming the path
// and the limit (docs/failure-modes.md#limits).
#include <cstdint>
#include <string>
#include <string_view>

namespace softpath::core {

constexpr std::uintmax_t kMiB = 1024 * 1024;

// Coordinates (workspace, start, goal, mesh vertices, obstacles placed) beyond +-1e12: squared
// distances, volumes and the energy bound overflow or lose all precision long before 1e308, and
// no scene needs them (a kilometre in nanometres is 1e12).
constexpr double kMaxCoordinate = 1e12;
// Robot mass: node masses, their moments and mass-weighted centroids overflow near 1e308 / N;
// 1e12 leaves room for any unit (a tonne in milligrams is 1e9).
constexpr double kMaxMass = 1e12;
// And from below: a lumped node mass is the mass times the node's share of the area, which
// underflows to zero for a mass near 1e-308 (a milligram in tonnes is 1e-9).
constexpr double kMinMass = 1e-12;
// The robot's extent: triangle areas and volumes are its square and cube, which underflow below
// about 1e-150, and positions in the workspace lose the robot's scale to rounding when the
// robot is far smaller than the coordinates (a nanometre in metres is 1e-9).
constexpr double kMinRobotExtent = 1e-9;
constexpr double kMinRobotToWorkspace = 1e-9;

// Throws InputError unless `path` is a regular file of at most max_bytes. `what` names the file's
// role in the message ("config file", "mesh file", "result.json").
void checkInputFile(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

// The whole file, after the same checks, made on the opened file itself (no race with a rename).
std::string readInputFile(const std::string& path, std::uintmax_t max_bytes,
                          const std::string& what);

// Throws InputError when JSON text nests arrays and objects deeper than max_depth: the parser and
// the json tree recurse per level, and 100 000 levels overflow the stack.
void checkJsonDepth(std::string_view text, int max_depth, const std::string& path);

}  // namespace softpath::core
