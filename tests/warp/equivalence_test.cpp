// Property: the indexed path and the brute-force path of the paper's dent give bit-identical
// bodies, for random meshes, random settings and random sequences of impacts (including dents deep enough that vertices leave
// their rest cells, which only the padded grid query finds).
#include "crumple/warp/warp.hpp"
#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

namespace crumple::warp {
namespace {

bool bitwiseEqual(std::span<const glm::vec3> a, std::span<const glm::vec3> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

// A closed ellipsoid, jittered, with some extra split duplicates, shuffled or Morton-ordered.
SurfaceMesh randomMesh(std::mt19937& rng) {
  std::uniform_int_distribution<int> rows(6, 40);
  std::uniform_real_distribution<float> radius(0.3f, 2.5f);
  SurfaceMesh mesh = test::ellipsoid(rows(rng), 2 * rows(rng), {radius(rng), radius(rng), radius(rng)});
  std::uniform_real_distribution<float> jitter(-0.01f, 0.01f);
  for (glm::vec3& p : mesh.positions) p += glm::vec3(jitter(rng), jitter(rng), jitter(rng));
  // Split a few vertices the way an exporter does at hard edges: a copy that some triangles use.
  std::uniform_int_distribution<size_t> corner(0, mesh.indices.size() - 1);
  for (int i = 0; i < 20; ++i) {
    uint32_t& index = mesh.indices[corner(rng)];
    mesh.positions.push_back(mesh.positions[index]);
    mesh.normals.push_back(mesh.normals[index]);
    mesh.uvs.push_back(mesh.uvs[index]);
    index = uint32_t(mesh.positions.size() - 1);
  }
  if (rng() % 2) reorderForLocality(mesh);
  return mesh;
}

WarpSettings randomSettings(std::mt19937& rng) {
  WarpSettings s;
  std::uniform_real_distribution<float> tolerance(0.05f, 0.6f);
  s.tolerance = {tolerance(rng), tolerance(rng), tolerance(rng)};
  s.k = std::uniform_real_distribution<float>(0.3f, 2.0f)(rng);
  s.mode = Mode::Paper;
  s.paperSelection = rng() % 2 ? PaperSelection::AnyAxis : PaperSelection::AllAxes;
  return s;
}

TEST(IndexedVersusBruteForce, BitIdenticalOnRandomMeshesAndImpacts) {
  std::mt19937 rng(20240601);
  int applied = 0, deepFollowUps = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const SurfaceMesh mesh = randomMesh(rng);
    const WarpSettings settings = randomSettings(rng);
    DeformableBody indexed(mesh, settings);
    DeformableBody brute(mesh, settings);
    std::uniform_int_distribution<size_t> anyVertex(0, mesh.positions.size() - 1);
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    std::uniform_real_distribution<float> impulse(0.0f, 30000.0f);
    for (int i = 0; i < 25; ++i) {
      // Contacts on the current surface (often inside an earlier dent) or near it.
      const glm::vec3 on = indexed.positions()[anyVertex(rng)];
      const glm::vec3 point = on + 0.05f * glm::vec3(gauss(rng), gauss(rng), gauss(rng));
      const glm::vec3 direction(gauss(rng), gauss(rng), gauss(rng));
      const Impact impact{point, direction, impulse(rng)};
      const ImpactOutcome a = indexed.applyImpact(impact);
      const ImpactOutcome b = brute.applyImpactBruteForce(impact);
      ASSERT_EQ(a.status, b.status) << "trial " << trial << " impact " << i;
      ASSERT_EQ(a.verticesMoved, b.verticesMoved) << "trial " << trial << " impact " << i;
      ASSERT_TRUE(bitwiseEqual(indexed.positions(), brute.positions())) << "trial " << trial << " impact " << i;
      ASSERT_TRUE(bitwiseEqual(indexed.normals(), brute.normals())) << "trial " << trial << " impact " << i;
      const auto ra = indexed.takeDirtyRanges();
      const auto rb = brute.takeDirtyRanges();
      ASSERT_EQ(ra.size(), rb.size());
      for (size_t r = 0; r < ra.size(); ++r) {
        ASSERT_EQ(ra[r].first, rb[r].first);
        ASSERT_EQ(ra[r].count, rb[r].count);
      }
      applied += a.status == ImpactStatus::Applied && a.verticesMoved > 0;
      deepFollowUps += indexed.maxDisplacement() > 0.5f * std::min({settings.tolerance.x, settings.tolerance.y,
                                                                    settings.tolerance.z});
    }
  }
  // The property is only worth something if the runs actually dented, and deeply.
  EXPECT_GT(applied, 400);
  EXPECT_GT(deepFollowUps, 100);
}

// A vertex pushed far from its rest cell must still be found by the indexed path.
TEST(IndexedVersusBruteForce, FindsVerticesFarFromTheirRestCell) {
  WarpSettings s;
  s.mode = Mode::Paper;
  s.tolerance = {0.1f, 0.1f, 0.05f};
  const SurfaceMesh mesh = test::sheet(40, 40, 0.01f);
  DeformableBody indexed(mesh, s);
  DeformableBody brute(mesh, s);
  // Each hit on the bottom of the dent pushes it down by T.z.
  for (int i = 0; i < 7; ++i) {
    const Impact impact{indexed.positions()[20 * 41 + 20], {0.0f, 0.0f, -1.0f}, 50000.0f};
    indexed.applyImpact(impact);
    brute.applyImpactBruteForce(impact);
  }
  const glm::vec3 bottom = indexed.positions()[20 * 41 + 20];
  ASSERT_LT(bottom.z, -0.3f);  // seven tolerances below the rest plane
  const Impact sideways{bottom, {1.0f, 0.0f, 0.0f}, 50000.0f};
  const ImpactOutcome a = indexed.applyImpact(sideways);
  const ImpactOutcome b = brute.applyImpactBruteForce(sideways);
  EXPECT_EQ(a.status, ImpactStatus::Applied);
  EXPECT_GT(a.verticesMoved, 0u);
  EXPECT_EQ(a.verticesMoved, b.verticesMoved);
  EXPECT_TRUE(bitwiseEqual(indexed.positions(), brute.positions()));
  EXPECT_TRUE(bitwiseEqual(indexed.normals(), brute.normals()));
}

// Vertices on no triangle (and a welded pair of them) still move, count and reach the dirty
// ranges: their dirty marks cannot come with the normals of faces around them, as the others' do.
TEST(IndexedVersusBruteForce, VerticesOnNoTriangleMoveAndAreUploaded) {
  SurfaceMesh mesh = test::sheet(20, 20, 0.01f);
  const uint32_t loose = uint32_t(mesh.positions.size());
  for (int copy = 0; copy < 3; ++copy) {  // one alone, then a welded pair
    mesh.positions.push_back({copy == 0 ? 0.005f : -0.005f, 0.005f, 0.0f});
    mesh.normals.push_back({0.0f, 0.0f, 1.0f});
  }
  WarpSettings s;
  s.mode = Mode::Paper;
  DeformableBody indexed(mesh, s);
  DeformableBody brute(mesh, s);
  indexed.takeDirtyRanges();
  brute.takeDirtyRanges();
  const Impact impact{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 9000.0f};
  const ImpactOutcome a = indexed.applyImpact(impact);
  const ImpactOutcome b = brute.applyImpactBruteForce(impact);
  EXPECT_EQ(a.verticesMoved, b.verticesMoved);
  EXPECT_TRUE(bitwiseEqual(indexed.positions(), brute.positions()));
  EXPECT_TRUE(bitwiseEqual(indexed.normals(), brute.normals()));
  const auto ra = indexed.takeDirtyRanges();
  const auto rb = brute.takeDirtyRanges();
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t r = 0; r < ra.size(); ++r) {
    EXPECT_EQ(ra[r].first, rb[r].first);
    EXPECT_EQ(ra[r].count, rb[r].count);
  }
  for (uint32_t v = loose; v < loose + 3; ++v) {
    EXPECT_LT(indexed.positions()[v].z, 0.0f) << v;
    EXPECT_TRUE(std::any_of(ra.begin(), ra.end(), [v](VertexRange r) { return v >= r.first && v < r.first + r.count; }))
        << v;
  }
}

// A neighbourhood larger than the body, under both selections: every vertex and every triangle is in
// the dent, so the scratch lists fill to the last slot (the branch-free appends write one past
// the last kept entry), and both paths still agree bit for bit.
TEST(IndexedVersusBruteForce, DentOfTheWholeBodyUnderEveryRule) {
  const SurfaceMesh mesh = test::ellipsoid(8, 16, {0.3f, 0.2f, 0.4f});
  for (const PaperSelection rule : {PaperSelection::AllAxes, PaperSelection::AnyAxis}) {
    WarpSettings s;
    s.tolerance = {2.0f, 2.0f, 2.0f};
    s.k = 0.3f;
    s.mode = Mode::Paper;
    s.paperSelection = rule;
    DeformableBody indexed(mesh, s);
    DeformableBody brute(mesh, s);
    indexed.takeDirtyRanges();
    brute.takeDirtyRanges();
    const Impact impact{{0.05f, 0.0f, 0.1f}, {0.2f, 0.1f, -1.0f}, 20000.0f};
    const ImpactOutcome a = indexed.applyImpact(impact);
    const ImpactOutcome b = brute.applyImpactBruteForce(impact);
    ASSERT_EQ(a.status, ImpactStatus::Applied) << int(rule);
    EXPECT_EQ(a.verticesMoved, uint32_t(mesh.positions.size())) << int(rule);
    EXPECT_EQ(a.verticesMoved, b.verticesMoved) << int(rule);
    EXPECT_TRUE(bitwiseEqual(indexed.positions(), brute.positions())) << int(rule);
    EXPECT_TRUE(bitwiseEqual(indexed.normals(), brute.normals())) << int(rule);
    const auto ra = indexed.takeDirtyRanges();
    const auto rb = brute.takeDirtyRanges();
    ASSERT_EQ(ra.size(), 1u) << int(rule);
    EXPECT_EQ(ra[0].first, 0u);
    EXPECT_EQ(ra[0].count, uint32_t(mesh.positions.size()));
    ASSERT_EQ(rb.size(), 1u) << int(rule);
    EXPECT_EQ(rb[0].count, ra[0].count);
  }
}

}  // namespace
}  // namespace crumple::warp
