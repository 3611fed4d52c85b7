#pragma once
// Writes a generated car as binary glTF (.glb) the way media/*.glb are made: a flat list of named
// nodes (car_shape.hpp), one mesh per node with one triangle primitive per material, FLOAT
// POSITION (with min/max), NORMAL and TEXCOORD_0, UNSIGNED_INT indices, and metallic-roughness
// materials named after what they are (paint, stripe, glass, chrome, rubber, plastic, headlight,
// taillight).
#include "car_shape.hpp"

#include <array>
#include <string>

namespace crumple::tools {

// A glTF metallic-roughness material.
struct CarMaterialLook {
  const char* name;
  std::array<float, 4> baseColour;  // linear RGBA
  float metallic;
  float roughness;
  std::array<float, 3> emissive;    // linear RGB
};

// Indexed by CarMaterial. The paint is near white, so each car's livery tints it.
extern const std::array<CarMaterialLook, kCarMaterialCount> kCarMaterialLooks;

// False when the file cannot be written.
bool writeCarModel(const CarAsset& car, const std::string& path);

}  // namespace crumple::tools
