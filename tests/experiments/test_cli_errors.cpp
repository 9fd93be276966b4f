// Bad input on the real `softpath` binary: one named test per case. Each case writes its config
// (and meshes) into a fresh folder, runs the command and checks exit code 2 and one message on
// stderr that names the file, the key or line, and says what to change.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// A valid scene without any mesh: a 80-triangle ball above a box; every case spoils one thing.
const char* const kBase = R"(name: cli_case
seed: 1
workspace: {min: [-4, -4, -2], max: [4, 4, 6]}
obstacles:
  - box: {min: [-1, -1, -1], max: [1, 1, 0]}
robot:
  shape:
    icosphere: {radius: 0.5, subdivisions: 1}
  start: [0, 0, 3]
  goal: [2, 2, 1]
  mass: 1.0
  springs: {stiffness: 200.0, damping: 2.0}
simulation:
  dt: 0.0025
  max_steps: 50
output: {frames_every: 0}
)";

// The base config with `key: old` replaced by `key: value` on the first line holding it.
std::string with(const std::string& line_prefix, const std::string& replacement) {
  std::string s = kBase;
  const std::size_t at = s.find(line_prefix);
  if (at == std::string::npos) {
    ADD_FAILURE() << "base config has no " << line_prefix;
    return s;
  }
  const std::size_t end = s.find('\n', at);
  return s.replace(at, end - at, replacement);
}

const char* const kTetraObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

struct Case {
  std::string name;
  // files to write: name -> content (the config is "config.yaml" unless the command says otherwise)
  std::vector<std::pair<std::string, std::string>> files;
  std::string command;              // after the binary; {dir} is the case folder
  std::vector<std::string> expect;  // substrings of stderr: file, key or line, what to do
};

std::string robotMeshConfig(const std::string& mesh) {
  return with("    icosphere: {radius: 0.5, subdivisions: 1}", "    mesh: " + mesh);
}

std::vector<Case> cases() {
  const std::string run = "run {dir}/config.yaml --out {dir}/out --quiet";
  return {
      {"MissingConfigFile", {}, "run {dir}/absent.yaml --quiet", {"absent.yaml", "not found"}},
      {"MissingRobotMeshFile",
       {{"config.yaml", robotMeshConfig("robot.obj")}},
       run,
       {"config.yaml:8", "robot.shape.mesh", "robot.obj", "not found"}},
      {"MissingObstacleMeshFile",
       {{"config.yaml",
         with("  - box: {min: [-1, -1, -1], max: [1, 1, 0]}", "  - mesh: walls.stl")}},
       run,
       {"config.yaml:5", "obstacles[0].mesh", "walls.stl", "not found"}},
      {"MalformedYamlUnclosedList",
       {{"config.yaml", with("  start: [0, 0, 3]", "  start: [0, 0, 3")}},
       run,
       {"config.yaml:", "YAML"}},
      {"MalformedYamlBadIndentation",
       {{"config.yaml", with("  max_steps: 50", "    max_steps: 50")}},
       run,
       {"config.yaml:", "YAML"}},
      // yaml-cpp alone would loop forever here, allocating (tests/fuzz/regressions/config/).
      {"MalformedYamlStrayComma",
       {{"config.yaml", "# a list, not a config\n- a\n,\n"}},
       run,
       {"config.yaml:3", "malformed YAML", "','", "inside [...] or {...}"}},
      {"UnknownKeyWithSuggestion",
       {{"config.yaml", with("  dt: 0.0025", "  dtt: 0.0025")}},
       run,
       {"config.yaml:14", "simulation.dtt", "did you mean", "dt"}},
      {"UnknownSectionWithSuggestion",
       {{"config.yaml", with("output: {frames_every: 0}", "ouptut: {frames_every: 0}")}},
       run,
       {"config.yaml:16", "ouptut", "did you mean", "output"}},
      {"UnknownKeyOnTheCommandLine",
       {{"config.yaml", kBase}},
       run + " --set simulation.integrater=explicit",
       {"--set simulation.integrater", "did you mean", "simulation.integrator"}},
      {"DuplicateKey",
       {{"config.yaml", with("  max_steps: 50", "  max_steps: 50\n  max_steps: 60")}},
       run,
       {"config.yaml:16", "simulation.max_steps", "duplicate"}},
      {"WrongTypeStringForNumber",
       {{"config.yaml", with("  dt: 0.0025", "  dt: fast")}},
       run,
       {"config.yaml:14", "simulation.dt", "number", "fast"}},
      {"WrongTypeVectorLength",
       {{"config.yaml", with("  start: [0, 0, 3]", "  start: [0, 3]")}},
       run,
       {"config.yaml:9", "robot.start", "3"}},
      {"WrongTypeFractionalInteger",
       {{"config.yaml", with("  max_steps: 50", "  max_steps: 50.5")}},
       run,
       {"config.yaml:15", "simulation.max_steps", "integer"}},
      {"NanMass",
       {{"config.yaml", with("  mass: 1.0", "  mass: .nan")}},
       run,
       {"config.yaml:11", "robot.mass", "finite"}},
      {"InfiniteStiffness",
       {{"config.yaml", with("  springs:", "  springs: {stiffness: .inf, damping: 2.0}")}},
       run,
       {"config.yaml:12", "robot.springs.stiffness", "finite"}},
      {"NegativeMass",
       {{"config.yaml", with("  mass: 1.0", "  mass: -1")}},
       run,
       {"config.yaml:11", "robot.mass", "positive", "-1"}},
      {"ZeroMass",
       {{"config.yaml", with("  mass: 1.0", "  mass: 0")}},
       run,
       {"config.yaml:11", "robot.mass", "positive"}},
      {"NegativeStiffness",
       {{"config.yaml", with("  springs:", "  springs: {stiffness: -200, damping: 2.0}")}},
       run,
       {"config.yaml:12", "robot.springs.stiffness", "positive"}},
      {"ZeroStiffness",
       {{"config.yaml", with("  springs:", "  springs: {stiffness: 0, damping: 2.0}")}},
       run,
       {"config.yaml:12", "robot.springs.stiffness", "positive"}},
      {"ZeroDt",
       {{"config.yaml", with("  dt: 0.0025", "  dt: 0")}},
       run,
       {"config.yaml:14", "simulation.dt", "positive"}},
      {"NegativeDt",
       {{"config.yaml", with("  dt: 0.0025", "  dt: -0.001")}},
       run,
       {"config.yaml:14", "simulation.dt", "positive"}},
      {"InfiniteDt",
       {{"config.yaml", with("  dt: 0.0025", "  dt: .inf")}},
       run,
       {"config.yaml:14", "simulation.dt", "finite"}},
      {"ZeroRobotRadius",
       {{"config.yaml", with("    icosphere:", "    icosphere: {radius: 0, subdivisions: 1}")}},
       run,
       {"config.yaml:8", "robot.shape.icosphere.radius", "positive"}},
      {"NegativeCylinderRadius",
       {{"config.yaml", with("    icosphere:", "    cylinder: {radius: -0.5, length: 2}")}},
       run,
       {"config.yaml:8", "robot.shape.cylinder.radius", "positive"}},
      {"NanObstacleRadius",
       {{"config.yaml",
         with("  - box: {min: [-1, -1, -1], max: [1, 1, 0]}", "  - sphere: {radius: .nan}")}},
       run,
       {"config.yaml:5", "obstacles[0].sphere.radius", "finite"}},
      {"DtBeyondTheExplicitStabilityLimit",
       {{"config.yaml", with("  dt: 0.0025", "  dt: 0.05\n  integrator: explicit")}},
       run,
       {"config.yaml:14", "simulation.dt", "explicit", "stability limit", "implicit_euler"}},
      {"WorkspaceMinEqualsMax",
       {{"config.yaml", with("workspace:", "workspace: {min: [-4, -4, 6], max: [4, 4, 6]}")}},
       run,
       {"config.yaml:3", "workspace", "must be less than"}},
      {"WorkspaceMinAboveMax",
       {{"config.yaml", with("workspace:", "workspace: {min: [4, -4, -2], max: [-4, 4, 6]}")}},
       run,
       {"config.yaml:3", "workspace", "must be less than"}},
      {"StartOutsideTheWorkspace",
       {{"config.yaml", with("  start: [0, 0, 3]", "  start: [0, 0, 30]")}},
       run,
       {"config.yaml:9", "robot.start", "outside the workspace"}},
      {"GoalOutsideTheWorkspace",
       {{"config.yaml", with("  goal: [2, 2, 1]", "  goal: [-9, 2, 1]")}},
       run,
       {"config.yaml:10", "robot.goal", "outside the workspace"}},
      {"StartInsideAnObstacle",
       {{"config.yaml", with("  start: [0, 0, 3]", "  start: [0, 0, -0.5]")}},
       run,
       {"config.yaml:9", "robot.start", "inside an obstacle", "move the start"}},
      {"GoalInsideAnObstacle",
       {{"config.yaml", with("  goal: [2, 2, 1]", "  goal: [0.5, 0.5, -0.5]")}},
       run,
       {"config.yaml:10", "robot.goal", "inside an obstacle", "move the goal"}},
      {"RobotMeshOpen",
       {{"config.yaml", robotMeshConfig("open.obj")},
        {"open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n"}},
       run,
       {"config.yaml:8", "open.obj", "robot.shape.mesh", "closed"}},
      {"RobotMeshNonManifold",
       {{"config.yaml", robotMeshConfig("bowtie.obj")},
        {"bowtie.obj",
         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 3 0 0\nv 4 0 0\nv 3 1 0\n"
         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 2 3 5\nf 2 5 6\n"}},
       run,
       {"config.yaml:8", "bowtie.obj", "robot.shape.mesh", "manifold"}},
      {"RobotMeshSelfIntersecting",
       {{"config.yaml", robotMeshConfig("dent.obj")},
        // A cube with one corner pushed through the opposite corner: one closed surface crossing
        // itself.
        {"dent.obj",
         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv -0.5 -0.5 -0.5\nv 0 1 1\n"
         "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 "
         "7\nf 4 1 5\nf 4 5 8\n"}},
       run,
       {"config.yaml:8", "dent.obj", "robot.shape.mesh", "self-intersecting"}},
      {"RobotMeshEmpty",
       {{"config.yaml", robotMeshConfig("empty.obj")}, {"empty.obj", ""}},
       run,
       {"config.yaml:8", "empty.obj", "robot.shape.mesh", "empty"}},
      {"RobotMeshNanVertex",
       {{"config.yaml", robotMeshConfig("nan.obj")},
        {"nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"}},
       run,
       {"config.yaml:8", "nan.obj", "robot.shape.mesh", "non-finite"}},
      {"RobotMeshBinaryRenamedObj",
       {{"config.yaml", robotMeshConfig("model.obj")},
        {"model.obj", std::string("\x7f"
                                  "ELF\x02\x01\x01\0\0\0\xff\xfe\x10",
                                  13)}},
       run,
       {"config.yaml:8", "model.obj", "robot.shape.mesh", "not OBJ text"}},
      {"ObstacleMeshWithoutTriangles",
       {{"config.yaml",
         with("  - box: {min: [-1, -1, -1], max: [1, 1, 0]}", "  - mesh: points.off")},
        {"points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"}},
       run,
       {"config.yaml:5", "points.off", "obstacles[0].mesh", "no faces"}},
      {"SweepUnknownParameterPath",
       {{"config.yaml", kBase},
        {"sweep.yaml",
         "name: s\nbase: config.yaml\nparameters:\n  simulation.dtt: [0.001, 0.002]\n"}},
       "sweep {dir}/sweep.yaml --out {dir}/out --quiet",
       {"sweep.yaml:4", "simulation.dtt", "did you mean", "simulation.dt"}},
      {"SweepShardBeyondItsCount",
       {{"config.yaml", kBase}, {"sweep.yaml", "name: s\nbase: config.yaml\nseeds: [1, 2]\n"}},
       "sweep {dir}/sweep.yaml --out {dir}/out --shard 3/2 --quiet",
       {"--shard '3/2'", "K must not exceed N", "1 <= K <= N"}},
      {"SweepZeroJobs",
       {{"config.yaml", kBase}, {"sweep.yaml", "name: s\nbase: config.yaml\nseeds: [1, 2]\n"}},
       "sweep {dir}/sweep.yaml --out {dir}/out --jobs 0 --quiet",
       {"--jobs 0", "at least 1"}},
      {"UnknownMaterialPreset",
       {{"config.yaml", with("  mass: 1.0", "  mass: 1.0\n  material: {preset: ecoflex}")}},
       run,
       {"config.yaml:12", "robot.material.preset", "ecoflex", "ecoflex_00_30"}},
      {"AutoMassWithoutDensity",
       {{"config.yaml", with("  mass: 1.0", "  mass: auto")}},
       run,
       {"config.yaml:11", "robot.mass", "robot.material.density", "preset"}},
      {"ValidateRejectsWhatRunRejects",
       {{"config.yaml", with("  mass: 1.0", "  mass: -1")}},
       "validate {dir}/config.yaml",
       {"config.yaml:11", "robot.mass", "positive"}},
  };
}

struct Output {
  int code = -1;
  std::string err;
};

Output runBinary(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  // A hang is a failure too: 124 from timeout(1), not 2.
  const std::string cmd = "timeout -k 5 120 " + std::string(SOFTPATH_BINARY) + " " + args + " > " +
                          (dir / "stdout.txt").string() + " 2> " + err.string() + " < /dev/null";
  const int status = std::system(cmd.c_str());
  Output out;
  out.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  out.err = s.str();
  return out;
}

class CliBadInput : public ::testing::TestWithParam<Case> {};

TEST_P(CliBadInput, ExitsWithTwoAndAnActionableMessage) {
  const Case& c = GetParam();
  const fs::path dir =
      fs::temp_directory_path() / ("softpath_cli_" + c.name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, text] : c.files) std::ofstream(dir / name, std::ios::binary) << text;
  std::string command = c.command;
  for (std::size_t at; (at = command.find("{dir}")) != std::string::npos;)
    command.replace(at, 5, dir.string());
  const Output out = runBinary(command, dir);
  EXPECT_EQ(out.code, 2) << out.err;
  // One message, starting with "error:", no stack trace or internal error.
  EXPECT_EQ(out.err.rfind("error: ", 0), 0u) << out.err;
  EXPECT_EQ(out.err.find("internal error"), std::string::npos) << out.err;
  for (const std::string& e : c.expect)
    EXPECT_NE(out.err.find(e), std::string::npos) << "no '" << e << "' in: " << out.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "result.json")) << "bad input must run nothing";
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cases, CliBadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.name;
                         });

}  // namespace
