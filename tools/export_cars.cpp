#include "export_cars.hpp"
#include "gltf_buffers.hpp"

#include "crumple/vocab.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace crumple::tools {
namespace {

// ---- shapes in the design frame (m, +X left, +Y up, +Z forward, ground at y = 0) ----

struct Shape {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec2> uvs;
  std::vector<uint32_t> indices;

  // Appends a triangle wound counter-clockwise seen from outside: `inside` is a point behind it.
  void triangle(uint32_t a, uint32_t b, uint32_t c, const glm::vec3& inside) {
    const glm::vec3 normal = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    const glm::vec3 centroid = (positions[a] + positions[b] + positions[c]) / 3.0f;
    if (glm::dot(normal, centroid - inside) < 0.0f) std::swap(b, c);
    indices.insert(indices.end(), {a, b, c});
  }
  uint32_t vertex(const glm::vec3& p, const glm::vec2& uv) {
    positions.push_back(p);
    uvs.push_back(uv);
    return uint32_t(positions.size() - 1);
  }
};

// A cross-section of a lofted part at one station along Z.
struct Section {
  float z;
  float halfWidth;     // at the bottom
  float topHalfWidth;  // at the top (a greenhouse narrows)
  float bottom, top;   // m above the ground
  float radius;        // of the corners
};

// The outline of a section: a rounded rectangle (tapered to topHalfWidth), from the bottom centre
// round the +X side to the top centre, and on round the -X side unless only half is wanted.
std::vector<glm::vec3> outline(const Section& s, int perCorner, bool half) {
  std::vector<glm::vec3> points;
  const float r = std::min(s.radius, 0.45f * std::min(s.halfWidth, s.top - s.bottom));
  const auto taper = [&](float x, float y) {
    const float t = s.top > s.bottom ? (y - s.bottom) / (s.top - s.bottom) : 0.0f;
    return glm::vec3(x * (1.0f + t * (s.topHalfWidth / s.halfWidth - 1.0f)), y, s.z);
  };
  const auto arc = [&](float cx, float cy, float from, float to, float side) {
    for (int i = 0; i <= perCorner; ++i) {
      const float a = from + (to - from) * float(i) / float(std::max(perCorner, 1));
      points.push_back(taper(side * (cx + r * std::cos(a)), cy + r * std::sin(a)));
    }
  };
  const float halfPi = glm::half_pi<float>();
  points.push_back(taper(0.0f, s.bottom));
  arc(s.halfWidth - r, s.bottom + r, -halfPi, 0.0f, 1.0f);
  arc(s.halfWidth - r, s.top - r, 0.0f, halfPi, 1.0f);
  points.push_back(taper(0.0f, s.top));
  if (half) return points;
  arc(s.halfWidth - r, s.top - r, halfPi, 0.0f, -1.0f);
  arc(s.halfWidth - r, s.bottom + r, 0.0f, -halfPi, -1.0f);
  return points;
}

// Sections joined into a closed body (capped at both ends); half: only the +X side, open at x = 0.
Shape loft(const std::vector<Section>& sections, int perCorner, bool half = false) {
  Shape shape;
  std::vector<std::vector<uint32_t>> rings;
  for (size_t k = 0; k < sections.size(); ++k) {
    const std::vector<glm::vec3> points = outline(sections[k], perCorner, half);
    std::vector<uint32_t> ring;
    for (size_t i = 0; i < points.size(); ++i)
      ring.push_back(shape.vertex(points[i], {float(i) / float(points.size()), float(k) / float(sections.size() - 1)}));
    rings.push_back(ring);
  }
  const auto middle = [&](size_t k) {
    const Section& s = sections[k];
    return glm::vec3(0.0f, 0.5f * (s.bottom + s.top), s.z);
  };
  for (size_t k = 0; k + 1 < rings.size(); ++k) {
    const size_t n = rings[k].size();
    const glm::vec3 inside = 0.5f * (middle(k) + middle(k + 1));
    for (size_t i = 0; i < (half ? n - 1 : n); ++i) {
      const size_t j = (i + 1) % n;
      shape.triangle(rings[k][i], rings[k + 1][i], rings[k + 1][j], inside);
      shape.triangle(rings[k][i], rings[k + 1][j], rings[k][j], inside);
    }
  }
  for (size_t end : {size_t(0), rings.size() - 1}) {
    const glm::vec3 c = middle(end);
    const glm::vec3 inside = c + glm::vec3(0.0f, 0.0f, end == 0 ? 0.1f : -0.1f);
    const uint32_t centre = shape.vertex(c, {0.5f, 0.5f});
    const size_t n = rings[end].size();
    for (size_t i = 0; i < (half ? n - 1 : n); ++i) shape.triangle(centre, rings[end][i], rings[end][(i + 1) % n], inside);
  }
  return shape;
}

// A closed cylinder along X (a tyre or a rim), centred at the origin.
Shape cylinder(float radius, float width, int segments) {
  Shape shape;
  std::vector<uint32_t> rim[2];
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? -0.5f * width : 0.5f * width;
    for (int i = 0; i < segments; ++i) {
      const float a = glm::two_pi<float>() * float(i) / float(segments);
      rim[side].push_back(shape.vertex({x, radius * std::cos(a), radius * std::sin(a)}, {float(i) / float(segments), float(side)}));
    }
  }
  const glm::vec3 centre(0.0f);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    shape.triangle(rim[0][size_t(i)], rim[1][size_t(i)], rim[1][size_t(j)], centre);
    shape.triangle(rim[0][size_t(i)], rim[1][size_t(j)], rim[0][size_t(j)], centre);
  }
  for (int side = 0; side < 2; ++side) {
    const uint32_t hub = shape.vertex({side == 0 ? -0.5f * width : 0.5f * width, 0.0f, 0.0f}, {0.5f, 0.5f});
    for (int i = 0; i < segments; ++i) shape.triangle(hub, rim[side][size_t(i)], rim[side][size_t((i + 1) % segments)], centre);
  }
  return shape;
}

Shape box(const glm::vec3& lo, const glm::vec3& hi) {
  const glm::vec3 c = 0.5f * (lo + hi), h = 0.5f * (hi - lo);
  const float r = 0.2f * std::min({h.x, h.y, h.z});
  Shape shape = loft({{lo.z, h.x, h.x, lo.y, hi.y, r}, {hi.z, h.x, h.x, lo.y, hi.y, r}}, 1);
  for (glm::vec3& p : shape.positions) p.x += c.x;
  return shape;
}

Shape moved(Shape shape, const glm::vec3& by) {
  for (glm::vec3& p : shape.positions) p += by;
  return shape;
}

Shape merged(const std::vector<Shape>& shapes) {
  Shape all;
  for (const Shape& s : shapes) {
    const auto base = uint32_t(all.positions.size());
    all.positions.insert(all.positions.end(), s.positions.begin(), s.positions.end());
    all.uvs.insert(all.uvs.end(), s.uvs.begin(), s.uvs.end());
    for (uint32_t i : s.indices) all.indices.push_back(base + i);
  }
  return all;
}

// The sedan: 4.3 m long, 1.78 m wide, 1.42 m high; wheels of 0.31 m radius whose lower halves
// show under the sills and whose outer faces stand out of the sides.
constexpr float kHalfLength = 2.15f, kHalfWidth = 0.89f, kSill = 0.30f, kBelt = 0.85f, kRoof = 1.42f;
constexpr float kWheelRadius = 0.31f, kWheelWidth = 0.21f, kWheelX = 0.80f, kFrontAxle = 1.35f, kRearAxle = -1.30f;

// Lower body: plan view rounded at the nose and tail (radius 0.15 m), the bonnet sloping down to the nose.
Shape lowerBody(int stations, int perCorner, bool half) {
  std::vector<Section> sections;
  constexpr float kNose = 0.15f;
  for (int k = 0; k <= stations; ++k) {
    // Stations packed towards the ends, where the plan view curves.
    const float t = float(k) / float(stations);
    const float z = -kHalfLength * std::cos(glm::pi<float>() * t);
    const float fromEnd = kHalfLength - std::abs(z);
    const float inset = fromEnd < kNose ? kNose - std::sqrt(kNose * kNose - (kNose - fromEnd) * (kNose - fromEnd)) : 0.0f;
    const float top = z > 0.9f ? kBelt - 0.12f * (z - 0.9f) / (kHalfLength - 0.9f) : kBelt;
    sections.push_back({z, kHalfWidth - inset, kHalfWidth - inset, kSill, top, 0.08f});
  }
  return loft(sections, perCorner, half);
}

Shape cabin(int perCorner, bool half) {
  return loft({{1.00f, 0.80f, 0.78f, kBelt - 0.02f, kBelt + 0.02f, 0.02f},
               {0.45f, 0.82f, 0.62f, kBelt - 0.02f, kRoof, 0.10f},
               {-0.90f, 0.82f, 0.62f, kBelt - 0.02f, kRoof, 0.10f},
               {-1.40f, 0.80f, 0.76f, kBelt - 0.02f, kBelt + 0.04f, 0.02f}},
              perCorner, half);
}

// ---- glTF writing ----

struct Transform {
  glm::mat3 linear{1.0f};  // applied to design positions before they are written
  float scale = 1.0f;
  glm::vec3 map(const glm::vec3& p) const { return scale * (linear * p); }
};

class Writer {
 public:
  Writer() {
    model_.asset.version = "2.0";
    model_.asset.generator = "crumple make_export_car";
    model_.buffers.emplace_back();
    model_.scenes.emplace_back();
    model_.defaultScene = 0;
  }

  int material(const std::string& name, const glm::vec3& colour, int texture = -1) {
    tinygltf::Material m;
    m.name = name;
    m.pbrMetallicRoughness.baseColorFactor = {colour.r, colour.g, colour.b, 1.0};
    m.pbrMetallicRoughness.baseColorTexture.index = texture;
    model_.materials.push_back(m);
    return int(model_.materials.size()) - 1;
  }

  // A 4x4 checker texture, so a textured part shows its UVs.
  int checkerTexture() {
    tinygltf::Image image;
    image.name = "checker";
    image.width = image.height = 4;
    image.component = 4;
    image.bits = 8;
    image.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image.mimeType = "image/png";
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const unsigned char v = (x + y) % 2 ? 255 : 200;
        image.image.insert(image.image.end(), {v, v, v, 255});
      }
    model_.images.push_back(image);
    tinygltf::Texture texture;
    texture.source = int(model_.images.size()) - 1;
    model_.textures.push_back(texture);
    return int(model_.textures.size()) - 1;
  }

  // A mesh of one primitive per (shape, material), positions through `to` (file units and axes).
  int mesh(const std::string& name, const std::vector<std::pair<Shape, int>>& primitives, const Transform& to) {
    tinygltf::Mesh mesh;
    mesh.name = name;
    for (const auto& [shape, material] : primitives) {
      std::vector<glm::vec3> positions;
      for (const glm::vec3& p : shape.positions) positions.push_back(to.map(p));
      tinygltf::Primitive primitive;
      primitive.mode = TINYGLTF_MODE_TRIANGLES;
      constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
      primitive.attributes["POSITION"] = appendAccessor(model_, positions, kFloat, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
      setPositionBounds(model_.accessors.back(), positions);
      primitive.attributes["TEXCOORD_0"] = appendAccessor(model_, shape.uvs, kFloat, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER);
      primitive.indices = appendAccessor(model_, shape.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                         TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      primitive.material = material;
      mesh.primitives.push_back(primitive);
    }
    model_.meshes.push_back(mesh);
    return int(model_.meshes.size()) - 1;
  }

  // A node (a root of the scene when parent is -1); translation in file units.
  int node(const std::string& name, int mesh, int parent = -1, const glm::vec3& translation = glm::vec3(0.0f),
           const glm::vec3& scale = glm::vec3(1.0f), const std::vector<double>& rotation = {}) {
    tinygltf::Node n;
    n.name = name;
    n.mesh = mesh;
    if (translation != glm::vec3(0.0f)) n.translation = {translation.x, translation.y, translation.z};
    if (scale != glm::vec3(1.0f)) n.scale = {scale.x, scale.y, scale.z};
    n.rotation = rotation;
    model_.nodes.push_back(n);
    const int index = int(model_.nodes.size()) - 1;
    if (parent < 0) model_.scenes[0].nodes.push_back(index);
    else model_.nodes[size_t(parent)].children.push_back(index);
    return index;
  }

  bool write(const std::string& path) const {
    tinygltf::TinyGLTF writer;
    const bool binary = std::filesystem::path(path).extension() == ".glb";
    return writer.WriteGltfSceneToFile(&model_, path, true, true, !binary, binary);
  }

 private:
  tinygltf::Model model_;
};

// Design-frame wheel centres, front-left, front-right, rear-left, rear-right.
const glm::vec3 kWheelCentres[4] = {{kWheelX, kWheelRadius, kFrontAxle},
                                    {-kWheelX, kWheelRadius, kFrontAxle},
                                    {kWheelX, kWheelRadius, kRearAxle},
                                    {-kWheelX, kWheelRadius, kRearAxle}};

const glm::vec3 kPaint{0.9f, 0.9f, 0.9f}, kGlass{0.15f, 0.2f, 0.25f}, kRubber{0.05f, 0.05f, 0.05f},
    kMetal{0.7f, 0.7f, 0.72f}, kSeatColour{0.3f, 0.15f, 0.1f}, kPlateColour{0.95f, 0.9f, 0.3f};

// +Z forward to +X forward (left becomes -Z), and to -X forward (left becomes +Z).
const glm::mat3 kFacePlusX{glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)};
const glm::mat3 kFaceMinusX{glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), glm::vec3(-1, 0, 0)};

void facingPlusX(Writer& w) {
  const Transform to{kFacePlusX, 1.0f};
  const int paint = w.material("CarPaint", kPaint), glass = w.material("Glass", kGlass);
  const int rubber = w.material("Rubber", kRubber), metal = w.material("Chrome", kMetal);
  const int car = w.node("Car", -1);
  w.node("Body", w.mesh("Body", {{lowerBody(40, 3, false), paint}}, to), car);
  w.node("Cabin", w.mesh("Cabin", {{cabin(3, false), glass}}, to), car);
  const int tyre = w.mesh("Tyre", {{cylinder(kWheelRadius, kWheelWidth, 24), rubber}}, to);
  const int rim = w.mesh("Rim", {{cylinder(0.2f, kWheelWidth + 0.01f, 16), metal}}, to);
  const char* names[4] = {"WheelLF", "WheelRF", "WheelLB", "WheelRB"};
  for (int i = 0; i < 4; ++i) {
    const int wheel = w.node(names[i], -1, car, to.map(kWheelCentres[i]));
    w.node(std::string(names[i]) + "_Tyre", tyre, wheel);
    w.node(std::string(names[i]) + "_Rim", rim, wheel);
  }
}

void centimetres(Writer& w) {
  // Z-up centimetres inside; the root node turns them to glTF's Y up (-90 degrees about X).
  const Transform to{glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, 0, 1), glm::vec3(0, -1, 0)), 100.0f};
  const double s = std::sqrt(0.5);
  const int paint = w.material("paint", kPaint), glass = w.material("glass", kGlass), rubber = w.material("tire", kRubber);
  const int root = w.node("RootNode", -1, -1, glm::vec3(0.0f), glm::vec3(1.0f), {-s, 0.0, 0.0, s});
  w.node("body", w.mesh("body", {{lowerBody(32, 3, false), paint}, {cabin(3, false), glass}}, to), root);
  const int wheel = w.mesh("tire", {{merged({cylinder(kWheelRadius, kWheelWidth, 20), cylinder(0.2f, kWheelWidth + 0.01f, 12)}), rubber}}, to);
  const char* names[4] = {"Tire_FL", "Tire_FR", "Tire_RL", "Tire_RR"};
  for (int i = 0; i < 4; ++i) w.node(names[i], wheel, root, to.map(kWheelCentres[i]));
}

void lowPoly(Writer& w) {
  const Transform to{glm::mat3(1.0f), 1.8f / (2.0f * kHalfLength)};  // a 1.8 m toy
  const int material = w.material("Material.001", kPaint), dark = w.material("Material.002", kRubber);
  w.node("Object.001", w.mesh("Object.001", {{lowerBody(8, 1, false), material}}, to));
  w.node("Object.002", w.mesh("Object.002", {{cabin(1, false), material}}, to));
  const int wheel = w.mesh("Object.003", {{cylinder(kWheelRadius, kWheelWidth, 8), dark}}, to);
  for (int i = 0; i < 4; ++i) w.node("Object.00" + std::to_string(4 + i), wheel, -1, to.map(kWheelCentres[i]));
}

// A low, flat toy of about 200 vertices, 1.8 x 0.8 x 0.4 units: a slab of a body, a low cabin
// and four small wheels, nothing named.
void lowFlat(Writer& w) {
  const Transform to{glm::mat3(1.0f), 1.0f};
  const int material = w.material("Material", kPaint), dark = w.material("Material.001", kRubber);
  std::vector<Section> slab;
  for (int k = 0; k <= 8; ++k) {
    const float z = -0.9f + 1.8f * float(k) / 8.0f;
    slab.push_back({z, 0.4f, 0.38f, 0.06f, std::abs(z) > 0.6f ? 0.24f : 0.28f, 0.03f});
  }
  w.node("Cube", w.mesh("Cube", {{loft(slab, 1), material}}, to));
  w.node("Cube.001", w.mesh("Cube.001", {{box({-0.3f, 0.28f, -0.45f}, {0.3f, 0.4f, 0.2f}), material}}, to));
  const int wheel = w.mesh("Cylinder", {{cylinder(0.09f, 0.08f, 8), dark}}, to);
  const glm::vec3 corners[4] = {{0.36f, 0.09f, 0.6f}, {-0.36f, 0.09f, 0.6f}, {0.36f, 0.09f, -0.6f}, {-0.36f, 0.09f, -0.6f}};
  for (int i = 0; i < 4; ++i) w.node("Cylinder.00" + std::to_string(i + 1), wheel, -1, corners[i]);
}

// The cabin with its window openings cut out, as a modeller leaves them for separate panes: the
// sides between the pillars, the windscreen and the rear window, each from above the belt line to
// below the roof's edge (the triangles whose middles lie there).
Shape openCabin() {
  Shape shape = cabin(3, false);
  std::vector<uint32_t> kept;
  for (size_t i = 0; i + 2 < shape.indices.size(); i += 3) {
    const glm::vec3 c = (shape.positions[shape.indices[i]] + shape.positions[shape.indices[i + 1]] + shape.positions[shape.indices[i + 2]]) / 3.0f;
    const bool glassHeight = c.y > kBelt + 0.05f && c.y < kRoof - 0.05f;
    const bool side = std::abs(c.x) > 0.5f && c.z > -0.9f && c.z < 0.45f;
    const bool ends = std::abs(c.x) < 0.55f && (c.z > 0.45f || c.z < -0.9f);
    if (glassHeight && (side || ends)) continue;
    kept.insert(kept.end(), shape.indices.begin() + std::ptrdiff_t(i), shape.indices.begin() + std::ptrdiff_t(i + 3));
  }
  shape.indices = std::move(kept);
  return shape;
}

void detailed(Writer& w) {
  const Transform to{kFaceMinusX, 4.5f};  // about 8 units wide
  const int paint = w.material("Body_Paint", kPaint), glass = w.material("Window_Glass", kGlass);
  const int tyre = w.material("Tyre", kRubber), rim = w.material("Alloy", kMetal);
  const int seat = w.material("Seat_Leather", kSeatColour), plate = w.material("Plate", kPlateColour);
  const int root = w.node("Sedan", -1);
  w.node("Shell", w.mesh("Shell", {{lowerBody(40, 3, false), paint}, {openCabin(), paint}}, to), root);
  // Windows: thin panes in the cabin's openings, the windscreen and the rear window.
  w.node("Window_Left", w.mesh("Window_Left", {{box({0.72f, 0.95f, -0.75f}, {0.745f, 1.30f, 0.35f}), glass}}, to), root);
  w.node("Window_Right", w.mesh("Window_Right", {{box({-0.745f, 0.95f, -0.75f}, {-0.72f, 1.30f, 0.35f}), glass}}, to), root);
  w.node("Windscreen", w.mesh("Windscreen", {{box({-0.6f, 0.95f, 0.62f}, {0.6f, 1.25f, 0.66f}), glass}}, to), root);
  w.node("Rear_Window", w.mesh("Rear_Window", {{box({-0.6f, 0.95f, -1.13f}, {0.6f, 1.25f, -1.09f}), glass}}, to), root);
  // Seats inside the cabin; the plates on the bumpers.
  for (const float x : {0.4f, -0.4f}) {
    w.node("Seat", w.mesh("Seat", {{box({x - 0.22f, 0.40f, -0.35f}, {x + 0.22f, 1.05f, 0.15f}), seat}}, to), root);
  }
  w.node("Seat_Rear", w.mesh("Seat_Rear", {{box({-0.65f, 0.40f, -1.05f}, {0.65f, 0.95f, -0.65f}), seat}}, to), root);
  w.node("Plate_Front", w.mesh("Plate_Front", {{box({-0.26f, 0.45f, 2.14f}, {0.26f, 0.57f, 2.16f}), plate}}, to), root);
  w.node("Plate_Rear", w.mesh("Plate_Rear", {{box({-0.26f, 0.55f, -2.16f}, {0.26f, 0.67f, -2.14f}), plate}}, to), root);
  // All four tyres in one primitive; each rim a mesh of its own.
  std::vector<Shape> tyres;
  for (const glm::vec3& c : kWheelCentres) tyres.push_back(moved(cylinder(kWheelRadius, kWheelWidth, 24), c));
  w.node("Tyres", w.mesh("Tyres", {{merged(tyres), tyre}}, to), root);
  for (int i = 0; i < 4; ++i) {
    const Shape hub = moved(cylinder(0.2f, kWheelWidth + 0.01f, 16), kWheelCentres[i]);
    w.node("Rim." + std::to_string(i), w.mesh("Rim." + std::to_string(i), {{hub, rim}}, to), root);
  }
}

void mirrored(Writer& w) {
  const Transform to{glm::mat3(1.0f), 1.0f};
  const int paint = w.material("paint", kPaint, w.checkerTexture()), glass = w.material("glass", kGlass);
  const int rubber = w.material("tyre", kRubber), metal = w.material("rim", kMetal);
  const int half = w.mesh("half", {{lowerBody(40, 3, true), paint}, {cabin(3, true), glass}}, to);
  w.node("body_left", half);
  w.node("body_right", half, -1, glm::vec3(0.0f), glm::vec3(-1.0f, 1.0f, 1.0f));
  // The left wheels are modelled; the right ones are the same nodes mirrored.
  const int wheel = w.mesh("wheel", {{cylinder(kWheelRadius, kWheelWidth, 24), rubber}, {cylinder(0.2f, kWheelWidth + 0.01f, 16), metal}}, to);
  using vocab::Wheel, vocab::kWheelNames;
  w.node(kWheelNames[Wheel::FrontLeft], wheel, -1, kWheelCentres[0]);
  w.node(kWheelNames[Wheel::FrontRight], wheel, -1, kWheelCentres[1], glm::vec3(-1.0f, 1.0f, 1.0f));
  w.node(kWheelNames[Wheel::RearLeft], wheel, -1, kWheelCentres[2]);
  w.node(kWheelNames[Wheel::RearRight], wheel, -1, kWheelCentres[3], glm::vec3(-1.0f, 1.0f, 1.0f));
}

}  // namespace

const std::vector<ExportCar>& exportCars() {
  static const std::vector<ExportCar> cars{{ExportKind::FacingPlusX, "facing_plus_x"},
                                           {ExportKind::Centimetres, "centimetres"},
                                           {ExportKind::LowPoly, "low_poly"},
                                           {ExportKind::Detailed, "detailed"},
                                           {ExportKind::Mirrored, "mirrored"},
                                           {ExportKind::LowFlat, "low_flat"}};
  return cars;
}

bool writeBoxCar(const glm::vec3& size, const std::string& path) {
  Writer writer;
  const glm::vec3 h = 0.5f * size;
  writer.node("Box", writer.mesh("Box", {{box({-h.x, 0.0f, -h.z}, {h.x, size.y, h.z}), writer.material("Material", kPaint)}}, {}));
  return writer.write(path);
}

bool writeExportCar(ExportKind kind, const std::string& path) {
  Writer writer;
  switch (kind) {
    case ExportKind::FacingPlusX: facingPlusX(writer); break;
    case ExportKind::Centimetres: centimetres(writer); break;
    case ExportKind::LowPoly: lowPoly(writer); break;
    case ExportKind::Detailed: detailed(writer); break;
    case ExportKind::Mirrored: mirrored(writer); break;
    case ExportKind::LowFlat: lowFlat(writer); break;
  }
  return writer.write(path);
}

}  // namespace crumple::tools
