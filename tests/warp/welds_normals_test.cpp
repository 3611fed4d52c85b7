// Welded duplicates move as one and shade as one; normals are the area-weighted ones of the
// current surface.
#include "crumple/warp/warp.hpp"
#include "meshes.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>
#include <vector>

namespace crumple::warp {
namespace {

constexpr int kSplitSide = 60;
constexpr float kSplitSpacing = 0.01f;
constexpr int kSeam = 30;  // the column through the sheet's centre

// Grid point (i, j) of the split sheet: the seam column has two copies, (first, second).
uint32_t splitVertex(int i, int j, bool second = false) {
  const int perRow = kSplitSide + 2;
  return uint32_t(j * perRow + (i < kSeam ? i : i == kSeam ? i + (second ? 1 : 0) : i + 1));
}
uint32_t wholeVertex(int i, int j) { return uint32_t(j * (kSplitSide + 1) + i); }

TEST(Welds, SplitSheetDentsExactlyLikeTheUnsplitOne) {
  DeformableBody split(test::sheet(kSplitSide, kSplitSide, kSplitSpacing, kSeam), WarpSettings{});
  DeformableBody whole(test::sheet(kSplitSide, kSplitSide, kSplitSpacing), WarpSettings{});
  ASSERT_EQ(split.vertexCount(), whole.vertexCount() + kSplitSide + 1);
  // On the seam, and beside it, obliquely, twice: the duplicates must never drift apart.
  for (const Impact& impact : {Impact{{0.0f, 0.0f, 0.0f}, {0.3f, 0.0f, -1.0f}, 9000.0f},
                               Impact{{0.03f, 0.05f, -0.05f}, {0.0f, 0.2f, -1.0f}, 20000.0f}}) {
    EXPECT_EQ(split.applyImpact(impact).status, ImpactStatus::Applied);
    whole.applyImpact(impact);
  }
  int seamMoved = 0;
  for (int j = 0; j <= kSplitSide; ++j) {
    const uint32_t a = splitVertex(kSeam, j), b = splitVertex(kSeam, j, true);
    EXPECT_EQ(split.positions()[a], split.positions()[b]) << j;
    EXPECT_EQ(split.normals()[a], split.normals()[b]) << j;
    seamMoved += split.positions()[a] != split.restPositions()[a];
    for (int i = 0; i <= kSplitSide; ++i) {
      EXPECT_EQ(split.positions()[splitVertex(i, j)], whole.positions()[wholeVertex(i, j)]);
      EXPECT_EQ(split.normals()[splitVertex(i, j)], whole.normals()[wholeVertex(i, j)]);
    }
  }
  EXPECT_GT(seamMoved, 20);
}

TEST(Welds, SeamAndPolesOfAClosedBodyStayClosed) {
  const SurfaceMesh mesh = test::ellipsoid(30, 60, {0.9f, 0.7f, 2.1f});
  DeformableBody body(mesh, WarpSettings{});
  // Longitude 0 (the seam) is the +X side; the top pole is +Y.
  body.applyImpact({{0.9f, 0.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}, 15000.0f});
  body.applyImpact({{0.0f, 0.7f, 0.0f}, {0.0f, -1.0f, 0.0f}, 15000.0f});
  std::map<std::tuple<float, float, float>, std::vector<uint32_t>> byRest;
  for (uint32_t v = 0; v < body.vertexCount(); ++v) {
    const glm::vec3 r = body.restPositions()[v];
    byRest[{r.x, r.y, r.z}].push_back(v);
  }
  int weldedMoved = 0;
  for (const auto& [rest, group] : byRest) {
    for (uint32_t v : group) {
      EXPECT_EQ(body.positions()[v], body.positions()[group[0]]);
      EXPECT_EQ(body.normals()[v], body.normals()[group[0]]);
    }
    weldedMoved += group.size() > 1 && body.positions()[group[0]] != body.restPositions()[group[0]];
  }
  EXPECT_GT(weldedMoved, 5);
}

// Independent recomputation: for each vertex, the normalised sum of cross products of every
// triangle that has a corner at the same rest position.
std::vector<glm::vec3> referenceNormals(const DeformableBody& body) {
  const auto p = body.positions();
  const auto idx = body.indices();
  std::map<std::tuple<float, float, float>, glm::vec3> sums;
  const auto key = [&](uint32_t v) {
    const glm::vec3 r = body.restPositions()[v];
    return std::tuple(r.x, r.y, r.z);
  };
  for (size_t t = 0; t < idx.size() / 3; ++t) {
    const glm::vec3 n = glm::cross(p[idx[3 * t + 1]] - p[idx[3 * t]], p[idx[3 * t + 2]] - p[idx[3 * t]]);
    for (int c = 0; c < 3; ++c) sums[key(idx[3 * t + c])] += n;
  }
  std::vector<glm::vec3> normals(body.vertexCount());
  for (uint32_t v = 0; v < body.vertexCount(); ++v) normals[v] = glm::normalize(sums[key(v)]);
  return normals;
}

TEST(Normals, AreAreaWeightedNormalsOfTheDentedSurface) {
  // No normals given: the body starts from computed ones, so after any dent every normal must
  // match a full recomputation, touched or not.
  SurfaceMesh mesh = test::sheet(kSplitSide, kSplitSide, kSplitSpacing, kSeam);
  mesh.normals.clear();
  DeformableBody body(std::move(mesh), WarpSettings{});
  body.applyImpact({{0.0f, 0.0f, 0.0f}, {0.3f, 0.0f, -1.0f}, 9000.0f});
  body.applyImpact({{0.08f, -0.1f, 0.0f}, {0.0f, 0.0f, -1.0f}, 30000.0f});
  const std::vector<glm::vec3> expected = referenceNormals(body);
  int tilted = 0;
  for (uint32_t v = 0; v < body.vertexCount(); ++v) {
    const glm::vec3 n = body.normals()[v];
    EXPECT_NEAR(n.x, expected[v].x, 1e-5f) << v;
    EXPECT_NEAR(n.y, expected[v].y, 1e-5f) << v;
    EXPECT_NEAR(n.z, expected[v].z, 1e-5f) << v;
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
    tilted += n.z < 0.999f;
  }
  EXPECT_GT(tilted, 100);
}

TEST(Normals, RingOutsideTheDentIsRecomputedButUnmovedVerticesFarAwayKeepTheirs) {
  SurfaceMesh mesh = test::sheet(kSplitSide, kSplitSide, kSplitSpacing);
  for (glm::vec3& n : mesh.normals) n = glm::normalize(glm::vec3(0.0f, 0.1f, 1.0f));  // loaded, not computed
  WarpSettings s;
  s.tolerance.x = 0.095f;  // the rim falls between grid columns
  DeformableBody body(mesh, s);
  body.applyImpact({{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 9000.0f});
  // Along +x, 9 columns out moves, 10 columns out does not but shares triangles with column 9, so
  // its normal is recomputed; column 11 shares triangles only with unmoved vertices.
  const uint32_t ring = wholeVertex(kSeam + 10, kSplitSide / 2);
  const uint32_t far = wholeVertex(kSeam + 11, kSplitSide / 2);
  EXPECT_NE(body.positions()[ring - 1], body.restPositions()[ring - 1]);
  EXPECT_EQ(body.positions()[ring], body.restPositions()[ring]);
  EXPECT_NE(body.normals()[ring], mesh.normals[ring]);
  EXPECT_EQ(body.normals()[far], mesh.normals[far]);
}

}  // namespace
}  // namespace crumple::warp
