#include "car_model_file.hpp"

#include "gltf_buffers.hpp"

#include <tiny_gltf.h>

#include <glm/common.hpp>

#include <cstring>

namespace crumple::tools {

// Clear-coated paint (dielectric, smooth), dark tinted glass, polished metal for trim and rims,
// rubber, black plastic, and lamps that glow a little by themselves.
const std::array<CarMaterialLook, kCarMaterialCount> kCarMaterialLooks{{
    {"paint", {0.92f, 0.92f, 0.92f, 1.0f}, 0.0f, 0.25f, {0.0f, 0.0f, 0.0f}},
    {"paint_stripe", {0.92f, 0.92f, 0.92f, 1.0f}, 0.0f, 0.25f, {0.0f, 0.0f, 0.0f}},
    {"glass", {0.05f, 0.07f, 0.09f, 1.0f}, 0.0f, 0.05f, {0.0f, 0.0f, 0.0f}},
    {"chrome", {0.80f, 0.80f, 0.82f, 1.0f}, 1.0f, 0.15f, {0.0f, 0.0f, 0.0f}},
    {"rubber", {0.035f, 0.035f, 0.035f, 1.0f}, 0.0f, 0.90f, {0.0f, 0.0f, 0.0f}},
    {"plastic", {0.02f, 0.02f, 0.025f, 1.0f}, 0.0f, 0.60f, {0.0f, 0.0f, 0.0f}},
    {"headlight", {0.90f, 0.92f, 0.95f, 1.0f}, 0.0f, 0.05f, {0.55f, 0.55f, 0.50f}},
    {"taillight", {0.60f, 0.02f, 0.02f, 1.0f}, 0.0f, 0.10f, {0.45f, 0.0f, 0.0f}},
    // Dark, but light enough that the shapes under a torn-off bonnet show. The bay sits in the
    // bonnet's shadow, where the sky's ambient alone leaves the underbody near-black: a faint glow
    // of its own keeps its shadowed side grey, as the bare-metal back faces are.
    {"engine", {0.42f, 0.42f, 0.43f, 1.0f}, 0.3f, 0.45f, {0.0f, 0.0f, 0.0f}},
    {"underbody", {0.22f, 0.22f, 0.23f, 1.0f}, 0.0f, 0.60f, {0.05f, 0.05f, 0.05f}},
}};

namespace {

using warp::SurfaceMesh;

void appendPrimitive(tinygltf::Model& model, const CarPrimitive& primitive, tinygltf::Primitive& out) {
  const SurfaceMesh& mesh = primitive.mesh;
  out.mode = TINYGLTF_MODE_TRIANGLES;
  out.attributes["POSITION"] = appendAccessor(model, mesh.positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                              TINYGLTF_TARGET_ARRAY_BUFFER);
  setPositionBounds(model.accessors.back(), mesh.positions);
  out.attributes["NORMAL"] = appendAccessor(model, mesh.normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                            TINYGLTF_TARGET_ARRAY_BUFFER);
  out.attributes["TEXCOORD_0"] = appendAccessor(model, mesh.uvs, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2,
                                                TINYGLTF_TARGET_ARRAY_BUFFER);
  out.indices = appendAccessor(model, mesh.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                               TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  out.material = static_cast<int>(primitive.material);

}

tinygltf::Model carModel(const CarAsset& car) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "crumple make_car_model";
  model.buffers.emplace_back();

  for (const CarMaterialLook& look : kCarMaterialLooks) {
    tinygltf::Material material;
    material.name = look.name;
    material.pbrMetallicRoughness.baseColorFactor.assign(look.baseColour.begin(), look.baseColour.end());
    material.pbrMetallicRoughness.metallicFactor = look.metallic;
    material.pbrMetallicRoughness.roughnessFactor = look.roughness;
    material.emissiveFactor.assign(look.emissive.begin(), look.emissive.end());
    model.materials.push_back(material);
  }

  model.scenes.emplace_back();
  for (const CarNode& part : car.nodes) {
    if (part.primitives.empty()) continue;  // a style without that part (never for the names the loader needs)
    tinygltf::Mesh mesh;
    mesh.name = part.name;
    for (const CarPrimitive& primitive : part.primitives) {
      if (primitive.mesh.indices.empty()) continue;
      tinygltf::Primitive out;
      appendPrimitive(model, primitive, out);
      mesh.primitives.push_back(out);
    }
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = part.name;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    if (part.translation != glm::vec3(0.0f)) node.translation = {part.translation.x, part.translation.y, part.translation.z};
    model.nodes.push_back(node);
    model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  model.defaultScene = 0;
  return model;
}

}  // namespace

bool writeCarModel(const CarAsset& car, const std::string& path) {
  const tinygltf::Model model = carModel(car);
  tinygltf::TinyGLTF writer;
  return writer.WriteGltfSceneToFile(&model, path, /*embedImages=*/true, /*embedBuffers=*/true,
                                     /*prettyPrint=*/false, /*writeBinary=*/true);
}

}  // namespace crumple::tools
