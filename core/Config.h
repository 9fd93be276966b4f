#pragma once
// Experiment configuration: one struct per section of the YAML file (docs/config-reference.md).
// Defaults live here; experiments/ConfigLoader fills these from YAML and validates every key.
// Keys that scale with the robot hold NaN for "auto" and are resolved by
// experiments::prepareExperiment() once the robot is built.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/EnumNames.h"

namespace softpath::core {

inline constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();
inline bool isAuto(double v) { return std::isnan(v); }

struct MeshObstacleConfig {
  std::string mesh;  // path, resolved against the config file's folder
  double scale = 1.0;
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotate_deg = Eigen::Vector3d::Zero();  // XYZ Euler angles
};
struct SphereObstacleConfig {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 1.0;
  int subdivisions = 3;
};
struct BoxObstacleConfig {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
};
// A cup: closed solid of revolution with a rim narrower than its cavity (geometry/Primitives.h).
struct CupObstacleConfig {
  Eigen::Vector3d base_center = Eigen::Vector3d::Zero();
  double outer_radius = 1.45;
  double rim_radius = 0.9;     // inner radius of the opening
  double cavity_radius = 1.3;  // inner radius of the cavity below the rim
  double height = 2.6;
  double wall = 0.15;  // floor thickness and rim lip height scale
  int segments = 42;
};
// Scripted rigid motion of an obstacle (obstacles[].motion, docs/moving-obstacles.md): its pose
// at time t maps the obstacle as configured to where it is, x = R(t) p + T(t). Either a constant
// velocity and angular velocity about `pivot`, or keyframes interpolated linearly in translation
// and by slerp in rotation.
struct MotionKeyframe {
  double t = 0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  // axis times angle, in degrees
};
struct MotionConfig {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_deg = Eigen::Vector3d::Zero();  // axis times deg/s
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();                 // rotation centre at t = 0
  std::vector<MotionKeyframe> keyframes;  // non-empty: keyframed (no velocity keys then)
  double period = 0;  // keyframes: the pose at t is the pose at t mod period; 0: no repeat
};
struct ObstacleConfig {
  enum class Kind { Mesh, Sphere, Box, Cup } kind = Kind::Box;
  MeshObstacleConfig mesh;
  SphereObstacleConfig sphere;
  BoxObstacleConfig box;
  CupObstacleConfig cup;
  std::optional<MotionConfig> motion;  // absent: a static obstacle
};

struct WorkspaceConfig {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
};

// An open rod (core/Rod.h): straight at rest along `axis`, centred at robot.start, with its
// material in physical units so that a finer rod is the same rod.
struct RodShapeConfig {
  double length = 1.0;
  double radius = 0.02;  // of the round cross-section: contact capsules, bending strain r kappa
  int segments = 20;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // from the tail to the tip, which leads
  double stretch_stiffness = 1e4;                   // EA [N]
  double bending_stiffness = 0.05;                  // EI [N L^2]
};

struct RobotShapeConfig {
  enum class Kind { Icosphere, Cylinder, Mesh, Rod } kind = Kind::Icosphere;
  // icosphere
  double radius = 1.0;
  int subdivisions = 2;
  // cylinder (radius shared with icosphere)
  double length = 3.0;
  int segments = 24;
  int rings = 14;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  bool round_ends =
      false;  // hemispherical ends (a capsule of the same length) instead of flat caps
  // mesh
  std::string mesh;
  RodShapeConfig rod;
};

struct SpringsConfig {
  // Per-edge stiffness per unit of robot mass [N/m per kg = 1/s^2]: k_edge = stiffness * mass,
  // so a heavier robot keeps the same natural frequencies and the same dt.
  double stiffness = 200.0;
  // Mass-proportional damping [1/s]: C = damping * M (the paper's diagonal C).
  double damping = 2.0;
  // Extra springs across every edge (between the two opposite vertices of its two faces), as a
  // fraction of the edge stiffness; they resist folding where pressure alone cannot. 0 disables.
  double bending = 0.0;
};

// The skin's material (robot.material): the plain mass-spring network of the paper, or a
// membrane of St. Venant-Kirchhoff triangles whose moduli are per unit area, so that the same
// material behaves the same at any mesh resolution.
struct MaterialConfig {
  // A measured material (core/MaterialPresets.h) whose values the loader puts in before reading
  // the section's other keys, so that explicit keys override it; "none": no preset.
  std::string preset = "none";
  MaterialModel model = MaterialModel::kSprings;
  // Young's modulus [Pa] and shell thickness [L] of the membrane; their product is its stretch
  // modulus. auto: the stretch modulus of the spring network's lattice, 2 k_edge / sqrt(3).
  double youngs_modulus = kAuto;
  double thickness = kAuto;    // auto: 1 (youngs_modulus is then the stretch modulus itself)
  double poisson = 1.0 / 3.0;  // the spring lattice's; in [0, 0.5)
  double density = kAuto;      // [kg/L^3]; robot.mass: auto is density x thickness x area
};

struct PressureConfig {
  double nRT = kAuto;       // auto: nRT = bulk_ratio * (k_edge / R) * V0
  double bulk_ratio = 4.0;  // gas bulk modulus nRT/V0 in units of k_edge / R
};

struct LimitsConfig {
  double max_strain = 0.5;            // |L - L0| / L0 per spring
  double max_pressure_change = 0.25;  // |P_gauge| / (nRT / V0), i.e. relative to the rest pressure
};

struct RobotConfig {
  RobotShapeConfig shape;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  double mass = 1.0;  // total; auto: robot.material.density x thickness x surface area
  SpringsConfig springs;
  MaterialConfig material;
  PressureConfig pressure;
  LimitsConfig limits;
};

struct RoadmapConfig {
  std::string planner = "prm";  // prm | prm_star | lazy_prm
  int milestones = 400;
  int neighbors = 10;
  double clearance_weight = 0.0;
  // Links are charged for the squeezing they ask of the robot: along a link, every length where
  // the clearance c is below squeeze_radius costs 1 + squeeze_weight * (squeeze_radius / c - 1)
  // per unit instead of 1, so the path goes round a gap narrower than the robot when a wider
  // way exists, and through the least narrow one when none does. 0 weighs plain lengths.
  double squeeze_weight = 8.0;
  double squeeze_radius = kAuto;  // auto = the robot's half thickness
  // Memory guard on growth (a milestone costs about 1 kB); the time budget ends growth first.
  int max_milestones = 1000000;
  double max_time_s = 10.0;  // wall-clock budget of the growth while start and goal are apart
  std::string sampler = "uniform";  // roadmap.sampler: a name of milestoneSamplerNames()
  double sampler_distance = kAuto;  // gaussian / bridge pair distance; auto = 2 R
  bool retract = true;              // move milestones toward the medial axis before linking
  double retract_distance =
      kAuto;              // clearance up to which milestones move; auto = centering distance
  bool shortcut = true;   // straighten path estimates through visible milestones
  bool centering = true;  // move path estimates away from the obstacles (elastic band)
  double centering_distance = kAuto;  // obstacles nearer than this push the path; auto = 3 R
};

struct SimulationConfig {
  std::string integrator = "implicit_euler";  // explicit | implicit_euler | cvode
  std::string linear_solver = "cholmod";      // cholmod | ldlt | cg | klu (cvode only)
  // every_step: factorise the implicit system every step; when_needed: reuse the last factor as
  // a preconditioner and refactor only when it stops converging quickly (same answer, cheaper);
  // never: one constant matrix per robot and dt (Liu et al. 2013), chord iterations on the exact
  // nonlinear residual.
  RefactorPolicy refactor = RefactorPolicy::kWhenNeeded;
  CholmodMode cholmod = CholmodMode::kAuto;  // CHOLMOD's factorisation method
  double cg_tolerance = 1e-10;               // relative residual at which the cg solver stops
  // cvode's error control: relative tolerance, and absolute tolerance on positions (length;
  // velocities get atol / dt); auto = rtol R.
  double rtol = 1e-4;
  double atol = kAuto;
  double dt = 0.0025;
  int max_steps = 20000;
  double goal_tolerance = kAuto;  // length; auto = 0.1 R
  double path_gain = 300.0;       // kp [1/s^2] of the path-following acceleration
  double path_damping = kAuto;    // kd [1/s]; auto = 2 sqrt(kp) (critical)
  double lookahead = kAuto;       // carrot distance along the path; auto = R
  double stall_time = 1.0;        // simulated seconds without progress before a link is pruned
  // The path force eases as strain or pressure near their limits and grows while the robot
  // stalls (planning/AdaptiveDrive.h); off: path_gain always.
  bool adaptive_drive = true;
  int gentle_retries = 2;  // retries of a link that broke a limit, each with half the drive
  double prune_radius =
      kAuto;  // links passing this near a failure are pruned with it; auto = 1.5 R
  double max_wall_s = 3600.0;
  // Longest wait, in simulated seconds, for a moving obstacle to clear the path ahead before the
  // link counts as failed (planning/MovingWait.h).
  double max_wait = 10.0;
};

struct VolumeConfig {
  std::string method = "local_pressure";  // local_pressure | global_nlopt
  double tolerance = 0.02;                // eps of |V - V0| <= eps V0 (global_nlopt)
  // global_nlopt only: the NLopt algorithm (auglag_lbfgs measured fastest on Ball in Cup,
  // docs/volume.md), its relative position tolerance and its cap on objective evaluations per
  // projection (a Ball in Cup projection takes 70 to 80, at most about 200).
  std::string algorithm = "auglag_lbfgs";  // slsqp | auglag_lbfgs | ccsaq
  double xtol_rel = 1e-6;
  int max_iterations = 1000;
};

// Coulomb friction at the node contacts (solvers/Friction.h); 0 and 0: frictionless.
struct FrictionConfig {
  double static_coefficient = 0;       // mu_s
  double kinetic_coefficient = kAuto;  // mu_k <= mu_s; auto = mu_s
  double slip_speed = kAuto;           // velocity; auto = 0.01 R per second
};

struct ContactConfig {
  double tolerance = kAuto;  // length; auto = 0.01 R
  double penalty = 0;        // implicit integrators: contact plane stiffness as dt^2 k / m (0: off)
  std::string model = "projection";  // projection | barrier (solvers/ContactModel.h)
  FrictionConfig friction;
};

struct OutputConfig {
  int frames_every = 10;
};

struct ExperimentConfig {
  std::string name;
  int seed = 1;
  WorkspaceConfig workspace;
  std::vector<ObstacleConfig> obstacles;
  RobotConfig robot;
  RoadmapConfig roadmap;
  SimulationConfig simulation;
  VolumeConfig volume;
  ContactConfig contact;
  OutputConfig output;
  std::string base_dir;  // folder of the config file; mesh paths are relative to it
  // Where keys came from, for messages about them after loading (meshes, obstacles, stability):
  // dotted key -> "file:line", or "file: --set key=value" for overridden ones.
  std::string source;  // the config file as named by the user
  std::map<std::string, std::string> locations;
  // "file:line: key" for `key`, falling back to the file alone.
  std::string where(const std::string& key) const {
    auto it = locations.find(key);
    const std::string at = it != locations.end() ? it->second
                           : source.empty()      ? std::string("<config>")
                                                 : source;
    return at + ": " + key;
  }
};

}  // namespace softpath::core
