#pragma once
// Connectivity of a body, built once from the rest pose: weld groups (vertices sharing a rest
// position) and, per group, the triangles around it. Never changes afterwards.
#include "simd.hpp"

#include <glm/vec3.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace crumple::warp::detail {

// Compressed rows: the items of row r are items[start[r] .. start[r + 1]).
struct Rows {
  std::vector<uint32_t> start;
  std::vector<uint32_t> items;

  std::span<const uint32_t> operator[](uint32_t row) const {
    return {items.data() + start[row], items.data() + start[row + 1]};
  }
};

struct Topology {
  // Groups are numbered in the order of their lowest vertex, which is the representative: the
  // displacement of a group is computed once from it and copied to the other members.
  std::vector<uint32_t> groupOfVertex;
  std::vector<uint32_t> representative;  // per group
  Rows members;                          // per group, ascending vertex ids
  Rows triangles;                        // per group: triangles with a corner in the group
  std::vector<glm::uvec3> cornerGroups;  // per triangle: the groups of its corners (saves a lookup
                                         // per corner on the path that recomputes normals)

  Topology() = default;
  Topology(std::span<const glm::vec3> restPositions, std::span<const uint32_t> indices);

  uint32_t groupCount() const { return uint32_t(representative.size()); }
};

// Area-weighted: the length of the cross product is twice the triangle's area, so summing the
// unnormalised products around a vertex weights each triangle by its area. positions ends with the
// spare vec3 that load3 needs.
inline __m128 faceNormal(std::span<const glm::vec3> positions, std::span<const uint32_t> indices, uint32_t triangle) {
  const uint32_t* corner = &indices[3 * size_t(triangle)];
  const __m128 a = load3(positions[corner[0]]);
  const __m128 b = load3(positions[corner[1]]);
  const __m128 c = load3(positions[corner[2]]);
  return cross(_mm_sub_ps(b, a), _mm_sub_ps(c, a));
}

}  // namespace crumple::warp::detail
