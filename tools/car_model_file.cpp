#include "car_model_file.hpp"
#include "gltf_buffers.hpp"

#include <tiny_gltf.h>

namespace crumple::tools {
namespace {

using warp::SurfaceMesh;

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
