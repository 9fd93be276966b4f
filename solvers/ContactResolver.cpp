#include "solvers/ContactResolver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "geometry/ObstacleFeatures.h"
#include "geometry/TriangleKernels.h"
#include "solvers/MovingContact.h"
#include "solvers/RodContact.h"

namespace softpath::solvers {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Projected and stopped nodes land this fraction of the contact tolerance outside the surface:
// clear of round-off, so the next step's inside test does not catch them again, yet deep inside
// the band that counts as contact.
constexpr double kPushFraction = 0.1;
// Radius of the rounding of convex sharp edges (filletNormal), in robot edge lengths: wide
// enough that a node beside the edge feels it, small against the robot.
constexpr double kFilletFraction = 0.25;
// Swept-test restarts per node and step: an entry, a slide and a second entry cover a node
// moving into a concave corner; more would only chase round-off.
constexpr int kMaxBounces = 3;

struct CellKey {
  static std::int64_t of(const Eigen::Vector3d& p, double inv_cell) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() * inv_cell)) + (1 << 20);
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() * inv_cell)) + (1 << 20);
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() * inv_cell)) + (1 << 20);
    return (ix << 42) | (iy << 21) | iz;
  }
  static std::int64_t offset(std::int64_t key, int dx, int dy, int dz) {
    return key + (static_cast<std::int64_t>(dx) << 42) + (static_cast<std::int64_t>(dy) << 21) + dz;
  }
};
}  // namespace

struct ContactResolver::Impl {
  const geometry::ObstacleSet& obstacles;
  const core::SpringNetwork& robot;
  double cell = 0, inv_cell = 0, push = 0, margin = 0;
  // Static obstacle feature points (every vertex and samples along sharp edges), hashed by cell.
  std::vector<Eigen::Vector3d> features;
  std::unordered_map<std::int64_t, std::vector<int>> feature_grid;
  // Convex sharp obstacle edges, each with the outward normals of its two faces, for the rounded
  // contact normal near them (filletNormal).
  struct ConvexEdge {
    Eigen::Vector3d p0, p1, n0, n1;
    Eigen::AlignedBox3d box;  // the segment grown by the fillet radius
  };
  std::vector<ConvexEdge> convex_edges;
  std::unordered_map<std::int64_t, std::vector<int>> edge_grid;
  double fillet = 0;
  // Robot topology: faces incident to each node (CSR).
  std::vector<int> node_face_begin, node_faces;
  // Per-step scratch.
  std::vector<int> near_nodes, feature_stamp, candidate_features, pushed_features, moved_nodes,
      node_stamp;
  std::vector<std::vector<int>> feature_nodes;
  int stamp = 0;
  std::vector<NodeContact> contacts, nearby;
  std::vector<FaceContact> nearby_features;
  Eigen::VectorXd integrated_velocity;  // V as the integrator left it, for removed_speed
  bool report_nearby = false;
  mutable std::vector<int> face_stamp;
  mutable std::vector<std::pair<int, Eigen::Vector3d>> ties;
  mutable int face_round = 0;

  Impl(const geometry::ObstacleSet& o, const core::SpringNetwork& r, double tol)
      : obstacles(o), robot(r) {
    cell = r.longestRestEdge();
    inv_cell = 1.0 / cell;
    push = kPushFraction * tol;
    margin = std::max(2.0 * tol, cell);  // nodes this close look for obstacle features
    fillet = kFilletFraction * cell;
    if (!o.empty()) {
      std::vector<int> sharp_vertices;
      std::vector<std::pair<int, int>> edges;
      o.sharpFeaturesIn(o.bounds(), sharp_vertices, edges);
      buildFeatures(edges);
      buildConvexEdges(edges);
    }
    buildTopology();
    feature_stamp.assign(features.size(), -1);
    face_stamp.assign(r.faces().rows(), -1);
    node_stamp.assign(r.numNodes(), -1);
    feature_nodes.resize(features.size());
  }

  // Feature points: every obstacle vertex (once per position), and points along the sharp edges
  // at half a cell. The vertices of smooth obstacles count too: a robot face pressed on a finely
  // tessellated sphere lies across the sphere's vertices, which it would otherwise swallow by the
  // cap's height (0.029 in Many Spheres, three contact tolerances) while every node stays outside.
  void buildFeatures(const std::vector<std::pair<int, int>>& edges) {
    const auto& mesh = obstacles.merged();
    features.reserve(mesh.numVertices());
    for (int v = 0; v < mesh.numVertices(); ++v) features.push_back(mesh.vertex(v));
    std::sort(features.begin(), features.end(),
              [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
              });
    features.erase(std::unique(features.begin(), features.end()), features.end());
    const double spacing = 0.5 * cell;
    for (const auto& [a, b] : edges) {
      const Eigen::Vector3d pa = mesh.vertex(a), pb = mesh.vertex(b);
      const int pieces = static_cast<int>(std::ceil((pb - pa).norm() / spacing));
      for (int k = 1; k < pieces; ++k) features.push_back(pa + (pb - pa) * (double(k) / pieces));
    }
    for (int i = 0; i < static_cast<int>(features.size()); ++i)
      feature_grid[CellKey::of(features[i], inv_cell)].push_back(i);
  }

  // The convex sharp edges with their two faces' normals (faces matched by vertex position, so
  // that parts welded or split by the obstacle set do not matter); edges with other than two
  // faces, or concave ones, are left out.
  void buildConvexEdges(const std::vector<std::pair<int, int>>& edges) {
    const auto& mesh = obstacles.merged();
    std::unordered_map<std::int64_t, std::vector<int>>
        faces_at;  // faces by the cell of each vertex
    const double inv = inv_cell;
    for (int f = 0; f < mesh.numFaces(); ++f)
      for (int k = 0; k < 3; ++k) {
        auto& list = faces_at[CellKey::of(mesh.vertex(mesh.F(f, k)), inv)];
        if (list.empty() || list.back() != f) list.push_back(f);
      }
    const double eps = 1e-9 * (1.0 + obstacles.bounds().diagonal().norm());
    for (const auto& [a, b] : edges) {
      const Eigen::Vector3d pa = mesh.vertex(a), pb = mesh.vertex(b);
      std::vector<int> incident;
      for (int f : faces_at[CellKey::of(pa, inv)]) {
        int hits = 0;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d v = mesh.vertex(mesh.F(f, k));
          if ((v - pa).norm() <= eps || (v - pb).norm() <= eps) ++hits;
        }
        if (hits == 2 && std::find(incident.begin(), incident.end(), f) == incident.end())
          incident.push_back(f);
      }
      if (incident.size() != 2) continue;
      Eigen::Vector3d n[2], far[2];
      for (int s = 0; s < 2; ++s) {
        const int f = incident[s];
        const Eigen::Vector3d v0 = mesh.vertex(mesh.F(f, 0)), v1 = mesh.vertex(mesh.F(f, 1)),
                              v2 = mesh.vertex(mesh.F(f, 2));
        n[s] = (v1 - v0).cross(v2 - v0).normalized();
        far[s] = (v0 + v1 + v2) / 3.0;
      }
      // Convex (the second face lies behind the first one's plane) and sharp by the obstacle
      // set's own test, which chose these edges.
      if (n[0].dot(far[1] - pa) >= -eps || !geometry::isSharpDihedral(n[0], n[1])) continue;
      ConvexEdge e{pa, pb, n[0], n[1], Eigen::AlignedBox3d(pa.cwiseMin(pb), pa.cwiseMax(pb))};
      e.box.min().array() -= fillet;
      e.box.max().array() += fillet;
      const int id = static_cast<int>(convex_edges.size());
      convex_edges.push_back(e);
      const double spacing = 0.5 * cell;
      const int pieces = std::max(1, static_cast<int>(std::ceil((pb - pa).norm() / spacing)));
      std::vector<std::int64_t> keys;
      for (int k = 0; k <= pieces; ++k)
        keys.push_back(CellKey::of(pa + (pb - pa) * (double(k) / pieces), inv));
      std::sort(keys.begin(), keys.end());
      keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
      for (auto key : keys) edge_grid[key].push_back(id);
    }
  }

  // Contact normal at the obstacle surface point c whose face has outward normal n, with the
  // convex sharp edges rounded: within `fillet` of such an edge the normal turns toward the
  // other face's, up to their bisector at the edge itself, as on an edge rounded by a fillet.
  // A skin node caught just beside a sharp edge (e.g. under a wall at the rim of a hole) has
  // only the flat face's normal with the sharp edge: the drive into that face is lost and the
  // node stays hooked while the body is pulled through; on a rounded edge the same push slides
  // it round the edge, as the frictionless skin of a continuous membrane would.
  Eigen::Vector3d filletNormal(const Eigen::Vector3d& c, const Eigen::Vector3d& n) const {
    if (convex_edges.empty()) return n;
    const std::int64_t key = CellKey::of(c, inv_cell);
    double best = fillet;
    Eigen::Vector3d out = n;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = edge_grid.find(CellKey::offset(key, dx, dy, dz));
          if (it == edge_grid.end()) continue;
          for (int id : it->second) {
            const ConvexEdge& e = convex_edges[id];
            if (!e.box.contains(c)) continue;
            const Eigen::Vector3d ab = e.p1 - e.p0;
            const double t = std::clamp((c - e.p0).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
            const double d = (c - (e.p0 + t * ab)).norm();
            if (d >= best) continue;
            Eigen::Vector3d other;
            if (n.dot(e.n0) > 0.999)
              other = e.n1;
            else if (n.dot(e.n1) > 0.999)
              other = e.n0;
            else
              continue;
            const Eigen::Vector3d tangent = (other - other.dot(n) * n).normalized();
            const double phi =
                0.5 * std::acos(std::clamp(n.dot(other), -1.0, 1.0)) * (1.0 - d / fillet);
            best = d;
            out = std::cos(phi) * n + std::sin(phi) * tangent;
          }
        }
    return out;
  }

  void buildTopology() {
    const auto& F = robot.faces();
    const int n = robot.numNodes();
    node_face_begin.assign(n + 1, 0);
    for (int f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) ++node_face_begin[F(f, k) + 1];
    for (int i = 0; i < n; ++i) node_face_begin[i + 1] += node_face_begin[i];
    node_faces.resize(node_face_begin[n]);
    std::vector<int> fill(node_face_begin.begin(), node_face_begin.end() - 1);
    for (int f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) node_faces[fill[F(f, k)]++] = f;
  }

  static void removeInwardVelocity(Eigen::Ref<Eigen::Vector3d> v, const Eigen::Vector3d& outward) {
    const double vn = v.dot(outward);
    if (vn < 0) v -= vn * outward;
  }

  // Winding number of the robot surface about q (robot faces are outward oriented): the exact
  // inside test, used where the local test below cannot decide.
  bool insideRobot(const Eigen::VectorXd& X, const Eigen::Vector3d& q) const {
    const auto& F = robot.faces();
    double omega = 0;
    for (int f = 0; f < F.rows(); ++f)
      omega += geometry::solidAngle(q, X.segment<3>(3 * F(f, 0)), X.segment<3>(3 * F(f, 1)),
                                    X.segment<3>(3 * F(f, 2)));
    return omega > 2.0 * std::numbers::pi;
  }

  // Closest robot face to q among the faces of `nodes`, with the side of the surface q is on.
  struct FaceHit {
    int face = -1;
    Eigen::Vector3d bary, point, normal;
    double distance = kInf;
    double signed_distance = kInf;  // < 0: q is behind the surface (inside the robot)
  };
  FaceHit closestFace(const Eigen::VectorXd& X, const Eigen::Vector3d& q,
                      const std::vector<int>& nodes) const {
    const auto& F = robot.faces();
    FaceHit best;
    ++face_round;
    ties.clear();
    for (int node : nodes)
      for (int k = node_face_begin[node]; k < node_face_begin[node + 1]; ++k) {
        const int f = node_faces[k];
        if (face_stamp[f] == face_round) continue;  // faces are shared by up to three nodes
        face_stamp[f] = face_round;
        const Eigen::Vector3d a = X.segment<3>(3 * F(f, 0)), b = X.segment<3>(3 * F(f, 1)),
                              c = X.segment<3>(3 * F(f, 2));
        Eigen::Vector3d bary;
        const Eigen::Vector3d cp = geometry::closestPointOnTriangle(q, a, b, c, &bary);
        const double d = (q - cp).norm();
        if (d < best.distance - 1e-12) {
          best = {f, bary, cp, (b - a).cross(c - a).normalized(), d, kInf};
          ties.clear();
        }
        if (std::abs(d - best.distance) <= 1e-12) ties.push_back({f, bary});
      }
    if (best.face < 0) return best;
    // Several faces share the closest point when it lies on an edge or a vertex: their
    // angle-weighted normals (Baerentzen and Aanaes' pseudo-normal) decide the side.
    Eigen::Vector3d pseudo = Eigen::Vector3d::Zero();
    for (const auto& [f, bary] : ties) {
      const Eigen::Vector3d a = X.segment<3>(3 * F(f, 0)), b = X.segment<3>(3 * F(f, 1)),
                            c = X.segment<3>(3 * F(f, 2));
      double weight = 1.0;
      for (int v = 0; v < 3; ++v)
        if (bary[v] == 1.0) {
          const Eigen::Vector3d p0 = X.segment<3>(3 * F(f, v)),
                                p1 = X.segment<3>(3 * F(f, (v + 1) % 3)),
                                p2 = X.segment<3>(3 * F(f, (v + 2) % 3));
          weight =
              std::acos(std::clamp((p1 - p0).normalized().dot((p2 - p0).normalized()), -1.0, 1.0));
        }
      pseudo += weight * (b - a).cross(c - a).normalized();
    }
    best.signed_distance = (q - best.point).dot(pseudo) >= 0 ? best.distance : -best.distance;
    return best;
  }

  // Collects the feature points within one cell of any node in `near_nodes`, and the nodes near
  // each of them.
  void gatherFeatures(const Eigen::VectorXd& X) {
    ++stamp;
    candidate_features.clear();
    for (int node : near_nodes) {
      const std::int64_t key = CellKey::of(X.segment<3>(3 * node), inv_cell);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = feature_grid.find(CellKey::offset(key, dx, dy, dz));
            if (it == feature_grid.end()) continue;
            for (int fp : it->second) {
              // Only nodes within two rest edge lengths can own a face that q pokes through.
              if ((features[fp] - X.segment<3>(3 * node)).squaredNorm() > 4 * cell * cell) continue;
              if (feature_stamp[fp] != stamp) {
                feature_stamp[fp] = stamp;
                feature_nodes[fp].clear();
                candidate_features.push_back(fp);
              }
              feature_nodes[fp].push_back(node);
            }
          }
    }
    // The face a feature pokes through belongs to one of the nodes nearest to it: keeping the
    // few nearest makes the face search a dozen faces instead of dozens.
    for (int fp : candidate_features) {
      auto& nodes = feature_nodes[fp];
      if (nodes.size() <= kNearestNodes) continue;
      const Eigen::Vector3d& q = features[fp];
      std::partial_sort(nodes.begin(), nodes.begin() + kNearestNodes, nodes.end(),
                        [&](int a, int b) {
                          return (X.segment<3>(3 * a) - q).squaredNorm() <
                                 (X.segment<3>(3 * b) - q).squaredNorm();
                        });
      nodes.resize(kNearestNodes);
    }
  }
  static constexpr std::size_t kNearestNodes = 4;

  // Depth of the deepest feature point inside the robot, among those near `near_nodes`.
  double deepestFeature(const Eigen::VectorXd& X) {
    if (near_nodes.empty() || features.empty()) return 0;
    gatherFeatures(X);
    return deepestOf(X, candidate_features);
  }
  double deepestOf(const Eigen::VectorXd& X, const std::vector<int>& which) const {
    double worst = 0;
    for (int fp : which) {
      const FaceHit hit = closestFace(X, features[fp], feature_nodes[fp]);
      // A local "behind the face" is confirmed by the winding number, the exact inside test.
      if (hit.face >= 0 && hit.signed_distance >= 0) continue;
      if (insideRobot(X, features[fp])) worst = std::max(worst, hit.distance);
    }
    return worst;
  }

  // Pushes robot faces off feature points that poke through them. Returns the number pushed.
  int resolveFeatures(Eigen::VectorXd& X, Eigen::VectorXd& V) {
    if (features.empty() || near_nodes.empty()) return 0;
    gatherFeatures(X);
    const auto& F = robot.faces();
    pushed_features.clear();
    moved_nodes.clear();
    for (int fp : candidate_features) {
      const Eigen::Vector3d& q = features[fp];
      const FaceHit hit = closestFace(X, q, feature_nodes[fp]);
      if (hit.face < 0) continue;
      if (hit.signed_distance >= 0) continue;
      // The side is decided locally, on the faces of the few nearest nodes; where the robot's
      // surface folds near the feature (the skin hugging the corner of an opening) the closest
      // of those faces can be the wrong one, and a feature outside the robot then looks deep
      // inside it: pushing that face by the false depth throws its nodes across a whole edge
      // length in one step. Beyond the contact tolerance the winding number, the exact inside
      // test, confirms it first.
      if (hit.distance > 10 * push && !insideRobot(X, q)) continue;
      pushed_features.push_back(fp);
      const double depth = hit.distance + push;
      const double w2 = hit.bary.squaredNorm();
      for (int k = 0; k < 3; ++k) {
        const int node = F(hit.face, k);
        X.segment<3>(3 * node) -= (hit.bary[k] * depth / w2) * hit.normal;
        if (node_stamp[node] != stamp) node_stamp[node] = stamp, moved_nodes.push_back(node);
        removeInwardVelocity(V.segment<3>(3 * node), -hit.normal);
      }
    }
    return static_cast<int>(pushed_features.size());
  }
};

ContactResolver::ContactResolver(const geometry::ObstacleSet& obstacles,
                                 const core::SpringNetwork& robot, double tolerance)
    : impl_(std::make_unique<Impl>(obstacles, robot, tolerance)), tolerance_(tolerance) {}

ContactResolver::~ContactResolver() = default;

const std::vector<NodeContact>& ContactResolver::contacts() const { return impl_->contacts; }
const std::vector<NodeContact>& ContactResolver::nearby() const { return impl_->nearby; }
const std::vector<FaceContact>& ContactResolver::nearbyFeatures() const {
  return impl_->nearby_features;
}
void ContactResolver::setReportNearby(bool report) { impl_->report_nearby = report; }

int ContactResolver::numFeaturePoints() const { return static_cast<int>(impl_->features.size()); }

void ContactResolver::addMoving(const geometry::MovingObstacle& obstacle) {
  if (!moving_) moving_ = std::make_unique<MovingContact>(impl_->robot, tolerance_);
  moving_->add(obstacle);
}

ContactStats ContactResolver::resolve(const Eigen::VectorXd& X_prev, Eigen::VectorXd& X,
                                      Eigen::VectorXd& V, double t_prev, double t) {
  ContactStats stats = resolveStatic(X_prev, X, V);
  if (moving_)
    moving_->resolve(X_prev, X, V, t_prev, t, impl_->report_nearby, stats, impl_->contacts,
                     impl_->nearby, impl_->nearby_features);
  return stats;
}

ContactStats ContactResolver::resolveStatic(const Eigen::VectorXd& X_prev, Eigen::VectorXd& X,
                                            Eigen::VectorXd& V) {
  Impl& m = *impl_;
  ContactStats stats;
  stats.min_clearance = kInf;
  m.near_nodes.clear();
  m.contacts.clear();
  m.nearby.clear();
  m.nearby_features.clear();
  m.candidate_features.clear();
  if (m.obstacles.empty()) return stats;
  m.integrated_velocity = V;
  const int n = m.robot.numNodes();
  for (int i = 0; i < n; ++i) {
    auto x = X.segment<3>(3 * i);
    auto v = V.segment<3>(3 * i);
    // 1. Swept test: stop at the entry and slide along the tangent plane (a few bounces at most).
    Eigen::Vector3d from = X_prev.segment<3>(3 * i);
    for (int bounce = 0; bounce < kMaxBounces; ++bounce) {
      const auto hit = m.obstacles.firstEntry(from, x);
      if (!hit) break;
      ++stats.swept_entries;
      const Eigen::Vector3d rest = x - hit->point;
      const Eigen::Vector3d slide = m.filletNormal(hit->point, hit->normal);
      from = hit->point + m.push * hit->normal;
      x = from + rest - std::min(0.0, rest.dot(slide)) * slide;
      m.removeInwardVelocity(v, slide);
    }
    // 2. Discrete test of where the node ended up.
    const auto prox = m.obstacles.proximity(x, m.margin);
    if (!prox) continue;
    // Obstacle features can reach through the faces of nodes within an edge length.
    if (prox->inside || prox->distance <= m.cell) m.near_nodes.push_back(i);
    if (prox->inside) {
      x = prox->point + m.push * prox->normal;
      ++stats.projections;
    }
    if (prox->inside || prox->distance <= tolerance_) {
      const Eigen::Vector3d outward = m.filletNormal(prox->point, prox->normal);
      m.removeInwardVelocity(v, outward);
      ++stats.nodes_in_contact;
      m.contacts.push_back({i, prox->point, prox->normal, outward, 0.0});
    }
    if (m.report_nearby) m.nearby.push_back({i, prox->point, prox->normal});
    stats.min_clearance = std::min(stats.min_clearance, prox->inside ? 0.0 : prox->distance);
  }
  // 3. Obstacle features through robot faces; the nodes they moved are checked once more.
  m.moved_nodes.clear();
  stats.feature_pushes = m.resolveFeatures(X, V);
  for (int i : m.moved_nodes) {
    auto x = X.segment<3>(3 * i);
    const auto prox = m.obstacles.proximity(x, m.margin);
    if (!prox) continue;
    if (prox->inside) {
      x = prox->point + m.push * prox->normal;
      m.removeInwardVelocity(V.segment<3>(3 * i), prox->normal);
      const auto again = m.obstacles.proximity(x, m.margin);
      if (again && again->inside)
        stats.node_penetration = std::max(stats.node_penetration, again->distance);
    }
  }
  // The inward speed each contact node lost in the whole resolution (swept stop, projection,
  // feature pushes).
  for (NodeContact& c : m.contacts)
    c.removed_speed =
        std::max(0.0, c.velocity_normal.dot(V.segment<3>(3 * c.node) -
                                            m.integrated_velocity.segment<3>(3 * c.node)));
  // Features that could not be pushed out (e.g. a spike deeper than a face) are measured.
  // The pushed features are measured again: one that could not be pushed out (a spike deeper
  // than a face) shows up as penetration.
  if (stats.feature_pushes > 0) stats.feature_penetration = m.deepestOf(X, m.pushed_features);
  if (m.robot.isRod()) {
    const RodContactStats rod = resolveRodSegments(m.obstacles, m.robot, tolerance_, X_prev, X, V);
    stats.capsule_pushes = rod.capsule_pushes;
    stats.restored_nodes = rod.restored_nodes;
    stats.node_penetration = std::max(stats.node_penetration, rod.capsule_depth);
  }
  if (m.report_nearby) {
    const auto& F = m.robot.faces();
    for (int fp : m.candidate_features) {
      const Impl::FaceHit hit = m.closestFace(X, m.features[fp], m.feature_nodes[fp]);
      if (hit.face < 0 || hit.signed_distance > m.cell) continue;
      m.nearby_features.push_back(
          {{F(hit.face, 0), F(hit.face, 1), F(hit.face, 2)}, hit.bary, m.features[fp], hit.normal});
    }
  }
  return stats;
}

double ContactResolver::nodePenetration(const Eigen::VectorXd& X, double t) const {
  double worst = moving_ ? moving_->nodePenetration(X, t) : 0.0;
  for (int i = 0; i < impl_->robot.numNodes(); ++i) {
    const auto prox = impl_->obstacles.proximity(X.segment<3>(3 * i), 0.0);
    if (prox && prox->inside) worst = std::max(worst, prox->distance);
  }
  return worst;
}

double ContactResolver::featurePenetration(const Eigen::VectorXd& X, double t) const {
  const double moving = moving_ ? moving_->featurePenetration(X, t) : 0.0;
  return std::max(moving, staticFeaturePenetration(X));
}

double ContactResolver::staticFeaturePenetration(const Eigen::VectorXd& X) const {
  Impl& m = *impl_;
  // Every node that is near an obstacle gathers the features around it.
  m.near_nodes.clear();
  for (int i = 0; i < m.robot.numNodes(); ++i)
    if (const auto prox = m.obstacles.proximity(X.segment<3>(3 * i), m.cell))
      m.near_nodes.push_back(i);
  return m.deepestFeature(X);
}

}  // namespace softpath::solvers
