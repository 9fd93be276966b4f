// ObstacleSet queries against brute force: first entry and segment tests against per-triangle
// Moller-Trumbore, sharp features of a box, the empty set, clearance, misuse, moves and the
// timing report.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>
#include "core/Error.h"
#include "geometry/ObstacleSet.h"
#include "support/ObstacleSetReferences.h"

namespace softpath::geometry {
namespace {

using core::TriangleMesh;
using Vec3 = Eigen::Vector3d;
using namespace obstacle_test;

double firstEntryRef(const TriangleMesh& m, const Vec3& a, const Vec3& b, int& tri) {
  double best = 2;
  tri = -1;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 n = faceNormal(m, f);
    if ((b - a).dot(n) >= 0) continue;
    const double t =
        mollerTrumbore(a, b, m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)), m.vertex(m.F(f, 2)));
    if (t >= 0 && t < best) {
      best = t;
      tri = f;
    }
  }
  return tri < 0 ? -1 : best;
}

TEST(ObstacleSet, FirstEntryMatchesBruteForce) {
  std::mt19937 gen(99);
  for (const Scene& s : {windingScenes()[2], windingScenes()[4], windingScenes()[3]}) {
    const TriangleMesh all = mergedOf(s.parts);
    const double cell = 0.3;
    const ObstacleSet set = makeSet(s.parts, cell, 0.2);
    const Vec3 lo = all.boundsMin().array() - 0.4, hi = all.boundsMax().array() + 0.4;
    int hits = 0, misses = 0;
    for (int n = 0; n < 4000; ++n) {
      const Vec3 a = randomIn(gen, lo, hi);
      // Mostly about one cell long; every tenth crosses the scene (the tree path).
      const double len = n % 10 == 0 ? std::uniform_real_distribution<double>(1, 4)(gen)
                                     : std::uniform_real_distribution<double>(0, 2 * cell)(gen);
      const Vec3 b = a + len * randomUnit(gen);
      int tri;
      const double t = firstEntryRef(all, a, b, tri);
      const auto hit = set.firstEntry(a, b);
      ASSERT_EQ(hit.has_value(), t >= 0)
          << s.name << " " << a.transpose() << " -> " << b.transpose();
      if (!hit) {
        ++misses;
        continue;
      }
      ++hits;
      EXPECT_NEAR(hit->t, t, 1e-9);
      EXPECT_NEAR((hit->point - (a + t * (b - a))).norm(), 0.0, 1e-9);
      EXPECT_NEAR(hit->normal.dot(faceNormal(all, tri).normalized()), 1.0, 1e-9);
      EXPECT_LT(hit->normal.dot(b - a), 0.0);
      EXPECT_NEAR(hit->normal.dot(faceNormal(all, hit->triangle).normalized()), 1.0, 1e-12);
    }
    EXPECT_GT(hits, 200) << s.name;
    EXPECT_GT(misses, 200) << s.name;
  }
  // Leaving an obstacle is not an entry; starting on the surface and going in is, at t = 0.
  const ObstacleSet box = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  EXPECT_FALSE(box.firstEntry(Vec3(0.5, 0.5, 0.9), Vec3(0.5, 0.5, 1.2)).has_value());
  const auto at_surface = box.firstEntry(Vec3(0.5, 0.5, 1.0), Vec3(0.5, 0.5, 0.9));
  ASSERT_TRUE(at_surface.has_value());
  EXPECT_EQ(at_surface->t, 0.0);
  EXPECT_EQ(at_surface->normal, Vec3(0, 0, 1));
  const auto through = box.firstEntry(Vec3(-0.5, 0.5, 0.5), Vec3(1.5, 0.5, 0.5));
  ASSERT_TRUE(through.has_value());
  EXPECT_NEAR(through->t, 0.25, 1e-15);
  EXPECT_EQ(through->normal, Vec3(-1, 0, 0));
}

bool segmentCollidesRef(const TriangleMesh& m, const Vec3& a, const Vec3& b) {
  for (int f = 0; f < m.numFaces(); ++f)
    if (mollerTrumbore(a, b, m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)), m.vertex(m.F(f, 2))) >= 0)
      return true;
  return gwn(m, a) > 0.5;
}

TEST(ObstacleSet, SegmentCollidesMatchesBruteForce) {
  std::mt19937 gen(31337);
  for (const Scene& s :
       {windingScenes()[4], windingScenes()[2], windingScenes()[3], windingScenes()[1]}) {
    const TriangleMesh all = mergedOf(s.parts);
    const ObstacleSet set = makeSet(s.parts, 0.3, 0.3);
    const Vec3 lo = all.boundsMin().array() - 1.0, hi = all.boundsMax().array() + 1.0;
    int yes = 0, no = 0, mismatches = 0;
    for (int n = 0; n < 3000; ++n) {
      const Vec3 a = randomIn(gen, lo, hi);
      const Vec3 b = n % 2 ? randomIn(gen, lo, hi) : Vec3(a + 0.4 * randomUnit(gen));
      const bool expected = segmentCollidesRef(all, a, b);
      if (set.segmentCollides(a, b) != expected) ++mismatches;
      if (set.segmentCollides(b, a) != expected) ++mismatches;
      (expected ? yes : no)++;
    }
    EXPECT_EQ(mismatches, 0) << s.name;
    EXPECT_GT(yes, 300) << s.name;
    EXPECT_GT(no, 300) << s.name;
  }
}

TEST(ObstacleSet, SegmentCollidesSpecialCases) {
  const ObstacleSet box = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  auto both = [&](const ObstacleSet& set, const Vec3& a, const Vec3& b) {
    const bool ab = set.segmentCollides(a, b), ba = set.segmentCollides(b, a);
    EXPECT_EQ(ab, ba) << a.transpose() << " -> " << b.transpose();
    return ab;
  };
  // Grazing the vertical edge x = y = 1 at one point, and missing it by 7e-4.
  EXPECT_TRUE(both(box, Vec3(2, 0, 0.5), Vec3(0, 2, 0.5)));
  EXPECT_FALSE(both(box, Vec3(2.001, 0, 0.5), Vec3(0, 2.001, 0.5)));
  // Lying in the plane of the top face: inside it, across it, and just above it.
  EXPECT_TRUE(both(box, Vec3(0.2, 0.2, 1), Vec3(0.8, 0.8, 1)));
  EXPECT_TRUE(both(box, Vec3(-1, 0.5, 1), Vec3(2, 0.5, 1)));
  EXPECT_FALSE(both(box, Vec3(-1, 0.5, 1.001), Vec3(2, 0.5, 1.001)));
  // Along an edge's line beyond the box, and parallel to an edge just outside.
  EXPECT_TRUE(both(box, Vec3(1, 1, -1), Vec3(1, 1, 0)));
  EXPECT_FALSE(both(box, Vec3(1, 1, -1), Vec3(1, 1, -1e-3)));
  EXPECT_FALSE(both(box, Vec3(1.001, 1.001, -1), Vec3(1.001, 1.001, 2)));
  // Touching a corner from outside.
  EXPECT_TRUE(both(box, Vec3(1, 1, 1), Vec3(2, 2, 2)));
  EXPECT_FALSE(both(box, Vec3(1, 1, 1.001), Vec3(2, 2, 2)));
  // Inside, through, and degenerate segments.
  EXPECT_TRUE(both(box, Vec3(0.2, 0.3, 0.4), Vec3(0.6, 0.7, 0.5)));
  EXPECT_TRUE(both(box, Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5)));
  EXPECT_TRUE(both(box, Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(both(box, Vec3(1.5, 0.5, 0.5), Vec3(1.5, 0.5, 0.5)));
  EXPECT_TRUE(both(box, Vec3(1, 0.5, 0.5), Vec3(1, 0.5, 0.5)));
  EXPECT_FALSE(both(box, Vec3(3, 3, 3), Vec3(5, 4, 3)));  // outside the grid

  // A thin wall: a crossing segment, a slanted one, and one stopping short.
  const ObstacleSet wall = makeSet({makeBox(Vec3(0, -1, -1), Vec3(0.01, 1, 1))}, 0.5, 0.2);
  EXPECT_TRUE(both(wall, Vec3(-1, 0, 0), Vec3(1, 0, 0)));
  EXPECT_TRUE(both(wall, Vec3(-1, 0.3, 0.2), Vec3(1, 0.31, -0.7)));
  EXPECT_FALSE(both(wall, Vec3(-1, 0, 0), Vec3(-1e-4, 0, 0)));
  EXPECT_FALSE(both(wall, Vec3(-1, 1.01, 0), Vec3(1, 1.01, 0)));
  EXPECT_TRUE(both(wall, Vec3(0.005, -2, 0), Vec3(0.005, 2, 0)));  // along the wall's inside
}

TEST(ObstacleSet, SharpFeaturesOfABox) {
  const ObstacleSet box = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  std::vector<int> vertices;
  std::vector<std::pair<int, int>> edges;
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-1), Vec3::Constant(2)), vertices, edges);
  EXPECT_EQ(vertices.size(), 8u);
  ASSERT_EQ(edges.size(), 12u);
  for (const auto& [i, j] : edges) {
    const Vec3 d = box.merged().vertex(i) - box.merged().vertex(j);
    EXPECT_EQ((d.array() != 0).count(), 1) << "a face diagonal was reported";
  }
  // Around one corner: that corner and its three edges.
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(0.9), Vec3::Constant(1.1)), vertices,
                      edges);
  EXPECT_EQ(vertices.size(), 1u);
  EXPECT_EQ(edges.size(), 3u);
  // The middle of a face crosses a flat diagonal only.
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3(0.4, 0.4, 0.9), Vec3(0.6, 0.6, 1.1)), vertices,
                      edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_TRUE(edges.empty());
  // Across the middle of an edge, without its vertices.
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3(0.4, 0.9, 0.9), Vec3(0.6, 1.1, 1.1)), vertices,
                      edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_EQ(edges.size(), 1u);

  // A fine sphere has no sharp features; an open box has boundary edges.
  const ObstacleSet ball = makeSet({makeIcosphere(1, 3, Vec3::Zero())}, 0.3, 0.1);
  ball.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-2), Vec3::Constant(2)), vertices, edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_TRUE(edges.empty());
  TriangleMesh open = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  open.F.conservativeResize(10, 3);  // drops both triangles of the last side
  makeSet({open}, 0.3, 0.1)
      .sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-1), Vec3::Constant(2)), vertices, edges);
  EXPECT_EQ(edges.size(),
            12u);  // the 12 box edges (4 of them now boundary edges); the open diagonal is gone
}

TEST(ObstacleSet, EmptySetIsFree) {
  ObstacleSet set;
  set.finalize(0.5, 0.1);
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(set.numTriangles(), 0);
  EXPECT_TRUE(set.closed());
  EXPECT_TRUE(set.bounds().isEmpty());
  const Vec3 p(0.1, 0.2, 0.3);
  EXPECT_EQ(set.windingNumber(p), 0);
  EXPECT_FALSE(set.isInside(p));
  EXPECT_FALSE(set.segmentCollides(p, Vec3(5, 5, 5)));
  EXPECT_EQ(set.clearance(p), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(set.proximity(p, 0.1).has_value());
  EXPECT_FALSE(set.proximity(p, 100.0).has_value());
  EXPECT_FALSE(set.firstEntry(p, Vec3(5, 5, 5)).has_value());
  std::vector<int> vertices{1};
  std::vector<std::pair<int, int>> edges{{1, 2}};
  set.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-9), Vec3::Constant(9)), vertices, edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_TRUE(edges.empty());
}

TEST(ObstacleSet, ClearanceMatchesBruteForce) {
  std::mt19937 gen(5);
  const TriangleMesh cup = makeCup(42);
  const ObstacleSet set = makeSet({cup}, 0.3, 0.2);
  int outside = 0;
  for (int n = 0; n < 1000; ++n) {
    const Vec3 p = randomIn(gen, Vec3(-3, -3, -1), Vec3(3, 3, 4));
    const double d = nearestRef(cup, p).distance;
    if (d < 1e-7) continue;
    if (gwn(cup, p) > 0.5) {
      EXPECT_EQ(set.clearance(p), 0.0);
    } else {
      EXPECT_NEAR(set.clearance(p), d, 1e-12 * std::max(1.0, d));
      ++outside;
    }
  }
  EXPECT_GT(outside, 500);
}

TEST(ObstacleSet, MisuseIsRejected) {
  ObstacleSet set;
  set.add(makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  EXPECT_TRUE(set.closed());  // answered before finalize too
  EXPECT_THROW(set.windingNumber(Vec3::Zero()), std::logic_error);
  EXPECT_THROW(set.finalize(0.0, 0.1), core::InputError);
  EXPECT_THROW(set.finalize(0.1, -1.0), core::InputError);
  EXPECT_THROW(set.finalize(std::numeric_limits<double>::quiet_NaN(), 0.1), core::InputError);
  TriangleMesh bad = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  bad.F(3, 1) = 8;
  EXPECT_THROW(set.add(bad), core::InputError);
  TriangleMesh nan = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  nan.V(2, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(set.add(nan), core::InputError);
  set.finalize(0.3, 0.1);
  EXPECT_TRUE(set.isInside(Vec3(0.5, 0.5, 0.5)));
  set.add(makeBox(Vec3(2, 0, 0), Vec3(3, 1, 1)));  // invalidates until finalized again
  EXPECT_THROW(set.isInside(Vec3(0.5, 0.5, 0.5)), std::logic_error);
  set.finalize(0.3, 0.1);
  EXPECT_TRUE(set.isInside(Vec3(2.5, 0.5, 0.5)));
  EXPECT_EQ(set.numTriangles(), 24);
}

TEST(ObstacleSet, MoveKeepsTheStructures) {
  ObstacleSet a = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  ObstacleSet b(std::move(a));
  EXPECT_TRUE(b.isInside(Vec3(0.5, 0.5, 0.5)));
  ObstacleSet c;
  c = std::move(b);
  EXPECT_TRUE(c.segmentCollides(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5)));
  EXPECT_EQ(c.numTriangles(), 12);
  EXPECT_TRUE(c.bounds().isApprox(Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Ones())));
}

// Not an assertion: per-query cost on the 504-triangle cup, cell and margin 0.35 (about the
// longest rest edge of the 162-node ball of radius 1).
TEST(ObstacleSet, TimingReport) {
  const TriangleMesh cup = makeCup(42);
  const double cell = 0.35, margin = 0.35;
  const auto t_build = std::chrono::steady_clock::now();
  const ObstacleSet set = makeSet({cup}, cell, margin);
  const double build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_build).count();
  std::mt19937 gen(8);
  // far: inside the grid but in cells with no triangle (farther than margin + a cell diagonal);
  // outside: beyond the grid.
  std::vector<Vec3> far, outside, near, inside_near, inside_deep;
  while (far.size() < 2000 || outside.size() < 2000 || near.size() < 2000 ||
         inside_near.size() < 500) {
    const Vec3 p = randomIn(gen, Vec3(-2.5, -2.5, -1), Vec3(2.5, 2.5, 3.6));
    const double d = nearestRef(cup, p).distance;
    const bool in = gwn(cup, p) > 0.5;
    const bool in_grid = inBox(p, Vec3(-1.45 - 2 * cell, -1.45 - 2 * cell, -2 * cell),
                               Vec3(1.45 + 2 * cell, 1.45 + 2 * cell, 2.6 + 2 * cell));
    if (in && inside_near.size() < 500) inside_near.push_back(p);
    if (!in && in_grid && d > margin + std::sqrt(3.0) * cell && far.size() < 2000) far.push_back(p);
    if (!in && !in_grid && outside.size() < 2000) outside.push_back(p);
    if (!in && d < margin && near.size() < 2000) near.push_back(p);
  }
  // Deep points need a thick solid: the ball's interior.
  const TriangleMesh ballmesh = makeIcosphere(1, 3, Vec3::Zero());
  const ObstacleSet ball = makeSet({ballmesh}, 0.2, 0.2);
  for (int n = 0; n < 500; ++n)
    inside_deep.push_back(0.6 * randomIn(gen, Vec3::Constant(-1), Vec3::Constant(1)) /
                          std::sqrt(3.0));

  auto perQuery = [](const std::vector<Vec3>& pts, auto&& f) {
    const int reps = 20;
    double sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r)
      for (const Vec3& p : pts) sink += f(p);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(std::isfinite(sink));
    return us / (reps * static_cast<double>(pts.size()));
  };
  auto prox = [&](const ObstacleSet& s) {
    return [&s, margin](const Vec3& p) {
      const auto r = s.proximity(p, margin);
      return r ? r->distance : 0.0;
    };
  };
  const double t_far = perQuery(far, prox(set));
  const double t_out = perQuery(outside, prox(set));
  const double t_near = perQuery(near, prox(set));
  const double t_in = perQuery(inside_near, prox(set));
  const double t_deep = perQuery(inside_deep, prox(ball));
  const double t_wind =
      perQuery(near, [&](const Vec3& p) { return static_cast<double>(set.windingNumber(p)); });
  std::vector<Vec3> seg_a, seg_b;
  for (int n = 0; n < 2000; ++n) {
    seg_a.push_back(randomIn(gen, Vec3(-2.5, -2.5, -1), Vec3(2.5, 2.5, 3.6)));
    seg_b.push_back(seg_a.back() +
                    std::uniform_real_distribution<double>(0.5, 2.5)(gen) * randomUnit(gen));
  }
  int idx = 0;
  const double t_seg = perQuery(seg_a, [&](const Vec3& a) {
    return static_cast<double>(set.segmentCollides(a, seg_b[idx++ % seg_b.size()]));
  });
  idx = 0;
  const double t_entry = perQuery(near, [&](const Vec3& a) {
    const auto h =
        set.firstEntry(a, a + 0.3 * (seg_b[idx % 2000] - seg_a[idx % 2000]).normalized());
    ++idx;
    return h ? h->t : 0.0;
  });
  std::printf("[ timing ] cup %d triangles, cell %.2f, margin %.2f, build %.2f ms\n",
              set.numTriangles(), cell, margin, build_ms);
  std::printf(
      "[ timing ] proximity: beyond the grid %.3f us, empty cell %.3f us, near outside %.3f us, "
      "inside near %.3f us, inside deep (ball, %d tris) %.3f us\n",
      t_out, t_far, t_near, t_in, ball.numTriangles(), t_deep);
  std::printf(
      "[ timing ] windingNumber near %.3f us, segmentCollides (0.5-2.5 long) %.3f us, "
      "firstEntry (0.3 long) %.3f us\n",
      t_wind, t_seg, t_entry);
  RecordProperty("proximity_far_us", std::to_string(t_far));
  RecordProperty("proximity_near_us", std::to_string(t_near));
}

}  // namespace
}  // namespace softpath::geometry
