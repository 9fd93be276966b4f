// The field tables of workspace, roadmap and simulation. A table is data, one row per key, so
// the functions that hold the two long ones run past the 80 lines a function of logic keeps to.
#include "planning/ConfigFields.h"

#include "planning/MilestoneSamplers.h"
#include "planning/RoadmapBuilder.h"
#include "solvers/Integrator.h"
#include "solvers/LinearSolver.h"

namespace softpath::planning {

using core::autoField;
using core::booleanField;
using core::Bound;
using core::choiceField;
using core::FieldTable;
using core::integerField;
using core::numberField;
using core::RoadmapConfig;
using core::SimulationConfig;

namespace {
// The linear solvers of the registry, and klu, which is CVODE's own (SUNDIALS' KLU on the full
// Newton matrix) rather than a LinearSolver.
std::vector<std::string> linearSolverChoices() {
  std::vector<std::string> names = solvers::LinearSolver::names();
  names.push_back("klu");
  return names;
}
}  // namespace

const FieldTable<core::WorkspaceConfig>& workspaceFields() {
  using core::WorkspaceConfig;
  static const FieldTable<WorkspaceConfig> table{
      "workspace",
      "The box in which the roadmap samples milestones.",
      {
          core::required(core::vectorField<WorkspaceConfig>("min", &WorkspaceConfig::min, "L",
                                                            "Lower corner.")),
          core::required(core::vectorField<WorkspaceConfig>(
              "max", &WorkspaceConfig::max, "L",
              "Upper corner; greater than `workspace.min` in every coordinate.")),
      },
      true};
  return table;
}

const FieldTable<RoadmapConfig>& roadmapFields() {
  static const FieldTable<RoadmapConfig> table{
      "roadmap",
      "Roadmap settings.",
      {
          choiceField<RoadmapConfig>(
              "planner", &RoadmapConfig::planner, RoadmapBuilder::names,
              "Roadmap builder (OMPL). `lazy_prm` checks links only when a path uses them. The "
              "trees `rrt`, `rrt_connect`, `rrt_star` and `bit_star` grow from start to goal "
              "with uniform samples (`sampler`, `retract` and `neighbors` are the PRM family's) "
              "and, when a pruned link leaves no path, grow a new tree from the last valid "
              "milestone away from where the robot failed (`path.regrowths`): "
              "[planners.md](planners.md)."),
          integerField<RoadmapConfig>(
              "milestones", &RoadmapConfig::milestones, 1, INT_MAX,
              "Milestones sampled in the free workspace. Trees: the samples `rrt_star` and "
              "`bit_star` draw before they stop improving their first solution (`rrt` and "
              "`rrt_connect` stop at it)."),
          integerField<RoadmapConfig>("neighbors", &RoadmapConfig::neighbors, 1, INT_MAX,
                                      "Nearest neighbours each milestone is linked to."),
          numberField<RoadmapConfig>("clearance_weight", &RoadmapConfig::clearance_weight,
                                     Bound::NonNegative, "",
                                     "> 0 weights links by their distance to obstacles "
                                     "(minimal-energy paths); 0 uses plain length."),
          integerField<RoadmapConfig>(
              "max_milestones", &RoadmapConfig::max_milestones, 1, INT_MAX,
              "Memory guard on growth: while start and goal are not connected, milestones are "
              "added up to this many (at least `milestones`, which is checked when the roadmap is "
              "built; equal means no growth). A whole run takes about 10 kB per milestone (1.1 GB "
              "at 100 000); with the default budget growth ends on `max_time_s` long before this. "
              "Before `max_time_s` existed the default was `4000`. Trees: the samples a tree may "
              "draw before it gives up (`budget_exhausted` stays false)."),
          booleanField<RoadmapConfig>(
              "shortcut", &RoadmapConfig::shortcut,
              "Straighten every path estimate: from each milestone jump to the farthest later "
              "milestone of the path that is directly visible (exact segment test); the shortcut "
              "becomes a roadmap link and can be pruned like any other. `false` follows Dijkstra's "
              "path as the paper does."),
          booleanField<RoadmapConfig>(
              "centering", &RoadmapConfig::centering,
              "Centre every path estimate in the free space before it is followed (an elastic "
              "band: the path is resampled at R/2 and each point climbs the obstacle distance, "
              "smoothed over R/4, while a contraction keeps the path short; points and segments "
              "stay collision-free, exact tests). A point-robot path grazes rims and crosses "
              "openings at a slant; the centred one passes through the middle and lines up with an "
              "opening before entering it. `false` follows the roadmap's polyline."),
          autoField<RoadmapConfig>(
              "centering_distance", &RoadmapConfig::centering_distance, Bound::Positive, "L",
              "Obstacles nearer than this push the path estimate away. *auto*: 3 R."),
          numberField<RoadmapConfig>(
              "max_time_s", &RoadmapConfig::max_time_s, Bound::Positive, "s, wall clock",
              "Budget of the roadmap's growth while start and goal are not connected: grow to "
              "`milestones`, check, grow by half again, … until they connect, `max_milestones` is "
              "reached or this runs out. The roadmap depends only on the seed unless the budget "
              "runs out; then the run ends as `no_path` (exit 1) and `result.json`'s `roadmap` "
              "says so (`budget_exhausted`, `start_component`, `goal_component`, "
              "`larger_component`; the time is `timing.roadmap_s`), as does the summary line. The "
              "last round's export comes after the budget. 10 s holds a few hundred thousand "
              "milestones (a bug trap that needs 20 000–50 000 uniform milestones connects in 1–2 "
              "s) and stays small beside `simulation.max_wall_s`, which also ends the build. "
              "Trees: the budget of the tree's growth, and of each regrowth."),
          choiceField<RoadmapConfig>(
              "sampler", &RoadmapConfig::sampler, milestoneSamplerNames,
              "How milestones are drawn (OMPL's valid state samplers): `uniform` over the free "
              "workspace; `obstacle_based` on the obstacle surfaces (use it with `retract`: "
              "unretracted surface milestones rarely link); `gaussian` within about "
              "`sampler_distance` of a surface; `bridge` at free midpoints of blocked pairs "
              "(narrow passages only: open regions stay empty and thin walls starve it); "
              "`uniform_bridge` uniform and bridge draws in turn. Measurements: "
              "[algorithm.md](algorithm.md#milestone-sampling)."),
          autoField<RoadmapConfig>(
              "sampler_distance", &RoadmapConfig::sampler_distance, Bound::Positive, "L",
              "Pair distance of `gaussian` and `bridge` (standard deviation per axis): passages "
              "about the robot's width are the ones that matter. *auto*: 2 R."),
          booleanField<RoadmapConfig>(
              "retract", &RoadmapConfig::retract,
              "Move every sampled milestone away from its closest obstacle point, along the "
              "clearance gradient, until it reaches the medial axis (a second obstacle point as "
              "near), a clearance of `retract_distance`, or the workspace boundary; before PRM "
              "links it. Start and goal stay where they are."),
          autoField<RoadmapConfig>(
              "retract_distance", &RoadmapConfig::retract_distance, Bound::Positive, "L",
              "Clearance up to which milestones are moved: farther ones stay put, so open space "
              "keeps its uniform spread instead of collapsing onto far medial sheets; obstacles "
              "farther than the centring distance no longer push the path either. *auto*: "
              "`centering_distance`."),
          numberField<RoadmapConfig>(
              "squeeze_weight", &RoadmapConfig::squeeze_weight, Bound::NonNegative, "",
              "Charges each link for the squeezing it asks of the robot: along the link, every "
              "unit of length where the obstacle clearance c is below `squeeze_radius` costs 1 + "
              "`squeeze_weight` · (`squeeze_radius` / c − 1) instead of 1 (c held at ≥ "
              "`squeeze_radius` / 20). A gap of half the robot's size then costs 9 times its "
              "length, so the path goes round a gap the robot does not fit when a wider way exists "
              "within that detour, and through the least narrow one when none does. 0: plain "
              "lengths, as in the paper. Measurements: "
              "[algorithm.md](algorithm.md#roadmap-and-path-estimate-iva--planning)."),
          autoField<RoadmapConfig>(
              "squeeze_radius", &RoadmapConfig::squeeze_radius, Bound::Positive, "L",
              "Clearance below which a link counts as a squeeze. *auto*: the robot's half "
              "thickness, half its rest shape's extent along its thinnest principal axis (a ball's "
              "radius, a capsule's cross-section radius; not R, which for a capsule is larger) "
              "(result.json: `resolved.squeeze_radius`)."),
      }};
  return table;
}

const FieldTable<SimulationConfig>& simulationFields() {
  static const FieldTable<SimulationConfig> table{
      "simulation",
      "Simulation settings.",
      {
          choiceField<SimulationConfig>(
              "integrator", &SimulationConfig::integrator, solvers::Integrator::names,
              "Time integrator. `cvode` is SUNDIALS CVODE: variable-order, variable-step BDF with "
              "Newton iterations and an analytic Jacobian, error-controlled by `simulation.rtol` "
              "and `simulation.atol`; a step of `dt` from a state the contact resolver or the "
              "volume method changed is integrated as its own CVODE problem, restarted from that "
              "state; otherwise CVODE goes on from the last step, internal steps capped at `dt` "
              "(docs/algorithm.md)."),
          choiceField<SimulationConfig>(
              "linear_solver", &SimulationConfig::linear_solver, linearSolverChoices,
              "Sparse solver of the implicit step. With `cvode`, `cholmod`, `ldlt` and `cg` solve "
              "CVODE's Newton systems reduced to the 3N SPD system M + γC + γ²K (gas term exact), "
              "as for `implicit_euler`; `klu` factorises CVODE's full 6N Newton matrix with "
              "SUNDIALS' KLU (gas term left out of its Jacobian). `klu` is rejected with any other "
              "integrator."),
          enumField<SimulationConfig>(
              "refactor", &SimulationConfig::refactor,
              "When the implicit step refactorises its matrix. *every_step*: one Newton step of "
              "backward Euler linearised at the current state (Baraff and Witkin), a fresh "
              "factorisation each step. *when_needed*: the last factorisation preconditions "
              "conjugate gradients on the current system (gas term included) and the matrix is "
              "refactored only when that needs more than 8 iterations; the current system is then "
              "solved to a relative residual of 1e-8, so the policy changes the cost, not the "
              "result. *never*: one constant matrix per robot and `dt`, factorised once (Liu et "
              "al. 2013, \"Fast Simulation of Mass-Spring Systems\"): (M + dt C + dt² L) ⊗ I₃ with "
              "L the springs' weighted graph Laplacian, which bounds the spring stiffness from "
              "above at any state, turned or stretched; each step minimises the step's incremental "
              "potential (the exact nonlinear backward-Euler residual) by preconditioned nonlinear "
              "conjugate gradients, the constant factor as preconditioner (the gas's rank-one term "
              "by Sherman–Morrison against it), every iterate keeping the incremental potential at "
              "or below its start, until the update is below 1e-5 of the velocity or for at most "
              "20 iterations. Stable and dissipative at any `dt`. On small robots it converges to "
              "the nonlinear backward-Euler step (within 6e-5 of the velocity change on the "
              "162-node ball at dt 1/240); from about 2500 nodes the cap ends it 10–20% off, no "
              "closer than *every_step*; and on Ball in Cup at 10 times the default stiffness it "
              "does not reach the goal where *when_needed* does (docs/performance.md). *never* "
              "needs a direct solver (`cholmod` or `ldlt`). *when_needed* and *every_step* with "
              "`cg` both solve afresh. Not used by `explicit` or by `cvode`, which sets up its "
              "Newton matrix when CVODE's own heuristics ask for it. `timing.factorizations` in "
              "result.json counts the factorisations (one per run with *never*)."),
          enumField<SimulationConfig>(
              "cholmod", &SimulationConfig::cholmod,
              "CHOLMOD's factorisation method (`linear_solver: cholmod`): *auto* lets CHOLMOD "
              "choose by the flops per non-zero of the factor; the others force one, for solver "
              "ablations."),
          numberField<SimulationConfig>("cg_tolerance", &SimulationConfig::cg_tolerance,
                                        Bound::OpenUnit, "",
                                        "Relative residual at which the `cg` solver "
                                        "(Jacobi-preconditioned, warm-started) stops."),
          numberField<SimulationConfig>("rtol", &SimulationConfig::rtol, Bound::OpenUnit, "",
                                        "`cvode` only: relative tolerance of CVODE's local error "
                                        "test, on positions and velocities."),
          autoField<SimulationConfig>(
              "atol", &SimulationConfig::atol, Bound::Positive, "L",
              "`cvode` only: absolute tolerance on node positions; velocities get `atol` / `dt` "
              "[L/s], the velocity error that moves a node by `atol` within one step. *auto*: "
              "`rtol` · R: it scales with the robot, and a coordinate that happens to be near zero "
              "gets a tolerance of the robot's scale, not a tiny one that would dominate CVODE's "
              "error norm (result.json: `resolved.atol`). The control is per step: after K steps "
              "the error can be up to K times the tolerance, and it falls in proportion to it."),
          numberField<SimulationConfig>(
              "dt", &SimulationConfig::dt, Bound::Positive, "s",
              "Time step. Independent of mass and size because stiffness is per unit mass. At "
              "0.005 the contact projection of a fast ball moves single nodes far enough in one "
              "step to strain their springs to 0.7 at the cup's rim; at 0.0025 the peak is 0.31."),
          integerField<SimulationConfig>(
              "max_steps", &SimulationConfig::max_steps, 1, INT_MAX,
              "Step budget; the run stops with `max_steps` when it is spent."),
          autoField<SimulationConfig>(
              "goal_tolerance", &SimulationConfig::goal_tolerance, Bound::Positive, "L",
              "Distance of the centroid to the goal that counts as reached. *auto*: 0.1 R."),
          numberField<SimulationConfig>(
              "path_gain", &SimulationConfig::path_gain, Bound::NonNegative, "1/s²",
              "kp of the soft path-following acceleration towards the carrot point, before "
              "`adaptive_drive` scales it. With the default lookahead the robot cruises at about "
              "√kp R / 2 (8.7 R/s), 0.022 R a step at the default `dt`. At 600 a capsule sliding "
              "round the Tunnel's corners presses obstacle edges into its skin beyond the contact "
              "tolerance even with the adaptive drive (the squeezed robot springs forward faster "
              "than the drive can brake it); at 300 and 150 all four paper scenarios pass with no "
              "controller key set (docs/benchmark.md)."),
          autoField<SimulationConfig>(
              "path_damping", &SimulationConfig::path_damping, Bound::NonNegative, "1/s",
              "kd of the path-following acceleration. *auto*: 2 √kp (critical damping)."),
          autoField<SimulationConfig>(
              "lookahead", &SimulationConfig::lookahead, Bound::Positive, "L",
              "Carrot distance along the path ahead of the robot. *auto*: R."),
          numberField<SimulationConfig>(
              "stall_time", &SimulationConfig::stall_time, Bound::Positive, "s, simulated",
              "Simulated time without progress after which the current link is pruned and the path "
              "replanned (from the state recorded at the link's first milestone). With "
              "`adaptive_drive` the drive grows from a quarter of it on."),
          numberField<SimulationConfig>(
              "max_wait", &SimulationConfig::max_wait, Bound::Positive, "s, simulated",
              "Moving obstacles only: longest the robot holds in front of a moving obstacle that "
              "blocks the path ahead at the time it would get there; past it the link is pruned "
              "and the path replanned as after a stall "
              "([moving-obstacles.md](moving-obstacles.md))."),
          numberField<SimulationConfig>(
              "max_wall_s", &SimulationConfig::max_wall_s, Bound::Positive, "s, wall clock",
              "Wall-clock budget of the run: roadmap build, path estimates and simulation; past it "
              "the run ends at the next step as `\"stopped\": \"max_wall\"`, exit 1, with what it "
              "has ([failure-modes.md](failure-modes.md))."),
          booleanField<SimulationConfig>(
              "adaptive_drive", &SimulationConfig::adaptive_drive,
              "Adapt the path force to the robot's state: `path_gain` is scaled by a factor that "
              "falls linearly from 1 to 0.1 as the robot's use of its limits (the larger of strain "
              "/ `robot.limits.max_strain` and pressure change / "
              "`robot.limits.max_pressure_change`) goes from 0.6 to 0.95, recovers at most 2 per "
              "simulated second, and is multiplied by up to 4 while the robot makes no progress "
              "(from a quarter to three quarters of `stall_time`); the damping follows the square "
              "root of the factor. One default then serves narrow and wide passages "
              "(docs/algorithm.md). `false`: `path_gain` and `path_damping` always. log.csv's "
              "`drive_scale` is the factor of each step."),
          integerField<SimulationConfig>(
              "gentle_retries", &SimulationConfig::gentle_retries, 0, 100,
              "A link that broke a limit (or the volume tolerance) is retried this many times from "
              "the state recorded at its first milestone, each time with half the drive of the "
              "last, before it is pruned. Stalls are pruned at once."),
          autoField<SimulationConfig>(
              "prune_radius", &SimulationConfig::prune_radius, Bound::NonNegative, "L",
              "When a link is pruned, every other link whose segment passes within this distance "
              "of the robot's centroid where it failed is pruned with it: a passage the robot "
              "could not get through fails every link through it, and trying them one at a time "
              "costs a stall or a squeeze each. Links of the milestone the robot goes back to that "
              "lead away from that place are kept, and when the pruning leaves no path from there "
              "it is undone, for this failure and the earlier ones (only the failing links stay "
              "pruned, and `prune_reasons` lists only those). *auto*: 1.5 R (result.json: "
              "`resolved.prune_radius`). 0: the failing link alone, as in the paper."),
      }};
  return table;
}

}  // namespace softpath::planning
