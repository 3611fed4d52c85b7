#include "paper.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace crumple::warp::detail {

namespace {

// Grid cells of a quarter of the tolerance: a neighbourhood query then spans 8-9 cells per axis
// (rows of cells are one span each, so more cells cost little), and on a surface it visits few
// vertices outside the box.
constexpr float kCellsPerTolerance = 4.0f;

// The paper's rule for one vertex, fixed before the first vertex is visited, so both candidate
// enumerations run the very same arithmetic (x = current position, c = contact, u = direction):
// a neighbour when |c_i - x_i| < T_i on every axis (anyAxis: on at least one), moved by
// (T_i - |c_i - x_i| * k) * u_i.
template <bool anyAxis>
struct PaperKernel {
  __m128 centre, direction, tolerance, k;

  PaperKernel(glm::vec3 c, glm::vec3 u, glm::vec3 t, float hardness)
      : centre(vector3(c)), direction(vector3(u)), tolerance(vector3(t)), k(splat(hardness)) {}

  // False when p is outside the neighbourhood; else true with the new position in out.
  bool displace(__m128 p, __m128& out) const {
    const __m128 distance = abs(_mm_sub_ps(p, centre));
    const int within = lanes3(_mm_cmplt_ps(distance, tolerance));
    if (anyAxis ? within == 0 : within != 7) return false;
    out = _mm_add_ps(p, _mm_mul_ps(_mm_sub_ps(tolerance, _mm_mul_ps(distance, k)), direction));
    return true;
  }
};

}  // namespace

PaperDent::PaperDent(const BodyCore& body, const WarpSettings& s)
    : tolerance(s.tolerance), k(s.k), minImpulse(s.minImpulse), anyAxis(s.paperSelection == PaperSelection::AnyAxis) {
  const Topology& topology = body.topology;
  std::vector<glm::vec3> representativeRest(topology.groupCount());
  for (uint32_t g = 0; g < topology.groupCount(); ++g)
    representativeRest[g] = body.restPositions[topology.representative[g]];
  // The grid stores representative vertex ids rather than group ids: the test of a candidate then
  // reads its position without going through the group.
  grid = UniformGrid(representativeRest, s.tolerance / kCellsPerTolerance,
                     std::max<size_t>(4096, 4 * size_t(topology.groupCount())), topology.representative);
}

// Checks the impact; false with the outcome in early when the impact leaves the body alone.
bool PaperDent::begin(BodyCore& body, const Impact& impact, Dent& dent, ImpactOutcome& early) const {
  // Length in double: a finite but huge direction must not overflow to Inf and pass as "long".
  const glm::dvec3 direction(impact.direction);
  const double length = std::sqrt(glm::dot(direction, direction));
  if (!isFinite(impact.point) || !isFinite(impact.direction) || !std::isfinite(impact.impulse) ||
      impact.impulse < 0.0f || !(length > 1e-12)) {
    ++body.rejected;
    early = {ImpactStatus::Rejected, 0};
    return false;
  }
  if (impact.impulse < minImpulse) {
    early = {ImpactStatus::BelowMinimum, 0};
    return false;
  }
  dent = {impact.point, glm::vec3(direction / length)};
  body.beginChange();
  return true;
}

// Representatives whose rest position lies in the box grown by how far any vertex has moved: a
// superset of the groups whose current position is inside. Fills runs with [first, end) ranges of
// the returned array. AnyAxis selects slabs through the whole body: every group is a candidate.
std::span<const uint32_t> PaperDent::collectNearby(const BodyCore& body, const Dent& dent) {
  runs.clear();
  if (anyAxis) {
    runs.push_back({0, body.topology.groupCount()});
    return body.topology.representative;
  }
  // The slack covers rounding of the box corners and of displacementBound (a few ulps each).
  const glm::vec3 c = dent.centre;
  const float magnitude = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z), 1.0f});
  const glm::vec3 half = tolerance * 1.0001f + (body.displacementBound * 1.0001f + 1e-5f * magnitude);
  grid.collectRuns(
      c - half, c + half, [&](float, float, float, float) { return glm::vec2(c.x - half.x, c.x + half.x); }, runs);
  return grid.items();
}

// Each weld group is displaced once, through its representative, and copied to its members; the
// triangles to recompute are found through the adjacency of the moved groups, and every moved
// group goes to normalGroups at once (it is a corner of those triangles, or on none).
template <bool anyAxis>
ImpactOutcome PaperDent::dentIndexed(BodyCore& body, const Dent& dent) {
  const PaperKernel<anyAxis> kernel(dent.centre, dent.direction, tolerance, k);
  DentTally tally(body.bounds, body.displacementBound);
  GroupMover mover(body);
  const std::span<const glm::vec3> p = body.positions;
  const std::span<const uint32_t> groupOf = body.topology.groupOfVertex;
  const std::span<const uint32_t> representatives = collectNearby(body, dent);
  for (const glm::uvec2 run : runs) {
    for (uint32_t candidate = run.x; candidate < run.y; ++candidate) {
      const uint32_t r = representatives[candidate];  // the representative of a group
      const __m128 old = load3(p[r]);
      __m128 moved;
      if (!kernel.displace(old, moved)) continue;
      tally.anyInside = true;
      if (equal3(moved, old)) continue;
      mover.move(groupOf[r], r, moved, tally);
    }
  }
  mover.store(body);
  return body.finish(tally);
}

// What an implementation without the index does: every vertex through the kernel, then every
// triangle checked for a moved corner. Welded duplicates share position and rest position, so each
// gets the result its representative gets on the indexed path.
template <bool anyAxis>
ImpactOutcome PaperDent::dentEveryVertex(BodyCore& body, const Dent& dent) {
  const PaperKernel<anyAxis> kernel(dent.centre, dent.direction, tolerance, k);
  DentTally tally(body.bounds, body.displacementBound);
  // Locals, not members: the calls in the loops may write memory, so without them the compiler
  // reloads every array's address on every vertex and triangle.
  const std::span<glm::vec3> p = body.positions;
  const std::span<const glm::vec3> rest = body.restPositions;
  const std::span<const uint32_t> groupOf = body.topology.groupOfVertex;
  const std::span<uint32_t> moved = body.movedStamp;
  const std::span<uint8_t> displaced = body.displacedFlag;
  const uint32_t now = body.epoch;
  uint32_t* nextDisplaced = body.displacedList.data() + body.displacedCount;
  DirtyVertexSet::Marker marks = body.dirty.marker();
  for (uint32_t v = 0; v < body.vertexCount; ++v) {
    const __m128 old = load3(p[v]);
    __m128 out;
    if (!kernel.displace(old, out)) continue;
    tally.anyInside = true;
    if (equal3(out, old)) continue;
    store3(p[v], out);
    marks.mark(v);
    const uint32_t group = groupOf[v];
    *nextDisplaced = group;
    nextDisplaced += !displaced[group];
    displaced[group] = 1;
    moved[group] = now;
    tally.add(out, rest[v], 1);
  }
  body.dirty.commit(marks);
  body.displacedCount = uint32_t(nextDisplaced - body.displacedList.data());
  const std::span<const glm::uvec3> cornerGroups = body.topology.cornerGroups;
  uint32_t* nextFace = body.faces.data();
  for (uint32_t t = 0; t < uint32_t(cornerGroups.size()); ++t) {
    const glm::uvec3 corners = cornerGroups[t];
    if (moved[corners[0]] == now || moved[corners[1]] == now || moved[corners[2]] == now) *nextFace++ = t;
  }
  body.faceCount = uint32_t(nextFace - body.faces.data());
  return body.finish(tally);
}

ImpactOutcome PaperDent::apply(BodyCore& body, const Impact& impact) {
  Dent dent;
  ImpactOutcome early;
  if (!begin(body, impact, dent, early)) return early;
  return anyAxis ? dentIndexed<true>(body, dent) : dentIndexed<false>(body, dent);
}

ImpactOutcome PaperDent::applyEveryVertex(BodyCore& body, const Impact& impact) {
  Dent dent;
  ImpactOutcome early;
  if (!begin(body, impact, dent, early)) return early;
  return anyAxis ? dentEveryVertex<true>(body, dent) : dentEveryVertex<false>(body, dent);
}

}  // namespace crumple::warp::detail
