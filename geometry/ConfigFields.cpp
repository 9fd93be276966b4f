#include "geometry/ConfigFields.h"

namespace softpath::geometry {

using core::Bound;
using core::BoxObstacleConfig;
using core::CupObstacleConfig;
using core::FieldTable;
using core::MeshObstacleConfig;
using core::RobotShapeConfig;
using core::RodShapeConfig;
using core::SphereObstacleConfig;

const FieldTable<MeshObstacleConfig>& meshObstacleFields() {
  using M = MeshObstacleConfig;
  static const FieldTable<M> table{
      "obstacles[]",
      "One obstacle: exactly one of `mesh`, `sphere`, `box`, `cup`.",
      {
          core::fileField<M>("mesh", &M::mesh,
                             "A triangle mesh file: OBJ, OFF, STL, PLY, or through Assimp COLLADA, "
                             "glTF/GLB, 3DS, FBX and "
                             "the rest it imports (usage.md#mesh-files)."),
          core::numberField<M>("scale", &M::scale, Bound::Positive, "",
                               "Uniform scale applied to the mesh (mesh obstacles only)."),
          core::vectorField<M>(
              "translate", &M::translate, "L",
              "Translation applied after scaling and rotation (mesh obstacles only)."),
          core::vectorField<M>("rotate_deg", &M::rotate_deg, "degrees",
                               "XYZ Euler angles of the rotation (mesh obstacles only)."),
      }};
  return table;
}

const FieldTable<SphereObstacleConfig>& sphereObstacleFields() {
  using S = SphereObstacleConfig;
  static const FieldTable<S> table{
      "obstacles[].sphere",
      "An icosphere obstacle.",
      {
          core::vectorField<S>("center", &S::center, "L", "Centre."),
          core::numberField<S>("radius", &S::radius, Bound::Positive, "L", "Radius."),
          core::integerField<S>("subdivisions", &S::subdivisions, 0, 6,
                                "Icosahedron subdivisions: 20·4^s faces."),
      }};
  return table;
}

const FieldTable<BoxObstacleConfig>& boxObstacleFields() {
  using B = BoxObstacleConfig;
  static const FieldTable<B> table{
      "obstacles[].box",
      "An axis-aligned box obstacle.",
      {
          core::vectorField<B>("min", &B::min, "L", "Lower corner."),
          core::vectorField<B>("max", &B::max, "L",
                               "Upper corner; greater than `min` in every coordinate."),
      }};
  return table;
}

const FieldTable<CupObstacleConfig>& cupObstacleFields() {
  using C = CupObstacleConfig;
  static const FieldTable<C> table{
      "obstacles[].cup",
      "A cup: a closed solid of revolution about +z whose rim is narrower than its cavity.",
      {
          core::vectorField<C>("base_center", &C::base_center, "L", "Centre of the bottom face."),
          core::numberField<C>("outer_radius", &C::outer_radius, Bound::Positive, "L",
                               "Outer radius of the wall."),
          core::numberField<C>("rim_radius", &C::rim_radius, Bound::Positive, "L",
                               "Inner radius of the opening; less than `cavity_radius`."),
          core::numberField<C>(
              "cavity_radius", &C::cavity_radius, Bound::Positive, "L",
              "Inner radius of the cavity below the rim; less than `outer_radius`."),
          core::numberField<C>("height", &C::height, Bound::Positive, "L", "Total height."),
          core::numberField<C>(
              "wall", &C::wall, Bound::Positive, "L",
              "Floor thickness and scale of the rim lip height; less than half the height."),
          core::integerField<C>("segments", &C::segments, 3, kMaxSegments,
                                "Segments around the axis (12 faces per segment)."),
      }};
  return table;
}

const FieldTable<RobotShapeConfig>& icosphereShapeFields() {
  using R = RobotShapeConfig;
  static const FieldTable<R> table{
      "robot.shape.icosphere",
      "A subdivided icosahedron projected on a sphere.",
      {
          core::numberField<R>("radius", &R::radius, Bound::Positive, "L", "Radius; this is R."),
          core::integerField<R>("subdivisions", &R::subdivisions, 0, 6,
                                "Subdivisions: 20·4^s faces."),
      }};
  return table;
}

const FieldTable<RobotShapeConfig>& cylinderShapeFields() {
  using R = RobotShapeConfig;
  static const FieldTable<R> table{
      "robot.shape.cylinder",
      "A closed cylinder with fanned end caps, centred on its centroid.",
      {
          core::numberField<R>("radius", &R::radius, Bound::Positive, "L", "Radius; this is R."),
          core::numberField<R>("length", &R::length, Bound::Positive, "L",
                               "Length along the axis."),
          core::integerField<R>("segments", &R::segments, 3, kMaxSegments,
                                "Vertices around each ring."),
          core::integerField<R>("rings", &R::rings, 2, kMaxSegments,
                                "Vertex rings along the length."),
          core::booleanField<R>(
              "round_ends", &R::round_ends,
              "Hemispherical ends instead of flat caps: the same mesh (same vertex and face "
              "counts) laid out as a capsule of the same overall length (needs length ≥ 2 "
              "radius). A flat end pressed against an opening narrower than itself only crushes "
              "its rim; a round end is pushed into the middle of the opening."),
          core::vectorField<R>("axis", &R::axis, "",
                               "Direction of the axis (any length, not zero)."),
      }};
  return table;
}

const FieldTable<RobotShapeConfig>& meshShapeFields() {
  using R = RobotShapeConfig;
  static const FieldTable<R> table{
      "robot.shape",
      "The rest shape: exactly one of `icosphere`, `cylinder`, `mesh`, `rod` (default: an "
      "icosphere).",
      {
          core::fileField<R>(
              "mesh", &R::mesh,
              "A closed, outward-oriented triangle mesh file: OBJ, OFF, STL, PLY, or through "
              "Assimp "
              "COLLADA, glTF/GLB, 3DS, FBX and the rest it imports (usage.md#mesh-files)."),
      }};
  return table;
}

const FieldTable<RodShapeConfig>& rodShapeFields() {
  using R = RodShapeConfig;
  static const FieldTable<R> table{
      "robot.shape.rod",
      "An open rod (docs/rods.md): a chain of `segments` equal segments, straight at rest along "
      "`axis` with its mass centroid at `robot.start`, a stretch spring on every segment and a "
      "bending hinge at every interior node; its mass is `robot.mass`. It has no volume: no "
      "gas, `volume.method: global_nlopt` and `simulation.refactor: never` are refused. The path "
      "force pulls its tip (the end `axis` points to) and the rest follows.",
      {
          core::numberField<R>("length", &R::length, Bound::Positive, "L", "Length at rest."),
          core::numberField<R>("radius", &R::radius, Bound::Positive, "L",
                               "Radius of the round cross-section; this is R for the auto lengths "
                               "(docs/rods.md#auto-lengths) and the bending strain is radius × "
                               "curvature."),
          core::integerField<R>("segments", &R::segments, 2, kMaxSegments,
                                "Segments along the length: a finer rod of the same material is "
                                "the same rod."),
          core::vectorField<R>("axis", &R::axis, "",
                               "Direction from the tail to the leading tip (any length, not "
                               "zero)."),
          core::numberField<R>("stretch_stiffness", &R::stretch_stiffness, Bound::Positive, "N",
                               "EA: each segment of rest length h is a spring of k = EA / h."),
          core::numberField<R>(
              "bending_stiffness", &R::bending_stiffness, Bound::Positive, "N·L²",
              "EI: the discrete elastic rod's bending energy EI / (2 l) · |κb|² at each interior "
              "node (l its Voronoi length)."),
      }};
  return table;
}

const FieldTable<core::MotionConfig>& velocityMotionFields() {
  using M = core::MotionConfig;
  static const FieldTable<M> table{
      "obstacles[].motion",
      "Scripted rigid motion (docs/moving-obstacles.md): a constant velocity and angular "
      "velocity, or `keyframes`. Absent: the obstacle is static.",
      {
          core::vectorField<M>("velocity", &M::velocity, "L/s",
                               "Constant velocity (not with `keyframes`)."),
          core::vectorField<M>("angular_velocity", &M::angular_velocity_deg, "degrees/s",
                               "Constant angular velocity, axis times rate, about `pivot` (not "
                               "with `keyframes`)."),
          core::vectorField<M>("pivot", &M::pivot, "L",
                               "Centre of the rotation at t = 0 (not with `keyframes`)."),
      }};
  return table;
}

const FieldTable<core::MotionConfig>& keyframedMotionFields() {
  using M = core::MotionConfig;
  static const FieldTable<M> table{
      "obstacles[].motion",
      "",
      {
          core::numberField<M>("period", &M::period, Bound::NonNegative, "s",
                               "Keyframes only: the pose at t is the pose at t mod period, so the "
                               "motion repeats forever (every keyframe's t in [0, period]; end "
                               "on the first pose for a smooth loop); 0: the last pose is held."),
      }};
  return table;
}

const FieldTable<core::MotionKeyframe>& keyframeFields() {
  using K = core::MotionKeyframe;
  static const FieldTable<K> table{
      "obstacles[].motion.keyframes[]",
      "A pose of the obstacle at time t: translation linear and rotation slerped (the shorter "
      "way) between neighbours, held before the first and after the last.",
      {
          core::required(core::numberField<K>("t", &K::t, Bound::Any, "s",
                                              "Time; greater than the previous keyframe's.")),
          core::vectorField<K>("translation", &K::translation, "L",
                               "Translation applied after the rotation."),
          core::vectorField<K>("rotation", &K::rotation_deg, "degrees",
                               "Rotation about the origin as a rotation vector: axis times "
                               "angle in degrees."),
      }};
  return table;
}

}  // namespace softpath::geometry
