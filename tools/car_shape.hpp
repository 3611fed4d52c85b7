#pragma once
// The procedural cars that make_car_model writes to media/: a modern compact body in one of three
// styles, built like an artist's asset — named parts that can come off, wheels with tyre and rim,
// and a material per surface kind.
//
// Car-local frame (the physics chassis frame): metres, +X left, +Y up, +Z forward, origin at the
// centre of the chassis box (PhysicsSettings' chassisHalfExtents 0.9 x 0.4 x 2.1 m, 0.75 m above
// the ground). The body spans the box's length and width, its sills and bumpers reach below the
// box and its cabin rises above it, as a real car's do; the wheels stand where physics puts them.
#include "crumple/vocab.hpp"
#include "crumple/warp/warp.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <string>
#include <vector>

namespace crumple::tools {

enum class BodyStyle { Hatchback, Sedan, Pickup };

// The car's materials, in the order the .glb lists them (car_model_file.cpp gives each its
// metallic-roughness values). Stripe is the livery's second colour.
// Engine and Underbody are what lies under the panels: the cast engine block, and the dark-painted
// radiator, bulkhead, inner wings and floor.
enum class CarMaterial { Paint, Stripe, Glass, Chrome, Rubber, Plastic, Headlight, Taillight, Engine, Underbody };
inline constexpr int kCarMaterialCount = 10;

// Where the wheels are (car-local, m): the physics vehicle's hinge anchors at rest.
struct WheelLayout {
  float radius = 0.335f;        // tyre, m (physics wheelRadius 0.34)
  float width = 0.22f;          // tyre tread, m
  float rimRadius = 0.235f;     // m: an 18-inch rim
  float lateral = 0.80f;        // |x| of the wheel centres
  float centreY = -0.41f;       // 0.34 m above the ground, which is at y = -0.75
  float frontZ = 1.30f;
  float rearZ = -1.25f;
};

struct CarPrimitive {
  CarMaterial material = CarMaterial::Paint;
  warp::SurfaceMesh mesh;  // node-local positions, unit normals, UVs
};

struct CarNode {
  std::string name;
  glm::vec3 translation{0.0f};  // the node's only transform; right-hand parts are mirrored geometry
  std::vector<CarPrimitive> primitives;
};

// Nodes named as users' cars name them (the loader's conventions): body, front_bumper,
// rear_bumper, hood, boot, door_fl, door_fr, door_rl, door_rr, mirror_l, mirror_r, and
// wheel_fl, wheel_fr, wheel_rl, wheel_rr centred on their axles (tyre and rim primitives).
struct CarAsset {
  std::vector<CarNode> nodes;
  size_t vertexCount() const;
  size_t bodyVertexCount() const;  // every node but the wheels: what deforms
};

// The names every generated car uses, each by exactly one node: "body", then the parts
// (vocab::kPartNames), then the wheels (vocab::kWheelNames), in the vocabulary's order.
inline constexpr size_t kCarNodes = 1 + vocab::kPartKinds + vocab::kWheels;
extern const std::array<const char*, kCarNodes> kCarNodeNames;
constexpr size_t partNode(vocab::PartKind part) { return 1 + size_t(part); }
constexpr size_t wheelNode(vocab::Wheel wheel) { return 1 + vocab::kPartKinds + size_t(wheel); }

// targetVertices is met or exceeded (by at most ~10 %) by the parts that deform, the wheels come
// on top. Throws std::invalid_argument below 2 000.
CarAsset makeCar(BodyStyle style, int targetVertices, const WheelLayout& wheels = {});

}  // namespace crumple::tools
