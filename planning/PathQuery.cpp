#include "planning/PathQuery.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "planning/PathFollower.h"
#include "planning/PathShortcut.h"

namespace softpath::planning {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Why the state after a step is numerical garbage, or "" when it is not: a NaN or inf anywhere,
// a node farther outside the workspace than the workspace's own diagonal, or a mechanical energy
// (kinetic + deformation) above that of the whole robot crossing that diagonal within one step,
// which no path force supplies: only an unstable integration grows the energy so far.
std::string divergence(const solvers::RobotDynamics& dyn, const Eigen::AlignedBox3d& workspace, double dt,
                       const Eigen::VectorXd& X, const Eigen::VectorXd& V) {
  if (!X.allFinite() || !V.allFinite()) return "non-finite node position or velocity";
  const double diagonal = workspace.diagonal().norm();
  const core::SpringNetwork& net = dyn.network();
  for (int i = 0; i < net.numNodes(); ++i) {
    const double out = workspace.exteriorDistance(Eigen::Vector3d(X.segment<3>(3 * i)));
    if (out > diagonal)
      return "node " + std::to_string(i) + " is " + std::to_string(out) + " outside the workspace (diagonal " +
             std::to_string(diagonal) + ")";
  }
  double kinetic = 0;
  for (int i = 0; i < net.numNodes(); ++i) kinetic += 0.5 * net.masses()[i] * V.segment<3>(3 * i).squaredNorm();
  const double energy = kinetic + dyn.potentialEnergy(X);
  const double ceiling = 0.5 * net.totalMass() * (diagonal / dt) * (diagonal / dt);
  if (!(energy <= ceiling))
    return "energy " + std::to_string(energy) + " beyond the bound " + std::to_string(ceiling) +
           " of the robot crossing the workspace in one step";
  return "";
}
}  // namespace

PathQuery::PathQuery(Roadmap& roadmap, RoadmapQuery query, solvers::RobotDynamics& dynamics,
                     solvers::Integrator& integrator, solvers::ContactResolver& contact, PathQueryParams params,
                     std::function<bool(int, int)> validate_link)
    : roadmap_(roadmap),
      query_(query),
      dynamics_(dynamics),
      integrator_(integrator),
      contact_(contact),
      params_(params),
      validate_link_(std::move(validate_link)) {}

PathQueryOutcome PathQuery::run(Eigen::VectorXd X, Eigen::VectorXd V, PathQueryObserver* observer,
                                const std::atomic<bool>* interrupt) {
  const core::SpringNetwork& net = dynamics_.network();
  const core::PressureModel& gas = dynamics_.gas();
  const Eigen::VectorXd& masses = net.masses();
  const double total_mass = net.totalMass();
  const Eigen::Vector3d goal = roadmap_.milestone(query_.goal).position;
  const double workspace_slack = params_.workspace.diagonal().norm();
  const double reach = 0.5 * params_.lookahead;

  PathQueryOutcome out;
  out.followed.push_back(query_.start);
  const auto t_start = Clock::now();
  double path_time = 0;

  // Path estimate (Dijkstra) from a milestone; timed apart from the simulation.
  auto plan = [&](int from) {
    const auto t0 = Clock::now();
    std::vector<int> ids = roadmap_.shortestPath(from, query_.goal, validate_link_);
    if (params_.shortcut && validate_link_)
      ids = shortcutPath(roadmap_, ids, {validate_link_, link_clearance_, params_.lookahead});
    path_time += secondsSince(t0);
    if (observer && !ids.empty()) observer->onPath(ids);
    return ids;
  };
  auto positions = [&](const std::vector<int>& ids) {
    std::vector<Eigen::Vector3d> p;
    for (int id : ids) p.push_back(id >= 0 ? roadmap_.milestone(id).position : Eigen::Vector3d::Zero());
    return p;
  };
  auto finish = [&](const std::string& why) {
    out.stopped = why;
    out.success = why == "goal";
    out.path_estimation_s = path_time;
    out.simulation_s = secondsSince(t_start) - path_time;
    out.final_goal_distance = (net.centroid(X) - goal).norm();
    out.X = X;
    out.V = V;
    return out;
  };

  // The follower runs along the path estimate, centred in the free space when enabled; seg_of
  // maps each of its points back to the roadmap link (poly_ids[k], poly_ids[k + 1]) it lies on.
  // After a failure the path starts with the way back to the last valid milestone (segment 0):
  // that leg is followed as it is and only the rest is centred, so that the band cannot pull
  // the turning point at the milestone away from it and fold the path short of it.
  std::vector<int> seg_of;
  auto makeFollower = [&](const std::vector<Eigen::Vector3d>& pts, bool way_back) {
    const int fixed = way_back ? 1 : 0;  // pts[0, fixed) are followed as they are
    const std::vector<Eigen::Vector3d> rest(pts.begin() + fixed, pts.end());
    CenteredPath tail;
    if (params_.center && obstacles_) {
      const auto t0 = Clock::now();
      tail = centerPath(rest, *obstacles_, params_.centering);
      path_time += secondsSince(t0);
    } else {
      tail.points = rest;
      for (std::size_t k = 0; k < rest.size(); ++k) tail.segment.push_back(k == 0 ? 0 : static_cast<int>(k) - 1);
    }
    std::vector<Eigen::Vector3d> followed(pts.begin(), pts.begin() + fixed);
    seg_of.clear();
    for (int k = 0; k < fixed; ++k) seg_of.push_back(std::max(0, k - 1));
    for (std::size_t j = 0; j < tail.points.size(); ++j) {
      followed.push_back(tail.points[j]);
      // A vertex belongs to the segment that ends at it: the tail's first point ends the way back.
      seg_of.push_back(j == 0 ? std::max(0, fixed - 1) : tail.segment[j] + fixed);
    }
    return PathFollower(std::move(followed), params_.lookahead, reach);
  };
  // The roadmap link being followed: index k of (poly_ids[k], poly_ids[k + 1]).
  auto currentLink = [&](const PathFollower& f) { return seg_of[f.target()]; };

  // A stop that came during the roadmap build ends the query before it plans.
  if (interrupt && interrupt->load()) return finish("interrupted");
  if (params_.max_wall_s <= 0) return finish("max_wall");
  std::vector<int> poly_ids = plan(query_.start);
  if (poly_ids.empty()) return finish("no_path");
  PathFollower follower = makeFollower(positions(poly_ids), false);
  int reached = 0;
  double best_progress = -std::numeric_limits<double>::infinity(), progress_time = 0, t = 0;

  Eigen::VectorXd external(X.size()), X_prev, V_prev;
  const bool penalize = params_.contact_penalty > 0 && integrator_.caps().implicit;
  const double penalty = params_.contact_penalty / (params_.dt * params_.dt);
  // The planes hold for this query only; the dynamics are left without them.
  struct ClearPlanes {
    solvers::RobotDynamics& d;
    ~ClearPlanes() { d.setContactPlanes({}); }
  } clear_planes{dynamics_};
  contact_.setReportNearby(penalize);
  core::LimitCheck previous = core::checkLimits(net, gas, X, params_.limits);
  for (int step = 1; step <= params_.max_steps; ++step) {
    if (interrupt && interrupt->load()) return finish("interrupted");
    if (secondsSince(t_start) > params_.max_wall_s) return finish("max_wall");

    const Eigen::Vector3d c = net.centroid(X);
    Eigen::Vector3d vc = Eigen::Vector3d::Zero();
    for (int i = 0; i < net.numNodes(); ++i) vc += masses[i] * V.segment<3>(3 * i);
    vc /= total_mass;
    follower.update(c);
    for (; reached < currentLink(follower); ++reached) {
      const int id = poly_ids[reached + 1];
      if (id >= 0 && out.followed.back() != id) out.followed.push_back(id);
    }
    const Eigen::Vector3d a = follower.acceleration(c, vc, params_.path_gain, params_.path_damping);
    for (int i = 0; i < net.numNodes(); ++i) external.segment<3>(3 * i) = masses[i] * a;

    X_prev = X;
    V_prev = V;
    if (penalize) {
      std::vector<solvers::ContactPlane> planes;
      for (const solvers::NodeContact& k : contact_.nearby())
        planes.push_back(solvers::ContactPlane::node(k.node, k.point, k.normal, penalty * masses[k.node]));
      // The feature must stay outside the robot: the face point on the feature's side of it.
      for (const solvers::FaceContact& f : contact_.nearbyFeatures()) {
        double m = 0;
        for (int k = 0; k < 3; ++k) m += f.bary[k] * masses[f.nodes[k]];
        planes.push_back(solvers::ContactPlane::face(f.nodes, {f.bary[0], f.bary[1], f.bary[2]}, f.point, -f.normal,
                                                     penalty * m));
      }
      dynamics_.setContactPlanes(std::move(planes));
    }
    const auto t_integrate = Clock::now();
    const solvers::StepStats ss = integrator_.step(dynamics_, external, params_.dt, X, V);
    if (penalize) dynamics_.setContactPlanes({});  // limits, energy and volume see the robot alone
    const auto t_contact = Clock::now();
    out.integrator_s += std::chrono::duration<double>(t_contact - t_integrate).count();
    out.factorizations += ss.refactored;
    out.solver_iterations += ss.solver_iterations;
    if (!ss.ok || !X.allFinite() || !V.allFinite()) {
      const bool finite = X.allFinite() && V.allFinite();
      out.stop_reason = "step " + std::to_string(step) + ": " +
                        (finite ? "the integrator's solve failed" : "non-finite node position or velocity after the integration");
      X = X_prev;
      V = V_prev;
      return finish("diverged");
    }
    const solvers::ContactStats cs = contact_.resolve(X_prev, X, V);
    out.contact_s += secondsSince(t_contact);
    solvers::VolumeStepResult volume_step;
    if (volume_) {
      const auto t_volume = Clock::now();
      volume_step = volume_->apply(dynamics_, contact_.contacts(), params_.dt, X_prev, X, V);
      out.volume_s += secondsSince(t_volume);
      out.volume_iterations += volume_step.iterations;
    }
    core::LimitCheck check = core::checkLimits(net, gas, X, params_.limits);
    const Eigen::Vector3d c_new = net.centroid(X);
    // Away from every obstacle nothing deforms the robot but the integration itself (the path
    // force is uniform): a limit broken there is numerical instability, not a squeeze.
    const bool free_flight = !std::isfinite(cs.min_clearance);
    const bool blown_up = !X.allFinite() || !V.allFinite() ||
                          params_.workspace.exteriorDistance(c_new) > workspace_slack ||
                          check.max_strain > 10 * params_.limits.max_strain || (free_flight && !check.ok());
    std::string garbage = divergence(dynamics_, params_.workspace, params_.dt, X, V);
    if (blown_up || !garbage.empty()) {
      if (garbage.empty())
        garbage = check.max_strain > 10 * params_.limits.max_strain
                      ? "strain " + std::to_string(check.max_strain) + " beyond 10 times robot.limits.max_strain"
                      : "limit " + core::toString(check.violation) + " broken in free flight";
      out.stop_reason = "step " + std::to_string(step) + ": " + garbage;
      X = X_prev;
      V = V_prev;
      return finish("diverged");
    }
    t += params_.dt;
    out.steps = step;
    out.simulated_time = t;

    // A failed hard constraint or a stall prunes the link being followed and replans. On the way
    // back to the last valid milestone the robot is still deformed by the failure: limits there
    // prune no more links, and a stall means it is stuck.
    const bool returning = poly_ids[currentLink(follower)] < 0;
    std::string failure;
    if (!check.ok() && !returning) failure = core::toString(check.violation);
    if (!volume_step.ok && !returning && failure.empty()) failure = "volume: " + volume_step.message;
    // On the way back a step may leave a limit broken only if it eases it: the robot backs out
    // of the squeeze; one that makes it worse is undone, and the stall timer ends a hopeless
    // retreat.
    const bool worse = check.max_strain > previous.max_strain + 1e-12 ||
                       check.pressure_change > previous.pressure_change + 1e-12 ||
                       check.violation == core::LimitViolation::Inverted;
    if (returning && !check.ok() && worse) {
      X = X_prev;
      V.setZero();
      check = previous;
    }
    previous = check;
    const double p = follower.progress();
    if (p > best_progress + params_.stall_distance) {
      best_progress = p;
      progress_time = t;
    } else if (failure.empty() && t - progress_time > params_.stall_time) {
      if (returning) {
        out.prune_reasons.push_back("stuck on the way back to milestone " + std::to_string(poly_ids[1]));
        return finish("no_path");
      }
      failure = "stalled";
    }
    if (!failure.empty()) {
      if (!check.ok() || !volume_step.ok) X = X_prev;  // the failing step is undone
      V.setZero();
      const int seg = currentLink(follower);
      const int a_id = poly_ids[seg], b_id = poly_ids[std::min<int>(seg + 1, poly_ids.size() - 1)];
      const int last_valid = a_id;
      if (a_id >= 0 && b_id >= 0 && roadmap_.prune(a_id, b_id)) {
        out.prune_reasons.push_back(std::to_string(a_id) + "-" + std::to_string(b_id) + ": " + failure);
        if (observer) observer->onPrune(a_id, b_id, failure);
      }
      if (++out.replans > params_.max_replans) return finish("no_path");
      std::vector<int> ids = plan(last_valid);
      if (ids.empty()) return finish("no_path");
      // The milestones after last_valid were not part of the path finally followed.
      auto it = std::find(out.followed.rbegin(), out.followed.rend(), last_valid);
      if (it != out.followed.rend()) out.followed.erase(it.base(), out.followed.end());
      poly_ids.assign(1, -1);
      poly_ids.insert(poly_ids.end(), ids.begin(), ids.end());
      std::vector<Eigen::Vector3d> pts = positions(poly_ids);
      pts[0] = net.centroid(X);
      follower = makeFollower(pts, true);
      reached = 0;
      best_progress = -std::numeric_limits<double>::infinity();
      progress_time = t;
      continue;
    }

    const Eigen::Vector3d c_now = net.centroid(X);  // after a possible undo on the way back
    const double volume_error = std::abs(check.volume - net.restVolume()) / net.restVolume();
    out.max_volume_error = std::max(out.max_volume_error, volume_error);
    out.max_strain = std::max(out.max_strain, check.max_strain);
    out.max_pressure_change = std::max(out.max_pressure_change, check.pressure_change);
    out.max_penetration = std::max({out.max_penetration, cs.node_penetration, cs.feature_penetration});
    if (observer) {
      StepRecord r;
      r.step = step;
      r.t = t;
      r.centroid = c_now;
      r.volume = check.volume;
      r.energy = dynamics_.potentialEnergy(X);
      r.max_strain = check.max_strain;
      r.min_clearance = cs.min_clearance;
      r.target_milestone = poly_ids[std::min<int>(currentLink(follower) + 1, poly_ids.size() - 1)];
      observer->onStep(r, X);
    }
    if ((c_now - goal).norm() <= params_.goal_tolerance) {
      if (out.followed.back() != query_.goal) out.followed.push_back(query_.goal);
      return finish("goal");
    }
  }
  return finish("max_steps");
}

}  // namespace softpath::planning
