// contact.model: barrier (solvers/ContactModel.h, docs/contact.md#the-barrier-inside-the-step).
// Before each step, the pairs between the robot's and the static obstacles' surfaces closer than
// dhat (the contact tolerance) go into the implicit solve as IPC's log barrier: robot nodes
// against obstacle triangles, obstacle vertices against robot faces, robot edges against every
// obstacle edge (a robot edge sags into a tessellated sphere between its vertices as it does
// across a box's corner). After it, the additive CCD bound over the pairs the step could
// bring together scales the step's displacement so that none of them closes below a tenth of its
// distance. Pairs already through each other (a node inside an obstacle, an obstacle vertex
// behind a robot face, a robot edge whose closest point is inside) are left out of both: the
// unsigned distance would hold them through, and the projection after the step resolves them.
// Moving obstacles are left to the projection.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "core/ContactKernels.h"
#include "core/Error.h"
#include "solvers/BarrierEnergy.h"
#include "solvers/ContactModel.h"

namespace softpath::solvers {

namespace {

using Vec3 = Eigen::Vector3d;

// Obstacle primitives hashed by the cells of points sampled over them at most a cell apart, so
// that a query box grown by a cell finds every primitive that reaches into the box, however
// large its triangles are.
class SampleGrid {
 public:
  explicit SampleGrid(double cell) : cell_(cell), inv_(1.0 / cell) {}
  void addPoint(const Vec3& p, int id) { add(key(p), id); }
  void addTriangle(const Vec3& a, const Vec3& b, const Vec3& c, int id) {
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest * inv_)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        add(key(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n)), id);
  }
  void addSegment(const Vec3& a, const Vec3& b, int id) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() * inv_)));
    for (int i = 0; i <= n; ++i) add(key(a + (b - a) * (double(i) / n)), id);
  }
  // Visits each primitive id listed in a cell the box [lo, hi] grown by a cell reaches; ids may
  // repeat (the caller stamps them).
  template <class F>
  void query(const Vec3& lo, const Vec3& hi, F&& visit) const {
    const Vec3 a = lo.array() - cell_, b = hi.array() + cell_;
    for (auto x = coord(a.x()); x <= coord(b.x()); ++x)
      for (auto y = coord(a.y()); y <= coord(b.y()); ++y)
        for (auto z = coord(a.z()); z <= coord(b.z()); ++z) {
          const auto it = cells_.find(pack(x, y, z));
          if (it == cells_.end()) continue;
          for (int id : it->second) visit(id);
        }
  }

 private:
  std::int64_t coord(double v) const { return static_cast<std::int64_t>(std::floor(v * inv_)); }
  static std::int64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
    constexpr std::int64_t bias = 1 << 20;
    return ((x + bias) << 42) | ((y + bias) << 21) | (z + bias);
  }
  std::int64_t key(const Vec3& p) const { return pack(coord(p.x()), coord(p.y()), coord(p.z())); }
  void add(std::int64_t k, int id) {
    auto& list = cells_[k];
    if (list.empty() || list.back() != id) list.push_back(id);
  }
  double cell_, inv_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

// A pair counts when its distance is below `reach`; touching pairs (no direction) are left to
// the projection.
bool near(double squared_distance, double reach) {
  return squared_distance > 0 && squared_distance < reach * reach;
}

bool lexLess(const Vec3& a, const Vec3& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// Pairs found by one broad phase, each with its squared distance.
struct Gathered {
  std::vector<BarrierPair> pairs;
  std::vector<double> squared;
  void add(const BarrierPair& p, double d2) {
    pairs.push_back(p);
    squared.push_back(d2);
  }
};

// The one broad phase of a step reaches this many times the last step's largest node
// displacement (and at least dhat), so that its pairs serve the CCD after the step as well as
// the solve; a step that moves farther gathers again.
constexpr double kMotionMargin = 1.5;

// The step keeps at least this fraction of every pair's distance (the CCD bound's `keep`).
constexpr double kKeepDistance = 0.1;

class BarrierContact final : public ContactModel {
 public:
  explicit BarrierContact(const ContactModelContext& c);
  std::string name() const override { return "barrier"; }
  bool needsLinearisedStep() const override { return true; }
  void beforeStep(RobotDynamics& dynamics, const Eigen::VectorXd& X) override;
  ContactModelStats afterStep(RobotDynamics& dynamics, const Eigen::VectorXd& X_prev,
                              Eigen::VectorXd& X, Eigen::VectorXd& V) override;

 private:
  // Every pair closer than `reach` at X.
  Gathered gather(const Eigen::VectorXd& X, double reach);
  void gatherNodes(const Eigen::VectorXd& X, double reach, Gathered& out);
  void gatherFaces(const Eigen::VectorXd& X, double reach, Gathered& out);
  void gatherEdges(const Eigen::VectorXd& X, double reach, Gathered& out);
  // Visits each id of `grid` near the box once per call.
  template <class F>
  void candidates(const SampleGrid& grid, const Vec3& lo, const Vec3& hi, double reach, F&& visit) {
    ++round_;
    grid.query(lo.array() - reach, hi.array() + reach, [&](int id) {
      if (stamp_[id] == round_) return;
      stamp_[id] = round_;
      visit(id);
    });
  }

  const geometry::ObstacleSet& obstacles_;
  const core::SpringNetwork& robot_;
  double dhat_, kappa_;
  std::vector<Vec3> vertices_;                  // obstacle vertices, each position once
  std::vector<std::array<Vec3, 3>> triangles_;  // obstacle triangles
  std::vector<std::pair<Vec3, Vec3>> edges_;    // obstacle edges, each once
  SampleGrid vertex_grid_, triangle_grid_, edge_grid_;
  std::vector<std::pair<int, int>> robot_edges_;  // each edge of the robot's faces once
  std::vector<int> stamp_;
  int round_ = 0;
  BarrierEnergy energy_;
  Eigen::VectorXd start_;  // the step's start, where near_ was gathered
  Gathered near_;          // the pairs closer than reach_ there
  double reach_ = 0, last_motion_ = 0;
};

BarrierContact::BarrierContact(const ContactModelContext& c)
    : obstacles_(c.obstacles),
      robot_(c.robot),
      dhat_(c.tolerance),
      // kappa = m / dt^2, m the mean node mass: the barrier's share h^2 kappa b''(d) of the step
      // matrix M + h^2 K is then m b''(d) whatever dt is, and it stops a node that closes a
      // tolerance per step (kinetic energy m dhat^2 / 2 dt^2 = kappa dhat^2 / 2) at about a
      // third of the tolerance, where b(d) = dhat^2 / 2. Faster nodes are the CCD's.
      kappa_(c.robot.totalMass() / c.robot.numNodes() / (c.dt * c.dt)),
      vertex_grid_(c.robot.longestRestEdge()),
      triangle_grid_(c.robot.longestRestEdge()),
      edge_grid_(c.robot.longestRestEdge()) {
  if (c.robot.isRod() || c.robot.faces().rows() == 0)
    throw core::InputError(
        "contact.model: 'barrier' needs a closed robot surface; an open rod's segments are "
        "capsules kept out by the projection (use 'projection')");
  if (!(dhat_ > 0))
    throw core::InputError("contact.model: 'barrier' needs contact.tolerance > 0 (its dhat)");
  const core::TriangleMesh& mesh = c.obstacles.merged();
  for (int v = 0; v < mesh.numVertices(); ++v) vertices_.push_back(mesh.vertex(v));
  std::sort(vertices_.begin(), vertices_.end(), lexLess);
  vertices_.erase(std::unique(vertices_.begin(), vertices_.end()), vertices_.end());
  for (int v = 0; v < static_cast<int>(vertices_.size()); ++v)
    vertex_grid_.addPoint(vertices_[v], v);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    triangles_.push_back(
        {mesh.vertex(mesh.F(f, 0)), mesh.vertex(mesh.F(f, 1)), mesh.vertex(mesh.F(f, 2))});
    triangle_grid_.addTriangle(triangles_[f][0], triangles_[f][1], triangles_[f][2], f);
  }
  // Every obstacle edge once, by its ends' positions (parts added as separate meshes may repeat
  // a vertex), smooth ones too: a robot edge sags between a sphere's vertices as it does across a
  // box's corner.
  const auto id = [&](int v) {
    const Vec3 p = mesh.vertex(v);
    return static_cast<int>(std::lower_bound(vertices_.begin(), vertices_.end(), p, lexLess) -
                            vertices_.begin());
  };
  std::vector<std::pair<int, int>> obstacle_edges;
  for (int f = 0; f < mesh.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = id(mesh.F(f, k)), b = id(mesh.F(f, (k + 1) % 3));
      if (a != b) obstacle_edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(obstacle_edges.begin(), obstacle_edges.end());
  obstacle_edges.erase(std::unique(obstacle_edges.begin(), obstacle_edges.end()),
                       obstacle_edges.end());
  for (const auto& [a, b] : obstacle_edges) {
    edge_grid_.addSegment(vertices_[a], vertices_[b], static_cast<int>(edges_.size()));
    edges_.emplace_back(vertices_[a], vertices_[b]);
  }
  const core::Faces& F = robot_.faces();
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      robot_edges_.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(robot_edges_.begin(), robot_edges_.end());
  robot_edges_.erase(std::unique(robot_edges_.begin(), robot_edges_.end()), robot_edges_.end());
  const std::size_t most = std::max({vertices_.size(), triangles_.size(), edges_.size()});
  stamp_.assign(most, -1);
}

// Robot nodes against obstacle triangles.
void BarrierContact::gatherNodes(const Eigen::VectorXd& X, double reach, Gathered& out) {
  for (int i = 0; i < robot_.numNodes(); ++i) {
    const Vec3 x = X.segment<3>(3 * i);
    if (obstacles_.isInside(x)) continue;  // through already: the projection's
    candidates(triangle_grid_, x, x, reach, [&](int t) {
      const core::ContactPoints p{x, triangles_[t][0], triangles_[t][1], triangles_[t][2]};
      const double d2 = core::pointTriangleSquaredDistance(p);
      if (near(d2, reach)) out.add({false, {i, -1, -1, -1}, p, 0}, d2);
    });
  }
}

// Obstacle vertices against robot faces.
void BarrierContact::gatherFaces(const Eigen::VectorXd& X, double reach, Gathered& out) {
  const core::Faces& F = robot_.faces();
  for (int f = 0; f < F.rows(); ++f) {
    const std::array<int, 3> n{F(f, 0), F(f, 1), F(f, 2)};
    const Vec3 a = X.segment<3>(3 * n[0]), b = X.segment<3>(3 * n[1]), c = X.segment<3>(3 * n[2]);
    candidates(vertex_grid_, a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c), reach,
               [&](int v) {
                 const core::ContactPoints p{vertices_[v], a, b, c};
                 // On the face's inner side the vertex is through it: the projection's.
                 if ((b - a).cross(c - a).dot(vertices_[v] - a) <= 0) return;
                 const double d2 = core::pointTriangleSquaredDistance(p);
                 if (near(d2, reach)) out.add({false, {-1, n[0], n[1], n[2]}, p, 0}, d2);
               });
  }
}

// Robot edges against obstacle edges, mollified by their rest lengths.
void BarrierContact::gatherEdges(const Eigen::VectorXd& X, double reach, Gathered& out) {
  const Eigen::VectorXd& rest = robot_.restPositions();
  for (const auto& edge : robot_edges_) {
    // Plain names, not a structured binding: clang before 16 cannot capture those in a lambda.
    const int i = edge.first, j = edge.second;
    const Vec3 a = X.segment<3>(3 * i), b = X.segment<3>(3 * j);
    candidates(edge_grid_, a.cwiseMin(b), a.cwiseMax(b), reach, [&](int e) {
      const core::ContactPoints p{a, b, edges_[e].first, edges_[e].second};
      double s = 0;
      const double d2 = core::edgeEdgeSquaredDistance(p, &s);
      if (!near(d2, reach)) return;
      // Where the robot edge is closest: inside an obstacle the edge cuts through it already,
      // and the pair is the projection's.
      if (obstacles_.isInside((1 - s) * a + s * b)) return;
      const double rest_length = (rest.segment<3>(3 * i) - rest.segment<3>(3 * j)).norm();
      out.add({true,
               {i, j, -1, -1},
               p,
               core::edgeEdgeMollifierThreshold(rest_length,
                                                (edges_[e].second - edges_[e].first).norm())},
              d2);
    });
  }
}

Gathered BarrierContact::gather(const Eigen::VectorXd& X, double reach) {
  Gathered pairs;
  gatherNodes(X, reach, pairs);
  gatherFaces(X, reach, pairs);
  gatherEdges(X, reach, pairs);
  return pairs;
}

void BarrierContact::beforeStep(RobotDynamics& dynamics, const Eigen::VectorXd& X) {
  start_ = X;
  reach_ = std::max(dhat_, kMotionMargin * last_motion_);
  near_ = gather(X, reach_);
  std::vector<BarrierPair> active;
  for (std::size_t k = 0; k < near_.pairs.size(); ++k)
    if (near_.squared[k] < dhat_ * dhat_) active.push_back(near_.pairs[k]);
  energy_.set(dhat_, kappa_, std::move(active));
  dynamics.setBarrier(&energy_);
}

// The largest fraction of the step X_prev -> X along which no pair that the step could bring
// together closes below kKeepDistance of its distance at X_prev; X and V are scaled back to it.
// The pairs are those closer at X_prev than the largest node displacement (the obstacles are
// static, so no other pair can meet): the step's broad phase found them when it reached that
// far, and a step that moved farther gathers again.
ContactModelStats BarrierContact::afterStep(RobotDynamics& dynamics, const Eigen::VectorXd& X_prev,
                                            Eigen::VectorXd& X, Eigen::VectorXd& V) {
  dynamics.setBarrier(nullptr);
  ContactModelStats stats;
  stats.pairs = static_cast<int>(energy_.pairs().size());
  energy_.clear();
  if (!X.allFinite() || !V.allFinite()) return stats;
  const Eigen::VectorXd P = X - X_prev;
  double reach = 0;
  for (int i = 0; i < robot_.numNodes(); ++i) reach = std::max(reach, P.segment<3>(3 * i).norm());
  last_motion_ = reach;
  if (!(reach > 0)) return stats;
  if (reach > reach_ || X_prev != start_) near_ = gather(X_prev, reach);
  double t = 1;
  for (std::size_t k = 0; k < near_.pairs.size(); ++k) {
    if (!(near_.squared[k] < reach * reach)) continue;
    const BarrierPair& pair = near_.pairs[k];
    core::ContactPoints p{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    for (int m = 0; m < 4; ++m)
      if (pair.nodes[m] >= 0) p[m] = P.segment<3>(3 * pair.nodes[m]);
    const core::ContactPoints x = energy_.points(pair, X_prev);
    t = std::min(t, pair.edge_edge ? core::edgeEdgeStepBound(x, p, kKeepDistance)
                                   : core::pointTriangleStepBound(x, p, kKeepDistance));
  }
  if (t < 1) {
    X = X_prev + t * P;
    V *= t;
  }
  stats.step_fraction = t;
  return stats;
}

}  // namespace

std::unique_ptr<ContactModel> makeBarrierContact(const ContactModelContext& context) {
  return std::make_unique<BarrierContact>(context);
}

}  // namespace softpath::solvers
