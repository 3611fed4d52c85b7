// Bad data from the physics engine or the loader: rejected, counted, never a crash or a NaN.
#include "crumple/warp/warp.hpp"
#include "meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace crumple::warp {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(BadImpacts, AreRejectedCountedAndLeaveTheMeshUntouched) {
  const SurfaceMesh mesh = test::sheet(20, 20, 0.01f);
  DeformableBody body(mesh, WarpSettings{});
  const glm::vec3 c(0.0f), down(0.0f, 0.0f, -1.0f);
  const Impact bad[] = {
      {{kNaN, 0, 0}, down, 8000.0f}, {{0, kInf, 0}, down, 8000.0f}, {{0, 0, -kInf}, down, 8000.0f},
      {c, {0, kNaN, -1}, 8000.0f},   {c, {kInf, 0, -1}, 8000.0f},   {c, {0, 0, 0}, 8000.0f},
      {c, down, kNaN},               {c, down, kInf},               {c, down, -8000.0f},
  };
  uint32_t expected = 0;
  for (const Impact& impact : bad) {
    EXPECT_EQ(body.applyImpact(impact).status, ImpactStatus::Rejected);
    EXPECT_EQ(body.applyImpactBruteForce(impact).status, ImpactStatus::Rejected);
    expected += 2;
    EXPECT_EQ(body.rejectedImpacts(), expected);
  }
  EXPECT_TRUE(std::equal(body.positions().begin(), body.positions().end(), mesh.positions.begin()));
  EXPECT_TRUE(std::equal(body.normals().begin(), body.normals().end(), mesh.normals.begin()));
  EXPECT_TRUE(body.takeDirtyRanges().empty());
  // A good impact afterwards works and is not counted.
  EXPECT_EQ(body.applyImpact({c, down, 8000.0f}).status, ImpactStatus::Applied);
  EXPECT_EQ(body.rejectedImpacts(), expected);
}

TEST(BadImpacts, HugeButFiniteValuesStayFinite) {
  DeformableBody body(test::sheet(20, 20, 0.01f), WarpSettings{});
  EXPECT_EQ(body.applyImpact({{0, 0, 0}, {0, 0, -3e38f}, 3e38f}).status, ImpactStatus::Applied);
  EXPECT_EQ(body.applyImpact({{3e38f, 0, 0}, {0, 0, -1}, 8000.0f}).status, ImpactStatus::NoVertices);
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    EXPECT_TRUE(std::isfinite(body.positions()[v].z));
    EXPECT_TRUE(std::isfinite(body.normals()[v].z));
  }
  // The paper's push along -Z is at most T.z, whatever the impulse.
  EXPECT_LE(body.maxDisplacement(), WarpSettings{}.tolerance.z + 1e-6f);
}

// The constructor's message, or "" when it did not throw.
std::string constructionError(SurfaceMesh mesh, const WarpSettings& settings = {}) {
  try {
    DeformableBody body(std::move(mesh), settings);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BadMeshes, ConstructorThrowsNamingTheProblem) {
  SurfaceMesh good = test::sheet(2, 2, 0.1f);
  EXPECT_EQ(constructionError(good), "");

  SurfaceMesh nanPosition = good;
  nanPosition.positions[4].y = kNaN;
  EXPECT_EQ(constructionError(nanPosition), "mesh position 4 is not finite");

  SurfaceMesh infPosition = good;
  infPosition.positions[0].x = kInf;
  EXPECT_EQ(constructionError(infPosition), "mesh position 0 is not finite");

  SurfaceMesh outOfRange = good;
  outOfRange.indices[5] = 9;
  EXPECT_EQ(constructionError(outOfRange), "mesh index 5 is 9, out of range for 9 vertices");

  SurfaceMesh ragged = good;
  ragged.indices.pop_back();
  EXPECT_EQ(constructionError(ragged), "mesh index count 23 is not a multiple of 3");

  SurfaceMesh badNormal = good;
  badNormal.normals[2] = {kNaN, 0, 0};
  EXPECT_EQ(constructionError(badNormal), "mesh normal 2 is not finite");

  SurfaceMesh fewNormals = good;
  fewNormals.normals.pop_back();
  EXPECT_EQ(constructionError(fewNormals), "mesh has 8 normals for 9 positions");

  EXPECT_EQ(constructionError(SurfaceMesh{}), "mesh has no vertices");

  WarpSettings soft;
  soft.k = 0.0f;
  EXPECT_NE(constructionError(good, soft).find("WarpSettings.k"), std::string::npos);
}

TEST(BadMeshes, TinyToleranceOnABigMeshDoesNotExplodeTheGrid) {
  WarpSettings s;
  s.tolerance = glm::vec3(1e-6f);
  SurfaceMesh mesh = test::sheet(10, 10, 100.0f);  // 1 km across, micrometre cells
  DeformableBody body(std::move(mesh), s);
  EXPECT_EQ(body.applyImpact({{0, 0, 0}, {0, 0, -1}, 8000.0f}).verticesMoved, 1u);
}

}  // namespace
}  // namespace crumple::warp
