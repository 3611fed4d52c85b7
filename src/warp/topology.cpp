#include "topology.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace crumple::warp::detail {

namespace {

// Counting sort of (row, item) pairs into Rows; items keep the order in which they were emitted.
template <class Emit>
Rows buildRows(uint32_t rowCount, Emit&& emit) {
  Rows rows;
  rows.start.assign(size_t(rowCount) + 1, 0);
  emit([&](uint32_t row, uint32_t) { ++rows.start[row + 1]; });
  std::partial_sum(rows.start.begin(), rows.start.end(), rows.start.begin());
  rows.items.resize(rows.start.back());
  std::vector<uint32_t> fill(rows.start.begin(), rows.start.end() - 1);
  emit([&](uint32_t row, uint32_t item) { rows.items[fill[row]++] = item; });
  return rows;
}

}  // namespace

Topology::Topology(std::span<const glm::vec3> rest, std::span<const uint32_t> indices) {
  const uint32_t n = uint32_t(rest.size());
  // Exact equality, not a tolerance: glTF exporters split a vertex by copying it, so the copies
  // are bitwise equal, and a tolerance would weld distinct vertices of fine meshes. -0 == +0.
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  const auto key = [&](uint32_t v) { return std::tuple(rest[v].x, rest[v].y, rest[v].z); };
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return key(a) < key(b) || (key(a) == key(b) && a < b);
  });
  std::vector<uint32_t> representativeOf(n);
  for (uint32_t i = 0; i < n; ++i) {
    const bool startsRun = i == 0 || key(order[i]) != key(order[i - 1]);
    representativeOf[order[i]] = startsRun ? order[i] : representativeOf[order[i - 1]];
  }

  groupOfVertex.resize(n);
  for (uint32_t v = 0; v < n; ++v) {
    if (representativeOf[v] == v) {
      groupOfVertex[v] = uint32_t(representative.size());
      representative.push_back(v);
    } else {
      groupOfVertex[v] = groupOfVertex[representativeOf[v]];
    }
  }

  members = buildRows(groupCount(), [&](auto&& add) {
    for (uint32_t v = 0; v < n; ++v) add(groupOfVertex[v], v);
  });
  const uint32_t triangleCount = uint32_t(indices.size() / 3);
  cornerGroups.resize(triangleCount);
  for (uint32_t t = 0; t < triangleCount; ++t)
    cornerGroups[t] = {groupOfVertex[indices[3 * t]], groupOfVertex[indices[3 * t + 1]],
                       groupOfVertex[indices[3 * t + 2]]};
  triangles = buildRows(groupCount(), [&](auto&& add) {
    for (uint32_t t = 0; t < triangleCount; ++t) {
      const glm::uvec3 g = cornerGroups[t];
      // A triangle with two corners in one group (degenerate) is listed once per group.
      add(g[0], t);
      if (g[1] != g[0]) add(g[1], t);
      if (g[2] != g[0] && g[2] != g[1]) add(g[2], t);
    }
  });
}

}  // namespace crumple::warp::detail
