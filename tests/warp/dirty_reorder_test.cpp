// What the renderer uploads: dirty ranges (sorted, coalesced, complete) and the Morton reorder
// that keeps them few and short.
#include "crumple/warp/warp.hpp"
#include "dirty.hpp"
#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <tuple>
#include <vector>

namespace crumple::warp {
namespace {

TEST(DirtyVertexSet, CoalescesGapsUpToTheLimit) {
  detail::DirtyVertexSet set(300);
  for (uint32_t v : {5u, 1u, 2u, 3u, 12u, 63u, 64u, 65u, 200u, 299u}) set.mark(v);
  set.mark(2);  // twice
  // 1-3 and 5 (gap 1), 12 (gap 6) merge; 63-65 is 50 away; 200; 299.
  const std::vector<VertexRange> ranges = set.take(8);
  ASSERT_EQ(ranges.size(), 4u);
  EXPECT_EQ(ranges[0].first, 1u);
  EXPECT_EQ(ranges[0].count, 12u);
  EXPECT_EQ(ranges[1].first, 63u);
  EXPECT_EQ(ranges[1].count, 3u);
  EXPECT_EQ(ranges[2].first, 200u);
  EXPECT_EQ(ranges[2].count, 1u);
  EXPECT_EQ(ranges[3].first, 299u);
  EXPECT_EQ(ranges[3].count, 1u);
  EXPECT_TRUE(set.take(8).empty());
}

TEST(DirtyVertexSet, GapOfExactlyTheLimitMergesOneMoreDoesNot) {
  detail::DirtyVertexSet set(100);
  set.mark(10);
  set.mark(19);  // 8 unmarked vertices between: merged
  set.mark(29);  // 9 between: separate
  const std::vector<VertexRange> ranges = set.take(8);
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_EQ(ranges[0].first, 10u);
  EXPECT_EQ(ranges[0].count, 10u);
  EXPECT_EQ(ranges[1].first, 29u);
}

TEST(DirtyVertexSet, FullWordsAndMarkAll) {
  detail::DirtyVertexSet set(256);
  for (uint32_t v = 64; v < 192; ++v) set.mark(v);
  auto ranges = set.take(0);
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_EQ(ranges[0].first, 64u);
  EXPECT_EQ(ranges[0].count, 128u);
  set.mark(3);
  set.markAll();
  ranges = set.take(0);
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_EQ(ranges[0].count, 256u);
  EXPECT_TRUE(set.take(0).empty());  // the earlier mark was consumed too
}

// A Marker batches marks (every word of the set, each vertex twice, out of order) and commit()
// makes them count; marks through mark() before and after join the same set.
TEST(DirtyVertexSet, MarkerBatchesMarksUntilCommitted) {
  detail::DirtyVertexSet set(640);
  set.mark(0);
  detail::DirtyVertexSet::Marker marks = set.marker();
  for (int pass = 0; pass < 2; ++pass)
    for (int v = 639; v > 0; v -= 10) marks.mark(uint32_t(v));
  set.commit(marks);
  set.mark(1);
  const std::vector<VertexRange> ranges = set.take(0);
  ASSERT_EQ(ranges.size(), 65u);
  EXPECT_EQ(ranges[0].first, 0u);
  EXPECT_EQ(ranges[0].count, 2u);
  for (size_t r = 1; r < ranges.size(); ++r) {
    EXPECT_EQ(ranges[r].first, uint32_t(10 * r - 1));
    EXPECT_EQ(ranges[r].count, 1u);
  }
  EXPECT_TRUE(set.take(0).empty());
}

TEST(DirtyRanges, CoverEveryChangeSortedAndCoalesced) {
  SurfaceMesh mesh = test::ellipsoid(60, 120, {0.9f, 0.7f, 2.1f});
  reorderForLocality(mesh);
  DeformableBody body(mesh, WarpSettings{});
  EXPECT_TRUE(body.takeDirtyRanges().empty());
  std::vector<glm::vec3> positions(body.positions().begin(), body.positions().end());
  std::vector<glm::vec3> normals(body.normals().begin(), body.normals().end());
  body.applyImpact({{0.0f, 0.0f, 2.1f}, {0.0f, 0.0f, -1.0f}, 8000.0f});
  body.applyImpact({{0.5f, 0.3f, 1.6f}, {-0.3f, 0.0f, -1.0f}, 8000.0f});
  const std::vector<VertexRange> ranges = body.takeDirtyRanges();
  ASSERT_FALSE(ranges.empty());
  std::vector<bool> covered(body.vertexCount(), false);
  for (size_t r = 0; r < ranges.size(); ++r) {
    EXPECT_GT(ranges[r].count, 0u);
    if (r > 0) {
      EXPECT_GT(ranges[r].first, ranges[r - 1].first + ranges[r - 1].count + kDirtyRangeMaxGap);
    }
    for (uint32_t v = ranges[r].first; v < ranges[r].first + ranges[r].count; ++v) covered[v] = true;
  }
  int changed = 0;
  for (uint32_t v = 0; v < body.vertexCount(); ++v) {
    if (body.positions()[v] != positions[v] || body.normals()[v] != normals[v]) {
      EXPECT_TRUE(covered[v]) << v;
      ++changed;
    }
  }
  EXPECT_GT(changed, 50);
  // Ranges start and end on changed vertices: nothing is uploaded beyond the merged gaps.
  for (const VertexRange& r : ranges) {
    EXPECT_TRUE(body.positions()[r.first] != positions[r.first] || body.normals()[r.first] != normals[r.first]);
    const uint32_t last = r.first + r.count - 1;
    EXPECT_TRUE(body.positions()[last] != positions[last] || body.normals()[last] != normals[last]);
  }
  EXPECT_TRUE(body.takeDirtyRanges().empty());
}

using Corner = std::tuple<float, float, float>;
using Triangle = std::array<Corner, 3>;

std::vector<Triangle> triangles(const SurfaceMesh& mesh) {
  std::vector<Triangle> out;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    Triangle tri;
    for (int c = 0; c < 3; ++c) {
      const glm::vec3 p = mesh.positions[mesh.indices[t + c]];
      tri[c] = {p.x, p.y, p.z};
    }
    out.push_back(tri);
  }
  return out;
}

TEST(ReorderForLocality, KeepsEveryTriangleAndItsAttributes) {
  const SurfaceMesh before = test::ellipsoid(30, 60, {0.9f, 0.7f, 2.1f});
  SurfaceMesh after = before;
  reorderForLocality(after);
  ASSERT_EQ(after.positions.size(), before.positions.size());
  ASSERT_EQ(after.indices.size(), before.indices.size());
  EXPECT_NE(after.indices, before.indices);
  // Triangle t is the same triple of positions, corners in the same order (so winding and index
  // ranges of materials survive) -- hence also the same set of triangles.
  EXPECT_EQ(triangles(after), triangles(before));
  auto sortedBefore = triangles(before), sortedAfter = triangles(after);
  std::sort(sortedBefore.begin(), sortedBefore.end());
  std::sort(sortedAfter.begin(), sortedAfter.end());
  EXPECT_EQ(sortedAfter, sortedBefore);
  // Each corner still carries its own normal and uv.
  for (size_t i = 0; i < before.indices.size(); ++i) {
    EXPECT_EQ(after.normals[after.indices[i]], before.normals[before.indices[i]]);
    EXPECT_EQ(after.uvs[after.indices[i]], before.uvs[before.indices[i]]);
  }
  // Welded duplicates are neighbours in the new order.
  for (size_t v = 1; v < after.positions.size(); ++v) {
    for (size_t w = v + 1; w < after.positions.size() && w < v + 200; ++w) {
      if (after.positions[w] == after.positions[v]) {
        EXPECT_EQ(after.positions[w - 1], after.positions[v]) << v << " " << w;
      }
    }
  }
}

struct Upload {
  size_t changed = 0;   // vertices whose position or normal changed
  size_t uploaded = 0;  // vertices covered by the dirty ranges
  size_t ranges = 0;    // buffer updates the renderer issues
};

Upload uploadOfADent(const SurfaceMesh& mesh) {
  DeformableBody body(mesh, WarpSettings{});
  body.applyImpact({{0.0f, 0.0f, 2.1f}, {0.0f, 0.0f, -1.0f}, 8000.0f});
  Upload upload;
  for (uint32_t v = 0; v < body.vertexCount(); ++v)
    upload.changed += body.positions()[v] != mesh.positions[v] || body.normals()[v] != mesh.normals[v];
  const std::vector<VertexRange> ranges = body.takeDirtyRanges();
  for (const VertexRange& r : ranges) upload.uploaded += r.count;
  upload.ranges = ranges.size();
  return upload;
}

TEST(ReorderForLocality, ShrinksTheUploadOfADent) {
  // Exporters emit vertices in whatever order their triangles come; a shuffle stands for that.
  SurfaceMesh mesh = test::ellipsoid(200, 400, {0.9f, 0.7f, 2.1f});
  std::vector<uint32_t> newToOld(mesh.positions.size());
  std::iota(newToOld.begin(), newToOld.end(), 0u);
  std::shuffle(newToOld.begin(), newToOld.end(), std::mt19937(7));
  std::vector<uint32_t> oldToNew(newToOld.size());
  for (uint32_t i = 0; i < newToOld.size(); ++i) oldToNew[newToOld[i]] = i;
  SurfaceMesh shuffled = mesh;
  for (uint32_t i = 0; i < newToOld.size(); ++i) {
    shuffled.positions[i] = mesh.positions[newToOld[i]];
    shuffled.normals[i] = mesh.normals[newToOld[i]];
  }
  for (uint32_t& index : shuffled.indices) index = oldToNew[index];

  const Upload before = uploadOfADent(shuffled);
  reorderForLocality(shuffled);
  const Upload after = uploadOfADent(shuffled);
  ASSERT_EQ(after.changed, before.changed);
  ASSERT_GT(after.changed, 300u);
  // Scattered, every changed vertex is an update call of its own; in Morton order a few dozen.
  EXPECT_LT(after.ranges * 10, before.ranges) << after.ranges << " vs " << before.ranges;
  // Morton order of a surface patch: fragments, but the merged gaps stay a small multiple.
  EXPECT_LT(after.uploaded, 3 * after.changed) << after.uploaded << " for " << after.changed;
}

TEST(ReorderForLocality, EmptyAndDegenerateMeshes) {
  SurfaceMesh empty;
  reorderForLocality(empty);
  EXPECT_TRUE(empty.positions.empty());
  SurfaceMesh point;
  point.positions = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  point.indices = {2, 1, 0};
  reorderForLocality(point);
  EXPECT_EQ(point.indices, (std::vector<uint32_t>{2, 1, 0}));
}

}  // namespace
}  // namespace crumple::warp
