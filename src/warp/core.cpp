#include "core.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::warp::detail {

namespace {

[[noreturn]] void reject(const std::string& reason) { throw std::invalid_argument(reason); }

void checkMesh(const SurfaceMesh& mesh) {
  const size_t n = mesh.positions.size();
  if (n == 0) reject("mesh has no vertices");
  if (n > size_t(UINT32_MAX)) reject("mesh has more than 2^32 - 1 vertices");
  for (size_t v = 0; v < n; ++v)
    if (!isFinite(mesh.positions[v])) reject("mesh position " + std::to_string(v) + " is not finite");
  if (!mesh.normals.empty()) {
    if (mesh.normals.size() != n)
      reject("mesh has " + std::to_string(mesh.normals.size()) + " normals for " + std::to_string(n) +
             " positions");
    for (size_t v = 0; v < n; ++v)
      if (!isFinite(mesh.normals[v])) reject("mesh normal " + std::to_string(v) + " is not finite");
  }
  if (mesh.indices.size() % 3 != 0)
    reject("mesh index count " + std::to_string(mesh.indices.size()) + " is not a multiple of 3");
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= n)
      reject("mesh index " + std::to_string(i) + " is " + std::to_string(mesh.indices[i]) +
             ", out of range for " + std::to_string(n) + " vertices");
}

// Triangles in the order of their lowest corner, each keeping its corners: the vertices a dent or
// a crush moves are a few runs of the vertex numbering (Morton order, reorderForLocality), and
// their triangles then are too, so the normals it recomputes are read and written in runs rather
// than scattered over the mesh. A counting sort: O(vertices + triangles), stable.
std::vector<uint32_t> byLowestCorner(const std::vector<uint32_t>& indices, uint32_t vertexCount) {
  const size_t triangles = indices.size() / 3;
  const auto lowest = [&](size_t t) { return std::min({indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]}); };
  std::vector<uint32_t> start(size_t(vertexCount) + 1, 0);
  for (size_t t = 0; t < triangles; ++t) ++start[lowest(t) + 1];
  for (uint32_t v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> sorted(indices.size());
  for (size_t t = 0; t < triangles; ++t) std::copy_n(&indices[3 * t], 3, &sorted[3 * size_t(start[lowest(t)]++)]);
  return sorted;
}

bool equalsRest(std::span<const glm::vec3> positions, std::span<const glm::vec3> rest, uint32_t v) {
  return equal3(load3(positions[v]), load3(rest[v]));
}

// Every corner of every triangle around `group` at its rest position.
bool trianglesAtRest(std::span<const glm::vec3> positions, std::span<const glm::vec3> rest, std::span<const uint32_t> corners,
                     std::span<const uint32_t> aroundStart, std::span<const uint32_t> around, uint32_t group) {
  for (uint32_t i = aroundStart[group]; i < aroundStart[group + 1]; ++i)
    for (size_t c = 0; c < 3; ++c)
      if (!equalsRest(positions, rest, corners[3 * size_t(around[i]) + c])) return false;
  return true;
}

// Unnormalised normal of a weld group: summed over every triangle around every member, so welded
// duplicates get one normal and the shading has no seam; summed in the fixed order of the
// adjacency, so the result does not depend on the order in which a change visited vertices or
// triangles (every path, and the constructor, get the same bits).
// Takes the adjacency as spans, not as Rows: loops calling it then keep the arrays in registers.
__m128 sumAround(std::span<const uint32_t> aroundStart, std::span<const uint32_t> around,
                 std::span<const Float4> faceNormals, uint32_t group) {
  __m128 sum = _mm_setzero_ps();
  const uint32_t* t = around.data() + aroundStart[group];
  const uint32_t* const last = around.data() + aroundStart[group + 1];
  // One accumulator, so the order of the sum stays the adjacency's. Most groups of a closed surface
  // have six triangles: those take six adds in a row, with no remainder dispatch of the unrolled loop.
  if (last - t == 6) {
    for (int i = 0; i < 6; ++i) sum = _mm_add_ps(sum, load(faceNormals[t[i]]));
    return sum;
  }
#pragma GCC unroll 4
  for (; t != last; ++t) sum = _mm_add_ps(sum, load(faceNormals[*t]));
  return sum;
}

}  // namespace

RestShape::RestShape(SurfaceMesh&& mesh) {
  checkMesh(mesh);
  const uint32_t vertexCount = uint32_t(mesh.positions.size());
  positions = std::move(mesh.positions);
  positions.emplace_back(0.0f);
  indices = byLowestCorner(mesh.indices, vertexCount);
  topology = Topology({positions.data(), vertexCount}, indices);

  const uint32_t triangleCount = uint32_t(indices.size() / 3);
  faceNormals.resize(triangleCount);
  for (uint32_t t = 0; t < triangleCount; ++t) store(faceNormals[t], faceNormal(positions, indices, t));

  normals = std::move(mesh.normals);
  if (normals.empty()) {
    normals.resize(vertexCount);
    for (uint32_t g = 0; g < topology.groupCount(); ++g) {
      const glm::vec3 sum = toVec3(sumAround(topology.triangles.start, topology.triangles.items, faceNormals, g));
      const float length = glm::length(sum);
      // A vertex on no triangle of non-zero area has no direction of its own; +Y is as good as any.
      const glm::vec3 normal = length > 0.0f ? sum / length : glm::vec3(0.0f, 1.0f, 0.0f);
      for (uint32_t v : topology.members[g]) normals[v] = normal;
    }
  }

  bounds = {positions[0], positions[0]};
  for (uint32_t v = 0; v < vertexCount; ++v) {
    bounds.min = glm::min(bounds.min, positions[v]);
    bounds.max = glm::max(bounds.max, positions[v]);
  }
}

BodyCore::BodyCore(SurfaceMesh&& mesh)
    : shape(std::make_shared<const RestShape>(std::move(mesh))),
      restPositions(shape->positions),
      restNormals(shape->normals),
      restFaceNormals(shape->faceNormals),
      restBounds(shape->bounds),
      indices(shape->indices),
      topology(shape->topology) {
  vertexCount = uint32_t(restPositions.size() - 1);
  positions = restPositions;
  normals = restNormals;
  faceNormals = restFaceNormals;
  bounds = restBounds;

  const uint32_t triangleCount = uint32_t(indices.size() / 3);
  displacedFlag.assign(topology.groupCount(), 0);
  displacedList.resize(size_t(topology.groupCount()) + 1);
  dirty = DirtyVertexSet(vertexCount);
  triangleStamp.assign(triangleCount, 0);
  groupStamp.assign(topology.groupCount(), 0);
  movedStamp.assign(topology.groupCount(), 0);
  faces.resize(triangleCount);
  normalGroups.resize(topology.groupCount());
  visitBits.assign((size_t(topology.groupCount()) + 63) / 64, 0);
}

void BodyCore::beginChange() {
  if (++epoch == 0) {
    for (std::vector<uint32_t>* stamps : {&triangleStamp, &groupStamp, &movedStamp})
      std::fill(stamps->begin(), stamps->end(), 0);
    epoch = 1;
  }
  faceCount = 0;
  normalGroupCount = 0;
}

ImpactOutcome BodyCore::finish(DentTally tally) {
  bounds = {toVec3(tally.min), toVec3(tally.max)};
  displacementBound = toVec3(tally.displacementBound);
  if (!tally.anyInside) return {ImpactStatus::NoVertices, 0};
  refreshFacesAndNormals();
  return {ImpactStatus::Applied, tally.verticesMoved};
}

// New face normals of the triangles in faces, then new vertex normals of all their corners (so the
// ring just outside the change tilts too) and of the groups already in normalGroups. Arrays are
// read through locals: the compiler cannot keep a member's address in a register across the stores
// of the loop. The moved groups are in normalGroups already, so only the ring's corners are new: a
// test that is almost never taken costs less than the two stores per corner of a branch-free append.
void BodyCore::refreshFacesAndNormals() {
  const std::span<const glm::vec3> p = positions;
  const std::span<const uint32_t> corners = indices;
  const std::span<const glm::uvec3> cornerGroups = topology.cornerGroups;
  const std::span<Float4> face = faceNormals;
  const std::span<uint32_t> stamp = groupStamp;
  const uint32_t now = epoch;
  uint32_t* nextGroup = normalGroups.data() + normalGroupCount;
  for (uint32_t t : std::span(faces.data(), faceCount)) {
    store(face[t], faceNormal(p, corners, t));
    // Through a pointer, not a uvec3 copy: GCC copies a uvec3 as one 64-bit and one 32-bit load
    // and splits the first with shifts.
    const uint32_t* g = &cornerGroups[t].x;
    const uint32_t corner[3] = {g[0], g[1], g[2]};  // once: the stores could alias cornerGroups
    for (const uint32_t c : corner) {
      // Likely: a group is new at one of its triangles and seen again at the other five or so;
      // without the hint GCC lays that case out of line.
      if (stamp[c] == now) [[likely]] continue;
      stamp[c] = now;
      *nextGroup++ = c;
    }
  }

  const std::span<const uint32_t> aroundStart = topology.triangles.start, around = topology.triangles.items;
  const std::span<const uint32_t> memberStart = topology.members.start, member = topology.members.items;
  const std::span<const uint32_t> representative = topology.representative;
  const std::span<glm::vec3> n = normals;
  const std::span<const glm::vec3> rest = restPositions;
  const std::span<const glm::vec3> givenNormals = restNormals;
  DirtyVertexSet::Marker marks = dirty.marker();
  for (uint32_t g : std::span(normalGroups.data(), nextGroup)) {
    // A group whose triangles are all back at rest takes its rest normal again (the one the mesh
    // gave), as a body that never moved them has: else a crush that grew and shrank again would
    // leave recomputed normals behind, and the body would not be what drawing its state afresh
    // gives. A group that is itself displaced is not at rest, which spares the test for most.
    if (equalsRest(p, rest, representative[g]) && trianglesAtRest(p, rest, corners, aroundStart, around, g)) {
      for (uint32_t i = memberStart[g]; i < memberStart[g + 1]; ++i) {
        marks.mark(member[i]);
        n[member[i]] = givenNormals[member[i]];
      }
      continue;
    }
    const __m128 sum = sumAround(aroundStart, around, face, g);
    const float length2 = detail::length2(sum);
    // One normalisation per group. A group whose triangles all collapsed, or that is on none,
    // keeps its last normal rather than becoming NaN. Dirty marks are set here, also for moved
    // groups (all of them are in normalGroups), rather than as they move: once per vertex, not twice.
    const bool keep = length2 <= 0.0f;
    const __m128 normal = _mm_mul_ps(sum, splat(1.0f / std::sqrt(length2)));
    const uint32_t first = memberStart[g], end = memberStart[g + 1];
    // Most groups are one vertex, their representative: no walk over members for those.
    if (end - first == 1) {
      const uint32_t v = representative[g];
      marks.mark(v);
      if (!keep) store3(n[v], normal);
      continue;
    }
    for (uint32_t i = first; i < end; ++i) {
      marks.mark(member[i]);
      if (!keep) store3(n[member[i]], normal);
    }
  }
  dirty.commit(marks);
}

// Restores only what changed, so repairing a lightly dented body costs O(dented vertices):
// positions change only in displaced groups, face normals only around them, vertex normals only
// at the corners of those triangles.
void BodyCore::repair() {
  beginChange();
  for (uint32_t g : displacedGroups()) {
    for (uint32_t v : topology.members[g]) positions[v] = restPositions[v];
    for (uint32_t t : topology.triangles[g]) {
      faceNormals[t] = restFaceNormals[t];
      const glm::uvec3 corners = topology.cornerGroups[t];
      for (int corner = 0; corner < 3; ++corner) {
        const uint32_t around = corners[corner];
        if (groupStamp[around] == epoch) continue;
        groupStamp[around] = epoch;
        for (uint32_t v : topology.members[around]) normals[v] = restNormals[v];
      }
    }
    displacedFlag[g] = 0;
  }
  displacedCount = 0;
  bounds = restBounds;
  displacementBound = glm::vec3(0.0f);
  dirty.markAll();
}

// The reports below walk only the groups moved since repair(), never the whole mesh.
float BodyCore::maxDisplacement() const {
  float largest = 0.0f;
  for (uint32_t g : displacedGroups()) {
    const uint32_t r = topology.representative[g];
    largest = std::max(largest, glm::length(positions[r] - restPositions[r]));
  }
  return largest;
}

glm::vec3 BodyCore::dentCentroid() const {
  glm::dvec3 sum(0.0);
  double count = 0.0;
  for (uint32_t g : displacedGroups()) {
    const uint32_t r = topology.representative[g];
    if (positions[r] == restPositions[r]) continue;
    const double members = double(topology.members[g].size());
    sum += glm::dvec3(restPositions[r]) * members;
    count += members;
  }
  return count > 0.0 ? glm::vec3(sum / count) : glm::vec3(0.0f);
}

uint32_t BodyCore::movedVertexCount() const {
  uint32_t count = 0;
  for (uint32_t g : displacedGroups()) {
    const uint32_t r = topology.representative[g];
    if (positions[r] != restPositions[r]) count += uint32_t(topology.members[g].size());
  }
  return count;
}

// On demand, not per change: reports ask once a run, and it is a pure function of the shape drawn.
float BodyCore::maxEdgeStretch() const {
  float stretch2 = 1.0f;  // squared ratios: one square root per call
  for (uint32_t g : displacedGroups()) {
    for (uint32_t t : topology.triangles[g]) {
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = indices[3 * size_t(t) + size_t(e)], b = indices[3 * size_t(t) + size_t((e + 1) % 3)];
        const glm::vec3 restEdge = restPositions[a] - restPositions[b], edge = positions[a] - positions[b];
        const float restLength2 = glm::dot(restEdge, restEdge);
        if (restLength2 > 1e-12f) stretch2 = std::max(stretch2, glm::dot(edge, edge) / restLength2);
      }
    }
  }
  return std::sqrt(stretch2);
}

float BodyCore::maxAreaStretch() const {
  float stretch2 = 1.0f;  // squared ratios, as for the edges
  for (uint32_t g : displacedGroups()) {
    for (uint32_t t : topology.triangles[g]) {
      const uint32_t* corner = &indices[3 * size_t(t)];
      const auto area2 = [&](std::span<const glm::vec3> p) {
        const glm::vec3 doubled = glm::cross(p[corner[1]] - p[corner[0]], p[corner[2]] - p[corner[0]]);
        return glm::dot(doubled, doubled);
      };
      const float rest2 = area2(restPositions);
      if (rest2 > 1e-16f) stretch2 = std::max(stretch2, area2(positions) / rest2);
    }
  }
  return std::sqrt(stretch2);
}

}  // namespace crumple::warp::detail
