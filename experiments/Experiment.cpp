#include "experiments/Experiment.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>

#include "core/Error.h"
#include "core/Stopwatch.h"
#include "core/Volume.h"
#include "experiments/ConfigLoader.h"
#include "experiments/InputLimits.h"
#include "experiments/JsonForms.h"
#include "experiments/MovingScene.h"
#include "experiments/OutputWriter.h"
#include "experiments/RobotSetup.h"
#include "experiments/StartPlacement.h"
#include "geometry/ExactVolume.h"
#include "planning/RoadmapBuilder.h"
#include "solvers/ContactModel.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"
#include "solvers/RodContact.h"
#include "solvers/VolumeMethod.h"

namespace softpath::experiments {

namespace {
using core::Clock;
using core::secondsSince;
double orAuto(double value, double fallback) { return core::isAuto(value) ? fallback : value; }
nlohmann::json toJson(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
// Symplectic Euler with the damping C = c M is stable for a mode of frequency w only when
// (h w)^2 < 4 - 2 h c. Two bounds on the highest frequency w_max of M^-1 K at rest, where the
// gas adds only a positive semi-definite term: from above, Gershgorin's 4 sum(k_i) / m_i (the
// resolved explicit_dt_limit, conservative by about a factor of two); from below, the Rayleigh
// quotient of one node moved alone along its stiffest direction, lambda_max(sum_j k_ij n n^T) /
// m_i. A dt beyond the first is a warning (the run may still hold); a dt that the second proves
// unstable cannot give a result, so it is an error.
void checkExplicitStability(PreparedExperiment& e, const core::ExperimentConfig& cfg) {
  const core::SpringNetwork& net = *e.robot;
  const Eigen::VectorXd& X = net.restPositions();
  std::vector<Eigen::Matrix3d> block(net.numNodes(), Eigen::Matrix3d::Zero());
  for (const auto& sp : net.springs()) {
    const Eigen::Vector3d d = (X.segment<3>(3 * sp.j) - X.segment<3>(3 * sp.i)).normalized();
    block[sp.i] += sp.stiffness * d * d.transpose();
    block[sp.j] += sp.stiffness * d * d.transpose();
  }
  double w2_low = 0;
  for (int i = 0; i < net.numNodes(); ++i)
    w2_low = std::max(w2_low, block[i].selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff() /
                                  net.masses()[i]);
  const double h = cfg.simulation.dt, c = cfg.robot.springs.damping;
  const double bound = 4.0 - 2.0 * h * c;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  if (bound <= 0 || h * h * w2_low >= bound)
    throw core::InputError(
        cfg.where("simulation.dt") + ": " + num(h) +
        " is beyond the explicit integrator's stability limit for this robot: its stiffest node "
        "oscillates at " +
        num(std::sqrt(w2_low)) +
        " rad/s or faster, so the run cannot be stable "
        "above dt = " +
        num(bound > 0 ? std::sqrt(bound / w2_low) : 0.0) + "; use dt <= " +
        num(e.resolved.explicit_dt_limit) + " or simulation.integrator: implicit_euler");
  if (h > e.resolved.explicit_dt_limit)
    e.warnings.push_back(cfg.where("simulation.dt") + ": " + num(h) +
                         " is above the explicit integrator's stability estimate of " +
                         num(e.resolved.explicit_dt_limit) +
                         " for this robot; expect divergence (use implicit_euler or a smaller dt)");
}

}  // namespace

nlohmann::json resolvedToJson(const ResolvedParameters& r) {
  nlohmann::json j = {{"mass", r.mass},
                      {"radius", r.radius},
                      {"edge_stiffness", r.edge_stiffness},
                      {"nRT", r.nRT},
                      {"goal_tolerance", r.goal_tolerance},
                      {"contact_tolerance", r.contact_tolerance},
                      {"lookahead", r.lookahead},
                      {"path_damping", r.path_damping},
                      {"explicit_dt_limit", r.explicit_dt_limit},
                      {"atol", r.atol},
                      {"centering_distance", r.centering_distance},
                      {"prune_radius", r.prune_radius},
                      {"sampler_distance", r.sampler_distance},
                      {"retract_distance", r.retract_distance},
                      {"squeeze_radius", r.squeeze_radius}};
  if (r.stretch_modulus > 0) j["stretch_modulus"] = r.stretch_modulus;
  if (r.friction_slip_speed > 0) {
    j["friction_kinetic"] = r.friction_kinetic;
    j["friction_slip_speed"] = r.friction_slip_speed;
  }
  return j;
}

planning::PathQueryParams PreparedExperiment::pathQueryParams() const {
  const core::SimulationConfig& s = config.simulation;
  planning::PathQueryParams p;
  p.dt = s.dt;
  p.max_steps = s.max_steps;
  p.goal_tolerance = resolved.goal_tolerance;
  p.path_gain = s.path_gain;
  p.path_damping = resolved.path_damping;
  p.lookahead = resolved.lookahead;
  p.stall_time = s.stall_time;
  p.drive.enabled = s.adaptive_drive;
  p.drive.penetration_scale = resolved.contact_tolerance;
  p.gentle_retries = s.gentle_retries;
  p.prune_radius = resolved.prune_radius;
  p.stall_distance = 0.02 * resolved.radius;
  p.max_wall_s = s.max_wall_s;
  p.max_wait = s.max_wait;
  p.wait_clearance = resolved.radius;
  p.contact_penalty = config.contact.penalty;
  if (resolved.friction_slip_speed > 0)
    p.friction = {config.contact.friction.static_coefficient, resolved.friction_kinetic,
                  resolved.friction_slip_speed};
  p.shortcut = config.roadmap.shortcut;
  p.center = config.roadmap.centering;
  p.centering.spacing = 0.5 * resolved.radius;
  p.centering.influence = resolved.centering_distance;
  p.limits = config.robot.limits;
  p.workspace = Eigen::AlignedBox3d(config.workspace.min, config.workspace.max);
  return p;
}

namespace {

// The auto values that scale with the robot (docs/config-reference.md, Conventions), from its
// characteristic radius R.
void resolveAutoLengths(PreparedExperiment& e) {
  const core::ExperimentConfig& cfg = e.config;
  const double R = e.resolved.radius;
  const core::SimulationConfig& s = cfg.simulation;
  // A rod's R is its radius: the passages it threads are about its width. Its tip leads, so the
  // goal counts as reached when the tip is within a radius of it, and the carrot runs a tenth of
  // the rod ahead of the tip (at R the rod would crawl: the drive's speed scales with it).
  const bool rod = e.robot->isRod();
  const double rod_length = cfg.robot.shape.rod.length;
  e.resolved.goal_tolerance = orAuto(s.goal_tolerance, rod ? R : 0.1 * R);
  e.resolved.contact_tolerance = orAuto(cfg.contact.tolerance, 0.01 * R);
  e.resolved.lookahead = orAuto(s.lookahead, rod ? std::max(R, 0.1 * rod_length) : R);
  e.resolved.path_damping = orAuto(s.path_damping, 2.0 * std::sqrt(s.path_gain));
  e.resolved.atol = orAuto(s.atol, s.rtol * R);
  e.resolved.centering_distance = orAuto(cfg.roadmap.centering_distance, 3.0 * R);
  e.resolved.prune_radius = orAuto(s.prune_radius, 1.5 * R);
  // Passages that matter are about the robot's width; beyond the centring distance obstacles
  // no longer push the path, so milestones need no more clearance than that.
  e.resolved.sampler_distance = orAuto(cfg.roadmap.sampler_distance, 2.0 * R);
  e.resolved.retract_distance = orAuto(cfg.roadmap.retract_distance, e.resolved.centering_distance);
  // A passage is narrow for the robot when it is narrower than the robot's thinnest width (the
  // radius of a capsule, not the larger radius of the ball of its volume).
  e.resolved.squeeze_radius =
      orAuto(cfg.roadmap.squeeze_radius, rod ? R : e.robot->halfThickness());
  const core::FrictionConfig& f = cfg.contact.friction;
  if (f.static_coefficient > 0) {
    e.resolved.friction_kinetic = orAuto(f.kinetic_coefficient, f.static_coefficient);
    e.resolved.friction_slip_speed = orAuto(f.slip_speed, 0.01 * R);
  }
}

// Explicit stability: h < 2 / omega_max, omega_max^2 <= max_i 4 (sum of k at i) / m_i
// (Gershgorin), plus the gas; the estimate is conservative by about a factor of two.
double explicitDtLimit(const core::SpringNetwork& robot) {
  Eigen::VectorXd ksum = Eigen::VectorXd::Zero(robot.numNodes());
  for (const auto& sp : robot.springs()) ksum[sp.i] += sp.stiffness, ksum[sp.j] += sp.stiffness;
  double w2 = 0;
  for (int i = 0; i < robot.numNodes(); ++i) w2 = std::max(w2, 4.0 * ksum[i] / robot.masses()[i]);
  return 2.0 / std::sqrt(w2);
}

}  // namespace

PreparedExperiment prepareExperiment(const core::ExperimentConfig& cfg) {
  PreparedExperiment e;
  e.config = cfg;
  checkConfigSize(cfg);
  checkConfigMagnitudes(cfg);
  e.scene = buildScene(cfg);
  checkSceneMagnitudes(cfg, e.scene);
  if (e.scene.robot.V.size() > 0)
    checkRobotFitsWorkspace(
        cfg,
        (e.scene.robot.V.colwise().maxCoeff() - e.scene.robot.V.colwise().minCoeff()).transpose());
  for (const auto& r : e.scene.reports)
    for (const auto& w : r.warnings)
      e.warnings.push_back(w.rfind(r.path, 0) == 0 ? w : r.path + ": " + w);

  buildRobot(e);
  resolveAutoLengths(e);
  e.resolved.explicit_dt_limit = explicitDtLimit(*e.robot);
  if (cfg.simulation.integrator == "explicit") checkExplicitStability(e, cfg);

  const double margin =
      std::max(2.0 * e.robot->longestRestEdge(), 4.0 * e.resolved.contact_tolerance);
  e.moving = splitObstacles(cfg, e.scene, e.obstacles, e.robot->longestRestEdge(), margin);
  e.obstacles.finalize(e.robot->longestRestEdge(), margin);
  if (!e.obstacles.empty() && !e.obstacles.closed())
    e.warnings.push_back(
        "obstacles are not all closed: inside tests fall back to surface distance");

  checkStartPlacement(e);
  return e;
}

namespace {

// Collects log rows, frames and path estimates while the path query runs.
class RunRecorder final : public planning::PathQueryObserver {
 public:
  RunRecorder(OutputWriter& out, const core::SpringNetwork& robot,
              const geometry::ObstacleSet& obstacles, int frames_every, bool progress,
              const Eigen::Vector3d& goal, double exact_V0,
              const std::function<void(const planning::StepRecord&)>& on_step)
      : out_(out),
        robot_(robot),
        obstacles_(obstacles),
        frames_every_(frames_every),
        progress_(progress),
        goal_(goal),
        exact_V0_(exact_V0),
        on_step_(on_step) {}

  void onPath(const std::vector<int>& ids) override { paths.push_back(ids); }
  void onPrune(int, int, const std::string&) override { ++prunes; }
  void onStep(const planning::StepRecord& r, const Eigen::VectorXd& X) override {
    out_.logStep(r);
    if (frames_every_ > 0 && r.step % frames_every_ == 0) {
      out_.writeFrame(r.step, robot_.surface(X));
      last_frame = r.step;
      measureExactVolume(X);
    }
    if (progress_ && Clock::now() - last_print_ > std::chrono::milliseconds(200)) {
      last_print_ = Clock::now();
      std::fprintf(stdout, "\r  step %d  t %.3f s  distance to goal %.4g  replans %d   ", r.step,
                   r.t, (r.centroid - goal_).norm(), prunes);
      std::fflush(stdout);
    }
    if (on_step_) on_step_(r);
  }
  void finishProgress() const {
    if (progress_) std::fprintf(stdout, "\r%80s\r", "");
  }

  // The prism volume the run used, checked with CGAL's exact volume on every frame written (at
  // the frame, not kept for later: a long run writes more frames than memory holds); it costs
  // less than writing the frame.
  // A rod has no volume: its frames measure how deep its capsules (segments of its radius) reach
  // into the obstacles instead.
  void measureExactVolume(const Eigen::VectorXd& X) {
    ++measured_frames;
    if (robot_.isRod()) {
      max_contact_depth =
          std::max(max_contact_depth, solvers::rodCapsuleDepth(obstacles_, robot_, X));
      return;
    }
    const double V = geometry::exactVolume(robot_.surface(X));
    max_volume_error_exact = std::max(max_volume_error_exact, std::abs(V - exact_V0_) / exact_V0_);
  }

  std::vector<std::vector<int>> paths;
  int prunes = 0, last_frame = -1, measured_frames = 0;
  double max_volume_error_exact = 0;
  double max_contact_depth = 0;  // rods: deepest capsule point inside an obstacle in a frame

 private:
  OutputWriter& out_;
  const core::SpringNetwork& robot_;
  const geometry::ObstacleSet& obstacles_;
  int frames_every_;
  bool progress_;
  Eigen::Vector3d goal_;
  double exact_V0_;
  const std::function<void(const planning::StepRecord&)>& on_step_;
  Clock::time_point last_print_ = Clock::now();
};

// result.json's "roadmap": its size, whether start and goal are connected, how the build ended,
// and the components of start and goal (the one to grow toward when they are apart). Its time
// is timing.roadmap_s: everything outside "timing" repeats exactly for a seed.
nlohmann::json roadmapJson(const planning::Roadmap& roadmap, const planning::RoadmapQuery& q) {
  const char* larger = q.start_component > q.goal_component   ? "start"
                       : q.goal_component > q.start_component ? "goal"
                                                              : "equal";
  return {{"milestones", roadmap.numMilestones()},
          {"links", roadmap.numLinks()},
          {"connected", q.connected},
          {"budget_exhausted", q.budget_exhausted},
          {"start_component", q.start_component},
          {"goal_component", q.goal_component},
          {"larger_component", larger}};
}

std::string unconnectedRoadmapLine(const core::ExperimentConfig& cfg,
                                   const planning::Roadmap& roadmap,
                                   const planning::RoadmapQuery& q) {
  const char* why =
      q.budget_exhausted ? "roadmap.max_time_s ran out" : "roadmap.max_milestones reached";
  char line[512];
  std::snprintf(
      line, sizeof line,
      "roadmap not connected: %s (%d milestones in %.3g s; max_time_s %g, max_milestones %d); "
      "the start's component has %d milestones, the goal's %d",
      why, roadmap.numMilestones(), q.seconds, cfg.roadmap.max_time_s, cfg.roadmap.max_milestones,
      q.start_component, q.goal_component);
  return line;
}

// Step 1: the roadmap for a point robot, start and goal included. An interrupt or the wall-clock
// budget ends a long roadmap build too; the path query then stops before its first step and
// reports which.
planning::RoadmapQuery buildRoadmap(const PreparedExperiment& e, planning::RoadmapBuilder& builder,
                                    const planning::StopRequest& stop, planning::Roadmap& roadmap) {
  const core::ExperimentConfig& cfg = e.config;
  core::RoadmapConfig roadmap_cfg = cfg.roadmap;
  roadmap_cfg.sampler_distance = e.resolved.sampler_distance;
  roadmap_cfg.retract_distance = e.resolved.retract_distance;
  roadmap_cfg.squeeze_radius = e.resolved.squeeze_radius;
  return builder.build(e.obstacles, cfg.workspace, roadmap_cfg, cfg.robot.start, cfg.robot.goal,
                       static_cast<std::uint32_t>(cfg.seed), roadmap, stop);
}

// The rest state as step 0 of the log (and frame 0).
void recordRestState(OutputWriter& out, const PreparedExperiment& e,
                     const solvers::RobotDynamics& dynamics, const Eigen::VectorXd& X0,
                     int start_milestone) {
  const core::SpringNetwork& robot = *e.robot;
  planning::StepRecord first;
  first.step = 0;
  first.centroid = robot.centroid(X0);
  first.volume = robot.restVolume();
  first.energy = dynamics.potentialEnergy(X0);
  first.min_clearance = std::numeric_limits<double>::infinity();
  first.target_milestone = start_milestone;
  out.logStep(first);
  if (e.config.output.frames_every > 0) out.writeFrame(0, robot.surface(X0));
}

// What result.json holds besides the config's own sections.
struct RunTimes {
  double roadmap_s = 0, total_s = 0;
};

nlohmann::json resultJson(const PreparedExperiment& e, const planning::Roadmap& roadmap,
                          const planning::RoadmapQuery& query, const planning::PathQueryOutcome& r,
                          const RunRecorder& recorder, const RunTimes& times) {
  const core::ExperimentConfig& cfg = e.config;
  const core::SpringNetwork& robot = *e.robot;
  nlohmann::json j;
  j["name"] = cfg.name;
  j["success"] = r.success;
  j["stopped"] = planning::toString(r.stopped);
  j["stop_reason"] = r.stop_reason;
  j["seed"] = cfg.seed;
  j["obstacle_triangles"] = e.obstacles.numTriangles();
  j["robot_triangles"] = robot.faces().rows();
  j["robot_nodes"] = robot.numNodes();
  j["robot_springs"] = static_cast<int>(robot.springs().size());
  if (!e.moving.empty())  // static scenes' result.json stays as it was
    j["moving_obstacles"] = {
        {"count", e.moving.size()}, {"waits", r.waits}, {"waited_s", r.waited_s}};
  if (cfg.contact.model != "projection")  // the default's result.json stays as it was
    j["contact_model"] = {{"name", cfg.contact.model},
                          {"barrier_pairs", r.barrier_pairs},
                          {"limited_steps", r.limited_steps},
                          {"min_step_fraction", r.min_step_fraction},
                          {"guard_corrections", r.guard_corrections}};
  j["timing"] = {{"roadmap_s", times.roadmap_s},
                 {"path_estimation_s", r.path_estimation_s},
                 {"simulation_s", r.simulation_s},
                 {"steps", r.steps},
                 {"mean_step_s", r.steps > 0 ? r.simulation_s / r.steps : 0.0},
                 {"total_s", times.total_s},
                 {"integrator_s", r.integrator_s},
                 {"contact_s", r.contact_s},
                 {"volume_s", r.volume_s},
                 {"volume_iterations", r.volume_iterations},
                 {"factorizations", r.factorizations},
                 {"solver_iterations", r.solver_iterations}};
  nlohmann::json ms = nlohmann::json::array();
  double length = 0;
  for (std::size_t k = 0; k < r.followed.size(); ++k) {
    const Eigen::Vector3d p = roadmap.milestone(r.followed[k]).position;
    ms.push_back(toJson(p));
    if (k > 0) length += (p - roadmap.milestone(r.followed[k - 1]).position).norm();
  }
  j["path"] = {{"milestones", ms},
               {"length", length},
               {"replans", r.replans},
               {"gentle_retries", r.gentle_retries},
               {"restores", r.restores},
               {"regrowths", r.regrowths},
               {"pruned_links", roadmap.numPruned()},
               {"prune_reasons", r.prune_reasons}};
  j["physics"] = {{"max_volume_error", r.max_volume_error},
                  {"max_volume_error_exact", recorder.max_volume_error_exact},
                  {"max_strain", r.max_strain},
                  {"max_penetration", r.max_penetration},
                  {"final_goal_distance", r.final_goal_distance},
                  {"max_pressure_change", r.max_pressure_change},
                  {"simulated_time", r.simulated_time}};
  if (robot.isRod()) {
    // A rod's own measures: the bending strain r kappa, the segments' stretch, and the depth its
    // capsule reached into an obstacle in a written frame.
    j["physics"]["max_bend"] = r.max_bend;
    j["physics"]["max_stretch"] = r.max_strain;
    j["physics"]["max_contact_depth"] = recorder.max_contact_depth;
  }
  j["roadmap"] = roadmapJson(roadmap, query);
  j["resolved"] = resolvedToJson(e.resolved);
  j["warnings"] = e.warnings;
  j["config"] = configToJson(cfg);
  return j;
}

// The run's line on the terminal, with the stop reason and an unconnected roadmap on lines of
// their own.
std::string summaryLine(const core::ExperimentConfig& cfg, const RunOptions& options,
                        const planning::Roadmap& roadmap, const planning::RoadmapQuery& query,
                        const planning::PathQueryOutcome& r, const RunTimes& times) {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "%s: %s (%s) steps %d, sim %.3f s, mean step %.3f ms, roadmap %.3f s, total %.3f s, replans "
      "%d, "
      "max volume error %.4f, max strain %.3f, max penetration %.2g, goal distance %.3g -> %s",
      cfg.name.c_str(), r.success ? "success" : "failed", planning::toString(r.stopped).c_str(),
      r.steps, r.simulated_time, 1e3 * (r.steps > 0 ? r.simulation_s / r.steps : 0.0),
      times.roadmap_s, times.total_s, r.replans, r.max_volume_error, r.max_strain,
      r.max_penetration, r.final_goal_distance, options.out_dir.c_str());
  std::string out = line;
  if (!r.stop_reason.empty())
    out += "\n" + cfg.name + ": " + planning::toString(r.stopped) + " at " + r.stop_reason;
  if (!query.connected && !query.stopped)
    out += "\n" + cfg.name + ": " + unconnectedRoadmapLine(cfg, roadmap, query);
  return out;
}

// Clearance along a link, sampled at a quarter of the robot's radius (exact distances).
std::function<double(int, int)> linkClearance(const PreparedExperiment& e,
                                              const planning::Roadmap& roadmap) {
  const double step = 0.25 * e.resolved.radius;
  return [&e, &roadmap, step](int a, int b) {
    const Eigen::Vector3d pa = roadmap.milestone(a).position, pb = roadmap.milestone(b).position;
    const int samples = 1 + static_cast<int>(std::ceil((pb - pa).norm() / step));
    double c = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= samples; ++k)
      c = std::min(c, e.obstacles.clearance(pa + (pb - pa) * (double(k) / samples)));
    return c;
  };
}

// The moving obstacles' rest meshes and their poses at every written frame.
void writeMovingObstacles(OutputWriter& out, const PreparedExperiment& e, int steps) {
  for (const geometry::MovingObstacle& m : e.moving)
    out.writeMesh("moving_" + std::to_string(m.index) + ".obj", m.rest.merged());
  if (!e.moving.empty())
    out.writeJson("moving_obstacles.json", movingFramesJson(e.moving, e.config.simulation.dt, steps,
                                                            e.config.output.frames_every));
}

}  // namespace

RunSummary runExperiment(PreparedExperiment& e, const RunOptions& options) {
  const core::ExperimentConfig& cfg = e.config;
  const auto t_total = Clock::now();
  OutputWriter out(options.out_dir);
  const core::SpringNetwork& robot = *e.robot;
  out.writeMesh("rest.obj", robot.surface(robot.restPositions()));
  out.writeMesh("scene.obj", e.obstacles.merged());

  RunTimes times;
  const auto t_roadmap = Clock::now();
  planning::Roadmap roadmap;
  // An interrupt or the run's wall-clock budget ends the roadmap's growth and regrowth.
  const planning::StopRequest stop = [&] {
    return (options.interrupt && options.interrupt->load()) ||
           secondsSince(t_total) > cfg.simulation.max_wall_s;
  };
  const auto builder = planning::RoadmapBuilder::create(cfg.roadmap.planner);
  const planning::RoadmapQuery query = buildRoadmap(e, *builder, stop, roadmap);
  times.roadmap_s = secondsSince(t_roadmap);

  // 2-3. Path estimate and path query (the constraint-based simulation).
  solvers::RobotDynamics dynamics(robot, *e.gas, cfg.robot.springs.damping);
  auto integrator = solvers::Integrator::create(
      cfg.simulation.integrator, {cfg.simulation.linear_solver,
                                  cfg.simulation.refactor,
                                  cfg.simulation.rtol,
                                  e.resolved.atol,
                                  {cfg.simulation.cholmod, cfg.simulation.cg_tolerance}});
  solvers::ContactResolver contact(e.obstacles, robot, e.resolved.contact_tolerance);
  for (const geometry::MovingObstacle& m : e.moving) contact.addMoving(m);
  auto validate = [&](int a, int b) {
    return !e.obstacles.segmentCollides(roadmap.milestone(a).position,
                                        roadmap.milestone(b).position);
  };
  planning::PathQueryParams query_params = e.pathQueryParams();
  query_params.max_wall_s -= secondsSince(t_total);  // the budget is the whole run's
  planning::PathQuery path_query(roadmap, query, dynamics, *integrator, contact, query_params,
                                 validate);
  path_query.setObstacles(&e.obstacles);
  if (!e.moving.empty()) path_query.setMovingDistance(movingDistance(e.moving));
  if (builder->regrows())
    path_query.setRegrow(
        [&](const planning::RegrowRequest& r) { return builder->regrow(roadmap, r, stop); });
  path_query.setLinkClearance(linkClearance(e, roadmap));
  auto volume_method = solvers::VolumeMethod::create(cfg.volume);
  path_query.setVolumeMethod(volume_method.get());
  auto contact_model = solvers::ContactModel::create(
      cfg.contact.model, {e.obstacles, robot, e.resolved.contact_tolerance, cfg.simulation.dt});
  path_query.setContactModel(contact_model.get());
  const Eigen::VectorXd X0 = robot.restPositions();
  RunRecorder recorder(
      out, robot, e.obstacles, cfg.output.frames_every, options.progress, cfg.robot.goal,
      robot.isRod() ? 0.0 : geometry::exactVolume(robot.surface(X0)), options.on_step);
  recordRestState(out, e, dynamics, X0, query.start);
  const planning::PathQueryOutcome r =
      path_query.run(X0, Eigen::VectorXd::Zero(X0.size()), &recorder, options.interrupt);
  recorder.finishProgress();
  // The last step is always a frame.
  if (cfg.output.frames_every > 0 && r.steps > 0 && recorder.last_frame != r.steps) {
    out.writeFrame(r.steps, robot.surface(r.X));
    recorder.measureExactVolume(r.X);
  }
  // Without frames, the final state alone.
  if (recorder.measured_frames == 0) recorder.measureExactVolume(r.X);
  out.flush();
  out.writeRoadmap(roadmap, query.start, query.goal, recorder.paths);
  writeMovingObstacles(out, e, r.steps);

  times.total_s = secondsSince(t_total);
  const nlohmann::json j = resultJson(e, roadmap, query, r, recorder, times);
  out.writeResult(j);
  out.commit();

  RunSummary s;
  s.exit_code = r.success ? 0 : 1;
  s.result_json = j.dump();
  s.line = summaryLine(cfg, options, roadmap, query, r, times);
  return s;
}

}  // namespace softpath::experiments
