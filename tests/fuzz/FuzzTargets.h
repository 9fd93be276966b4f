#pragma once
// The entry points the libFuzzer targets (tests/fuzz/targets/) and the regression test
// (test_fuzz_regressions.cpp) share: one input, fed to the real loader or reader. Bad input must
// end in core::InputError; anything else (a crash, another exception, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

namespace softpath::fuzz {

// The bytes as a config file (experiments::parseConfig, mesh paths relative to a scratch folder).
// Returns true when the config was accepted, false on core::InputError.
bool loadConfigBytes(const std::uint8_t* data, std::size_t size);

// The bytes as a mesh file with extension `ext` (".obj", ".off", ".stl", ".ply", ".dae", ".glb"),
// read by geometry::loadMesh as an obstacle and then as a robot. Returns true when both accepted
// it.
bool loadMeshBytes(const std::uint8_t* data, std::size_t size, const std::string& ext);

// The bytes as a run's result.json (and again as its roadmap.json) for `softpath view`
// (experiments::viewerData), beside a valid rest.obj and frame. Returns true when accepted.
bool loadViewerJsonBytes(const std::uint8_t* data, std::size_t size);

// The bytes as a run's rest.obj, only frame and scene.obj for `softpath view`.
bool loadViewerObjBytes(const std::uint8_t* data, std::size_t size);

// The bytes as a sweep file over a small valid base config (experiments::loadSweep, which checks
// every run's config). Returns true when accepted.
bool loadSweepBytes(const std::uint8_t* data, std::size_t size);

}  // namespace softpath::fuzz
