// The mesh-mesh contact kernels (core/ContactKernels.h): point-triangle and edge-edge distances
// against a brute-force minimisation, their gradients and Hessians and the barrier energies'
// against central finite differences on random and near-degenerate configurations, the PSD
// projection, and the additive CCD against a fast vertex, a sweeping edge and random motions.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "core/ContactKernels.h"

namespace {

using softpath::core::ContactPoints;
using softpath::core::DistanceType;
using softpath::core::Mat12;
using softpath::core::Vec12;
using Vec3 = Eigen::Vector3d;

ContactPoints perturbed(ContactPoints x, int i, double h) {
  x[i / 3][i % 3] += h;
  return x;
}

Vec12 differencedGradient(const std::function<double(const ContactPoints&)>& f,
                          const ContactPoints& x, double h) {
  Vec12 g;
  for (int i = 0; i < 12; ++i) g[i] = (f(perturbed(x, i, h)) - f(perturbed(x, i, -h))) / (2 * h);
  return g;
}

Mat12 differencedHessian(const std::function<Vec12(const ContactPoints&)>& g,
                         const ContactPoints& x, double h) {
  Mat12 H;
  for (int i = 0; i < 12; ++i)
    H.col(i) = (g(perturbed(x, i, h)) - g(perturbed(x, i, -h))) / (2 * h);
  return H;
}

// Random pairs in the unit cube, then near-degenerate ones. Point-triangle: a point almost on a
// triangle's edge line and near its plane, just above a face, by a vertex, over a sliver.
// Edge-edge: segments almost parallel and overlapping, parallel past each other's ends, crossing
// 1e-6 apart, one much shorter than the other. Each has one closest pair of features, so that
// finite differences do not straddle a change of features.
std::vector<ContactPoints> configurations(bool edge_edge) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-1, 1);
  auto rv = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  std::vector<ContactPoints> out;
  for (int s = 0; s < 200; ++s) out.push_back({rv(), rv(), rv(), rv()});
  for (int s = 0; s < 30; ++s) {
    const Vec3 a = rv(), b = rv(), c = rv();
    const Vec3 n = (b - a).cross(c - a).normalized();
    const Vec3 d = (b - a).normalized(), off = d.cross(rv()).normalized();
    const Vec3 m = a + 0.5 * (b - a), cross = d.cross(off);
    if (!edge_edge) {
      out.push_back({a + 0.37 * (b - a) + 1e-3 * rv() + 1e-4 * n, a, b, c});   // by an edge
      out.push_back({a + 0.3 * (b - a) + 0.2 * (c - a) + 3e-5 * n, a, b, c});  // just above
      out.push_back({a - 1e-4 * (b - a + c - a) + 1e-4 * n, a, b, c});         // by a vertex
      out.push_back({m + 0.3 * (c - m) + 0.1 * n, a, b, m + 1e-3 * (c - m)});  // a sliver
    } else {
      out.push_back({a, b, a + 0.2 * (b - a) + 0.05 * off,
                     b + 0.3 * (b - a) + 0.05 * off + 1e-2 * rv()});  // nearly parallel
      out.push_back({a, b, b + 0.3 * d + 0.1 * off, b + 0.9 * d + 0.1 * off + 1e-8 * rv()});
      out.push_back({a, b, m + 1e-6 * off - 0.4 * cross, m + 1e-6 * off + 0.6 * cross});
      out.push_back({a, b, m + 0.1 * off - 4e-3 * cross, m + 0.1 * off + 6e-3 * cross});  // short
    }
  }
  return out;
}

// Pairs whose closest features are not unique: exactly parallel overlapping segments, collinear
// ones, a point over a triangle with no plane. Their distance is still exact.
std::vector<ContactPoints> ties() {
  const Vec3 a(0.1, -0.2, 0.3), d = Vec3(1, 2, -0.5).normalized(),
                                off = Vec3(2, -1, 0) / std::sqrt(5.0);
  return {{a, a + d, a + 0.3 * d + 0.1 * off, a + 1.4 * d + 0.1 * off},
          {a, a + d, a + 0.5 * d, a + 1.5 * d},
          {a + 0.5 * d + 0.2 * off, a, a + d, a + 0.5 * d},
          {a + 0.5 * d + 0.2 * off, a, a + d, a + 0.5 * d + 1e-9 * off}};
}

double scaleOf(const Mat12& H) { return std::max(1.0, H.cwiseAbs().maxCoeff()); }

// The distance from a dense sampling of the closest point's parameters: never below the exact
// distance, and above it by no more than the grid spacing allows.
double sampledDistance(const ContactPoints& x, bool edge_edge) {
  constexpr int n = 400;
  double best = 1e300;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double s = double(i) / n, t = double(j) / n;
      if (!edge_edge && s + t > 1) continue;
      const Vec3 q = edge_edge ? Vec3(x[2] + t * (x[3] - x[2]))
                               : Vec3(x[1] + s * (x[2] - x[1]) + t * (x[3] - x[1]));
      const Vec3 p = edge_edge ? Vec3(x[0] + s * (x[1] - x[0])) : x[0];
      best = std::min(best, (p - q).norm());
    }
  return best;
}

// The broad phase's value-only distances are the full kernels' values.
TEST(ContactKernels, ValueOnlyDistancesAreTheKernelsValues) {
  for (bool ee : {false, true}) {
    std::vector<ContactPoints> cases = configurations(ee);
    for (const ContactPoints& x : ties()) cases.push_back(x);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const ContactPoints& x = cases[k];
      const double full = ee ? softpath::core::edgeEdgeDistance(x).value
                             : softpath::core::pointTriangleDistance(x).value;
      const double alone = ee ? softpath::core::edgeEdgeSquaredDistance(x)
                              : softpath::core::pointTriangleSquaredDistance(x);
      EXPECT_NEAR(alone, full, 1e-12 * (1 + full)) << k << (ee ? " edge-edge" : " point-triangle");
      if (!ee) continue;
      // The closest point's place on the first segment, against the one the gradient gives:
      // grad D = 2 ((1 - s) r, s r, ...).
      double s = -1;
      softpath::core::edgeEdgeSquaredDistance(x, &s);
      const auto g = softpath::core::edgeEdgeDistance(x).gradient;
      const double w0 = g.segment<3>(0).norm(), w1 = g.segment<3>(3).norm();
      if (w0 + w1 > 1e-9) {
        EXPECT_NEAR(s, w1 / (w0 + w1), 1e-9) << k;
      }
    }
  }
}

TEST(ContactKernels, DistancesAreTheMinimaOverBothFeatures) {
  for (bool ee : {false, true}) {
    const auto all = configurations(ee);
    std::vector<ContactPoints> cases;
    for (std::size_t k = 0; k < 40; ++k) cases.push_back(all[k * (all.size() / 40)]);
    for (const ContactPoints& x : ties()) cases.push_back(x);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const ContactPoints& x = cases[k];
      const double exact = std::sqrt(ee ? softpath::core::edgeEdgeDistance(x).value
                                        : softpath::core::pointTriangleDistance(x).value);
      const double sampled = sampledDistance(x, ee);
      EXPECT_LE(exact, sampled + 1e-12) << k << (ee ? " edge-edge" : " point-triangle");
      EXPECT_LE(sampled - exact, 2e-2) << k << (ee ? " edge-edge" : " point-triangle");
    }
  }
  // Known values: a point above a face, beside an edge, beyond a vertex; crossing and parallel
  // segments.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(softpath::core::pointTriangleDistance({Vec3(0.2, 0.2, 0.5), a, b, c}).value, 0.25,
              1e-15);
  EXPECT_NEAR(softpath::core::pointTriangleDistance({Vec3(0.5, -0.3, 0.4), a, b, c}).value, 0.25,
              1e-15);
  EXPECT_NEAR(softpath::core::pointTriangleDistance({Vec3(-1, -1, 0), a, b, c}).value, 2, 1e-15);
  EXPECT_NEAR(softpath::core::edgeEdgeDistance({a, b, Vec3(0.5, -1, 0.3), Vec3(0.5, 1, 0.3)}).value,
              0.09, 1e-15);
  EXPECT_NEAR(softpath::core::edgeEdgeDistance({a, b, Vec3(0.2, 0.1, 0), Vec3(2, 0.1, 0)}).value,
              0.01, 1e-15);
  EXPECT_EQ(softpath::core::edgeEdgeDistance({a, b, Vec3(0.2, 0.1, 0), Vec3(2, 0.1, 0)}).type,
            DistanceType::kPointEdge);
}

TEST(ContactKernels, SquaredDistanceDerivativesMatchFiniteDifferences) {
  int types[3] = {0, 0, 0};
  for (bool ee : {false, true}) {
    const auto all = configurations(ee);
    for (std::size_t k = 0; k < all.size(); ++k) {
      const ContactPoints& x = all[k];
      auto D = [ee](const ContactPoints& y) {
        return ee ? softpath::core::edgeEdgeDistance(y) : softpath::core::pointTriangleDistance(y);
      };
      const auto d = D(x);
      ++types[int(d.type)];
      const double h = 1e-6;
      const Vec12 g = differencedGradient([&](const ContactPoints& y) { return D(y).value; }, x, h);
      EXPECT_LE((g - d.gradient).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, d.gradient.norm()));
      const Mat12 H =
          differencedHessian([&](const ContactPoints& y) { return D(y).gradient; }, x, h);
      EXPECT_LE((H - d.hessian).cwiseAbs().maxCoeff(), 1e-5 * scaleOf(d.hessian))
          << (ee ? "edge-edge" : "point-triangle") << " type " << int(d.type) << " at " << k;
    }
  }
  // Every type was exercised.
  for (int t : types) EXPECT_GT(t, 20);
}

TEST(ContactKernels, BarrierProfileIsC2AtDhatAndItsDerivativesAreExact) {
  const double dhat = 0.01;
  for (double d : {1e-5, 1e-4, 0.001, 0.005, 0.0099}) {
    const auto b = softpath::core::barrierProfile(d, dhat);
    const double h = 1e-6 * d;
    const auto bp = softpath::core::barrierProfile(d + h, dhat);
    const auto bm = softpath::core::barrierProfile(d - h, dhat);
    EXPECT_GT(b.value, 0);
    // Relative to the curvature's scale: the slope vanishes at dhat.
    const double scale = std::abs(b.slope) + std::abs(b.curvature) * d;
    EXPECT_NEAR(b.slope, (bp.value - bm.value) / (2 * h), 1e-6 * scale);
    EXPECT_NEAR(b.curvature, (bp.slope - bm.slope) / (2 * h), 1e-6 * std::abs(b.curvature));
  }
  const auto at = softpath::core::barrierProfile(dhat * (1 - 1e-9), dhat);
  EXPECT_NEAR(at.value, 0, 1e-20);
  EXPECT_NEAR(at.slope, 0, 1e-10);
  EXPECT_NEAR(at.curvature, 0, 1e-7);
  EXPECT_EQ(softpath::core::barrierProfile(dhat, dhat).value, 0);
  EXPECT_TRUE(std::isinf(softpath::core::barrierProfile(0, dhat).value));
}

TEST(ContactKernels, BarrierEnergyDerivativesMatchFiniteDifferences) {
  int mollified = 0, tested = 0;
  for (bool ee : {false, true})
    for (const ContactPoints& x : configurations(ee)) {
      const auto D =
          ee ? softpath::core::edgeEdgeDistance(x) : softpath::core::pointTriangleDistance(x);
      const double d = std::sqrt(D.value);
      if (!(d > 1e-5)) continue;  // finite differences would step across contact
      const double dhat = 1.7 * d;
      // eps from the segments' current lengths: random pairs are far from parallel, the
      // near-parallel ones are mollified.
      const double eps =
          softpath::core::edgeEdgeMollifierThreshold((x[1] - x[0]).norm(), (x[3] - x[2]).norm());
      auto E = [&](const ContactPoints& y) {
        return ee ? softpath::core::edgeEdgeBarrier(y, dhat, eps)
                  : softpath::core::pointTriangleBarrier(y, dhat);
      };
      const auto e = E(x);
      ASSERT_GT(e.value, 0);
      if (ee && (x[1] - x[0]).cross(x[3] - x[2]).squaredNorm() < eps) ++mollified;
      const double h = std::max(1e-6 * d, 1e-9);  // not below the coordinates' rounding
      // The gradient's scale includes d |H|: of nearly parallel edges the mollifier leaves a
      // gradient far below the energy's curvature.
      const double g_scale = e.gradient.cwiseAbs().maxCoeff() + d * e.hessian.cwiseAbs().maxCoeff();
      const Vec12 g = differencedGradient([&](const ContactPoints& y) { return E(y).value; }, x, h);
      EXPECT_LE((g - e.gradient).cwiseAbs().maxCoeff(), 1e-6 * g_scale);
      const Mat12 H =
          differencedHessian([&](const ContactPoints& y) { return E(y).gradient; }, x, h);
      EXPECT_LE((H - e.hessian).cwiseAbs().maxCoeff(), 1e-4 * e.hessian.cwiseAbs().maxCoeff())
          << (ee ? "edge-edge" : "point-triangle") << " d " << d;
      ++tested;
    }
  EXPECT_GT(tested, 400);
  EXPECT_GT(mollified, 10);
}

TEST(ContactKernels, ProjectionIsTheNearestPsdMatrix) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int s = 0; s < 50; ++s) {
    Mat12 A;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) A(i, j) = u(rng);
    const Mat12 H = A + A.transpose();
    const Mat12 P = softpath::core::projectPsd<12>(H);
    Eigen::SelfAdjointEigenSolver<Mat12> p(P), rest(H - P);
    EXPECT_GE(p.eigenvalues().minCoeff(), -1e-12 * H.norm());
    EXPECT_LE(rest.eigenvalues().maxCoeff(), 1e-12 * H.norm());  // only the negative part removed
    EXPECT_LE((P - P.transpose()).norm(), 1e-12 * H.norm());
    const Mat12 psd = A * A.transpose();
    EXPECT_LE((softpath::core::projectPsd<12>(psd) - psd).norm(), 1e-12 * psd.norm());
  }
  // The barrier Hessians of real pairs are indefinite often enough for this to matter.
  int indefinite = 0;
  for (const ContactPoints& x : configurations(false)) {
    const double d = std::sqrt(softpath::core::pointTriangleDistance(x).value);
    if (!(d > 0)) continue;
    const Mat12 H = softpath::core::pointTriangleBarrier(x, 2 * d).hessian;
    Eigen::SelfAdjointEigenSolver<Mat12> e(H);
    if (e.eigenvalues().minCoeff() < -1e-9 * H.norm()) ++indefinite;
    Eigen::SelfAdjointEigenSolver<Mat12> p(softpath::core::projectPsd<12>(H));
    EXPECT_GE(p.eigenvalues().minCoeff(), -1e-12 * H.norm());
  }
  EXPECT_GT(indefinite, 10);
}

// A vertex falling at 10 units per step onto a plate 0.002 thick, 0.3 below it: the full step
// would carry it through both faces; the bound stops it above the top face.
TEST(ContactKernels, StepBoundStopsAFastVertexAboveAThinPlate) {
  const double top = 0, bottom = -0.002;
  std::vector<std::array<Vec3, 3>> plate;
  for (double z : {top, bottom}) {
    plate.push_back({Vec3(-1, -1, z), Vec3(1, -1, z), Vec3(1, 1, z)});
    plate.push_back({Vec3(-1, -1, z), Vec3(1, 1, z), Vec3(-1, 1, z)});
  }
  const Vec3 x(0.1, 0.2, 0.3), p(0.05, 0.02, -10);
  ASSERT_LT((x + p).z(), bottom);  // the unbounded step crosses the plate
  double bound = 1;
  for (const auto& f : plate)
    bound =
        std::min(bound, softpath::core::pointTriangleStepBound(
                            {x, f[0], f[1], f[2]}, {p, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}));
  const double impact = 0.3 / 10;  // the time the vertex reaches the top face
  EXPECT_LT(bound, impact);
  EXPECT_GT(bound, 0.8 * impact);  // conservative, not timid: it stops at 10 % of the gap
  for (int i = 0; i <= 1000; ++i) EXPECT_GT((x + bound * i / 1000.0 * p).z(), top);
  EXPECT_GE((x + bound * p).z(), 0.1 * 0.3 * (1 - 1e-12));
}

// An edge sweeping across another at speed 5 per step, 0.05 apart: bounded before they touch.
TEST(ContactKernels, StepBoundStopsAnEdgeBeforeItCrossesAnother) {
  const ContactPoints x{Vec3(-1, 0, 0.05), Vec3(1, 0, 0.05), Vec3(0, -1, 0), Vec3(0, 1, 0)};
  const Vec3 v(0.3, 0.1, -5);
  const ContactPoints p{v, v, Vec3::Zero(), Vec3::Zero()};
  const double bound = softpath::core::edgeEdgeStepBound(x, p);
  auto at = [&](double t) {
    return std::sqrt(
        softpath::core::edgeEdgeDistance({x[0] + t * v, x[1] + t * v, x[2], x[3]}).value);
  };
  EXPECT_LT(at(0.01), 1e-12);  // the full step passes through the other edge
  EXPECT_GT(bound, 0.5 * 0.05 / 5);
  for (int i = 0; i <= 1000; ++i) EXPECT_GT(at(bound * i / 1000.0), 0);
  EXPECT_GE(at(bound), 0.1 * 0.05 * (1 - 1e-12));
  // Moving apart, or not at all: the whole step.
  EXPECT_EQ(softpath::core::edgeEdgeStepBound(x, {-v, -v, Vec3::Zero(), Vec3::Zero()}), 1.0);
  EXPECT_EQ(softpath::core::edgeEdgeStepBound(
                x, {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}),
            1.0);
}

// Random pairs and motions: along [0, bound] the distance, sampled finely, never reaches zero,
// and at the bound it is at least a tenth of where it started.
TEST(ContactKernels, StepBoundKeepsRandomPairsApart) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  auto rv = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  int stopped = 0;
  for (int s = 0; s < 300; ++s) {
    const ContactPoints x{rv(), rv(), rv(), rv()}, p{3 * rv(), 3 * rv(), 3 * rv(), 3 * rv()};
    for (bool ee : {false, true}) {
      auto at = [&](double t) {
        const ContactPoints y{x[0] + t * p[0], x[1] + t * p[1], x[2] + t * p[2], x[3] + t * p[3]};
        return std::sqrt(ee ? softpath::core::edgeEdgeDistance(y).value
                            : softpath::core::pointTriangleDistance(y).value);
      };
      const double bound = ee ? softpath::core::edgeEdgeStepBound(x, p)
                              : softpath::core::pointTriangleStepBound(x, p);
      ASSERT_GE(bound, 0);
      ASSERT_LE(bound, 1);
      if (bound < 1) ++stopped;
      double lowest = at(0);
      for (int i = 1; i <= 400; ++i) lowest = std::min(lowest, at(bound * i / 400.0));
      EXPECT_GT(lowest, 0);
      if (bound < 1) {
        EXPECT_GE(at(bound), 0.1 * at(0) * (1 - 1e-9));
      }
    }
  }
  EXPECT_GT(stopped, 50);
}

}  // namespace
