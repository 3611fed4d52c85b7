#pragma once
// The state of a DeformableBody, shared by the files that implement it (warp.cpp: construction,
// impacts, repair; crush.cpp: drawing physics' crush). Internal to the warp module.
#include "crumple/warp/warp.hpp"

#include "dirty.hpp"
#include "grid.hpp"
#include "simd.hpp"
#include "topology.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <memory>
#include <span>
#include <vector>

namespace crumple::warp {

// The four neighbourhood rules. Each impact picks one, and every loop over candidates is compiled
// once per rule (a template parameter), so the per-candidate code tests no setting.
enum class Rule { Ellipsoid, Box, PaperAllAxes, PaperAnyAxis };

// What begin() fixes about one impact, whatever the rule.
struct Dent {
  glm::vec3 centre{0.0f};
  glm::vec3 direction{0.0f};  // unit
  float depth = 0.0f;         // smooth mode: push at the centre, m
  bool clamp = true;          // smooth mode: some vertex may end farther than maxDepth from rest
};

// What one impact did, grown in a local and stored once at the end: as members, bounds and the
// displacement bound are re-read and re-written around every position store (~5% of a dent). Passed
// by value, never by reference, so that its address does not escape and it can live in registers.
// Lane 3 of the vectors collects the junk lane of the positions and is never stored.
struct DentTally {
  __m128 min, max, displacementBound;
  uint32_t verticesMoved = 0;
  bool anyInside = false;

  DentTally(const Bounds& bounds, const glm::vec3& bound)
      : min(detail::vector3(bounds.min)), max(detail::vector3(bounds.max)), displacementBound(detail::vector3(bound)) {}

  // (moved < min ? moved : min) is glm::min(min, moved), operand order included.
  void add(__m128 moved, const glm::vec3& rest, uint32_t vertices) {
    min = _mm_min_ps(moved, min);
    max = _mm_max_ps(moved, max);
    displacementBound = _mm_max_ps(detail::abs(_mm_sub_ps(moved, detail::load3(rest))), displacementBound);
    verticesMoved += vertices;
  }
};

// Strips per face, over the rest bounds: four per crush sample where physics' span is the body's
// width (it is, for a fitted car), so that a strip's reach is that of the few samples it reads,
// and a contact's change of 4-9 samples leaves most strips alone.
inline constexpr int kCrushStrips = 4 * kCrushSamples;
// Slices of a strip by depth behind the face, so that a redraw stops at the reach: 5 cm (a few
// rows of a dense mesh, still in memory order within), at most 1024 of them.
inline constexpr float kCrushSliceDepth = 0.05f;  // m
inline constexpr int kCrushMaxSlices = 1024;

// For drawing crush, per face, from the rest pose alone: built with a body and shared by its
// copies (a 260k-vertex body's tables are ~35 MB: 28 bytes per group and face). The groups are
// listed in strips across the face's lateral axis, each strip in slices of depth, each slice in
// group order, so that a redraw reads only the strips whose crush changed, to the reach of the
// samples each strip reads, in memory order.
struct FaceTable {
  float extent = 0.0f;           // m, outermost rest coordinate along the face's outward axis
  std::vector<glm::vec3> fold;   // per group: its fold at full squeeze (FoldField::at)
  float sliceDepth = kCrushSliceDepth;      // m
  std::vector<uint32_t> stripStart;         // strip s is entries [stripStart[s], stripStart[s + 1])
  std::vector<float> stripLow, stripHigh;   // m, lateral range of each strip's entries
  std::vector<uint32_t> group;              // per entry
  std::vector<float> behind;                // m, per entry: depth of the group's rest position behind the face
  std::vector<float> lateral, across;       // m, per entry: its rest coordinates on the face's axes
};
using CrushTables = std::array<FaceTable, kCrushFaces>;

struct DeformableBody::Impl {
  WarpSettings settings;
  Rule rule;
  uint32_t vertexCount;

  // Hot: what every impact reads and writes, and what the renderer uploads. positions and
  // restPositions hold one spare vec3 past the last vertex, for load3.
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<detail::Float4> faceNormals;  // per triangle, always those of the current positions

  // Rest pose, for the clamp and for repair().
  std::vector<glm::vec3> restPositions;
  std::vector<glm::vec3> restNormals;
  std::vector<detail::Float4> restFaceNormals;
  Bounds restBounds;

  std::vector<uint32_t> indices;
  detail::Topology topology;
  detail::UniformGrid grid;  // items: representative vertices, at their rest positions

  // State since the last repair().
  Bounds bounds;
  glm::vec3 displacementBound{0.0f};     // per axis, >= |position - rest| of every vertex
  std::vector<uint8_t> displacedFlag;    // per group
  std::vector<uint32_t> displacedList;   // [0, displacedCount): groups moved at least once, and a
  uint32_t displacedCount = 0;           // spare slot for branch-free appends
  detail::DirtyVertexSet dirty;
  uint32_t rejected = 0;

  // Scratch of one impact; stamps (== epoch) dedupe without clearing arrays the size of the mesh.
  // The lists are sized once for the largest dent (every triangle, every group), so a dent
  // allocates nothing and appends through a cursor with no capacity check.
  uint32_t epoch = 0;
  std::vector<uint32_t> triangleStamp;  // in faces
  std::vector<uint32_t> groupStamp;     // in normalGroups
  std::vector<uint32_t> movedStamp;     // group moved (dents, reference path) or visited (crush redraws)
  std::vector<uint32_t> faces;          // [0, faceCount): triangles with a moved corner
  uint32_t faceCount = 0;
  std::vector<uint32_t> normalGroups;   // [0, normalGroupCount): groups whose normal is recomputed
  uint32_t normalGroupCount = 0;
  std::vector<glm::uvec2> runs;         // grid runs of candidates

  // Crush drawing.
  std::shared_ptr<const CrushTables> crushTables;
  CrushState shownCrush{};  // what positions show now

  Impl(SurfaceMesh&& mesh, const WarpSettings& s);

  std::span<const glm::vec3> vertexPositions() const { return {positions.data(), vertexCount}; }
  void nextEpoch();
  bool begin(const Impact& impact, Dent& dent, ImpactOutcome& early);
  ImpactOutcome finish(DentTally tally);
  std::span<const uint32_t> displacedGroups() const { return {displacedList.data(), displacedCount}; }
  void refreshFacesAndNormals();

  std::span<const uint32_t> collectNearby(const Dent& dent);
  template <Rule rule, bool clamp>
  ImpactOutcome dentIndexed(const Dent& dent);
  template <Rule rule, bool clamp>
  ImpactOutcome dentEveryVertex(const Dent& dent);

  struct GroupMover;  // below

  void prepareCrush();
  template <bool everyGroup>
  ImpactOutcome drawCrush(const CrushState& state);
};


// Records a moved group, on both paths that move groups one at a time (an indexed dent, a crush
// redraw): its members' positions, the displaced list, the tally, and the lists of groups and
// triangles whose normals are recomputed. The arrays are held here, a local of the loop: the stores
// of a move could alias the body's members, which would then be re-read for every group.
struct DeformableBody::Impl::GroupMover {
  std::span<glm::vec3> positions;
  std::span<const glm::vec3> rest;
  std::span<const uint32_t> memberStart, member, aroundStart, around;
  std::span<uint32_t> groupStamp, triangleStamp;
  std::span<uint8_t> displaced;
  uint32_t now;
  uint32_t* nextDisplaced;
  uint32_t* nextGroup;
  uint32_t* nextFace;

  explicit GroupMover(Impl& body)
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
      detail::store3(positions[r], moved);
    } else {
      for (uint32_t i = first; i < end; ++i) detail::store3(positions[member[i]], moved);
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
    // re-read on every triangle. A third of the triangles are new in a dent, yet neighbouring
    // groups come one after another along the grid rows, so the test predicts well: it measured
    // 0.8 us a dent faster than a branch-free append.
    const uint32_t* const last = around.data() + aroundStart[group + 1];
#pragma GCC unroll 4
    for (const uint32_t* it = around.data() + aroundStart[group]; it != last; ++it) {
      const uint32_t t = *it;  // once: the stamp store could alias *it
      if (triangleStamp[t] == now) continue;
      triangleStamp[t] = now;
      *nextFace++ = t;
    }
  }

  // The lists' lengths, into the body.
  void store(Impl& body) const {
    body.faceCount = uint32_t(nextFace - body.faces.data());
    body.normalGroupCount = uint32_t(nextGroup - body.normalGroups.data());
    body.displacedCount = uint32_t(nextDisplaced - body.displacedList.data());
  }
};

}  // namespace crumple::warp
