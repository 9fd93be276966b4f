#pragma once
// Closed, outward-oriented triangle meshes of simple solids.
#include "core/Config.h"
#include "core/TriangleMesh.h"

namespace softpath::geometry {

// Icosahedron subdivided `subdivisions` times, projected on the sphere: 20 * 4^s faces
// (s = 2: 162 vertices, 320 faces).
core::TriangleMesh icosphere(double radius, int subdivisions,
                             const Eigen::Vector3d& center = Eigen::Vector3d::Zero());

// Closed cylinder centred at the origin along `axis`: `segments` around, `rings` vertex rings
// along the length (rings >= 2), end caps fanned to a centre vertex each.
// Faces: 2 * segments * (rings - 1) + 2 * segments.
// `round_ends`: the same mesh laid out as a capsule of the same overall length (hemispherical
// ends, length >= 2 radius): the rings are spread evenly along the capsule's profile and the
// centre vertices become its poles. A flat end meets an opening smaller than itself with a rim
// that only crushes; a round one is pushed toward the middle of the opening.
core::TriangleMesh cylinder(double radius, double length, int segments, int rings,
                            const Eigen::Vector3d& axis = Eigen::Vector3d::UnitX(),
                            bool round_ends = false);

// Axis-aligned box, 12 faces.
core::TriangleMesh box(const Eigen::Vector3d& min, const Eigen::Vector3d& max);

// A cup as a closed solid of revolution about +z (see core::CupObstacleConfig): outer wall,
// flat top ring, a rim lip of inner radius rim_radius, a cavity of radius cavity_radius, a floor
// of thickness `wall`. 12 * segments faces (504 for 42 segments).
core::TriangleMesh cup(const core::CupObstacleConfig& c);

}  // namespace softpath::geometry
