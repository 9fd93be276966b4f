#pragma once
// The deformable robot as a mass-spring network built from a closed triangle surface (paper V):
// nodes with lumped masses, springs on the mesh edges and, optionally, "bending" springs across
// every edge (joining the two vertices opposite it), and the faces that carry the pressure.
// Positions are stacked as a 3N vector X = (x0 y0 z0 x1 ...) everywhere. An open rod (core/Rod.h)
// is a network too: a chain of stretch springs with a bending hinge at every interior node.
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "core/MembraneKernels.h"
#include "core/TriangleMesh.h"
#include "core/Volume.h"

namespace softpath::core {

struct Spring {
  int i = -1, j = -1;
  double rest_length = 0;
  double stiffness = 0;
  bool bending = false;
};

// The bending of an open rod at node b between its neighbours a and c (core/RodKernels.h):
// E = coefficient * |kb|^2 with coefficient = EI / (2 l), l the Voronoi length of b.
struct RodHinge {
  int a = -1, b = -1, c = -1;
  double voronoi_length = 0;
  double coefficient = 0;
};

// A rod's material in physical units, so that the same rod behaves the same at any segment
// count: stretch stiffness EA [N] (each edge a spring of k = EA / L) and bending stiffness EI
// [N L^2]; the radius of its round cross-section [L] (contact, bending strain r kappa).
struct RodMaterial {
  double stretch_stiffness = 0;  // EA
  double bending_stiffness = 0;  // EI
  double radius = 0;
};

struct SpringNetworkParams {
  double mass = 1.0;            // total, spread over the nodes by lumped (one third) face area
  double edge_stiffness = 200;  // k per edge spring [N/m]
  double bending_fraction = 0;  // k of a bending spring as a fraction of edge_stiffness
  // With `membrane`, the skin's stretch is carried by one St. Venant-Kirchhoff triangle per face
  // (core/MembraneKernels.h) of these moduli per unit area, and the edge springs keep only their
  // topology and rest lengths (stiffness 0): they still measure the edge strain of the limits.
  bool membrane = false;
  MembraneLame membrane_lame = {};
};

class SpringNetwork {
 public:
  // `rest` must be closed and outward oriented (geometry::loadMesh checks it for files).
  SpringNetwork(const TriangleMesh& rest, const SpringNetworkParams& params);
  // A bare network given node by node: point masses at `rest_positions` (3N) joined by springs
  // of stiffness k along `edges`, at their rest lengths. It has no surface: no faces, so no gas,
  // no volume (restVolume() and characteristicRadius() are 0) and nothing for contact. For
  // analytic checks of the integrators (a two-node spring); robots are built from meshes.
  SpringNetwork(const Eigen::VectorXd& rest_positions, const Eigen::VectorXd& masses,
                const std::vector<std::pair<int, int>>& edges, double k);
  // An open rod through the nodes `rest_positions` (3N, N >= 3, in order along the rod, on a
  // straight line: the bending energy's rest shape) with point masses `masses`: an edge spring
  // of k = EA / L between consecutive nodes and a hinge at every interior node. No faces, so no
  // gas and no volume. core::makeRod builds one from a length, segment count and total mass.
  SpringNetwork(const Eigen::VectorXd& rest_positions, const Eigen::VectorXd& masses,
                const RodMaterial& material);

  int numNodes() const { return static_cast<int>(masses_.size()); }
  int numDofs() const { return 3 * numNodes(); }
  int numEdgeSprings() const { return num_edge_springs_; }
  // The membrane triangles, one per face in face order (empty for the plain spring network).
  const std::vector<MembraneRest>& membraneElements() const { return membrane_; }
  const MembraneLame& membraneLame() const { return lame_; }
  const std::vector<Spring>& springs() const { return springs_; }
  // The bending hinges of an open rod, in node order (empty for a closed robot).
  const std::vector<RodHinge>& rodHinges() const { return hinges_; }
  bool isRod() const { return !hinges_.empty(); }
  const RodMaterial& rodMaterial() const { return rod_; }
  const Faces& faces() const { return faces_; }
  const Eigen::VectorXd& masses() const { return masses_; }       // N
  const Eigen::VectorXd& restPositions() const { return rest_; }  // 3N
  double restVolume() const { return rest_volume_; }
  // Radius of the sphere of the rest volume: the length every auto default scales with.
  double characteristicRadius() const { return radius_; }
  // Half the rest shape's extent along its thinnest principal axis (of the nodes' mass-weighted
  // covariance): the radius of a ball, of a capsule's cross-section, of an ellipsoid's shortest
  // axis; the largest hole the robot passes undeformed has about this radius.
  double halfThickness() const;
  double longestRestEdge() const { return longest_edge_; }
  double totalMass() const { return masses_.sum(); }

  // E(X) = sum_j k_j/2 (|d_j| - L_j)^2 (+ the membrane triangles, + the rod's hinges) and its
  // gradient dE/dX (3N).
  double elasticEnergy(const Eigen::Ref<const Eigen::VectorXd>& X) const;
  void addElasticGradient(const Eigen::Ref<const Eigen::VectorXd>& X,
                          Eigen::Ref<Eigen::VectorXd> g) const;
  // |L - L0| / L0 per spring, and the largest with its index (edge springs only: bending springs
  // measure folding, not stretch).
  double maxEdgeStrain(const Eigen::Ref<const Eigen::VectorXd>& X, int* which = nullptr) const;
  Eigen::Vector3d centroid(const Eigen::Ref<const Eigen::VectorXd>& X) const;  // mass weighted
  // The rod's largest curvature |kb| / l over its hinges [1/L] (0 without hinges), and which.
  double maxRodCurvature(const Eigen::Ref<const Eigen::VectorXd>& X, int* which = nullptr) const;

  TriangleMesh surface(const Eigen::Ref<const Eigen::VectorXd>& X) const {
    return unstackPositions(X, faces_);
  }

 private:
  Faces faces_;
  std::vector<Spring> springs_;
  int num_edge_springs_ = 0;
  std::vector<MembraneRest> membrane_;
  MembraneLame lame_;
  std::vector<RodHinge> hinges_;
  RodMaterial rod_;
  Eigen::VectorXd masses_, rest_;
  double rest_volume_ = 0, radius_ = 0, longest_edge_ = 0;
};

}  // namespace softpath::core
