#include "car_model_file.hpp"

#include <tiny_gltf.h>

#include <glm/common.hpp>

#include <cstring>

namespace crumple::tools {
namespace {

using warp::SurfaceMesh;

// Appends raw elements to the single buffer as a new buffer view and returns the view's index.
template <typename T>
int appendBufferView(tinygltf::Model& model, const std::vector<T>& elements, int target) {
  std::vector<unsigned char>& bytes = model.buffers[0].data;
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = bytes.size();
  view.byteLength = elements.size() * sizeof(T);
  view.target = target;
  bytes.resize(bytes.size() + view.byteLength);
  std::memcpy(bytes.data() + view.byteOffset, elements.data(), view.byteLength);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

template <typename T>
int appendAccessor(tinygltf::Model& model, const std::vector<T>& elements, int componentType, int type,
                   int target) {
  tinygltf::Accessor accessor;
  accessor.bufferView = appendBufferView(model, elements, target);
  accessor.componentType = componentType;
  accessor.type = type;
  accessor.count = elements.size();
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

// glTF requires min and max on POSITION accessors.
void setPositionBounds(tinygltf::Accessor& accessor, const std::vector<glm::vec3>& positions) {
  glm::vec3 low(positions.front()), high(positions.front());
  for (const glm::vec3& p : positions) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  accessor.minValues = {low.x, low.y, low.z};
  accessor.maxValues = {high.x, high.y, high.z};
}

tinygltf::Model carBodyModel(const SurfaceMesh& mesh) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "crumple make_car_model";
  model.buffers.emplace_back();

  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] = appendAccessor(model, mesh.positions, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                    TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
  setPositionBounds(model.accessors.back(), mesh.positions);
  primitive.attributes["NORMAL"] = appendAccessor(model, mesh.normals, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                  TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.attributes["TEXCOORD_0"] = appendAccessor(model, mesh.uvs, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                      TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.indices = appendAccessor(model, mesh.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                     TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);

  tinygltf::Material paint;
  paint.name = "paint";
  paint.pbrMetallicRoughness.baseColorFactor = {kPaintBaseColour, kPaintBaseColour, kPaintBaseColour, 1.0};
  paint.pbrMetallicRoughness.metallicFactor = 0.3;
  paint.pbrMetallicRoughness.roughnessFactor = 0.4;
  model.materials.push_back(paint);
  primitive.material = 0;

  tinygltf::Mesh body;
  body.name = "car_body";
  body.primitives.push_back(primitive);
  model.meshes.push_back(body);

  tinygltf::Node node;
  node.name = "car_body";
  node.mesh = 0;
  model.nodes.push_back(node);
  model.scenes.push_back({});
  model.scenes[0].nodes = {0};
  model.defaultScene = 0;
  return model;
}

}  // namespace

bool writeCarModel(const warp::SurfaceMesh& mesh, const std::string& path) {
  const tinygltf::Model model = carBodyModel(mesh);
  tinygltf::TinyGLTF writer;
  return writer.WriteGltfSceneToFile(&model, path, /*embedImages=*/true, /*embedBuffers=*/true,
                                     /*prettyPrint=*/false, /*writeBinary=*/true);
}

}  // namespace crumple::tools
