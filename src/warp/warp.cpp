#include "crumple/warp/warp.hpp"

#include "body.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace crumple::warp {

namespace {

// Grid cells of a quarter of the tolerance: a neighbourhood query then spans 8-9 cells per axis
// (rows of cells are one span each, so more cells cost little), and on a surface it visits ~1.3x
// the vertices of the box (cells of T/2: ~1.6x, cells of T: ~2.3x).
constexpr float kCellsPerTolerance = 4.0f;

bool isFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Rule ruleOf(const WarpSettings& s) {
  if (s.mode == Mode::Paper)
    return s.paperSelection == PaperSelection::AnyAxis ? Rule::PaperAnyAxis : Rule::PaperAllAxes;
  return s.shape == Neighbourhood::Box ? Rule::Box : Rule::Ellipsoid;
}

template <Rule rule>
using RuleConstant = std::integral_constant<Rule, rule>;

// Calls f with the rule and the dent's clamp as compile-time constants (paper mode never clamps).
template <class F>
decltype(auto) withRule(Rule rule, bool clamp, F&& f) {
  const auto smooth = [&](auto rule) {
    return clamp ? f(rule, std::true_type{}) : f(rule, std::false_type{});
  };
  switch (rule) {
    case Rule::Ellipsoid: return smooth(RuleConstant<Rule::Ellipsoid>{});
    case Rule::Box: return smooth(RuleConstant<Rule::Box>{});
    case Rule::PaperAllAxes: return f(RuleConstant<Rule::PaperAllAxes>{}, std::false_type{});
    case Rule::PaperAnyAxis: break;
  }
  return f(RuleConstant<Rule::PaperAnyAxis>{}, std::false_type{});
}

// Everything one impact needs per vertex, fixed before the first vertex is visited, so both
// candidate enumerations run the very same arithmetic. Without clamp the test against maxDepth is
// compiled out: begin() proved that it would never fire.
template <Rule rule, bool clamp>
struct Kernel {
  static constexpr bool kPaper = rule == Rule::PaperAllAxes || rule == Rule::PaperAnyAxis;
  __m128 centre, direction, tolerance;
  __m128 scale;  // paper: k; smooth: 1 / tolerance
  float depth, maxDepth, maxDepth2;

  Kernel(const WarpSettings& s, const Dent& dent)
      : centre(detail::vector3(dent.centre)),
        direction(detail::vector3(dent.direction)),
        tolerance(detail::vector3(s.tolerance)),
        scale(kPaper ? detail::splat(s.k) : detail::vector3(1.0f / s.tolerance)),
        depth(dent.depth),
        maxDepth(s.maxDepth),
        maxDepth2(s.maxDepth * s.maxDepth) {}

  // False when p is outside the neighbourhood; else true with the new position in out (which may
  // equal p, e.g. when the vertex already sits at maxDepth). rest is read only when p is inside.
  bool displace(__m128 p, const glm::vec3& rest, __m128& out) const {
    using namespace detail;
    const __m128 offset = _mm_sub_ps(p, centre);
    if constexpr (kPaper) {
      const __m128 distance = abs(offset);
      const int within = lanes3(_mm_cmplt_ps(distance, tolerance));
      if (rule == Rule::PaperAnyAxis ? within == 0 : within != 7) return false;
      out = _mm_add_ps(p, _mm_mul_ps(_mm_sub_ps(tolerance, _mm_mul_ps(distance, scale)), direction));
      return true;
    } else {
      // q: offset in units of the tolerance, so the neighbourhood is the unit ball / cube.
      const __m128 q = _mm_mul_ps(offset, scale);
      const __m128 q2 = _mm_mul_ps(q, q);
      float falloff;  // 1 at the centre, 0 on the boundary, with zero slope there: no visible rim
      if constexpr (rule == Rule::Ellipsoid) {
        const float r2 = sum3(q2);
        if (r2 > 1.0f) return false;
        falloff = (1.0f - r2) * (1.0f - r2);
      } else {
        if (lanes3(_mm_cmpgt_ps(q2, splat(1.0f))) != 0) return false;
        const __m128 s = _mm_sub_ps(splat(1.0f), q2);
        falloff = product3(_mm_mul_ps(s, s));
      }
      __m128 moved = _mm_add_ps(p, _mm_mul_ps(direction, splat(depth * falloff)));
      if constexpr (clamp) {
        const __m128 r = load3(rest);
        const __m128 fromRest = _mm_sub_ps(moved, r);
        const float fromRest2 = length2(fromRest);
        if (fromRest2 > maxDepth2) moved = _mm_add_ps(r, _mm_mul_ps(fromRest, splat(maxDepth / std::sqrt(fromRest2))));
      }
      out = moved;
      return true;
    }
  }
};

// Unnormalised normal of a weld group: summed over every triangle around every member, so welded
// duplicates get one normal and the shading has no seam; summed in the fixed order of the
// adjacency, so the result does not depend on the order in which an impact visited vertices or
// triangles (both paths of an impact, and the constructor, get the same bits).
// Takes the adjacency as spans, not as Rows: loops calling it then keep the arrays in registers.
bool equalsRest(std::span<const glm::vec3> positions, std::span<const glm::vec3> rest, uint32_t v) {
  return detail::equal3(detail::load3(positions[v]), detail::load3(rest[v]));
}

// Every corner of every triangle around `group` at its rest position.
bool trianglesAtRest(std::span<const glm::vec3> positions, std::span<const glm::vec3> rest, std::span<const uint32_t> corners,
                     std::span<const uint32_t> aroundStart, std::span<const uint32_t> around, uint32_t group) {
  for (uint32_t i = aroundStart[group]; i < aroundStart[group + 1]; ++i)
    for (size_t c = 0; c < 3; ++c)
      if (!equalsRest(positions, rest, corners[3 * size_t(around[i]) + c])) return false;
  return true;
}

__m128 sumAround(std::span<const uint32_t> aroundStart, std::span<const uint32_t> around,
                 std::span<const detail::Float4> faceNormals, uint32_t group) {
  __m128 sum = _mm_setzero_ps();
  const uint32_t* t = around.data() + aroundStart[group];
  const uint32_t* const last = around.data() + aroundStart[group + 1];
  // One accumulator, so the order of the sum stays the adjacency's. Most groups of a closed surface
  // have six triangles: those take six adds in a row, which spares the unrolled loop's remainder
  // dispatch (100k frontal dent: 197k -> 182k instructions of normals). The rest unroll by four:
  // the loop's own count, compare and jump were a third of its instructions.
  if (last - t == 6) {
    for (int i = 0; i < 6; ++i) sum = _mm_add_ps(sum, detail::load(faceNormals[t[i]]));
    return sum;
  }
#pragma GCC unroll 4
  for (; t != last; ++t) sum = _mm_add_ps(sum, detail::load(faceNormals[*t]));
  return sum;
}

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
// their triangles then are too, so the normals it recomputes are read and written in runs. In
// the order a mesh comes in, a 100k-vertex crush stalled on scattered triangles for a third of
// its time. A counting sort: O(vertices + triangles), stable.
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

}  // namespace

DeformableBody::Impl::Impl(SurfaceMesh&& mesh, const WarpSettings& s) : settings(s) {
  if (std::string reason = validate(s); !reason.empty()) reject(reason);
  checkMesh(mesh);
  rule = ruleOf(s);
  vertexCount = uint32_t(mesh.positions.size());
  positions = std::move(mesh.positions);
  positions.emplace_back(0.0f);
  indices = byLowestCorner(mesh.indices, vertexCount);
  restPositions = positions;
  topology = detail::Topology(vertexPositions(), indices);

  const uint32_t triangleCount = uint32_t(indices.size() / 3);
  faceNormals.resize(triangleCount);
  for (uint32_t t = 0; t < triangleCount; ++t) detail::store(faceNormals[t], detail::faceNormal(positions, indices, t));
  restFaceNormals = faceNormals;

  normals = std::move(mesh.normals);
  if (normals.empty()) {
    normals.resize(vertexCount);
    for (uint32_t g = 0; g < topology.groupCount(); ++g) {
      const glm::vec3 sum = detail::toVec3(sumAround(topology.triangles.start, topology.triangles.items, faceNormals, g));
      const float length = glm::length(sum);
      // A vertex on no triangle of non-zero area has no direction of its own; +Y is as good as any.
      const glm::vec3 normal = length > 0.0f ? sum / length : glm::vec3(0.0f, 1.0f, 0.0f);
      for (uint32_t v : topology.members[g]) normals[v] = normal;
    }
  }
  restNormals = normals;

  restBounds = {positions[0], positions[0]};
  for (const glm::vec3& p : vertexPositions()) {
    restBounds.min = glm::min(restBounds.min, p);
    restBounds.max = glm::max(restBounds.max, p);
  }
  bounds = restBounds;

  std::vector<glm::vec3> representativeRest(topology.groupCount());
  for (uint32_t g = 0; g < topology.groupCount(); ++g)
    representativeRest[g] = restPositions[topology.representative[g]];
  // The grid stores representative vertex ids rather than group ids: the test of a candidate then
  // reads its position without going through the group.
  grid = detail::UniformGrid(representativeRest, s.tolerance / kCellsPerTolerance,
                             std::max<size_t>(4096, 4 * size_t(topology.groupCount())), topology.representative);

  displacedFlag.assign(topology.groupCount(), 0);
  displacedList.resize(size_t(topology.groupCount()) + 1);
  dirty = detail::DirtyVertexSet(vertexCount);
  triangleStamp.assign(triangleCount, 0);
  groupStamp.assign(topology.groupCount(), 0);
  movedStamp.assign(topology.groupCount(), 0);
  faces.resize(triangleCount);
  normalGroups.resize(topology.groupCount());
  prepareCrush();
}

void DeformableBody::Impl::nextEpoch() {
  if (++epoch == 0) {
    for (std::vector<uint32_t>* stamps : {&triangleStamp, &groupStamp, &movedStamp})
      std::fill(stamps->begin(), stamps->end(), 0);
    epoch = 1;
  }
}

// Checks the impact and fixes what the kernel needs; false with the outcome in early when the
// impact leaves the body alone.
bool DeformableBody::Impl::begin(const Impact& impact, Dent& dent, ImpactOutcome& early) {
  // Length in double: a finite but huge direction must not overflow to Inf and pass as "long".
  const glm::dvec3 direction(impact.direction);
  const double length = std::sqrt(glm::dot(direction, direction));
  if (!isFinite(impact.point) || !isFinite(impact.direction) || !std::isfinite(impact.impulse) ||
      impact.impulse < 0.0f || !(length > 1e-12)) {
    ++rejected;
    early = {ImpactStatus::Rejected, 0};
    return false;
  }
  if (impact.impulse < settings.minImpulse) {
    early = {ImpactStatus::BelowMinimum, 0};
    return false;
  }
  dent = {impact.point, glm::vec3(direction / length), depthForImpulse(settings, impact.impulse)};
  // A vertex ends at most |position - rest| + depth from rest, and |position - rest| is at most the
  // length of displacementBound. When that stays under maxDepth with room for the rounding of the
  // position (relative 1e-3, plus 1e-5 of the largest coordinate a neighbour can have), the clamp
  // cannot fire for any vertex of this impact. On a body at rest that is every impact shallower
  // than maxDepth; compiling the test out spares the rest position's load and ~14 instructions per
  // moved vertex (100k frontal dent: 19.4 -> 18.4 us).
  const float reach = std::max({std::abs(dent.centre.x), std::abs(dent.centre.y), std::abs(dent.centre.z)}) +
                      std::max({settings.tolerance.x, settings.tolerance.y, settings.tolerance.z}) + 1.0f;
  dent.clamp = (glm::length(displacementBound) + dent.depth) * 1.001f + 1e-5f * reach >= settings.maxDepth;
  nextEpoch();
  faceCount = 0;
  normalGroupCount = 0;
  return true;
}

// Stores the tally and recomputes the normals around the triangles in faces.
ImpactOutcome DeformableBody::Impl::finish(DentTally tally) {
  bounds = {detail::toVec3(tally.min), detail::toVec3(tally.max)};
  displacementBound = detail::toVec3(tally.displacementBound);
  if (!tally.anyInside) return {ImpactStatus::NoVertices, 0};
  refreshFacesAndNormals();
  return {ImpactStatus::Applied, tally.verticesMoved};
}

// New face normals of the triangles in faces, then new vertex normals of all their corners (so the
// ring just outside the dent tilts too) and of the groups already in normalGroups. Arrays are read
// through locals: the compiler cannot keep a member's address in a register across the stores of
// the loop. On the indexed path the moved groups are in normalGroups already, so only the ring's
// corners are new (~150 of ~6000 on the 100k frontal dent): a test that is almost never taken
// costs less than the two stores per corner of a branch-free append (21.6 vs 23.8 us a dent).
void DeformableBody::Impl::refreshFacesAndNormals() {
  const std::span<const glm::vec3> p = positions;
  const std::span<const uint32_t> corners = indices;
  const std::span<const glm::uvec3> cornerGroups = topology.cornerGroups;
  const std::span<detail::Float4> face = faceNormals;
  const std::span<uint32_t> stamp = groupStamp;
  const uint32_t now = epoch;
  uint32_t* nextGroup = normalGroups.data() + normalGroupCount;
  for (uint32_t t : std::span(faces.data(), faceCount)) {
    detail::store(face[t], detail::faceNormal(p, corners, t));
    // Through a pointer, not a uvec3 copy: GCC copies a uvec3 as one 64-bit and one 32-bit load
    // and splits the first with shifts.
    const uint32_t* g = &cornerGroups[t].x;
    const uint32_t corner[3] = {g[0], g[1], g[2]};  // once: the stores could alias cornerGroups
    for (const uint32_t c : corner) {
      // Likely: a group is new at one of its triangles and seen again at the other five or so.
      // Without the hint GCC laid that case out of line: two more jumps per corner, 7.4k
      // instructions of the 100k frontal dent.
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
  detail::DirtyVertexSet::Marker marks = dirty.marker();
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
    const __m128 normal = _mm_mul_ps(sum, detail::splat(1.0f / std::sqrt(length2)));
    const uint32_t first = memberStart[g], end = memberStart[g + 1];
    // Most groups are one vertex, their representative: no walk over members for those.
    if (end - first == 1) {
      const uint32_t v = representative[g];
      marks.mark(v);
      if (!keep) detail::store3(n[v], normal);
      continue;
    }
    for (uint32_t i = first; i < end; ++i) {
      marks.mark(member[i]);
      if (!keep) detail::store3(n[member[i]], normal);
    }
  }
  dirty.commit(marks);
}

// Representatives whose rest position lies in the neighbourhood grown by how far any vertex has
// moved: a superset of the groups whose current position is inside. Fills runs with [first, end)
// ranges of the returned array. The box for Box and paper mode; for the ellipsoid, each row of
// cells only across the ellipsoid's width at the row's nearest point to the centre (on the 100k
// benchmark body that skips 1/3 of the box's candidates).
std::span<const uint32_t> DeformableBody::Impl::collectNearby(const Dent& dent) {
  runs.clear();
  if (rule == Rule::PaperAnyAxis) {
    runs.push_back({0, topology.groupCount()});
    return topology.representative;
  }
  // The slack covers rounding of the box corners, of the ellipsoid's width and of
  // displacementBound (a few ulps each).
  const glm::vec3 c = dent.centre;
  const float magnitude = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z), 1.0f});
  const glm::vec3 reach = settings.tolerance * 1.0001f;
  const glm::vec3 pad = displacementBound * 1.0001f + 1e-5f * magnitude;
  const glm::vec3 half = reach + pad;
  if (rule != Rule::Ellipsoid) {
    grid.collectRuns(
        c - half, c + half, [&](float, float, float, float) { return glm::vec2(c.x - half.x, c.x + half.x); }, runs);
    return grid.items();
  }
  // A rest position within pad (per axis) of a point inside the ellipsoid: in a row whose y and z
  // lie in [yLo, yHi] x [zLo, zHi], that point is at least the row's distance to the centre minus
  // pad away in y and in z, which leaves it an x-room of reach.x * sqrt(1 - qy^2 - qz^2).
  const auto gap = [](float centre, float lo, float hi, float pad) {
    return std::max({lo - centre - pad, centre - hi - pad, 0.0f});
  };
  grid.collectRuns(
      c - half, c + half,
      [&](float yLo, float yHi, float zLo, float zHi) {
        const float qy = gap(c.y, yLo, yHi, pad.y) / reach.y, qz = gap(c.z, zLo, zHi, pad.z) / reach.z;
        const float room = 1.0f - qy * qy - qz * qz;
        if (room < 0.0f) return glm::vec2(1.0f, 0.0f);
        const float width = reach.x * std::sqrt(room) * 1.0001f + pad.x;
        return glm::vec2(c.x - width, c.x + width);
      },
      runs);
  return grid.items();
}

DeformableBody::DeformableBody(SurfaceMesh mesh, const WarpSettings& settings)
    : impl_(std::make_unique<Impl>(std::move(mesh), settings)) {}
DeformableBody::DeformableBody(const DeformableBody& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
DeformableBody::~DeformableBody() = default;
DeformableBody::DeformableBody(DeformableBody&&) noexcept = default;
DeformableBody& DeformableBody::operator=(DeformableBody&&) noexcept = default;

// Each weld group is displaced once, through its representative, and copied to its members; the
// triangles to recompute are found through the adjacency of the moved groups, and every moved
// group goes to normalGroups at once (it is a corner of those triangles, or on none).
template <Rule rule, bool clamp>
ImpactOutcome DeformableBody::Impl::dentIndexed(const Dent& dent) {
  const Kernel<rule, clamp> kernel(settings, dent);
  DentTally tally(bounds, displacementBound);
  GroupMover mover(*this);
  const std::span<const glm::vec3> p = positions, rest = restPositions;
  const std::span<const uint32_t> groupOf = topology.groupOfVertex;
  const std::span<const uint32_t> representatives = collectNearby(dent);
  for (const glm::uvec2 run : runs) {
    for (uint32_t candidate = run.x; candidate < run.y; ++candidate) {
      const uint32_t r = representatives[candidate];  // the representative of a group
      const __m128 old = detail::load3(p[r]);
      __m128 moved;
      if (!kernel.displace(old, rest[r], moved)) continue;
      tally.anyInside = true;
      if (detail::equal3(moved, old)) continue;
      mover.move(groupOf[r], r, moved, tally);
    }
  }
  mover.store(*this);
  return finish(tally);
}

ImpactOutcome DeformableBody::applyImpact(const Impact& impact) {
  Impl& m = *impl_;
  Dent dent;
  ImpactOutcome early;
  if (!m.begin(impact, dent, early)) return early;
  return withRule(m.rule, dent.clamp,
                  [&](auto rule, auto clamp) { return m.dentIndexed<decltype(rule)::value, decltype(clamp)::value>(dent); });
}

// What an implementation without the index does: every vertex through the kernel, then every
// triangle checked for a moved corner. Welded duplicates share position and rest position, so each
// gets the result its representative gets on the indexed path.
template <Rule rule, bool clamp>
ImpactOutcome DeformableBody::Impl::dentEveryVertex(const Dent& dent) {
  const Kernel<rule, clamp> kernel(settings, dent);
  DentTally tally(bounds, displacementBound);
  // Locals, not members: the calls in the loops may write memory, so without them the compiler
  // reloads every array's address on every vertex and triangle.
  const std::span<glm::vec3> p = positions;
  const std::span<const glm::vec3> rest = restPositions;
  const std::span<const uint32_t> groupOf = topology.groupOfVertex;
  const std::span<uint32_t> moved = movedStamp;
  const std::span<uint8_t> displaced = displacedFlag;
  const uint32_t now = epoch;
  uint32_t* nextDisplaced = displacedList.data() + displacedCount;
  detail::DirtyVertexSet::Marker marks = dirty.marker();
  for (uint32_t v = 0; v < vertexCount; ++v) {
    const __m128 old = detail::load3(p[v]);
    __m128 out;
    if (!kernel.displace(old, rest[v], out)) continue;
    tally.anyInside = true;
    if (detail::equal3(out, old)) continue;
    detail::store3(p[v], out);
    marks.mark(v);
    const uint32_t group = groupOf[v];
    *nextDisplaced = group;
    nextDisplaced += !displaced[group];
    displaced[group] = 1;
    moved[group] = now;
    tally.add(out, rest[v], 1);
  }
  dirty.commit(marks);
  displacedCount = uint32_t(nextDisplaced - displacedList.data());
  const std::span<const glm::uvec3> cornerGroups = topology.cornerGroups;
  uint32_t* nextFace = faces.data();
  for (uint32_t t = 0; t < uint32_t(cornerGroups.size()); ++t) {
    const glm::uvec3 corners = cornerGroups[t];
    if (moved[corners[0]] == now || moved[corners[1]] == now || moved[corners[2]] == now) *nextFace++ = t;
  }
  faceCount = uint32_t(nextFace - faces.data());
  return finish(tally);
}

ImpactOutcome DeformableBody::applyImpactBruteForce(const Impact& impact) {
  Impl& m = *impl_;
  Dent dent;
  ImpactOutcome early;
  if (!m.begin(impact, dent, early)) return early;
  return withRule(m.rule, dent.clamp, [&](auto rule, auto clamp) {
    return m.dentEveryVertex<decltype(rule)::value, decltype(clamp)::value>(dent);
  });
}

// Restores only what dents changed, so repairing a lightly dented body costs O(dented vertices):
// positions change only in displaced groups, face normals only around them, vertex normals only
// at the corners of those triangles.
void DeformableBody::repair() {
  Impl& m = *impl_;
  m.nextEpoch();
  for (uint32_t g : m.displacedGroups()) {
    for (uint32_t v : m.topology.members[g]) m.positions[v] = m.restPositions[v];
    for (uint32_t t : m.topology.triangles[g]) {
      m.faceNormals[t] = m.restFaceNormals[t];
      const glm::uvec3 corners = m.topology.cornerGroups[t];
      for (int corner = 0; corner < 3; ++corner) {
        const uint32_t around = corners[corner];
        if (m.groupStamp[around] == m.epoch) continue;
        m.groupStamp[around] = m.epoch;
        for (uint32_t v : m.topology.members[around]) m.normals[v] = m.restNormals[v];
      }
    }
    m.displacedFlag[g] = 0;
  }
  m.displacedCount = 0;
  m.bounds = m.restBounds;
  m.displacementBound = glm::vec3(0.0f);
  m.shownCrush = {};
  m.dirty.markAll();
}

std::vector<VertexRange> DeformableBody::takeDirtyRanges() { return impl_->dirty.take(kDirtyRangeMaxGap); }

const WarpSettings& DeformableBody::settings() const { return impl_->settings; }
std::span<const glm::vec3> DeformableBody::positions() const { return impl_->vertexPositions(); }
std::span<const glm::vec3> DeformableBody::normals() const { return impl_->normals; }
std::span<const glm::vec3> DeformableBody::restPositions() const { return {impl_->restPositions.data(), impl_->vertexCount}; }
std::span<const uint32_t> DeformableBody::indices() const { return impl_->indices; }
size_t DeformableBody::vertexCount() const { return impl_->vertexCount; }
Bounds DeformableBody::bounds() const { return impl_->bounds; }
uint32_t DeformableBody::rejectedImpacts() const { return impl_->rejected; }

// The reports below walk only the groups moved since repair(), never the whole mesh.
float DeformableBody::maxDisplacement() const {
  float largest = 0.0f;
  for (uint32_t g : impl_->displacedGroups()) {
    const uint32_t r = impl_->topology.representative[g];
    largest = std::max(largest, glm::length(impl_->positions[r] - impl_->restPositions[r]));
  }
  return largest;
}

glm::vec3 DeformableBody::dentCentroid() const {
  glm::dvec3 sum(0.0);
  double count = 0.0;
  for (uint32_t g : impl_->displacedGroups()) {
    const uint32_t r = impl_->topology.representative[g];
    if (impl_->positions[r] == impl_->restPositions[r]) continue;
    const double members = double(impl_->topology.members[g].size());
    sum += glm::dvec3(impl_->restPositions[r]) * members;
    count += members;
  }
  return count > 0.0 ? glm::vec3(sum / count) : glm::vec3(0.0f);
}

uint32_t DeformableBody::movedVertexCount() const {
  uint32_t count = 0;
  for (uint32_t g : impl_->displacedGroups()) {
    const uint32_t r = impl_->topology.representative[g];
    if (impl_->positions[r] != impl_->restPositions[r]) count += uint32_t(impl_->topology.members[g].size());
  }
  return count;
}

}  // namespace crumple::warp
