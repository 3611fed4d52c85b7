// The body's core under dents: status, topology, triangle order, bounds, repair, the direction's
// length. The dents are the paper's (applyImpact); what is checked holds for any way of moving it.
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
constexpr int kSheetSide = 80;
constexpr float kSheetSpacing = 0.01f;
const Impact kHit{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 8000.0f};

TEST(Body, BelowMinimumAndFarAwayLeaveNoTrace) {
  const WarpSettings s;
  DeformableBody body(test::sheet(kSheetSide, kSheetSide, kSheetSpacing), s);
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

TEST(Body, TopologyNeverChanges) {
  const SurfaceMesh mesh = test::ellipsoid(40, 80, {0.9f, 0.7f, 2.1f});
  DeformableBody body(mesh, WarpSettings{});
  for (int i = 0; i < 20; ++i) body.applyImpact({{0.0f, 0.0f, 2.1f}, {0.0f, 0.0f, -1.0f}, 8000.0f});
  EXPECT_EQ(body.vertexCount(), mesh.positions.size());
  EXPECT_EQ(trianglesOf(body.indices()), trianglesOf(mesh.indices));
}

TEST(Body, KeepsTheMeshsTrianglesInTheOrderOfTheirLowestCorner) {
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

TEST(Body, BoundsContainEveryPositionAndGrowOutward) {
  DeformableBody body(test::sheet(kSheetSide, kSheetSide, kSheetSpacing), WarpSettings{});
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

TEST(Body, RepairRestoresPositionsAndOriginalNormalsExactly) {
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

TEST(Body, DirectionLengthDoesNotMatter) {
  DeformableBody unit(test::sheet(kSheetSide, kSheetSide, kSheetSpacing), WarpSettings{});
  DeformableBody scaled(test::sheet(kSheetSide, kSheetSide, kSheetSpacing), WarpSettings{});
  unit.applyImpact(kHit);
  scaled.applyImpact({kHit.point, {0.0f, 0.0f, -25.0f}, kHit.impulse});
  EXPECT_TRUE(std::equal(unit.positions().begin(), unit.positions().end(), scaled.positions().begin()));
}

}  // namespace
}  // namespace crumple::warp
