#include "car_shape.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace crumple::tools {
namespace {

// Side view of the cabin along Z (m): the windscreen rises from its base on the bonnet to the
// roof, the rear window falls from the roof to the boot deck.
constexpr float kWindscreenBaseZ = 1.05f;
constexpr float kWindscreenTopZ = 0.05f;
constexpr float kRearWindowTopZ = -0.95f;
constexpr float kRearWindowBaseZ = -1.60f;
// Cross-section of the cabin (m): the side glass meets the deck at the base half width and curves
// in to the flat part of the roof.
constexpr float kCabinBaseHalfWidth = 0.80f;
constexpr float kRoofHalfWidth = 0.52f;
// Exponent of the superellipse the cabin side follows; 2 would be an ellipse, higher is boxier.
constexpr float kCabinSideExponent = 2.5f;
// Approximate length of the cabin side curve at full height, m; weights its share of ring points.
constexpr float kCabinSideLength = 0.70f;

// A point of the right half of a ring outline before rounding: (x, y) on the lower body's box, and
// how much of the cabin height lifts it (0 off the cabin, 1 on the roof).
struct OutlinePoint {
  float x = 0.0f;
  float y = 0.0f;
  float cabinLift = 0.0f;
};

// One straight or curved piece of the half outline; weight ~ its length on the finished body, so
// ring points are spread evenly by arc length.
struct OutlinePiece {
  float weight;
  OutlinePoint (*at)(float t);  // t in [0, 1] along the piece
};

const glm::vec3 kBox = kLowerBodyHalfExtents;

OutlinePoint bottom(float t) { return {kBox.x * t, -kBox.y, 0.0f}; }
OutlinePoint side(float t) { return {kBox.x, glm::mix(-kBox.y, kBox.y, t), 0.0f}; }
OutlinePoint shoulder(float t) { return {glm::mix(kBox.x, kCabinBaseHalfWidth, t), kBox.y, 0.0f}; }
OutlinePoint cabinSide(float t) {
  // Quarter superellipse by angle, which spaces points evenly on both the steep glass and the
  // roof edge.
  const float angle = t * glm::half_pi<float>();
  const float exponent = 2.0f / kCabinSideExponent;
  const float across = std::pow(std::cos(angle), exponent);
  const float up = std::pow(std::sin(angle), exponent);
  return {kRoofHalfWidth + (kCabinBaseHalfWidth - kRoofHalfWidth) * across, kBox.y, up};
}
OutlinePoint roof(float t) { return {kRoofHalfWidth * (1.0f - t), kBox.y, 1.0f}; }

const std::array<OutlinePiece, 5> kHalfOutline{{
    {kBox.x, bottom},
    {2.0f * kBox.y, side},
    {kBox.x - kCabinBaseHalfWidth, shoulder},
    {kCabinSideLength, cabinSide},
    {kRoofHalfWidth, roof},
}};

float halfOutlineLength() {
  float length = 0.0f;
  for (const OutlinePiece& piece : kHalfOutline) length += piece.weight;
  return length;
}

// s in [0, 1]: from the bottom centre line up the right (+X) side to the roof centre line.
OutlinePoint halfOutline(float s) {
  float remaining = s * halfOutlineLength();
  for (const OutlinePiece& piece : kHalfOutline) {
    if (remaining <= piece.weight) return piece.at(remaining / piece.weight);
    remaining -= piece.weight;
  }
  return kHalfOutline.back().at(1.0f);
}

// u in [0, 1] once around the ring, starting and ending on the bottom centre line (the UV seam).
OutlinePoint ringOutline(float u) {
  if (u <= 0.5f) return halfOutline(2.0f * u);
  OutlinePoint mirrored = halfOutline(2.0f - 2.0f * u);
  mirrored.x = -mirrored.x;
  return mirrored;
}

// Fraction of the cabin height at z: quarter-sine ramps leave a crease where the glass meets the
// bonnet and boot and blend smoothly into the roof.
float cabinProfile(float z) {
  const auto ramp = [](float from, float to, float at) {
    const float t = glm::clamp((at - from) / (to - from), 0.0f, 1.0f);
    return std::sin(t * glm::half_pi<float>());
  };
  if (z > kWindscreenTopZ) return ramp(kWindscreenBaseZ, kWindscreenTopZ, z);
  if (z < kRearWindowTopZ) return ramp(kRearWindowBaseZ, kRearWindowTopZ, z);
  return 1.0f;
}

// Maps a point on the lower body's box surface onto the box with rounded edges: the nearest point
// of the inner box (shrunk by the radius) plus the radius along the direction to the point.
glm::vec3 roundEdges(const glm::vec3& onBox) {
  const glm::vec3 inner = kBox - glm::vec3(kLowerBodyEdgeRadius);
  const glm::vec3 core = glm::clamp(onBox, -inner, inner);
  return core + kLowerBodyEdgeRadius * glm::normalize(onBox - core);
}

// A ring of the grid: body rings have capScale 1 at their z; end-cap rings shrink the outline
// towards the cap centre.
struct Ring {
  float z;
  float capScale;
};

struct GridSize {
  int pointsAround;  // quads around a ring; the ring stores one more vertex, the seam duplicate
  int bodyRings;     // rings from the rear face to the front face, both included
  int capRings;      // rings inside each end face, between its edge and its centre vertex
};

GridSize gridSizeFor(int targetVertices) {
  const glm::vec3 b = kBox;
  const float ringLength = 2.0f * halfOutlineLength();
  const float area = ringLength * 2.0f * b.z + 2.0f * (4.0f * b.x * b.y);
  const float spacing = std::sqrt(area / static_cast<float>(std::max(targetVertices, 1)));
  GridSize grid;
  grid.pointsAround = std::max(16, 2 * static_cast<int>(std::lround(ringLength / spacing / 2.0f)));
  grid.capRings = std::max(1, static_cast<int>(std::lround(b.y / spacing)) - 1);
  const int ringVertices = grid.pointsAround + 1;
  const int capAndCentreVertices = 2 * grid.capRings * ringVertices + 2;
  grid.bodyRings = std::max(
      4, static_cast<int>(std::lround(static_cast<double>(targetVertices - capAndCentreVertices) /
                                      ringVertices)));
  return grid;
}

std::vector<Ring> ringsFor(const GridSize& grid) {
  const float halfLength = kBox.z;
  std::vector<Ring> rings;
  for (int i = 1; i <= grid.capRings; ++i) {
    rings.push_back({-halfLength, static_cast<float>(i) / (grid.capRings + 1)});
  }
  for (int i = 0; i < grid.bodyRings; ++i) {
    rings.push_back({glm::mix(-halfLength, halfLength, static_cast<float>(i) / (grid.bodyRings - 1)), 1.0f});
  }
  for (int i = grid.capRings; i >= 1; --i) {
    rings.push_back({halfLength, static_cast<float>(i) / (grid.capRings + 1)});
  }
  return rings;
}

glm::vec3 bodyPoint(const Ring& ring, float u) {
  const OutlinePoint outline = ringOutline(u);
  glm::vec3 position =
      roundEdges({outline.x * ring.capScale, outline.y * ring.capScale, ring.z});
  position.y += kCabinHeight * cabinProfile(ring.z) * outline.cabinLift;
  return position;
}

void addTriangle(warp::SurfaceMesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// Triangles wind counter-clockwise seen from outside: around the ring runs +X at the bottom, and
// ring order runs from the rear centre through the body to the front centre.
void addGridTriangles(warp::SurfaceMesh& mesh, uint32_t ringCount, uint32_t ringVertices) {
  const uint32_t rearCentre = 0;
  const uint32_t frontCentre = 1 + ringCount * ringVertices;
  const auto vertex = [&](uint32_t ring, uint32_t j) { return 1 + ring * ringVertices + j; };
  for (uint32_t j = 0; j + 1 < ringVertices; ++j) {
    addTriangle(mesh, rearCentre, vertex(0, j + 1), vertex(0, j));
    for (uint32_t ring = 0; ring + 1 < ringCount; ++ring) {
      addTriangle(mesh, vertex(ring, j), vertex(ring, j + 1), vertex(ring + 1, j));
      addTriangle(mesh, vertex(ring, j + 1), vertex(ring + 1, j + 1), vertex(ring + 1, j));
    }
    addTriangle(mesh, vertex(ringCount - 1, j), vertex(ringCount - 1, j + 1), frontCentre);
  }
}

// Area-weighted vertex normals; a seam duplicate accumulates into its ring's first vertex so both
// copies get the same normal.
void addSmoothNormals(warp::SurfaceMesh& mesh, uint32_t ringVertices) {
  const auto shared = [&](uint32_t v) {
    const bool seamDuplicate = v > 0 && v + 1 < mesh.positions.size() && (v - 1) % ringVertices == ringVertices - 1;
    return seamDuplicate ? v - (ringVertices - 1) : v;
  };
  std::vector<glm::vec3> sums(mesh.positions.size(), glm::vec3(0.0f));
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const glm::vec3 areaNormal =
        glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    for (uint32_t v : {a, b, c}) sums[shared(v)] += areaNormal;
  }
  mesh.normals.resize(mesh.positions.size());
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) mesh.normals[v] = glm::normalize(sums[shared(v)]);
}

}  // namespace

warp::SurfaceMesh makeCarBody(int targetVertices) {
  const GridSize grid = gridSizeFor(targetVertices);
  const std::vector<Ring> rings = ringsFor(grid);
  const uint32_t ringVertices = static_cast<uint32_t>(grid.pointsAround) + 1;
  const float vStep = 1.0f / static_cast<float>(rings.size() + 1);

  warp::SurfaceMesh mesh;
  mesh.positions.push_back({0.0f, 0.0f, -kBox.z});
  mesh.uvs.push_back({0.5f, 0.0f});
  for (size_t r = 0; r < rings.size(); ++r) {
    const size_t seamStart = mesh.positions.size();
    for (int j = 0; j < grid.pointsAround; ++j) {
      const float u = static_cast<float>(j) / static_cast<float>(grid.pointsAround);
      mesh.positions.push_back(bodyPoint(rings[r], u));
      mesh.uvs.push_back({u, static_cast<float>(r + 1) * vStep});
    }
    // The seam duplicate copies the ring's first position bit for bit, so welding finds it.
    mesh.positions.push_back(mesh.positions[seamStart]);
    mesh.uvs.push_back({1.0f, static_cast<float>(r + 1) * vStep});
  }
  mesh.positions.push_back({0.0f, 0.0f, kBox.z});
  mesh.uvs.push_back({0.5f, 1.0f});

  addGridTriangles(mesh, static_cast<uint32_t>(rings.size()), ringVertices);
  addSmoothNormals(mesh, ringVertices);
  return mesh;
}

}  // namespace crumple::tools
