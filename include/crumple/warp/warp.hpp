#pragma once
// Crumple warping module: dents a car body mesh where an impact hit it.
//
// Conventions (shared by every module):
//   units     metres, kilograms, seconds; impulses in N·s; angles in radians
//   frame     car-local, right-handed: +X lateral (left), +Y up, +Z forward (the glTF convention)
//   paper     the paper's axes map as x = lateral, y = vertical, z = longitudinal
//
// No Ogre, no ODE, no GL: positions in, positions out, plus the vertex ranges that changed.
// x86-64 only: the per-vertex and per-triangle arithmetic is SSE2 (the x86-64 baseline).
#include "crumple/vocab.hpp"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace crumple::warp {

// What the game draws on a car. The body offers both (applyCrush, applyImpact); the mode picks one.
enum class Mode {
  Smooth,  // default: the body drawn as physics' crush says (DeformableBody::applyCrush)
  Paper,   // the paper's dent per contact point (applyImpact):
           // x_i' = x_i + (T_i - |c_i - x_i| * k) along the impact axes
};
// Paper mode, exactly as read here (x = current vertex position, c = contact, u = unit direction):
//   neighbour   AnyAxis: |c_i - x_i| < T_i for at least one axis i (the paper's text and example);
//               AllAxes: |c_i - x_i| < T_i for every axis ("menor que": strict).
//   displace    d_i = T_i - |c_i - x_i| * k, then x_i' = x_i + d_i * u_i for each axis i.
//               The paper adds d_i and says "the direction decides which axis moves"; scaling by
//               u_i is that statement made exact: a frontal hit (u = -Z) moves only z, into the body.
//   no impulse  the paper's formula has no impulse term; minImpulse still gates it (the paper runs on
//               detected collisions, not on resting contact). Nothing bounds the accumulated dent.
// Under AnyAxis, d_i is negative on axes farther than T_i / k, so those vertices move out of the body:
// the pathology this mode exists to show.

enum class PaperSelection {
  AnyAxis,  // the paper's text: a vertex is a neighbour if ANY axis is within tolerance (selects slabs)
  AllAxes,  // every axis within tolerance (the box)
};

// How crush is drawn on a body. The crush of a face compresses the material behind
// it: the outer surface moves in by the crush C, a band behind it of band + bandPerCrush·C metres is
// squeezed into what is left (so the panel bends instead of stepping), and the squeezed length
// folds out of the surface like sheet metal does.
struct CrushLook {
  float band = 0.25f;           // m of material behind the crush surface that is compressed with it
  float bandPerCrush = 0.4f;    // more band per metre of crush: deep crush bends a longer panel
  float acrossMargin = 0.10f;   // m beyond the hit heights (x across the roof) that crush in full
  float acrossFalloff = 0.30f;  // m over which the crush fades beyond that margin, plus
  float acrossFalloffPerCrush = 0.8f;  //   this many metres per metre of crush (a gentle slope)
  float foldWavelength = 0.30f; // m of undamaged panel that goes into one fold
  // Share of the geometric fold height (the height at which the squeezed length fits in the
  // band) that the panels show: 1 is a concertina, 0 smooth dough.
  float foldRelief = 0.35f;
  float foldNoiseScale = 0.45f; // m, how far across the face the folds' phase keeps its course
};

// Parameters of the warp; plain data, defaults in class, checked once by validate().
struct WarpSettings {
  Mode mode = Mode::Smooth;
  // The paper's dent (applyImpact):
  glm::vec3 tolerance{0.10f, 0.40f, 0.15f};  // m, half-extents T of the neighbourhood per car-local axis, > 0
  float k = 0.7f;                             // material hardness, > 0; larger = stiffer = smaller dent
  PaperSelection paperSelection = PaperSelection::AllAxes;
  float minImpulse = 400.0f;  // N·s; impacts below this leave no dent (resting contact, scrapes)
  CrushLook crush;            // applyCrush
};

// m; how far beyond its rest bounds the renderer lets a drawn body reach before it is culled: the
// crush's folds rise a few centimetres out of the surface, the paper's dent moves a vertex by up
// to T per contact.
inline constexpr float kDrawnBoundsPadding = 0.30f;

// The faces crush is drawn on are physics' crush zones (crumple/vocab.hpp), in the same order.
using CrushFace = vocab::Zone;
inline constexpr int kCrushFaces = vocab::kZones;
inline constexpr int kCrushSamples = vocab::kCrushSamples;

// One face's crush as physics computed it, in the car-local frame. The lateral axis runs across the
// face (x for front and rear, z for the sides and the roof); "across" is height (x on the roof).
struct FaceCrush {
  float depth[kCrushSamples] = {};  // m, at evenly spaced points from spanLow to spanHigh
  float spanLow = 0.0f, spanHigh = 0.0f;
  float hitLow = 1.0f, hitHigh = -1.0f;  // across-range of the hits; empty (low > high): none yet
};

struct CrushState {
  FaceCrush faces[kCrushFaces];
};

// Empty when the settings are usable, else a one-line reason naming the field.
std::string validate(const WarpSettings& settings);

// One reported contact point, already in the car's local frame.
struct Impact {
  glm::vec3 point{0.0f};      // m, contact centre c
  glm::vec3 direction{0.0f};  // unit, the direction the surface is pushed (into the body)
  float impulse = 0.0f;       // N·s, magnitude of the impact at this point
};

// takeDirtyRanges() merges two changed runs separated by at most this many unchanged vertices:
// re-sending 8 vertices (192 bytes of position + normal) is cheaper than one more buffer update call.
inline constexpr uint32_t kDirtyRangeMaxGap = 8;

// Contiguous run of vertices [first, first + count).
struct VertexRange {
  uint32_t first = 0;
  uint32_t count = 0;
};

enum class ImpactStatus {
  Applied,       // vertices inside the neighbourhood were displaced (verticesMoved may be 0 when
                 // none of them changed position)
  BelowMinimum,  // impulse under WarpSettings::minImpulse
  NoVertices,    // nothing of the body inside the neighbourhood (contact far from the surface)
  Rejected,      // NaN/Inf or zero-length input: ignored, counted, mesh untouched
};

struct ImpactOutcome {
  ImpactStatus status = ImpactStatus::Rejected;
  uint32_t verticesMoved = 0;  // vertices whose position changed, welded duplicates included
};

// Axis-aligned bounds of the current positions. Kept incrementally: they grow with every moved
// vertex and shrink only at repair(), so after inward dents they may be looser than tight (never
// tighter), which is what culling needs.
struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
};

// Mesh arrays as loaded; the warp module owns positions and normals after construction.
// normals may be empty: the body then starts from area-weighted normals of the welded surface.
struct SurfaceMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;        // may be empty; carried through reorderForLocality only
  std::vector<uint32_t> indices;     // triangle list
};

// Reorders vertices once at load (Morton order of positions) and remaps indices so that a dent
// touches few, short vertex ranges. Triangles keep their corners; only vertex numbering changes.
// The order of triangles in indices is kept, so index ranges (materials, parts) stay valid.
// Vertices with equal positions end up adjacent. normals/uvs are permuted when they have one entry
// per vertex.
void reorderForLocality(SurfaceMesh& mesh);

// A deformable body: a shared core (rest pose, current pose, normals, weld groups of vertices
// sharing a position, bounds, dirty ranges) and two ways of moving it, each in its own file: the
// crush drawer the game runs (applyCrush) and the paper's dent (applyImpact), which searches a
// uniform grid over the rest pose so an impact costs O(vertices it moves).
//
// Known limits: the grid indexes rest positions, so accumulated dents are searched with the
// neighbourhood padded by the largest per-axis displacement so far;
// PaperSelection::AnyAxis selects slabs, so its indexed path visits every vertex;
// normals recomputed after a dent are smooth across welded duplicates, so a hard edge inside a dent
// loses its crease until repair(); topology never changes.
class DeformableBody {
 public:
  // Throws std::invalid_argument naming the problem for non-finite positions, index out of range,
  // an index count that is not a multiple of 3, or settings that fail validate().
  DeformableBody(SurfaceMesh mesh, const WarpSettings& settings);
  // A copy in every respect: shape, dents, pending dirty ranges. For many cars of one model it is
  // far cheaper than building each from the mesh (no welds, adjacency or grid; the rest pose, its
  // triangles and welds and the crush tables, which never change, are shared).
  DeformableBody(const DeformableBody& other);
  ~DeformableBody();
  DeformableBody(DeformableBody&&) noexcept;
  DeformableBody& operator=(DeformableBody&&) noexcept;

  // The paper's dent (Mode::Paper, the block above WarpSettings).
  // Indexed path, O(vertices it moves): candidates from the grid, each weld group
  // displaced once through its representative; the triangles whose normals change are found
  // through the adjacency of the moved groups. direction need not be unit length: it is
  // normalised here. A negative impulse, non-finite data or a zero direction is Rejected.
  ImpactOutcome applyImpact(const Impact& impact);
  // Reference path, O(vertices + triangles): what an implementation without the index does. Every
  // vertex goes through the displacement (welded duplicates each on their own: they share position
  // and rest position, so they get their group's result), then every triangle is checked for a
  // moved corner. Same result as applyImpact, bit for bit (positions, normals, outcome, dirty
  // ranges): both share the per-vertex arithmetic and the normal recomputation, and differ only in
  // how they find vertices and triangles. For tests and as the peer in benchmarks.
  ImpactOutcome applyImpactBruteForce(const Impact& impact);

  // Draws physics' crush: every vertex goes where the crush state puts its rest position (a pure
  // function of rest pose and state, so it never drifts and welded duplicates move together). Only
  // vertices within reach of a face whose crush changed since the last call are recomputed, found
  // through each face's per-vertex depth behind it, scanned in memory order, and of those only the
  // ones across from changed depth samples or near changed hit edges. The body then shows `state`
  // until the next call or repair(). Rejected for non-finite or negative depths. The crush
  // recomputes positions from the rest pose: what applyImpact did where it redraws is gone.
  ImpactOutcome applyCrush(const CrushState& state);
  // The same result, bit for bit, by recomputing every vertex (the naive peer of benchmarks).
  ImpactOutcome applyCrushBruteForce(const CrushState& state);
  // Largest deformed / rest length ratio over the edges of triangles with a corner moved since the
  // last repair, as the body is drawn now (1 for an undented body): the check that folds never tear
  // spikes out of the mesh. Costs O(vertices moved).
  float maxEdgeStretch() const;
  // The same for triangle areas: largest deformed / rest area over those triangles (a fold that
  // stretches a panel into a sliver or a spike grows its area too).
  float maxAreaStretch() const;

  // Back to the rest pose exactly (positions and the normals given at construction); marks
  // everything dirty. Costs O(vertices dented since the last repair), not O(vertex count).
  void repair();

  // Vertex ranges changed since the last call (positions or normals), sorted and coalesced
  // (gaps of up to kDirtyRangeMaxGap unchanged vertices are merged). After repair(): one range.
  std::vector<VertexRange> takeDirtyRanges();

  const WarpSettings& settings() const;
  std::span<const glm::vec3> positions() const;
  std::span<const glm::vec3> normals() const;
  std::span<const glm::vec3> restPositions() const;
  std::span<const uint32_t> indices() const;  // the mesh's triangles, by lowest corner (corners as given)
  size_t vertexCount() const;
  Bounds bounds() const;

  // Largest |position - rest| over all vertices, m.
  float maxDisplacement() const;
  // Mean rest position of the vertices that have moved (car-local, m); zero when none has.
  glm::vec3 dentCentroid() const;
  // Number of vertices currently displaced from rest.
  uint32_t movedVertexCount() const;
  // Impacts ignored because their data was not finite or their direction had zero length.
  uint32_t rejectedImpacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crumple::warp
