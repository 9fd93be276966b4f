#include "core/ConfigFields.h"

#include "core/Error.h"
#include "core/MaterialPresets.h"

namespace softpath::core {

bool withinBound(Bound b, double v) {
  switch (b) {
    case Bound::Positive:
      return v > 0.0;
    case Bound::NonNegative:
      return v >= 0.0;
    case Bound::OpenUnit:
      return v > 0.0 && v < 1.0;
    case Bound::Any:
      break;
  }
  return true;
}

BoundWords boundWords(Bound b) {
  switch (b) {
    case Bound::Positive:
      return {"a positive number", "number > 0"};
    case Bound::NonNegative:
      return {"a number >= 0", "number ≥ 0"};
    case Bound::OpenUnit:
      return {"a number strictly between 0 and 1", "number in (0, 1)"};
    case Bound::Any:
      break;
  }
  return {"a number", "number"};
}

std::string boundText(Bound b) { return boundWords(b).message; }

std::string integerText(long long lo, long long hi) {
  if (hi == INT_MAX && lo == 1) return "a positive integer";
  if (hi == INT_MAX && lo == 0) return "an integer >= 0";
  return "an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
}

void failField(const std::string& key, const std::string& what) {
  throw InputError(key + ": " + what);
}

void checkNumber(const std::string& key, double v, Bound b, bool allow_auto) {
  if (allow_auto && isAuto(v)) return;
  if (!std::isfinite(v) || !withinBound(b, v))
    failField(key, "must be " + boundText(b) + (allow_auto ? " or auto" : "") + ", got " +
                       std::to_string(v));
}

const FieldTable<SpringsConfig>& springsFields() {
  static const FieldTable<SpringsConfig> table{
      "robot.springs",
      "Edge springs.",
      {
          numberField<SpringsConfig>("stiffness", &SpringsConfig::stiffness, Bound::Positive,
                                     "1/s², i.e. N/m per kg",
                                     "Stiffness of every edge spring **per unit robot mass**: "
                                     "k_edge = stiffness · `robot.mass`, so a heavier robot keeps "
                                     "the same natural frequencies and the same `dt`."),
          numberField<SpringsConfig>("damping", &SpringsConfig::damping, Bound::NonNegative, "1/s",
                                     "Mass-proportional damping: C = damping · M (the diagonal "
                                     "damping matrix of the paper)."),
          numberField<SpringsConfig>(
              "bending", &SpringsConfig::bending, Bound::NonNegative, "",
              "Extra springs across every edge (between the two opposite vertices of its two "
              "faces) as a fraction of the edge stiffness; they resist folding where pressure "
              "alone cannot. 0 disables them."),
      }};
  return table;
}

const FieldTable<MaterialConfig>& materialFields() {
  static const FieldTable<MaterialConfig> table{
      "robot.material",
      "The skin's material.",
      {
          choiceField<MaterialConfig>(
              "preset", &MaterialConfig::preset, materialPresetChoices,
              "A measured material in SI units (docs/materials.md, with the sources): its "
              "Young's modulus [Pa], Poisson's ratio, density [kg/m³] and a typical thickness [m], "
              "and `model: membrane`. The other keys of this section, when given, override the "
              "preset's values. *none*: no preset."),
          enumField<MaterialConfig>(
              "model", &MaterialConfig::model,
              "*springs*: the paper's mass-spring network, a spring of k_edge on every edge. "
              "*membrane*: one St. Venant-Kirchhoff triangle per face, of the moduli below per "
              "unit area, so that a finer mesh of the same material is the same material; the "
              "edge springs keep their topology at stiffness 0. Bending springs "
              "(`robot.springs.bending`) work with both. `simulation.refactor: never` needs "
              "*springs*."),
          autoField<MaterialConfig>(
              "youngs_modulus", &MaterialConfig::youngs_modulus, Bound::Positive, "Pa = N/L²",
              "Young's modulus of the membrane. *auto*: the stretch modulus (Young's modulus × "
              "thickness) of the spring lattice of equilateral triangles, 2 k_edge / √3, so that "
              "*membrane* reproduces *springs* on a regular mesh."),
          autoField<MaterialConfig>("thickness", &MaterialConfig::thickness, Bound::Positive, "L",
                                    "Shell thickness of the membrane: its stretch modulus is "
                                    "`youngs_modulus` × thickness. *auto*: 1, so that "
                                    "`youngs_modulus` is the stretch modulus itself (N/L)."),
          numberField<MaterialConfig>("poisson", &MaterialConfig::poisson, Bound::NonNegative, "",
                                      "Poisson's ratio of the membrane, below 0.5; 1/3 is the "
                                      "spring lattice's."),
          autoField<MaterialConfig>("density", &MaterialConfig::density, Bound::Positive, "kg/L³",
                                    "Density of the skin, used by `robot.mass: auto` (mass = "
                                    "density × `thickness` × surface area). *auto*: none given."),
      }};
  return table;
}

const FieldTable<PressureConfig>& pressureFields() {
  static const FieldTable<PressureConfig> table{
      "robot.pressure",
      "Gas model.",
      {
          autoField<PressureConfig>(
              "nRT", &PressureConfig::nRT, Bound::Positive, "N·L",
              "The gas constant nRT. *auto*: nRT = `bulk_ratio` · (k_edge / R) · V0, which scales "
              "with the stiffness, the mass and the robot size."),
          numberField<PressureConfig>(
              "bulk_ratio", &PressureConfig::bulk_ratio, Bound::Positive, "",
              "Used by `nRT: auto`: the gas bulk modulus nRT/V0 in units of k_edge / R."),
      }};
  return table;
}

const FieldTable<LimitsConfig>& limitsFields() {
  static const FieldTable<LimitsConfig> table{
      "robot.limits",
      "Limits.",
      {
          numberField<LimitsConfig>(
              "max_strain", &LimitsConfig::max_strain, Bound::Positive, "",
              "Largest allowed strain of any skin triangle, max(λmax − 1, 1 − λmin) of the "
              "principal "
              "stretches of its deformation gradient (an open rod: \\|L − L0\\| / L0 of any "
              "segment); beyond it the link being followed is pruned. The same stretch reads the "
              "same at every mesh resolution, a face that only turns or folds reads 0, and the "
              "value bounds the edge strain \\|L − L0\\| / L0 of the face's edges (the measure "
              "before, which read 0.19 where this reads 0.25 on Ball in Cup). Squeezing through an "
              "opening strains the skin where obstacle edges press on it: Ball in Cup peaks at "
              "0.25, Many Spheres at 0.08–0.10, Walls with Holes and Tunnel at 0.39–0.50 (with "
              "restores and gentler retries where the first try breaks 0.5), so a smaller limit "
              "would prune honest passages; an opening of half the ball's radius drives it far "
              "beyond 0.5."),
          numberField<LimitsConfig>(
              "max_pressure_change", &LimitsConfig::max_pressure_change, Bound::Positive, "",
              "Largest allowed \\|P_gauge\\| / (nRT / V0), i.e. relative to the rest pressure."),
      }};
  return table;
}

const FieldTable<OutputConfig>& outputFields() {
  static const FieldTable<OutputConfig> table{
      "output",
      "Output files.",
      {
          integerField<OutputConfig>("frames_every", &OutputConfig::frames_every, 0, INT_MAX,
                                     "Write `frames/frame_NNNNNN.obj` every this many steps (first "
                                     "and last step always included); 0 writes no frames."),
      }};
  return table;
}

const FieldTable<RobotConfig>& robotFields() {
  static const FieldTable<RobotConfig> table{
      "robot",
      "The robot section (`robot.start` and `robot.goal` are required).",
      {
          required(vectorField<RobotConfig>(
              "start", &RobotConfig::start, "L",
              "Centroid of the robot at the start; inside the workspace.")),
          required(
              vectorField<RobotConfig>("goal", &RobotConfig::goal, "L",
                                       "Centroid of the robot at the goal; inside the workspace.")),
          autoField<RobotConfig>(
              "mass", &RobotConfig::mass, Bound::Positive, "kg",
              "Total mass, spread over the nodes by lumped area; at most 1e12 (mass-weighted sums "
              "overflow beyond). *auto*: `robot.material.density` × `robot.material.thickness` × "
              "the rest surface area (both must be given, e.g. by `robot.material.preset`); not "
              "for a rod."),
      }};
  return table;
}

}  // namespace softpath::core
