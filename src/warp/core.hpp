#pragma once
// The shared core of a deformable body: rest pose, current pose, normals, weld groups, bounds and
// dirty ranges. The two ways of moving it sit on top (crush.hpp: drawing physics' crush; paper.hpp:
// the paper's dent per contact); both move weld groups through GroupMover and end with finish(),
// which recomputes the normals of what moved. Internal to the warp module.
#include "crumple/warp/warp.hpp"

#include "dirty.hpp"
#include "simd.hpp"
#include "topology.hpp"

#include <cmath>
#include <memory>
#include <span>
#include <vector>

namespace crumple::warp::detail {

inline bool isFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// What one change did, grown in a local and stored once at the end: as members, bounds and the
// displacement bound are re-read and re-written around every position store. Passed by value,
// never by reference, so that its address does not escape and it can live in registers.
// Lane 3 of the vectors collects the junk lane of the positions and is never stored.
struct DentTally {
  __m128 min, max, displacementBound;
  uint32_t verticesMoved = 0;
  bool anyInside = false;

  DentTally(const Bounds& bounds, const glm::vec3& bound)
      : min(vector3(bounds.min)), max(vector3(bounds.max)), displacementBound(vector3(bound)) {}

  // (moved < min ? moved : min) is glm::min(min, moved), operand order included.
  void add(__m128 moved, const glm::vec3& rest, uint32_t vertices) {
    min = _mm_min_ps(moved, min);
    max = _mm_max_ps(moved, max);
    displacementBound = _mm_max_ps(abs(_mm_sub_ps(moved, load3(rest))), displacementBound);
    verticesMoved += vertices;
  }
};

// What depends on the mesh alone and never changes: built once per model and shared by its cars'
// bodies, so that twelve cars of one model read one copy of it (~36 MB for a 260k-vertex body),
// which then stays in the shared cache from one car's redraw to the next.
struct RestShape {
  std::vector<glm::vec3> positions;  // with one spare vec3, for load3
  std::vector<glm::vec3> normals;    // as the mesh gave them, or area-weighted
  std::vector<Float4> faceNormals;
  Bounds bounds;
  std::vector<uint32_t> indices;  // by lowest corner
  Topology topology;

  // Throws std::invalid_argument naming the problem (see DeformableBody's constructor).
  explicit RestShape(SurfaceMesh&& mesh);
};

struct BodyCore {
  uint32_t vertexCount;

  // Hot: what every change reads and writes, and what the renderer uploads. positions and
  // restPositions hold one spare vec3 past the last vertex, for load3.
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<Float4> faceNormals;  // per triangle, always those of the current positions

  // Rest pose and connectivity, for repair() and for the drawers, which work from them; shared by
  // a body's copies (see RestShape).
  std::shared_ptr<const RestShape> shape;
  const std::vector<glm::vec3>& restPositions;
  const std::vector<glm::vec3>& restNormals;
  const std::vector<Float4>& restFaceNormals;
  const Bounds& restBounds;
  const std::vector<uint32_t>& indices;
  const Topology& topology;

  // State since the last repair().
  Bounds bounds;
  glm::vec3 displacementBound{0.0f};     // per axis, >= |position - rest| of every vertex
  std::vector<uint8_t> displacedFlag;    // per group
  std::vector<uint32_t> displacedList;   // [0, displacedCount): groups moved at least once, and a
  uint32_t displacedCount = 0;           // spare slot for branch-free appends
  DirtyVertexSet dirty;
  uint32_t rejected = 0;

  // Scratch of one change; stamps (== epoch) dedupe without clearing arrays the size of the mesh.
  // The lists are sized once for the largest change (every triangle, every group), so a change
  // allocates nothing and appends through a cursor with no capacity check.
  uint32_t epoch = 0;
  std::vector<uint32_t> triangleStamp;  // in faces
  std::vector<uint32_t> groupStamp;     // in normalGroups
  std::vector<uint32_t> movedStamp;     // group moved (a dent's reference path)
  std::vector<uint32_t> faces;          // [0, faceCount): triangles with a moved corner
  uint32_t faceCount = 0;
  std::vector<uint32_t> normalGroups;   // [0, normalGroupCount): groups whose normal is recomputed
  uint32_t normalGroupCount = 0;
  // A bit per group: to visit in a crush redraw, zero between changes. The faces' tables list the
  // groups strip by strip; visited in group order instead, a redraw reads the body's arrays in runs.
  std::vector<uint64_t> visitBits;

  // Throws std::invalid_argument naming the problem (see DeformableBody's constructor).
  explicit BodyCore(SurfaceMesh&& mesh);
  // A copy shares the rest shape: its references are bound to the same shape, which the copied
  // pointer keeps alive.
  BodyCore(const BodyCore& other) = default;
  BodyCore& operator=(const BodyCore&) = delete;

  std::span<const glm::vec3> vertexPositions() const { return {positions.data(), vertexCount}; }
  std::span<const uint32_t> displacedGroups() const { return {displacedList.data(), displacedCount}; }
  // A new epoch and empty lists of triangles and groups: the start of every change.
  void beginChange();
  // Stores the tally and recomputes the normals around the triangles in faces.
  ImpactOutcome finish(DentTally tally);
  void repair();

  float maxDisplacement() const;
  glm::vec3 dentCentroid() const;
  uint32_t movedVertexCount() const;
  float maxEdgeStretch() const;
  float maxAreaStretch() const;

 private:
  void refreshFacesAndNormals();
};

// Records a moved group, on both paths that move groups one at a time (an indexed dent, a crush
// redraw): its members' positions, the displaced list, the tally, and the lists of groups and
// triangles whose normals are recomputed. The arrays are held here, a local of the loop: the stores
// of a move could alias the body's members, which would then be re-read for every group.
struct GroupMover {
  std::span<glm::vec3> positions;
  std::span<const glm::vec3> rest;
  std::span<const uint32_t> memberStart, member, aroundStart, around;
  std::span<uint32_t> groupStamp, triangleStamp;
  std::span<uint8_t> displaced;
  uint32_t now;
  uint32_t* nextDisplaced;
  uint32_t* nextGroup;
  uint32_t* nextFace;

  explicit GroupMover(BodyCore& body)
      : positions(body.positions),
        rest(body.restPositions),
        memberStart(body.topology.members.start),
        member(body.topology.members.items),
        aroundStart(body.topology.triangles.start),
        around(body.topology.triangles.items),
        groupStamp(body.groupStamp),
        triangleStamp(body.triangleStamp),
        displaced(body.displacedFlag),
        now(body.epoch),
        nextDisplaced(body.displacedList.data() + body.displacedCount),
        nextGroup(body.normalGroups.data()),
        nextFace(body.faces.data()) {}

  // Group `group`, whose representative is r, now at `moved`.
  void move(uint32_t group, uint32_t r, __m128 moved, DentTally& tally) {
    const uint32_t first = memberStart[group], end = memberStart[group + 1];
    // Most groups are one vertex (the representative): no walk over members for those.
    if (end - first == 1) {
      store3(positions[r], moved);
    } else {
      for (uint32_t i = first; i < end; ++i) store3(positions[member[i]], moved);
    }
    // Branch-free append (store always, advance the cursor only when new; the list has a spare
    // slot for that store).
    *nextDisplaced = group;
    nextDisplaced += !displaced[group];
    displaced[group] = 1;
    tally.add(moved, rest[r], end - first);
    groupStamp[group] = now;
    *nextGroup++ = group;
    // The bounds in locals: the stores in the loop could alias aroundStart, so it would be
    // re-read on every triangle. Neighbouring groups come one after another along the grid rows
    // and the strips, so the test whether a triangle is new predicts well.
    const uint32_t* it = around.data() + aroundStart[group];
    const uint32_t* const last = around.data() + aroundStart[group + 1];
    // Most groups of a closed surface are on six triangles: those in a row, with no remainder
    // dispatch of the unrolled loop.
    if (last - it == 6) {
      for (int i = 0; i < 6; ++i) addFace(it[i]);
      return;
    }
#pragma GCC unroll 4
    for (; it != last; ++it) addFace(*it);
  }

  // Triangle t to the list of those whose normals are recomputed, unless it is there already.
  void addFace(uint32_t t) {  // t by value: the stamp store could alias the adjacency
    if (triangleStamp[t] == now) return;
    triangleStamp[t] = now;
    *nextFace++ = t;
  }

  // The lists' lengths, into the body.
  void store(BodyCore& body) const {
    body.faceCount = uint32_t(nextFace - body.faces.data());
    body.normalGroupCount = uint32_t(nextGroup - body.normalGroups.data());
    body.displacedCount = uint32_t(nextDisplaced - body.displacedList.data());
  }
};

}  // namespace crumple::warp::detail
