#pragma once
// Checks of a mesh file made before CGAL reads it, where CGAL's readers would take a bad value
// silently (MeshIO.cpp).
#include <string>

namespace softpath::geometry {

// An OBJ face index beyond the file's vertices, or beyond what an index can hold: CGAL's reader
// wraps 4294967297 to 1, and the mesh then reads as merely "not closed". Throws InputError naming
// the line.
void checkObjFaceIndices(const std::string& path);

// A vertex coordinate beyond +-core::kMaxCoordinate (InputLimits.h). Throws InputError naming the
// vertex.
void checkCoordinate(const std::string& path, std::size_t vertex, double x, double y, double z);

}  // namespace softpath::geometry
