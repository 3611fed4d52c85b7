// Smooth mode (the default): shape of the dent, depth, clamps, bounds, repair.
#include "crumple/warp/warp.hpp"
#include "meshes.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

namespace crumple::warp {
namespace {

// 1 cm sheet of 81 x 81 vertices, facing +Z, the contact on its centre vertex.
constexpr int kSide = 80;
constexpr float kSpacing = 0.01f;
const Impact kHit{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 8000.0f};

// The centre's push for kHit with the default settings, worked out by hand from the depth curve
// d = (maxImpactDepth / k) * (1 - exp(-(J - minImpulse) / referenceImpulse)):
// (0.20 / 0.7) * (1 - exp(-(8000 - 400) / 5000)) = 0.285714 * (1 - exp(-1.52)) = 0.285714 * 0.781288.
constexpr float kHitDepth = 0.2232252f;  // m

uint32_t centreVertex() { return uint32_t((kSide / 2) * (kSide + 1) + kSide / 2); }

float pushed(const DeformableBody& body, uint32_t v) {
  return glm::length(body.positions()[v] - body.restPositions()[v]);
}

TEST(SmoothMode, CentreMovesByTheImpulseDepthAlongTheDirection) {
  const WarpSettings s;
  DeformableBody body(test::sheet(kSide, kSide, kSpacing), s);
  const ImpactOutcome outcome = body.applyImpact(kHit);
  ASSERT_EQ(outcome.status, ImpactStatus::Applied);
  const glm::vec3 centre = body.positions()[centreVertex()];
  EXPECT_NEAR(centre.z, -kHitDepth, 1e-6f);
  EXPECT_EQ(centre.x, 0.0f);
  EXPECT_EQ(centre.y, 0.0f);
  // Every moved vertex moved straight along the direction.
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    const glm::vec3 d = body.positions()[v] - body.restPositions()[v];
    EXPECT_EQ(d.x, 0.0f);
    EXPECT_EQ(d.y, 0.0f);
    EXPECT_LE(d.z, 0.0f);
  }
}

TEST(SmoothMode, FalloffDecreasesToZeroAtTheBoundary) {
  const WarpSettings s;  // T.x = 0.10: along +x, vertices 10 columns out reach the boundary
  DeformableBody body(test::sheet(kSide, kSide, kSpacing), s);
  body.applyImpact(kHit);
  const float depth = kHitDepth;
  float previous = depth * 2.0f;
  for (int i = 0; i <= 12; ++i) {
    const float r = float(i) * kSpacing / s.tolerance.x;
    const float expected = r < 1.0f ? depth * (1 - r * r) * (1 - r * r) : 0.0f;
    const float moved = pushed(body, centreVertex() + uint32_t(i));
    EXPECT_NEAR(moved, expected, 1e-6f) << i;
    EXPECT_TRUE(moved < previous || moved == 0.0f) << i;
    previous = moved;
  }
  // Continuity at the rim: the last vertex inside moves a tiny fraction of the centre.
  EXPECT_LT(pushed(body, centreVertex() + 9), 0.05f * depth);
  EXPECT_LT(pushed(body, centreVertex() + 10), 1e-9f);
}

TEST(SmoothMode, MovedCountMatchesTheEllipse) {
  DeformableBody body(test::sheet(kSide, kSide, kSpacing), WarpSettings{});
  const ImpactOutcome outcome = body.applyImpact(kHit);
  // On the z = 0 sheet the ellipsoid cuts an ellipse of semi-axes 0.10 x 0.40 (clipped by the sheet's
  // half-height 0.40): pi * 10 * 40 grid points, minus the rim where the falloff is exactly zero.
  EXPECT_GT(outcome.verticesMoved, 1000u);
  EXPECT_LT(outcome.verticesMoved, 1300u);
  EXPECT_EQ(outcome.verticesMoved, body.movedVertexCount());
  EXPECT_NEAR(body.dentCentroid().x, 0.0f, 1e-4f);
  EXPECT_NEAR(body.dentCentroid().y, 0.0f, 1e-4f);
}

TEST(SmoothMode, BoxReachesCornersTheEllipsoidDoesNot) {
  WarpSettings box;
  box.shape = Neighbourhood::Box;
  DeformableBody withBox(test::sheet(kSide, kSide, kSpacing), box);
  DeformableBody withEllipsoid(test::sheet(kSide, kSide, kSpacing), WarpSettings{});
  withBox.applyImpact(kHit);
  withEllipsoid.applyImpact(kHit);
  // Grid point (+0.08, +0.32): q = (0.8, 0.8, 0), inside the box, |q|^2 = 1.28 outside the ellipsoid.
  const uint32_t corner = centreVertex() + 32 * (kSide + 1) + 8;
  EXPECT_GT(pushed(withBox, corner), 0.0f);
  EXPECT_EQ(pushed(withEllipsoid, corner), 0.0f);
  const float depth = kHitDepth;
  const float fx = (1 - 0.64f) * (1 - 0.64f);
  EXPECT_NEAR(pushed(withBox, corner), depth * fx * fx, 1e-6f);
}

TEST(SmoothMode, HarderMaterialDentsLess) {
  WarpSettings hard;
  hard.k = 1.4f;
  DeformableBody soft(test::sheet(kSide, kSide, kSpacing), WarpSettings{});
  DeformableBody stiff(test::sheet(kSide, kSide, kSpacing), hard);
  soft.applyImpact(kHit);
  stiff.applyImpact(kHit);
  EXPECT_NEAR(stiff.maxDisplacement(), soft.maxDisplacement() / 2.0f, 1e-6f);
}

TEST(SmoothMode, HugeImpulseIsBounded) {
  const WarpSettings s;
  DeformableBody body(test::sheet(kSide, kSide, kSpacing), s);
  ASSERT_EQ(body.applyImpact({kHit.point, kHit.direction, 1e12f}).status, ImpactStatus::Applied);
  EXPECT_LE(body.maxDisplacement(), s.maxImpactDepth / s.k + 1e-6f);
  for (const glm::vec3& p : body.positions()) EXPECT_TRUE(std::isfinite(p.z));
}

TEST(SmoothMode, PileUpIsClampedToMaxDepth) {
  const WarpSettings s;
  DeformableBody body(test::sheet(kSide, kSide, kSpacing), s);
  for (int i = 0; i < 200; ++i) {
    // Keep hitting the dent where its bottom now is, as a pile-up pressing for seconds does.
    const glm::vec3 bottom = body.positions()[centreVertex()];
    body.applyImpact({bottom, {0.0f, 0.0f, -1.0f}, 1e6f});
  }
  EXPECT_LE(body.maxDisplacement(), s.maxDepth * (1.0f + 1e-6f));
  EXPECT_GT(body.maxDisplacement(), s.maxDepth * 0.999f);
  // Saturated: another hit finds vertices but none can move further.
  const glm::vec3 bottom = body.positions()[centreVertex()];
  const ImpactOutcome again = body.applyImpact({bottom, {0.0f, 0.0f, -1.0f}, 1e6f});
  EXPECT_EQ(again.status, ImpactStatus::Applied);
  EXPECT_NEAR(pushed(body, centreVertex()), s.maxDepth, 1e-6f);
}

// The clamp is compiled out of impacts that cannot reach maxDepth (depth plus the deepest dent so
// far stays under it, with room for rounding) and kept for the others; either way the centre moves
// by the impact's depth capped at maxDepth, and both paths agree bit for bit.
TEST(SmoothMode, ImpactsNearMaxDepthAreClampedExactlyWhenTheyReachIt) {
  // The exact float the warp computes, so maxDepth can sit right at it; the hand figure checks it.
  const float depth = depthForImpulse(WarpSettings{}, kHit.impulse);
  ASSERT_NEAR(depth, kHitDepth, 1e-6f);
  for (const float maxDepth : {1.01f * depth, 1.0005f * depth, depth, 0.5f * depth}) {
    WarpSettings s;
    s.maxDepth = maxDepth;
    DeformableBody indexed(test::sheet(kSide, kSide, kSpacing), s);
    DeformableBody brute(test::sheet(kSide, kSide, kSpacing), s);
    for (int i = 0; i < 2; ++i) {  // the second impact hits the bottom of the first one's dent
      const Impact hit{indexed.positions()[centreVertex()], kHit.direction, kHit.impulse};
      ASSERT_EQ(indexed.applyImpact(hit).status, ImpactStatus::Applied);
      brute.applyImpactBruteForce(hit);
      EXPECT_TRUE(std::equal(indexed.positions().begin(), indexed.positions().end(), brute.positions().begin()));
      EXPECT_TRUE(std::equal(indexed.normals().begin(), indexed.normals().end(), brute.normals().begin()));
      EXPECT_LE(indexed.maxDisplacement(), maxDepth * (1.0f + 1e-6f)) << maxDepth << " " << i;
      EXPECT_FLOAT_EQ(pushed(indexed, centreVertex()), std::min(maxDepth, (i + 1) * depth)) << maxDepth << " " << i;
    }
  }
}

TEST(SmoothMode, BelowMinimumAndFarAwayLeaveNoTrace) {
  const WarpSettings s;
  DeformableBody body(test::sheet(kSide, kSide, kSpacing), s);
  body.takeDirtyRanges();
  EXPECT_EQ(body.applyImpact({kHit.point, kHit.direction, s.minImpulse * 0.99f}).status,
            ImpactStatus::BelowMinimum);
  EXPECT_EQ(body.applyImpact({{0.0f, 0.0f, 3.0f}, kHit.direction, 8000.0f}).status, ImpactStatus::NoVertices);
  EXPECT_EQ(body.applyImpact({{1e30f, -1e30f, 1e30f}, kHit.direction, 8000.0f}).status,
            ImpactStatus::NoVertices);
  EXPECT_EQ(body.applyImpactBruteForce({{0.0f, 0.0f, 3.0f}, kHit.direction, 8000.0f}).status,
            ImpactStatus::NoVertices);
  EXPECT_TRUE(body.takeDirtyRanges().empty());
  EXPECT_EQ(body.maxDisplacement(), 0.0f);
  EXPECT_EQ(body.movedVertexCount(), 0u);
  EXPECT_EQ(body.dentCentroid(), glm::vec3(0.0f));
}

// A mesh's triangles as a sorted list of corner triples, each as given: the same triangles, in
// any order, compare equal.
std::vector<std::array<uint32_t, 3>> trianglesOf(std::span<const uint32_t> indices) {
  std::vector<std::array<uint32_t, 3>> triangles;
  for (size_t t = 0; t < indices.size() / 3; ++t) triangles.push_back({indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]});
  std::sort(triangles.begin(), triangles.end());
  return triangles;
}

TEST(SmoothMode, TopologyNeverChanges) {
  const SurfaceMesh mesh = test::ellipsoid(40, 80, {0.9f, 0.7f, 2.1f});
  DeformableBody body(mesh, WarpSettings{});
  for (int i = 0; i < 20; ++i) body.applyImpact({{0.0f, 0.0f, 2.1f}, {0.0f, 0.0f, -1.0f}, 8000.0f});
  EXPECT_EQ(body.vertexCount(), mesh.positions.size());
  EXPECT_EQ(trianglesOf(body.indices()), trianglesOf(mesh.indices));
}

TEST(SmoothMode, KeepsTheMeshsTrianglesInTheOrderOfTheirLowestCorner) {
  SurfaceMesh mesh = test::ellipsoid(8, 16, {0.9f, 0.7f, 2.1f});
  // The triangles shuffled, and each one's corners turned round once: a mesh as an exporter
  // may write it.
  std::vector<uint32_t> shuffled;
  for (size_t t = mesh.indices.size() / 3; t-- > 0;) {
    const uint32_t* corner = &mesh.indices[3 * t];
    shuffled.insert(shuffled.end(), {corner[1], corner[2], corner[0]});
  }
  mesh.indices = shuffled;
  const DeformableBody body(mesh, WarpSettings{});
  // Expected: the given triangles, stably sorted by lowest corner (ties keep the mesh's order).
  std::vector<std::array<uint32_t, 3>> expected;
  for (size_t t = 0; t < shuffled.size() / 3; ++t) expected.push_back({shuffled[3 * t], shuffled[3 * t + 1], shuffled[3 * t + 2]});
  std::stable_sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) {
    return std::min({a[0], a[1], a[2]}) < std::min({b[0], b[1], b[2]});
  });
  const std::span<const uint32_t> kept = body.indices();
  ASSERT_EQ(kept.size(), 3 * expected.size());
  for (size_t t = 0; t < expected.size(); ++t)
    EXPECT_TRUE(kept[3 * t] == expected[t][0] && kept[3 * t + 1] == expected[t][1] && kept[3 * t + 2] == expected[t][2]) << "triangle " << t;
}

TEST(SmoothMode, BoundsContainEveryPositionAndGrowOutward) {
  DeformableBody body(test::sheet(kSide, kSide, kSpacing), WarpSettings{});
  const Bounds rest = body.bounds();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(rest.min[a], a < 2 ? -0.4f : 0.0f, 1e-6f);
    EXPECT_NEAR(rest.max[a], a < 2 ? 0.4f : 0.0f, 1e-6f);
  }
  body.applyImpact({kHit.point, {0.0f, 0.0f, 1.0f}, 8000.0f});  // pulls the sheet out along +Z
  body.applyImpact({{0.2f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 8000.0f});
  const Bounds dented = body.bounds();
  EXPECT_GT(dented.max.z, 0.1f);
  EXPECT_LT(dented.min.z, -0.1f);
  for (const glm::vec3& p : body.positions()) {
    EXPECT_TRUE(glm::all(glm::greaterThanEqual(p, dented.min)));
    EXPECT_TRUE(glm::all(glm::lessThanEqual(p, dented.max)));
  }
  body.repair();
  EXPECT_EQ(body.bounds().min, rest.min);
  EXPECT_EQ(body.bounds().max, rest.max);
}

TEST(SmoothMode, RepairRestoresPositionsAndOriginalNormalsExactly) {
  SurfaceMesh mesh = test::ellipsoid(40, 80, {0.9f, 0.7f, 2.1f});
  // Loaded normals that no recomputation would produce, so a recompute cannot pass for a restore.
  for (size_t v = 0; v < mesh.normals.size(); ++v) mesh.normals[v] = glm::normalize(glm::vec3(1.0f, float(v % 7), 2.0f));
  DeformableBody body(mesh, WarpSettings{});
  for (int i = 0; i < 10; ++i) body.applyImpact({{0.1f * i - 0.5f, 0.0f, 2.1f}, {0.0f, 0.0f, -1.0f}, 9000.0f});
  ASSERT_GT(body.maxDisplacement(), 0.0f);
  body.takeDirtyRanges();
  body.repair();
  EXPECT_TRUE(std::equal(body.positions().begin(), body.positions().end(), mesh.positions.begin()));
  EXPECT_TRUE(std::equal(body.normals().begin(), body.normals().end(), mesh.normals.begin()));
  EXPECT_EQ(body.maxDisplacement(), 0.0f);
  EXPECT_EQ(body.movedVertexCount(), 0u);
  const std::vector<VertexRange> all = body.takeDirtyRanges();
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].first, 0u);
  EXPECT_EQ(all[0].count, body.vertexCount());
  // And the body dents again exactly as a new one does.
  DeformableBody fresh(mesh, WarpSettings{});
  const Impact nose{{0.0f, 0.0f, 2.1f}, {0.0f, 0.0f, -1.0f}, 9000.0f};
  ASSERT_EQ(body.applyImpact(nose).status, ImpactStatus::Applied);
  fresh.applyImpact(nose);
  EXPECT_TRUE(std::equal(body.positions().begin(), body.positions().end(), fresh.positions().begin()));
  EXPECT_TRUE(std::equal(body.normals().begin(), body.normals().end(), fresh.normals().begin()));
}

TEST(SmoothMode, DirectionLengthDoesNotMatter) {
  DeformableBody unit(test::sheet(kSide, kSide, kSpacing), WarpSettings{});
  DeformableBody scaled(test::sheet(kSide, kSide, kSpacing), WarpSettings{});
  unit.applyImpact(kHit);
  scaled.applyImpact({kHit.point, {0.0f, 0.0f, -25.0f}, kHit.impulse});
  EXPECT_TRUE(std::equal(unit.positions().begin(), unit.positions().end(), scaled.positions().begin()));
}

}  // namespace
}  // namespace crumple::warp
