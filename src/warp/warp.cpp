#include "crumple/warp/warp.hpp"

#include "dirty.hpp"
#include "grid.hpp"
#include "topology.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::warp {

namespace {

// Grid cells of a quarter of the tolerance: a neighbourhood query then spans 8-9 cells per axis
// (rows of cells are one span each, so more cells cost little), and on a surface it visits ~1.3x
// the vertices of the box (cells of T/2: ~1.6x, cells of T: ~2.3x).
constexpr float kCellsPerTolerance = 4.0f;

bool isFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Everything one impact needs per vertex, fixed before the first vertex is visited, so both
// candidate enumerations run the very same arithmetic.
struct Kernel {
  WarpSettings settings;
  glm::vec3 centre{0.0f};
  glm::vec3 direction{0.0f};  // unit
  glm::vec3 inverseTolerance{1.0f};
  float depth = 0.0f;  // smooth mode: push at the centre, m

  // False when p is outside the neighbourhood; else true with the new position in out (which may
  // equal p, e.g. when the vertex already sits at maxDepth).
  bool displace(const glm::vec3& p, const glm::vec3& rest, glm::vec3& out) const {
    const glm::vec3 offset = p - centre;
    if (settings.mode == Mode::Paper) {
      const glm::vec3 distance = glm::abs(offset);
      const glm::bvec3 within = glm::lessThan(distance, settings.tolerance);
      const bool neighbour =
          settings.paperSelection == PaperSelection::AnyAxis ? glm::any(within) : glm::all(within);
      if (!neighbour) return false;
      out = p + (settings.tolerance - distance * settings.k) * direction;
      return true;
    }
    // q: offset in units of the tolerance, so the neighbourhood is the unit ball / cube.
    const glm::vec3 q = offset * inverseTolerance;
    const glm::vec3 q2 = q * q;
    float falloff;  // 1 at the centre, 0 on the boundary, with zero slope there: no visible rim
    if (settings.shape == Neighbourhood::Ellipsoid) {
      const float r2 = q2.x + q2.y + q2.z;
      if (r2 > 1.0f) return false;
      falloff = (1.0f - r2) * (1.0f - r2);
    } else {
      if (q2.x > 1.0f || q2.y > 1.0f || q2.z > 1.0f) return false;
      const glm::vec3 s = (1.0f - q2) * (1.0f - q2);
      falloff = s.x * s.y * s.z;
    }
    glm::vec3 moved = p + direction * (depth * falloff);
    const glm::vec3 fromRest = moved - rest;
    const float length2 = glm::dot(fromRest, fromRest);
    if (length2 > settings.maxDepth * settings.maxDepth)
      moved = rest + fromRest * (settings.maxDepth / std::sqrt(length2));
    out = moved;
    return true;
  }
};

// Unnormalised normal of a weld group: summed over every triangle around every member, so welded
// duplicates get one normal and the shading has no seam; summed in the fixed order of the
// adjacency, so the result does not depend on the order in which an impact visited vertices or
// triangles (both paths of an impact, and the constructor, get the same bits).
glm::vec3 sumAround(const detail::Rows& around, std::span<const glm::vec3> faceNormals, uint32_t group) {
  glm::vec3 sum(0.0f);
  for (uint32_t i = around.start[group]; i < around.start[group + 1]; ++i) sum += faceNormals[around.items[i]];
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

}  // namespace

// What one impact did, grown in a local and stored once at the end: as members, bounds and the
// displacement bound are re-read and re-written around every position store (~5% of a dent). Passed
// by value, never by reference, so that its address does not escape and it can live in registers.
struct DentTally {
  Bounds bounds;
  glm::vec3 displacementBound{0.0f};
  uint32_t verticesMoved = 0;
  bool anyInside = false;

  void add(const glm::vec3& moved, const glm::vec3& rest, uint32_t vertices) {
    bounds.min = glm::min(bounds.min, moved);
    bounds.max = glm::max(bounds.max, moved);
    const glm::vec3 d = moved - rest;  // std::abs, not glm::abs: the latter compiles to branches
    displacementBound = glm::max(displacementBound, glm::vec3(std::abs(d.x), std::abs(d.y), std::abs(d.z)));
    verticesMoved += vertices;
  }
};

struct DeformableBody::Impl {
  WarpSettings settings;

  // Hot: what every impact reads and writes, and what the renderer uploads.
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec3> faceNormals;  // per triangle, always those of the current positions

  // Rest pose, for the clamp and for repair().
  std::vector<glm::vec3> restPositions;
  std::vector<glm::vec3> restNormals;
  std::vector<glm::vec3> restFaceNormals;
  Bounds restBounds;

  std::vector<uint32_t> indices;
  detail::Topology topology;
  detail::UniformGrid grid;  // items: representative vertices, at their rest positions

  // State since the last repair().
  Bounds bounds;
  glm::vec3 displacementBound{0.0f};     // per axis, >= |position - rest| of every vertex
  std::vector<uint8_t> displacedFlag;    // per group
  std::vector<uint32_t> displacedGroups;  // groups moved at least once
  detail::DirtyVertexSet dirty;
  uint32_t rejected = 0;

  // Scratch of one impact; stamps (== epoch) dedupe without clearing arrays the size of the mesh.
  // The lists are sized once for the largest dent (every triangle, every group), so a dent
  // allocates nothing and appends through a cursor with no capacity check.
  uint32_t epoch = 0;
  std::vector<uint32_t> triangleStamp;  // in faces
  std::vector<uint32_t> groupStamp;     // in normalGroups
  std::vector<uint32_t> movedStamp;     // group moved (reference path)
  std::vector<uint32_t> faces;          // [0, faceCount): triangles with a moved corner
  uint32_t faceCount = 0;
  std::vector<uint32_t> normalGroups;   // corners of faces, each once
  std::vector<glm::uvec2> runs;         // grid runs of candidates

  Impl(SurfaceMesh&& mesh, const WarpSettings& s);

  void nextEpoch();
  bool begin(const Impact& impact, Kernel& kernel, ImpactOutcome& early);
  ImpactOutcome finish(DentTally tally);
  void markDisplaced(uint32_t group);
  void refreshFacesAndNormals();

  std::span<const uint32_t> collectNearby(const Kernel& kernel);
};

DeformableBody::Impl::Impl(SurfaceMesh&& mesh, const WarpSettings& s) : settings(s) {
  if (std::string reason = validate(s); !reason.empty()) reject(reason);
  checkMesh(mesh);
  positions = std::move(mesh.positions);
  indices = std::move(mesh.indices);
  restPositions = positions;
  topology = detail::Topology(restPositions, indices);

  const uint32_t triangleCount = uint32_t(indices.size() / 3);
  faceNormals.resize(triangleCount);
  for (uint32_t t = 0; t < triangleCount; ++t) faceNormals[t] = detail::faceNormal(positions, indices, t);
  restFaceNormals = faceNormals;

  normals = std::move(mesh.normals);
  if (normals.empty()) {
    normals.resize(positions.size());
    for (uint32_t g = 0; g < topology.groupCount(); ++g) {
      const glm::vec3 sum = sumAround(topology.triangles, faceNormals, g);
      const float length = glm::length(sum);
      // A vertex on no triangle of non-zero area has no direction of its own; +Y is as good as any.
      const glm::vec3 normal = length > 0.0f ? sum / length : glm::vec3(0.0f, 1.0f, 0.0f);
      for (uint32_t v : topology.members[g]) normals[v] = normal;
    }
  }
  restNormals = normals;

  restBounds = {positions[0], positions[0]};
  for (const glm::vec3& p : positions) {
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
  dirty = detail::DirtyVertexSet(positions.size());
  triangleStamp.assign(triangleCount, 0);
  groupStamp.assign(topology.groupCount(), 0);
  movedStamp.assign(topology.groupCount(), 0);
  faces.resize(triangleCount);
  normalGroups.resize(topology.groupCount());
}

void DeformableBody::Impl::nextEpoch() {
  if (++epoch == 0) {
    for (std::vector<uint32_t>* stamps : {&triangleStamp, &groupStamp, &movedStamp})
      std::fill(stamps->begin(), stamps->end(), 0);
    epoch = 1;
  }
}

// Checks the impact and fixes the per-vertex arithmetic; false with the outcome in early when the
// impact leaves the body alone.
bool DeformableBody::Impl::begin(const Impact& impact, Kernel& kernel, ImpactOutcome& early) {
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
  kernel = {settings, impact.point, glm::vec3(direction / length), 1.0f / settings.tolerance,
            depthForImpulse(settings, impact.impulse)};
  nextEpoch();
  faceCount = 0;
  return true;
}

// Stores the tally and recomputes the normals around the triangles in faces.
ImpactOutcome DeformableBody::Impl::finish(DentTally tally) {
  bounds = tally.bounds;
  displacementBound = tally.displacementBound;
  if (!tally.anyInside) return {ImpactStatus::NoVertices, 0};
  refreshFacesAndNormals();
  return {ImpactStatus::Applied, tally.verticesMoved};
}

void DeformableBody::Impl::markDisplaced(uint32_t group) {
  if (displacedFlag[group]) return;
  displacedFlag[group] = 1;
  displacedGroups.push_back(group);
}

// New face normals of the triangles in faces, then new vertex normals of all their corners (so the
// ring just outside the dent tilts too). Arrays are read through locals: the compiler cannot keep a
// member's address in a register across the stores of the loop.
void DeformableBody::Impl::refreshFacesAndNormals() {
  const std::span<const glm::vec3> p = positions;
  const std::span<const uint32_t> corners = indices;
  const std::span<const glm::uvec3> cornerGroups = topology.cornerGroups;
  const std::span<glm::vec3> face = faceNormals;
  const std::span<uint32_t> stamp = groupStamp;
  const uint32_t now = epoch;
  uint32_t* nextGroup = normalGroups.data();
  for (uint32_t t : std::span(faces.data(), faceCount)) {
    face[t] = detail::faceNormal(p, corners, t);
    const glm::uvec3 g = cornerGroups[t];
    for (int c = 0; c < 3; ++c) {
      if (stamp[g[c]] == now) continue;
      stamp[g[c]] = now;
      *nextGroup++ = g[c];
    }
  }

  const detail::Rows& around = topology.triangles;
  const detail::Rows& members = topology.members;
  const std::span<glm::vec3> n = normals;
  for (uint32_t g : std::span(normalGroups.data(), nextGroup)) {
    const glm::vec3 sum = sumAround(around, face, g);
    const float length2 = glm::dot(sum, sum);
    const uint32_t first = members.start[g], end = members.start[g + 1];
    // Marked here, also for moved groups (all of them are corners of faces), rather than as they
    // move: once per vertex, not twice.
    for (uint32_t i = first; i < end; ++i) dirty.mark(members.items[i]);
    // A group whose triangles all collapsed keeps its last normal rather than becoming NaN.
    if (length2 <= 0.0f) continue;
    const glm::vec3 normal = sum * (1.0f / std::sqrt(length2));
    for (uint32_t i = first; i < end; ++i) n[members.items[i]] = normal;
  }
}

// Representatives whose rest position lies in the neighbourhood grown by how far any vertex has
// moved: a superset of the groups whose current position is inside. Fills runs with [first, end)
// ranges of the returned array. The box for Box and paper mode; for the ellipsoid, each row of
// cells only across the ellipsoid's width at the row's nearest point to the centre (on the 100k
// benchmark body that skips 1/3 of the box's candidates).
std::span<const uint32_t> DeformableBody::Impl::collectNearby(const Kernel& kernel) {
  runs.clear();
  if (settings.mode == Mode::Paper && settings.paperSelection == PaperSelection::AnyAxis) {
    runs.push_back({0, topology.groupCount()});
    return topology.representative;
  }
  // The slack covers rounding of the box corners, of the ellipsoid's width and of
  // displacementBound (a few ulps each).
  const glm::vec3 c = kernel.centre;
  const float magnitude = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z), 1.0f});
  const glm::vec3 reach = settings.tolerance * 1.0001f;
  const glm::vec3 pad = displacementBound * 1.0001f + 1e-5f * magnitude;
  const glm::vec3 half = reach + pad;
  if (settings.mode == Mode::Paper || settings.shape == Neighbourhood::Box) {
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
DeformableBody::~DeformableBody() = default;
DeformableBody::DeformableBody(DeformableBody&&) noexcept = default;
DeformableBody& DeformableBody::operator=(DeformableBody&&) noexcept = default;

// Each weld group is displaced once, through its representative, and copied to its members; the
// triangles to recompute are found through the adjacency of the moved groups.
ImpactOutcome DeformableBody::applyImpact(const Impact& impact) {
  Impl& m = *impl_;
  Kernel kernel;
  ImpactOutcome early;
  if (!m.begin(impact, kernel, early)) return early;
  DentTally tally{m.bounds, m.displacementBound};
  const std::span<glm::vec3> positions = m.positions;
  const std::span<const glm::vec3> rest = m.restPositions;
  const detail::Topology& topology = m.topology;
  const std::span<uint32_t> stamp = m.triangleStamp;
  const uint32_t epoch = m.epoch;
  uint32_t* nextFace = m.faces.data();
  const std::span<const uint32_t> representatives = m.collectNearby(kernel);
  for (const glm::uvec2 run : m.runs) {
    for (uint32_t candidate = run.x; candidate < run.y; ++candidate) {
      const uint32_t r = representatives[candidate];  // the representative of a group
      glm::vec3 moved;
      if (!kernel.displace(positions[r], rest[r], moved)) continue;
      tally.anyInside = true;
      if (moved == positions[r]) continue;
      const uint32_t group = topology.groupOfVertex[r];
      const uint32_t first = topology.members.start[group], end = topology.members.start[group + 1];
      for (uint32_t i = first; i < end; ++i) positions[topology.members.items[i]] = moved;
      m.markDisplaced(group);
      tally.add(moved, rest[r], end - first);
      const auto around = topology.triangles[group];
      // Dirty marks come with the normals of the faces' corners; a group on no triangle has none.
      if (around.empty())
        for (uint32_t i = first; i < end; ++i) m.dirty.mark(topology.members.items[i]);
      for (uint32_t t : around) {
        if (stamp[t] == epoch) continue;
        stamp[t] = epoch;
        *nextFace++ = t;
      }
    }
  }
  m.faceCount = uint32_t(nextFace - m.faces.data());
  return m.finish(tally);
}

// What an implementation without the index does: every vertex through the kernel, then every
// triangle checked for a moved corner. Welded duplicates share position and rest position, so each
// gets the result its representative gets on the indexed path.
ImpactOutcome DeformableBody::applyImpactBruteForce(const Impact& impact) {
  Impl& m = *impl_;
  Kernel kernel;
  ImpactOutcome early;
  if (!m.begin(impact, kernel, early)) return early;
  DentTally tally{m.bounds, m.displacementBound};
  // Locals, not members: the calls in the loops may write memory, so without them the compiler
  // reloads every array's address on every vertex and triangle.
  const std::span<glm::vec3> positions = m.positions;
  const std::span<const glm::vec3> rest = m.restPositions;
  const std::span<uint32_t> movedStamp = m.movedStamp;
  const uint32_t epoch = m.epoch;
  for (uint32_t v = 0; v < uint32_t(positions.size()); ++v) {
    glm::vec3 moved;
    if (!kernel.displace(positions[v], rest[v], moved)) continue;
    tally.anyInside = true;
    if (moved == positions[v]) continue;
    positions[v] = moved;
    m.dirty.mark(v);
    const uint32_t group = m.topology.groupOfVertex[v];
    m.markDisplaced(group);
    movedStamp[group] = epoch;
    tally.add(moved, rest[v], 1);
  }
  const std::span<const glm::uvec3> cornerGroups = m.topology.cornerGroups;
  uint32_t* nextFace = m.faces.data();
  for (uint32_t t = 0; t < uint32_t(cornerGroups.size()); ++t) {
    const glm::uvec3 corners = cornerGroups[t];
    if (movedStamp[corners[0]] == epoch || movedStamp[corners[1]] == epoch || movedStamp[corners[2]] == epoch)
      *nextFace++ = t;
  }
  m.faceCount = uint32_t(nextFace - m.faces.data());
  return m.finish(tally);
}

// Restores only what dents changed, so repairing a lightly dented body costs O(dented vertices):
// positions change only in displaced groups, face normals only around them, vertex normals only
// at the corners of those triangles.
void DeformableBody::repair() {
  Impl& m = *impl_;
  m.nextEpoch();
  for (uint32_t g : m.displacedGroups) {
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
  m.displacedGroups.clear();
  m.bounds = m.restBounds;
  m.displacementBound = glm::vec3(0.0f);
  m.dirty.markAll();
}

std::vector<VertexRange> DeformableBody::takeDirtyRanges() { return impl_->dirty.take(kDirtyRangeMaxGap); }

const WarpSettings& DeformableBody::settings() const { return impl_->settings; }
std::span<const glm::vec3> DeformableBody::positions() const { return impl_->positions; }
std::span<const glm::vec3> DeformableBody::normals() const { return impl_->normals; }
std::span<const glm::vec3> DeformableBody::restPositions() const { return impl_->restPositions; }
std::span<const uint32_t> DeformableBody::indices() const { return impl_->indices; }
size_t DeformableBody::vertexCount() const { return impl_->positions.size(); }
Bounds DeformableBody::bounds() const { return impl_->bounds; }
uint32_t DeformableBody::rejectedImpacts() const { return impl_->rejected; }

// The reports below walk only the groups moved since repair(), never the whole mesh.
float DeformableBody::maxDisplacement() const {
  float largest = 0.0f;
  for (uint32_t g : impl_->displacedGroups) {
    const uint32_t r = impl_->topology.representative[g];
    largest = std::max(largest, glm::length(impl_->positions[r] - impl_->restPositions[r]));
  }
  return largest;
}

glm::vec3 DeformableBody::dentCentroid() const {
  glm::dvec3 sum(0.0);
  double count = 0.0;
  for (uint32_t g : impl_->displacedGroups) {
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
  for (uint32_t g : impl_->displacedGroups) {
    const uint32_t r = impl_->topology.representative[g];
    if (impl_->positions[r] != impl_->restPositions[r]) count += uint32_t(impl_->topology.members[g].size());
  }
  return count;
}

}  // namespace crumple::warp
