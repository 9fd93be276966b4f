#include "experiments/ConfigAlternatives.h"

#include "geometry/ConfigFields.h"

namespace softpath::experiments::config_detail {

const Alternatives<core::ObstacleConfig>& obstacleAlternatives() {
  using O = core::ObstacleConfig;
  static const Alternatives<O> alts{
      "obstacles[]",
      "obstacles",
      "–",
      "One obstacle: exactly one of the four kinds below.",
      {
          alternative<O>(
              "mesh", O::Kind::Mesh, geometry::meshObstacleFields(), true,
              [](auto& o) -> auto& { return o.mesh; }),
          alternative<O>(
              "sphere", O::Kind::Sphere, geometry::sphereObstacleFields(), false,
              [](auto& o) -> auto& { return o.sphere; }),
          alternative<O>(
              "box", O::Kind::Box, geometry::boxObstacleFields(), false,
              [](auto& o) -> auto& { return o.box; }),
          alternative<O>(
              "cup", O::Kind::Cup, geometry::cupObstacleFields(), false,
              [](auto& o) -> auto& { return o.cup; }),
      }};
  return alts;
}

KeySpec motionSpec() {
  std::vector<KeySpec> keys = tableLeaves(geometry::velocityMotionFields());
  for (KeySpec& k : tableLeaves(geometry::keyframedMotionFields())) keys.push_back(std::move(k));
  keys.push_back({"keyframes", tableLeaves(geometry::keyframeFields()), true});
  return {"motion", std::move(keys), false};
}

// Only the keys of the motion's kind, so that the output loads back.
OrderedJson motionJson(const core::MotionConfig& m) {
  if (m.keyframes.empty()) return tableJson(m, geometry::velocityMotionFields());
  OrderedJson j = tableJson(m, geometry::keyframedMotionFields());
  j["keyframes"] = OrderedJson::array();
  for (const core::MotionKeyframe& k : m.keyframes)
    j["keyframes"].push_back(tableJson(k, geometry::keyframeFields()));
  return j;
}

std::string motionRows() {
  return sectionRow("obstacles[].motion", "map", "", geometry::velocityMotionFields().doc) +
         tableRows(geometry::velocityMotionFields(), false) +
         tableRows(geometry::keyframedMotionFields(), false) +
         sectionRow("obstacles[].motion.keyframes", "list", "",
                    "The keyframes, in increasing `t` (at least one).") +
         sectionRow(geometry::keyframeFields().path, "map", "", geometry::keyframeFields().doc) +
         tableRows(geometry::keyframeFields(), false);
}

const Alternatives<core::RobotShapeConfig>& shapeAlternatives() {
  using R = core::RobotShapeConfig;
  auto whole = [](auto& r) -> auto& { return r; };
  static const Alternatives<R> alts{
      "robot.shape",
      "shapes",
      "icosphere",
      "The shape alternative.",
      {
          alternative<R>("icosphere", R::Kind::Icosphere, geometry::icosphereShapeFields(), false,
                         whole),
          alternative<R>("cylinder", R::Kind::Cylinder, geometry::cylinderShapeFields(), false,
                         whole),
          alternative<R>("mesh", R::Kind::Mesh, geometry::meshShapeFields(), true, whole),
          alternative<R>(
              "rod", R::Kind::Rod, geometry::rodShapeFields(), false,
              [](auto& r) -> auto& { return r.rod; }),
      }};
  return alts;
}

}  // namespace softpath::experiments::config_detail
