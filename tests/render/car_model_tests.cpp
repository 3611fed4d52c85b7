// The generated cars (tools/car_shape, tools/car_model_file) and the media/*.glb made from them: sized
// like the physics car, built like an asset (named parts, wheels, metallic-roughness materials),
// and valid glTF by the Khronos validator's core rules (the validator itself runs in the
// gltf_validator test when node and the npm package are there).
#include "car_model_file.hpp"
#include "car_shape.hpp"
#include "crumple/model/model.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using crumple::model::CarModel;
using crumple::tools::BodyStyle;
using crumple::tools::CarAsset;
using crumple::tools::CarNode;
using crumple::tools::CarPrimitive;
using nlohmann::json;

constexpr float kGroundY = -0.75f;  // car-local: the chassis box centre is 0.75 m above the ground

bool isWheel(const CarNode& node) { return node.name.rfind("wheel_", 0) == 0; }
bool isMirror(const CarNode& node) { return node.name.rfind("mirror_", 0) == 0; }

struct Bounds {
  glm::vec3 low{1e9f}, high{-1e9f};
  void add(const glm::vec3& p) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
};

TEST(GeneratedCar, RoundTripsThroughGlbWithItsMaterials) {
  const fs::path dir = fs::temp_directory_path() / ("crumple_car_tests_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const CarAsset car = crumple::tools::makeCar(BodyStyle::Sedan, 5000);
  const std::string path = (dir / "car.glb").string();
  ASSERT_TRUE(crumple::tools::writeCarModel(car, path));
  const CarModel model = crumple::model::loadCarModel(path);
  EXPECT_EQ(model.mesh.positions.size(), car.vertexCount());
  size_t primitives = 0;
  for (const CarNode& node : car.nodes) primitives += node.primitives.size();
  ASSERT_EQ(model.parts.size(), primitives);
  std::map<std::string, int> partsPerMaterial;
  for (const crumple::model::ModelPart& part : model.parts) {
    ++partsPerMaterial[part.material];
    const auto look = std::find_if(crumple::tools::kCarMaterialLooks.begin(), crumple::tools::kCarMaterialLooks.end(),
                                   [&](const auto& l) { return part.material == l.name; });
    ASSERT_NE(look, crumple::tools::kCarMaterialLooks.end()) << part.material;
    EXPECT_FLOAT_EQ(part.metallic, look->metallic) << part.material;
    EXPECT_FLOAT_EQ(part.roughness, look->roughness) << part.material;
    EXPECT_FLOAT_EQ(part.baseColour.r, look->baseColour[0]) << part.material;
    EXPECT_FLOAT_EQ(part.emissive.r, look->emissive[0]) << part.material;
  }
  for (const char* name : {"paint", "glass", "chrome", "rubber", "headlight", "taillight", "engine", "underbody"})
    EXPECT_GT(partsPerMaterial[name], 0) << name;
  EXPECT_EQ(partsPerMaterial["rubber"], 4) << "one tyre per wheel";
  fs::remove_all(dir);
}

TEST(GeneratedCar, MeetsItsVertexTargetsWithUnitNormals) {
  for (const int target : {60000, 240000}) {
    const CarAsset car = crumple::tools::makeCar(BodyStyle::Hatchback, target);
    EXPECT_GE(car.bodyVertexCount(), size_t(target));
    EXPECT_LE(car.bodyVertexCount(), size_t(1.15 * target));
    for (const CarNode& node : car.nodes)
      for (const CarPrimitive& primitive : node.primitives) {
        const auto& mesh = primitive.mesh;
        ASSERT_EQ(mesh.normals.size(), mesh.positions.size()) << node.name;
        ASSERT_EQ(mesh.uvs.size(), mesh.positions.size()) << node.name;
        for (const glm::vec3& n : mesh.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f) << node.name;
        for (uint32_t index : mesh.indices) ASSERT_LT(index, mesh.positions.size()) << node.name;
      }
  }
}

// Every style is the physics car: the chassis box (0.9 x 0.4 x 2.1 m half extents) inside a body of a
// compact car's size, wheels where the hinges are.
TEST(GeneratedCar, EveryStyleFitsThePhysicsCar) {
  const crumple::tools::WheelLayout wheels;
  for (const BodyStyle style : {BodyStyle::Hatchback, BodyStyle::Sedan, BodyStyle::Pickup}) {
    const CarAsset car = crumple::tools::makeCar(style, 8000);
    Bounds body, waist;
    for (const CarNode& node : car.nodes) {
      if (isWheel(node) || isMirror(node)) continue;
      for (const CarPrimitive& primitive : node.primitives)
        for (const glm::vec3& p : primitive.mesh.positions) {
          body.add(p);
          if (std::abs(p.z) < 0.3f) waist.add(p);
        }
    }
    const glm::vec3 size = body.high - body.low;
    EXPECT_GT(size.z, 4.15f);
    EXPECT_LT(size.z, 4.40f);
    EXPECT_NEAR(size.x, 1.79f, 0.03f);
    EXPECT_GT(body.high.y - kGroundY, 1.40f);
    EXPECT_LT(body.high.y - kGroundY, 1.52f);
    EXPECT_GT(body.low.y - kGroundY, 0.12f) << "ground clearance";
    EXPECT_GT(waist.high.x, 0.88f) << "the body's sides reach the box's";
    EXPECT_GT(body.high.z, 2.10f);
    EXPECT_LT(body.low.z, -2.05f);
    int wheelCount = 0;
    for (const CarNode& node : car.nodes) {
      if (!isWheel(node)) continue;
      ++wheelCount;
      EXPECT_NEAR(std::abs(node.translation.x), wheels.lateral, 1e-6f) << node.name;
      EXPECT_NEAR(node.translation.y, wheels.centreY, 1e-6f) << node.name;
      // wheel_fl: front (f) or rear (r), then left (+X) or right.
      EXPECT_NEAR(node.translation.z, node.name[6] == 'f' ? wheels.frontZ : wheels.rearZ, 1e-6f) << node.name;
      EXPECT_EQ(node.translation.x > 0.0f, node.name[7] == 'l') << node.name;
      float radius = 0.0f;
      for (const glm::vec3& p : node.primitives.at(0).mesh.positions) radius = std::max(radius, std::hypot(p.y, p.z));
      EXPECT_NEAR(radius, wheels.radius, 1e-3f) << node.name;
    }
    EXPECT_EQ(wheelCount, 4);
  }
}

// Under the bonnet of every style: an engine block and the dark radiator, bulkhead, inner wings and
// floor, in the body node (they stay when panels come off, and dent with the body), between the
// wheel wells, under the bonnet and above the underside, so none pokes through the shell.
TEST(GeneratedCar, HasAnEngineBayAndFloorUnderThePanels) {
  using crumple::tools::CarMaterial;
  for (const BodyStyle style : {BodyStyle::Hatchback, BodyStyle::Sedan, BodyStyle::Pickup}) {
    const CarAsset car = crumple::tools::makeCar(style, 8000);
    Bounds hood, shell, inside;
    std::vector<glm::vec3> hoodPoints, insidePoints;
    size_t engine = 0, underbody = 0;
    for (const CarNode& node : car.nodes)
      for (const CarPrimitive& primitive : node.primitives) {
        const bool under = primitive.material == CarMaterial::Engine || primitive.material == CarMaterial::Underbody;
        EXPECT_TRUE(!under || node.name == "body") << node.name;
        for (const glm::vec3& p : primitive.mesh.positions) {
          if (under) inside.add(p), insidePoints.push_back(p);
          else if (node.name == "hood") hood.add(p), hoodPoints.push_back(p);
          else if (!isWheel(node) && !isMirror(node)) shell.add(p);
        }
        (primitive.material == CarMaterial::Engine ? engine : underbody) += under ? primitive.mesh.positions.size() : 0;
      }
    EXPECT_GT(engine, 50u);
    EXPECT_GT(underbody, 200u);
    EXPECT_LT(engine + underbody, 2500u) << "a small share of the vertices";
    EXPECT_LT(inside.high.x, 0.60f) << "inside the wheel wells";
    EXPECT_GT(inside.low.x, -0.60f);
    float clearance = 1.0f;  // of the bonnet above what lies under it
    for (const glm::vec3& p : insidePoints)
      for (const glm::vec3& h : hoodPoints)
        if (std::abs(h.x - p.x) < 0.05f && std::abs(h.z - p.z) < 0.05f) clearance = std::min(clearance, h.y - p.y);
    EXPECT_GT(clearance, 0.02f) << "under the bonnet";
    EXPECT_GT(inside.low.y, shell.low.y + 0.02f) << "above the underside";
    EXPECT_GT(inside.high.z, hood.low.z + 0.5f) << "reaching into the bay";
  }
}

// Parts are cut from one smooth shell: where two parts (or two materials) meet, their vertices
// coincide and carry the same normal, so the warp's welding keeps the seams shut and the panels meet
// without a shading step. (Away from the wheels a wheel well's wall has no height, so two rows of
// vertices coincide there with normals from different neighbours: within about a degree.)
TEST(GeneratedCar, PartsMeetWithTheSameNormals) {
  const CarAsset car = crumple::tools::makeCar(BodyStyle::Hatchback, 20000);
  struct Seen {
    glm::vec3 normal;
    const CarPrimitive* primitive;
  };
  std::map<std::tuple<float, float, float>, Seen> seen;
  size_t shared = 0;
  for (const CarNode& node : car.nodes) {
    if (isWheel(node) || isMirror(node)) continue;
    for (const CarPrimitive& primitive : node.primitives)
      for (size_t i = 0; i < primitive.mesh.positions.size(); ++i) {
        const glm::vec3& p = primitive.mesh.positions[i];
        const auto [known, inserted] = seen.try_emplace({p.x, p.y, p.z}, Seen{primitive.mesh.normals[i], &primitive});
        if (inserted || known->second.primitive == &primitive) continue;
        ++shared;
        ASSERT_LT(glm::distance(known->second.normal, primitive.mesh.normals[i]), 0.02f) << node.name;
      }
  }
  EXPECT_GT(shared, 1000u);
}

// ---- media/*.glb against the validator's core rules ----------------------------------------------

struct Glb {
  json doc;
  std::vector<unsigned char> bin;
};

Glb readGlb(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto word = [&](size_t at) {
    uint32_t value = 0;
    std::memcpy(&value, bytes.data() + at, 4);
    return value;
  };
  Glb glb;
  if (bytes.size() < 20 || word(0) != 0x46546C67u || word(4) != 2 || word(8) != bytes.size()) {
    ADD_FAILURE() << path << ": not a glTF 2.0 binary of its declared length";
    return glb;
  }
  const uint32_t jsonLength = word(12);
  EXPECT_EQ(word(16), 0x4E4F534Au) << "first chunk is JSON";
  glb.doc = json::parse(bytes.begin() + 20, bytes.begin() + 20 + jsonLength);
  const size_t binAt = 20 + jsonLength;
  if (binAt + 8 <= bytes.size()) {
    EXPECT_EQ(word(binAt + 4), 0x004E4942u) << "second chunk is BIN";
    glb.bin.assign(bytes.begin() + long(binAt + 8), bytes.begin() + long(binAt + 8 + word(binAt)));
  }
  return glb;
}

// The floats of a FLOAT accessor (checked against its view and buffer) — n components per element.
std::vector<float> floats(const Glb& glb, int index, int components) {
  const json& accessor = glb.doc["accessors"][size_t(index)];
  EXPECT_EQ(accessor["componentType"], 5126);
  const json& view = glb.doc["bufferViews"][size_t(accessor["bufferView"].get<int>())];
  const size_t offset = view.value("byteOffset", 0) + accessor.value("byteOffset", 0);
  const size_t count = accessor["count"].get<size_t>() * size_t(components);
  EXPECT_LE(accessor.value("byteOffset", 0) + count * 4, view["byteLength"].get<size_t>());
  EXPECT_LE(view.value("byteOffset", 0) + view["byteLength"].get<size_t>(), glb.bin.size());
  EXPECT_EQ(offset % 4, 0u) << "aligned";
  std::vector<float> out(count);
  std::memcpy(out.data(), glb.bin.data() + offset, count * 4);
  return out;
}

std::vector<uint32_t> indices(const Glb& glb, int index) {
  const json& accessor = glb.doc["accessors"][size_t(index)];
  EXPECT_EQ(accessor["componentType"], 5125);
  const json& view = glb.doc["bufferViews"][size_t(accessor["bufferView"].get<int>())];
  const size_t count = accessor["count"].get<size_t>();
  EXPECT_LE(view.value("byteOffset", 0) + view["byteLength"].get<size_t>(), glb.bin.size());
  std::vector<uint32_t> out(count);
  std::memcpy(out.data(), glb.bin.data() + view.value("byteOffset", 0) + accessor.value("byteOffset", 0), count * 4);
  return out;
}

class MediaCar : public ::testing::TestWithParam<std::pair<const char*, size_t>> {};

TEST_P(MediaCar, IsBuiltLikeAnAssetAndValid) {
  const auto [name, minimumBodyVertices] = GetParam();
  const Glb glb = readGlb(std::string(CRUMPLE_MEDIA_DIR) + "/" + name + ".glb");
  const json& doc = glb.doc;
  ASSERT_FALSE(doc.is_null());
  EXPECT_EQ(doc["asset"]["version"], "2.0");

  // At least five metallic-roughness materials, factors in range.
  ASSERT_GE(doc["materials"].size(), 5u);
  for (const json& material : doc["materials"]) {
    ASSERT_TRUE(material.contains("pbrMetallicRoughness")) << material.dump();
    const json& pbr = material["pbrMetallicRoughness"];
    for (const char* factor : {"metallicFactor", "roughnessFactor"}) {
      const double value = pbr.value(factor, 1.0);
      EXPECT_GE(value, 0.0);
      EXPECT_LE(value, 1.0);
    }
    for (const json& c : pbr["baseColorFactor"]) EXPECT_TRUE(c.get<double>() >= 0.0 && c.get<double>() <= 1.0);
  }

  // Every conventional name on exactly one node; every scene node exists; meshes are used.
  std::map<std::string, int> names;
  for (const json& node : doc["nodes"]) ++names[node.value("name", "")];
  for (const char* required : crumple::tools::kCarNodeNames) EXPECT_EQ(names[required], 1) << required;
  for (const json& root : doc["scenes"][0]["nodes"]) EXPECT_LT(root.get<size_t>(), doc["nodes"].size());

  size_t bodyVertices = 0;
  for (const json& node : doc["nodes"]) {
    const std::string nodeName = node.value("name", "");
    const json& mesh = doc["meshes"][node["mesh"].get<size_t>()];
    for (const json& primitive : mesh["primitives"]) {
      EXPECT_EQ(primitive.value("mode", 4), 4);
      EXPECT_LT(primitive["material"].get<size_t>(), doc["materials"].size());
      const int positionIndex = primitive["attributes"]["POSITION"];
      const json& positionAccessor = doc["accessors"][size_t(positionIndex)];
      const std::vector<float> positions = floats(glb, positionIndex, 3);
      const size_t vertices = positions.size() / 3;
      if (nodeName.rfind("wheel_", 0) != 0) bodyVertices += vertices;
      // POSITION min and max are required and must be the data's.
      ASSERT_TRUE(positionAccessor.contains("min") && positionAccessor.contains("max"));
      for (int axis = 0; axis < 3; ++axis) {
        float low = 1e30f, high = -1e30f;
        for (size_t v = 0; v < vertices; ++v) {
          low = std::min(low, positions[v * 3 + size_t(axis)]);
          high = std::max(high, positions[v * 3 + size_t(axis)]);
        }
        EXPECT_EQ(positionAccessor["min"][size_t(axis)].get<float>(), low);
        EXPECT_EQ(positionAccessor["max"][size_t(axis)].get<float>(), high);
      }
      const std::vector<float> normals = floats(glb, primitive["attributes"]["NORMAL"], 3);
      ASSERT_EQ(normals.size(), positions.size());
      for (size_t v = 0; v < vertices; ++v) {
        const float length = std::sqrt(normals[3 * v] * normals[3 * v] + normals[3 * v + 1] * normals[3 * v + 1] +
                                       normals[3 * v + 2] * normals[3 * v + 2]);
        ASSERT_NEAR(length, 1.0f, 5e-4f) << nodeName << " normal " << v;  // the validator's ACCESSOR_NON_UNIT
      }
      EXPECT_EQ(floats(glb, primitive["attributes"]["TEXCOORD_0"], 2).size(), 2 * vertices);
      const std::vector<uint32_t> corners = indices(glb, primitive["indices"]);
      EXPECT_EQ(corners.size() % 3, 0u);
      for (uint32_t corner : corners) ASSERT_LT(corner, vertices) << nodeName;
    }
  }
  EXPECT_GE(bodyVertices, minimumBodyVertices);
}

INSTANTIATE_TEST_SUITE_P(Media, MediaCar,
                         ::testing::Values(std::pair{"car", size_t(60000)}, std::pair{"car_hi", size_t(240000)},
                                           std::pair{"sedan", size_t(60000)}, std::pair{"pickup", size_t(60000)}),
                         [](const auto& info) { return std::string(info.param.first); });

}  // namespace
