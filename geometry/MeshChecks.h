#pragma once
// Checks of a mesh file made before a library reader reads it, where the reader would take a bad
// value silently, read past an array or allocate without bound (the readers in MeshReaders.h run
// them). Each throws core::InputError naming the file, and the line where there is one.
#include <cstddef>
#include <cstdint>
#include <string>

namespace softpath::geometry {

// An OBJ face index beyond the file's vertices, or beyond what an index can hold: CGAL's reader
// wraps 4294967297 to 1, and the mesh then reads as merely "not closed".
void checkObjFaceIndices(const std::string& path);

// CGAL's readers only return false; for OBJ, the common hand-edited format, the first line that
// CGAL would stumble on, so that the message can point at it. "" if nothing is found.
std::string diagnoseObj(const std::string& path);

// The OFF header's keyword and counts against the file's size, then every vertex and face line
// against what CGAL's OFF reader takes from it unchecked (OffChecks.cpp).
void checkOffFile(const std::string& path, std::uintmax_t fileSize);

// The PLY header's elements and property types, then every list's size against the bytes left
// in the file (PlyChecks.cpp).
void checkPlyFile(const std::string& path, std::uintmax_t fileSize);

// A NaN or infinite corner in a binary STL file: CGAL's reader de-duplicates corners through a
// std::map, where a NaN compares equal to everything and silently becomes some other vertex.
void checkBinaryStlFinite(const std::string& path, std::uintmax_t fileSize);

// A COLLADA or glTF (and GLB) file's declared counts, byte lengths and index lists against its
// size, before Assimp allocates by them (SceneFileChecks.cpp); other files pass.
void checkSceneFile(const std::string& path, std::uintmax_t fileSize);

// A vertex coordinate beyond +-core::kMaxCoordinate (InputLimits.h).
void checkCoordinate(const std::string& path, std::size_t vertex, double x, double y, double z);

// Throws the message for a header that declares `what` (e.g. "8 vertices and 12 faces"), more
// than a file of `fileSize` bytes can hold.
[[noreturn]] void throwCountsBeyondFile(const std::string& path, const std::string& what,
                                        std::uintmax_t fileSize);

}  // namespace softpath::geometry
