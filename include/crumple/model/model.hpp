#pragma once
// Car body models from glTF 2.0 (.glb or .gltf), loaded with tinygltf and validated.
// Uses no Ogre: the headless game, tests and the fuzz target load models through this alone.
#include "crumple/warp/warp.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace crumple::model {

// A malformed or unreadable model. what() is one line: "<path>: <reason>".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Limits of what a car model may be, checked before the work they bound is done (docs/CONTRACT.md).
inline constexpr size_t kMaxModelFileBytes = size_t(1) << 30;  // the model file, and each file it refers to
inline constexpr int kMaxNodeDepth = 64;                       // nodes nested in one another
inline constexpr size_t kMaxMeshInstances = 4096;              // nodes drawing a mesh

// Decoded RGBA8 image of a material's base-colour texture.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4
};

// A run of the index buffer drawn with one material (glTF metallic-roughness; defaults as glTF's).
struct ModelPart {
  uint32_t firstIndex = 0;
  uint32_t indexCount = 0;
  glm::vec4 baseColour{1.0f};  // linear RGBA factor
  int image = -1;              // index into CarModel::images, -1 for none
  // Names as the file gives them (any may be empty); wheels and the car's front are found by them.
  std::string node;      // the drawing node and its ancestors, root first, '/'-separated
  std::string mesh;      // the glTF mesh
  std::string material;  // the glTF material: the renderer tints "paint" ones with the livery
  float metallic = 1.0f;       // 0..1
  float roughness = 1.0f;      // 0..1
  glm::vec3 emissive{0.0f};    // linear RGB
};

// One of the model's own wheels, taken out of the body: its triangles in car-local axes around
// the wheel centre (so the physics wheel's pose places and spins it), with their materials.
struct WheelModel {
  warp::SurfaceMesh mesh;
  std::vector<ModelPart> parts;
};

// A level of detail of the body (model/lod.hpp): a simplified copy of its triangles on the body's
// own vertices, so that whatever is drawn on the body (a dent, a crush) shows on it as it is.
struct LodLevel {
  std::vector<uint32_t> indices;  // triangle list into the body's vertices
  std::vector<ModelPart> parts;   // the model's parts, in its order, each with its run of `indices`
  uint32_t vertices = 0;          // distinct vertices the level's triangles use
  float error = 0.0f;             // m, how far its surface may lie from the full detail's (the simplifier's bound)
};

// One body: every triangle primitive of the scene, node transforms baked into car-local space,
// in a single vertex array (so one deformable body covers the whole shell).
// After fitCar (car_fit.hpp) the body is in the fitted car's frame and the wheels are apart.
struct CarModel {
  std::string path;
  warp::SurfaceMesh mesh;
  std::vector<ModelPart> parts;
  std::vector<Image> images;
  std::vector<WheelModel> wheels;  // front-left, front-right, rear-left, rear-right; empty: none of its own
  std::vector<LodLevel> levels;    // simplified levels, coarser one by one (full detail is `mesh`); made last
};

// Loads and validates; throws ModelError naming the file and the reason for a missing file, a file
// that is not glTF, missing buffers, accessors of the wrong type or count, indices out of range,
// non-finite positions, recursive or missing nodes, nodes nested deeper than kMaxNodeDepth or more
// than kMaxMeshInstances nodes drawing meshes, or no triangles. Normals are generated when absent.
CarModel loadCarModel(const std::string& path);

}  // namespace crumple::model
