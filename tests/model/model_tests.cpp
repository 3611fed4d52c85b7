// The glTF car model loader (every bad kind of file is a one-line ModelError) and the procedural
// car body written to media/.
#include "car_model_file.hpp"
#include "crumple/model/model.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <stb_image_write.h>

#include <glm/geometric.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using crumple::model::CarModel;
using crumple::model::ModelError;
using crumple::model::loadCarModel;
using nlohmann::json;

constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;
constexpr int kLines = 1;

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t chunk = (bytes[i] << 16) | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) |
                           (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    for (size_t k = 0; k < 4; ++k) {
      text += i + k <= bytes.size() ? kAlphabet[(chunk >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return text;
}

template <typename T>
std::vector<unsigned char> bytesOf(const std::vector<T>& values) {
  std::vector<unsigned char> bytes(values.size() * sizeof(T));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

enum class Storage { BinFile, DataUri };

// A glTF document built as JSON plus one binary buffer, so tests can break any part of it.
struct GltfFile {
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<unsigned char> bin;

  int addAccessor(const std::vector<unsigned char>& data, int componentType, const std::string& type, size_t count) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", data.size()}});
    bin.insert(bin.end(), data.begin(), data.end());
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1},
                                {"componentType", componentType},
                                {"type", type},
                                {"count", count}});
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int addPositions(const std::vector<glm::vec3>& positions) {
    std::vector<float> flat;
    for (const glm::vec3& p : positions) flat.insert(flat.end(), {p.x, p.y, p.z});
    return addAccessor(bytesOf(flat), kFloat, "VEC3", positions.size());
  }
  // A mesh of one primitive, drawn by a new root node of scene 0; returns the node's index.
  int addMeshNode(const json& primitive) {
    doc["meshes"].push_back({{"primitives", json::array({primitive})}});
    doc["nodes"].push_back({{"mesh", doc["meshes"].size() - 1}});
    const int node = static_cast<int>(doc["nodes"].size()) - 1;
    doc["scenes"][0]["nodes"].push_back(node);
    doc["scene"] = 0;
    return node;
  }

  std::string write(const fs::path& file, Storage storage = Storage::BinFile) {
    const fs::path binFile = fs::path(file).replace_extension(".bin");
    const std::string uri = storage == Storage::BinFile ? binFile.filename().string()
                                                        : "data:application/octet-stream;base64," + base64(bin);
    doc["buffers"] = json::array({{{"byteLength", bin.size()}, {"uri", uri}}});
    if (storage == Storage::BinFile) std::ofstream(binFile, std::ios::binary).write(reinterpret_cast<const char*>(bin.data()), bin.size());
    std::ofstream(file) << doc.dump();
    return file.string();
  }
};

// A unit cube of 8 shared corners, triangles wound counter-clockwise seen from outside.
const std::vector<glm::vec3> kCubeCorners{{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                          {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
const std::vector<uint16_t> kCubeTriangles{0, 3, 2, 0, 2, 1, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                           3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};

// A single triangle with 16-bit indices.
GltfFile triangleFile() {
  GltfFile file;
  const int positions = file.addPositions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const int indices = file.addAccessor(bytesOf(std::vector<uint16_t>{0, 1, 2}), kUnsignedShort, "SCALAR", 3);
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}, {"indices", indices}});
  return file;
}

class ModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("crumple_model_tests_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Loading must fail with one line naming the file and containing the reason word.
  void expectModelError(const std::string& path, const std::string& reasonWord) {
    try {
      loadCarModel(path);
      ADD_FAILURE() << path << " loaded without error";
    } catch (const ModelError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(reasonWord), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }

  fs::path dir_;
};

TEST_F(ModelTest, ReadsBuffersFromDataUris) {
  const CarModel model = loadCarModel(triangleFile().write(dir_ / "embedded.gltf", Storage::DataUri));
  EXPECT_EQ(model.mesh.positions.size(), 3u);
  EXPECT_EQ(model.mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(ModelTest, AppliesTrsAndMatrixNodeTransforms) {
  GltfFile file = triangleFile();
  // Root: translate (10, 0, 0) then scale 2; child: rotate +90 degrees about Z, drawing the mesh.
  file.doc["nodes"][0].erase("mesh");
  file.doc["nodes"][0]["translation"] = {10, 0, 0};
  file.doc["nodes"][0]["scale"] = {2, 2, 2};
  file.doc["nodes"][0]["children"] = {1};
  const double half = std::sqrt(0.5);
  file.doc["nodes"].push_back({{"mesh", 0}, {"rotation", {0, 0, half, half}}});
  // A second root with a column-major matrix translating by (0, 0, 5).
  file.doc["nodes"].push_back({{"mesh", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}});
  file.doc["scenes"][0]["nodes"] = {0, 2};
  const CarModel model = loadCarModel(file.write(dir_ / "nodes.gltf"));
  ASSERT_EQ(model.mesh.positions.size(), 6u);
  // (1, 0, 0) -> rotated (0, 1, 0) -> scaled (0, 2, 0) -> translated (10, 2, 0).
  EXPECT_LT(glm::distance(model.mesh.positions[1], glm::vec3(10, 2, 0)), 1e-5f);
  EXPECT_LT(glm::distance(model.mesh.positions[4], glm::vec3(1, 0, 5)), 1e-5f);
  EXPECT_EQ(model.parts.size(), 2u);
  EXPECT_EQ(model.mesh.indices[3], 3u);
}

TEST_F(ModelTest, Reads8BitAnd16BitIndicesAndNonIndexedPrimitives) {
  GltfFile file;
  const int positions = file.addPositions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  const int bytes = file.addAccessor(bytesOf(std::vector<uint8_t>{0, 1, 2}), kUnsignedByte, "SCALAR", 3);
  const int shorts = file.addAccessor(bytesOf(std::vector<uint16_t>{1, 3, 2}), kUnsignedShort, "SCALAR", 3);
  const int ints = file.addAccessor(bytesOf(std::vector<uint32_t>{3, 2, 1}), kUnsignedInt, "SCALAR", 3);
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}, {"indices", bytes}});
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}, {"indices", shorts}});
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}, {"indices", ints}});
  file.addMeshNode({{"attributes", {{"POSITION", file.addPositions({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}})}}}});
  const CarModel model = loadCarModel(file.write(dir_ / "indices.gltf"));
  ASSERT_EQ(model.parts.size(), 4u);
  EXPECT_EQ(model.mesh.positions.size(), 15u);
  EXPECT_EQ(model.mesh.indices,
            (std::vector<uint32_t>{0, 1, 2, 4 + 1, 4 + 3, 4 + 2, 8 + 3, 8 + 2, 8 + 1, 12, 13, 14}));
}

TEST_F(ModelTest, ReadsNormalizedByteTexcoords) {
  GltfFile file = triangleFile();
  const int uvs = file.addAccessor({0, 0, 255, 0, 0, 255}, kUnsignedByte, "VEC2", 3);
  file.doc["accessors"][uvs]["normalized"] = true;
  file.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = uvs;
  const CarModel model = loadCarModel(file.write(dir_ / "uvs.gltf"));
  EXPECT_EQ(model.mesh.uvs, (std::vector<glm::vec2>{{0, 0}, {1, 0}, {0, 1}}));
}

TEST_F(ModelTest, ReadsBaseColourAndAnImageBesideTheFile) {
  const std::vector<uint8_t> pixels{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 9, 8, 7, 6};
  ASSERT_TRUE(stbi_write_png((dir_ / "paint.png").c_str(), 2, 2, 4, pixels.data(), 8));
  GltfFile file = triangleFile();
  file.doc["images"] = json::array({{{"uri", "paint.png"}}});
  file.doc["textures"] = json::array({{{"source", 0}}});
  file.doc["materials"] = json::array(
      {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1, 1}}, {"baseColorTexture", {{"index", 0}}}}}}});
  file.doc["meshes"][0]["primitives"][0]["material"] = 0;
  const CarModel model = loadCarModel(file.write(dir_ / "textured.gltf"));
  ASSERT_EQ(model.parts.size(), 1u);
  EXPECT_EQ(model.parts[0].baseColour, glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
  ASSERT_EQ(model.parts[0].image, 0);
  ASSERT_EQ(model.images.size(), 1u);
  EXPECT_EQ(model.images[0].width, 2);
  EXPECT_EQ(model.images[0].rgba, pixels);
}

TEST_F(ModelTest, GeneratesUnitOutwardNormalsWhenAbsent) {
  GltfFile file;
  const int positions = file.addPositions(kCubeCorners);
  const int indices = file.addAccessor(bytesOf(kCubeTriangles), kUnsignedShort, "SCALAR", kCubeTriangles.size());
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}, {"indices", indices}});
  const CarModel model = loadCarModel(file.write(dir_ / "cube.gltf"));
  ASSERT_EQ(model.mesh.normals.size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(glm::length(model.mesh.normals[i]), 1.0f, 1e-5f);
    EXPECT_GT(glm::dot(model.mesh.normals[i], model.mesh.positions[i]), 0.5f) << "vertex " << i;
  }
}

TEST_F(ModelTest, MirroringNodeKeepsNormalsOutward) {
  GltfFile file;
  const int positions = file.addPositions(kCubeCorners);
  const int indices = file.addAccessor(bytesOf(kCubeTriangles), kUnsignedShort, "SCALAR", kCubeTriangles.size());
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}, {"indices", indices}});
  file.doc["nodes"][0]["scale"] = {-1, 1, 1};
  const CarModel model = loadCarModel(file.write(dir_ / "mirrored.gltf"));
  for (size_t i = 0; i < 8; ++i) EXPECT_GT(glm::dot(model.mesh.normals[i], model.mesh.positions[i]), 0.5f);
}

TEST_F(ModelTest, NonexistentFile) { expectModelError((dir_ / "nowhere.glb").string(), "no such file"); }

TEST_F(ModelTest, EmptyFile) {
  const std::string path = (dir_ / "empty.glb").string();
  std::ofstream{path};
  expectModelError(path, "empty");
}

TEST_F(ModelTest, RandomBytesAreNotGltf) {
  const std::string path = (dir_ / "noise.glb").string();
  std::mt19937 random(7);
  std::ofstream file(path, std::ios::binary);
  for (int i = 0; i < 4096; ++i) file.put(static_cast<char>(random()));
  file.close();
  expectModelError(path, "cannot load as glTF");
}

TEST_F(ModelTest, TextIsNotGltf) {
  const std::string path = (dir_ / "notes.gltf").string();
  std::ofstream(path) << "line one\nline two\n";
  expectModelError(path, "cannot load as glTF");
}

TEST_F(ModelTest, TruncatedGlb) {
  const std::string whole = (dir_ / "whole.glb").string();
  ASSERT_TRUE(crumple::tools::writeCarModel(crumple::tools::makeCar(crumple::tools::BodyStyle::Hatchback, 2000), whole));
  const std::string path = (dir_ / "truncated.glb").string();
  fs::copy_file(whole, path);
  fs::resize_file(path, fs::file_size(path) / 2);
  expectModelError(path, "cannot load as glTF");
}

TEST_F(ModelTest, IndexOutOfRange) {
  GltfFile file;
  const int positions = file.addPositions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const int indices = file.addAccessor(bytesOf(std::vector<uint16_t>{0, 1, 3}), kUnsignedShort, "SCALAR", 3);
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}, {"indices", indices}});
  expectModelError(file.write(dir_ / "index.gltf"), "out of range");
}

TEST_F(ModelTest, MissingBufferFile) {
  GltfFile file = triangleFile();
  const std::string path = file.write(dir_ / "lost.gltf");
  fs::remove(dir_ / "lost.bin");
  expectModelError(path, "lost.bin");
}

TEST_F(ModelTest, PositionAccessorOfWrongType) {
  GltfFile file = triangleFile();
  file.doc["accessors"][0]["type"] = "VEC2";
  expectModelError(file.write(dir_ / "vec2.gltf"), "expected VEC3");
}

TEST_F(ModelTest, AccessorCountBeyondItsBuffer) {
  GltfFile file = triangleFile();
  file.doc["accessors"][0]["count"] = 4;
  expectModelError(file.write(dir_ / "count.gltf"), "past the end");
}

TEST_F(ModelTest, BufferViewBeyondItsBuffer) {
  GltfFile file = triangleFile();
  file.doc["bufferViews"][0]["byteLength"] = 4096;
  file.doc["accessors"][0]["count"] = 300;
  expectModelError(file.write(dir_ / "view.gltf"), "past the end of buffer");
}

TEST_F(ModelTest, NaNPosition) {
  GltfFile file;
  const int positions = file.addPositions({{0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}, {0, 1, 0}});
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}});
  expectModelError(file.write(dir_ / "nan.gltf"), "not finite");
}

TEST_F(ModelTest, InfPosition) {
  GltfFile file;
  const int positions = file.addPositions({{0, 0, 0}, {1, 0, 0}, {0, -std::numeric_limits<float>::infinity(), 0}});
  file.addMeshNode({{"attributes", {{"POSITION", positions}}}});
  expectModelError(file.write(dir_ / "inf.gltf"), "not finite");
}

TEST_F(ModelTest, RecursiveNodes) {
  GltfFile file = triangleFile();
  file.doc["nodes"].push_back({{"children", {0}}});
  file.doc["nodes"][0]["children"] = {1};
  expectModelError(file.write(dir_ / "cycle.gltf"), "recursive");
}

TEST_F(ModelTest, NodeWithTwoParents) {
  GltfFile file = triangleFile();
  file.doc["nodes"].push_back({{"children", {0}}});
  file.doc["scenes"][0]["nodes"] = {0, 1};
  expectModelError(file.write(dir_ / "shared.gltf"), "more than one parent");
}

TEST_F(ModelTest, MissingNodeIndex) {
  GltfFile file = triangleFile();
  file.doc["nodes"][0]["children"] = {7};
  expectModelError(file.write(dir_ / "child.gltf"), "missing node 7");
}

TEST_F(ModelTest, OnlyLines) {
  GltfFile file = triangleFile();
  file.doc["meshes"][0]["primitives"][0]["mode"] = kLines;
  expectModelError(file.write(dir_ / "lines.gltf"), "no triangles");
}

TEST_F(ModelTest, NoMeshes) {
  GltfFile file;
  file.doc["nodes"] = json::array({json::object()});
  file.doc["scenes"] = json::array({{{"nodes", {0}}}});
  const std::string path = (dir_ / "empty_scene.gltf").string();
  std::ofstream(path) << file.doc.dump();
  expectModelError(path, "no triangles");
}

// A cube drawn by a chain of `depth` nodes, each inside the one before, each drawing the cube and
// named with 70 characters.
GltfFile nodeChain(int depth) {
  GltfFile file;
  const int positions = file.addPositions(kCubeCorners);
  const int indices = file.addAccessor(bytesOf(kCubeTriangles), kUnsignedShort, "SCALAR", kCubeTriangles.size());
  file.doc["meshes"].push_back({{"primitives", json::array({{{"attributes", {{"POSITION", positions}}}, {"indices", indices}}})}});
  for (int n = 0; n < depth; ++n) {
    json node = {{"mesh", 0}, {"name", "a_node_name_as_long_as_exporters_write_them_with_their_paths_" + std::to_string(1000000 + n)}};
    if (n + 1 < depth) node["children"] = {n + 1};
    file.doc["nodes"].push_back(node);
  }
  file.doc["scenes"] = json::array({{{"nodes", {0}}}});
  file.doc["scene"] = 0;
  return file;
}

double secondsToLoad(const std::string& path) {
  const auto start = std::chrono::steady_clock::now();
  try {
    loadCarModel(path);
  } catch (const ModelError&) {
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST_F(ModelTest, NodesNestedDeeperThanTheLimitAreRefusedAtOnce) {
  const std::string deep = nodeChain(3000).write(dir_ / "deep.gltf");
  expectModelError(deep, "nested 65 deep (limit 64)");
  EXPECT_LT(secondsToLoad(deep), 0.5);
  // At the limit it loads: every node draws its cube, each path of names kept short.
  const CarModel atLimit = loadCarModel(nodeChain(crumple::model::kMaxNodeDepth).write(dir_ / "limit.gltf"));
  EXPECT_EQ(atLimit.parts.size(), size_t(crumple::model::kMaxNodeDepth));
  EXPECT_EQ(atLimit.mesh.positions.size(), 8u * crumple::model::kMaxNodeDepth);
  EXPECT_LT(atLimit.parts.back().node.size(), 64u * 80u);
}

TEST_F(ModelTest, MoreMeshInstancesThanTheLimitAreRefused) {
  GltfFile file = triangleFile();
  for (size_t n = 0; n < crumple::model::kMaxMeshInstances; ++n) {
    file.doc["nodes"].push_back({{"mesh", 0}});
    file.doc["scenes"][0]["nodes"].push_back(file.doc["nodes"].size() - 1);
  }
  expectModelError(file.write(dir_ / "many.gltf"), "more than 4096 nodes draw a mesh");
}

TEST_F(ModelTest, ABufferThatIsAFifoIsRefusedAtOnce) {
  GltfFile file = triangleFile();
  const std::string path = file.write(dir_ / "fifo.gltf");
  fs::remove(dir_ / "fifo.bin");
  ASSERT_EQ(::mkfifo((dir_ / "fifo.bin").c_str(), 0600), 0);
  expectModelError(path, "fifo.bin: the file the model refers to is a FIFO");
  EXPECT_LT(secondsToLoad(path), 0.5);
}

TEST_F(ModelTest, ABufferUriIsAPathNotAShellWord) {
  GltfFile file = triangleFile();
  const std::string path = file.write(dir_ / "word.gltf");
  file.doc["buffers"][0]["uri"] = "~/word.bin";
  std::ofstream(path, std::ios::trunc) << file.doc.dump();
  expectModelError(path, "not found : ~/word.bin");  // as written: a shell would have made it $HOME/word.bin
}

}  // namespace
