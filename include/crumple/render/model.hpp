#pragma once
// Car body models from glTF 2.0 (.glb or .gltf), loaded with tinygltf and validated.
// Uses no Ogre: the headless game, tests and the fuzz target load models through this alone.
#include "crumple/warp/warp.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace crumple::render {

// A malformed or unreadable model. what() is one line: "<path>: <reason>".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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
  std::string material;        // the glTF material's name: the renderer tints "paint" ones with the livery
  float metallic = 1.0f;       // 0..1
  float roughness = 1.0f;      // 0..1
  glm::vec3 emissive{0.0f};    // linear RGB
};

// One body: every triangle primitive of the scene, node transforms baked into car-local space,
// in a single vertex array (so one deformable body covers the whole shell).
struct CarModel {
  std::string path;
  warp::SurfaceMesh mesh;
  std::vector<ModelPart> parts;
  std::vector<Image> images;
};

// Loads and validates; throws ModelError naming the file and the reason for a missing file, a file
// that is not glTF, missing buffers, accessors of the wrong type or count, indices out of range,
// non-finite positions, recursive or missing nodes, or no triangles. Normals are generated when absent.
CarModel loadCarModel(const std::string& path);

// Scales and offsets the model so that its bounds fill a car of the given half extents (m) centred
// on the origin (+Y up, +Z forward). A model already in car-local metres is left as is: its length
// within 2 % of the box's, centred in X and Z, no wider than 1.25 box widths (mirrors and wheels
// stick out), and its bottom at or below the box's but less than a box height below it (sills,
// bumpers and wheels hang below a chassis box).
// Pass the physics chassis box: the scale is uniform (proportions and normals kept) and makes the
// footprint fit 2*x by 2*z, centred in X and Z, with the bottom at -y; the cabin then rises above
// the box as far as the model's proportions say. media/*.glb are made in PhysicsSettings' chassis
// frame and are left untouched.
void fitToChassis(CarModel& model, const glm::vec3& halfExtents);

}  // namespace crumple::render
