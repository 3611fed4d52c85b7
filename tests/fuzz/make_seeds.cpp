// Writes the seed corpus of gltf_body_fuzzer: small valid .gltf (data URIs) and .glb files covering
// the loader's branches (indexed and not, strips, fans, normals, UVs, materials, an embedded PNG,
// node transforms, two-level hierarchy), plus malformed ones near each validation rule.
// Usage: make_seeds DIR
#include <nlohmann/json.hpp>
#include <stb_image_write.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using Bytes = std::vector<unsigned char>;

constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;

std::string base64(const Bytes& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t chunk = (uint32_t(bytes[i]) << 16) | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0u) |
                           (i + 2 < bytes.size() ? uint32_t(bytes[i + 2]) : 0u);
    for (size_t k = 0; k < 4; ++k) text += i + k <= bytes.size() ? kAlphabet[(chunk >> (18 - 6 * k)) & 63] : '=';
  }
  return text;
}

template <typename T>
void append(Bytes& buffer, const std::vector<T>& values) {
  const size_t at = buffer.size();
  buffer.resize(at + values.size() * sizeof(T));
  std::memcpy(buffer.data() + at, values.data(), values.size() * sizeof(T));
  while (buffer.size() % 4 != 0) buffer.push_back(0);
}

// One glTF document with a single buffer assembled view by view.
struct Document {
  json gltf = {{"asset", {{"version", "2.0"}}}, {"buffers", json::array()}, {"bufferViews", json::array()},
               {"accessors", json::array()}, {"meshes", json::array()}, {"nodes", json::array()},
               {"scenes", json::array({{{"nodes", json::array()}}})}, {"scene", 0}};
  Bytes buffer;

  template <typename T>
  int accessor(const std::vector<T>& values, int componentType, const char* type, size_t count) {
    const size_t offset = buffer.size();
    append(buffer, values);
    gltf["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}});
    gltf["accessors"].push_back({{"bufferView", int(gltf["bufferViews"].size()) - 1}, {"componentType", componentType},
                                 {"count", count}, {"type", type}});
    return int(gltf["accessors"].size()) - 1;
  }

  int mesh(json primitive) {
    gltf["meshes"].push_back({{"primitives", json::array({std::move(primitive)})}});
    return int(gltf["meshes"].size()) - 1;
  }

  int node(json node, bool root = true) {
    gltf["nodes"].push_back(std::move(node));
    const int index = int(gltf["nodes"].size()) - 1;
    if (root) gltf["scenes"][0]["nodes"].push_back(index);
    return index;
  }

  std::string asText() {
    gltf["buffers"] = json::array({{{"byteLength", buffer.size()},
                                    {"uri", "data:application/octet-stream;base64," + base64(buffer)}}});
    return gltf.dump();
  }

  Bytes asBinary() {
    gltf["buffers"] = json::array({{{"byteLength", buffer.size()}}});
    std::string text = gltf.dump();
    while (text.size() % 4 != 0) text += ' ';
    Bytes glb;
    const auto word = [&glb](uint32_t value) {
      for (int b = 0; b < 4; ++b) glb.push_back(static_cast<unsigned char>(value >> (8 * b)));
    };
    glb.insert(glb.end(), {'g', 'l', 'T', 'F'});
    word(2);
    word(uint32_t(12 + 8 + text.size() + 8 + buffer.size()));
    word(uint32_t(text.size()));
    word(0x4E4F534A);  // JSON
    glb.insert(glb.end(), text.begin(), text.end());
    word(uint32_t(buffer.size()));
    word(0x004E4942);  // BIN
    glb.insert(glb.end(), buffer.begin(), buffer.end());
    return glb;
  }
};

// A unit cube, 24 vertices (split at the hard edges as exporters do), 12 triangles.
struct Cube {
  std::vector<float> positions, normals, uvs;
  std::vector<uint16_t> indices;
  Cube() {
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign = -1; sign <= 1; sign += 2) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const auto base = uint16_t(positions.size() / 3);
        for (int corner = 0; corner < 4; ++corner) {
          float p[3];
          p[axis] = 0.5f * float(sign);
          p[u] = (corner & 1) ? 0.5f : -0.5f;
          p[v] = (corner & 2) ? 0.5f : -0.5f;
          positions.insert(positions.end(), p, p + 3);
          float n[3] = {0, 0, 0};
          n[axis] = float(sign);
          normals.insert(normals.end(), n, n + 3);
          uvs.insert(uvs.end(), {float(corner & 1), float((corner >> 1) & 1)});
        }
        if (sign > 0) indices.insert(indices.end(), {base, uint16_t(base + 1), uint16_t(base + 3), base, uint16_t(base + 3), uint16_t(base + 2)});
        else indices.insert(indices.end(), {base, uint16_t(base + 3), uint16_t(base + 1), base, uint16_t(base + 2), uint16_t(base + 3)});
      }
    }
  }
};

Bytes png2x2() {
  const unsigned char rgba[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  Bytes png;
  stbi_write_png_to_func([](void* out, void* data, int size) {
    auto* bytes = static_cast<Bytes*>(out);
    bytes->insert(bytes->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
  }, &png, 2, 2, 4, rgba, 8);
  return png;
}

// The cube with every optional piece: indices, normals, UVs, a textured material, a transformed node.
Document fullCube(bool texture) {
  Document doc;
  const Cube cube;
  json primitive = {{"attributes", {{"POSITION", doc.accessor(cube.positions, kFloat, "VEC3", 24)},
                                    {"NORMAL", doc.accessor(cube.normals, kFloat, "VEC3", 24)},
                                    {"TEXCOORD_0", doc.accessor(cube.uvs, kFloat, "VEC2", 24)}}},
                    {"indices", doc.accessor(cube.indices, kUnsignedShort, "SCALAR", cube.indices.size())},
                    {"material", 0}};
  json material = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.2, 0.1, 1.0}}}}};
  if (texture) {
    material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    doc.gltf["textures"] = json::array({{{"source", 0}}});
    doc.gltf["images"] = json::array({{{"uri", "data:image/png;base64," + base64(png2x2())}}});
  }
  doc.gltf["materials"] = json::array({material});
  const int mesh = doc.mesh(primitive);
  doc.node({{"mesh", mesh}, {"translation", {0.0, 0.5, 0.0}}, {"rotation", {0.0, 0.3826834, 0.0, 0.9238795}},
            {"scale", {1.8, 0.8, 4.2}}});
  return doc;
}

// Positions only, no indices, drawn as `mode` (4 triangles, 5 strip, 6 fan) by a child node.
Document soup(int mode) {
  Document doc;
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0};
  const int mesh = doc.mesh({{"attributes", {{"POSITION", doc.accessor(positions, kFloat, "VEC3", 6)}}}, {"mode", mode}});
  const int child = doc.node({{"mesh", mesh}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1}}}, false);
  doc.node({{"children", {child}}, {"scale", {2.0, 2.0, 2.0}}});
  return doc;
}

// One triangle with byte indices and unsigned-short UVs, no scene (every parentless node is a root).
Document sceneless() {
  Document doc;
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 0, 1};
  const std::vector<uint16_t> uvs = {0, 0, 65535, 0, 0, 65535};
  const std::vector<uint8_t> indices = {0, 1, 2};
  const int position = doc.accessor(positions, kFloat, "VEC3", 3);
  const int uv = doc.accessor(uvs, kUnsignedShort, "VEC2", 3);
  doc.gltf["accessors"][uv]["normalized"] = true;
  const int mesh = doc.mesh({{"attributes", {{"POSITION", position}, {"TEXCOORD_0", uv}}},
                             {"indices", doc.accessor(indices, kUnsignedByte, "SCALAR", 3)}});
  doc.node({{"mesh", mesh}}, false);
  doc.gltf.erase("scenes");
  doc.gltf.erase("scene");
  return doc;
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
void write(const std::filesystem::path& path, const Bytes& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);

  write(dir / "cube.gltf", fullCube(false).asText());
  write(dir / "cube.glb", fullCube(false).asBinary());
  write(dir / "cube_textured.gltf", fullCube(true).asText());
  write(dir / "cube_textured.glb", fullCube(true).asBinary());
  write(dir / "triangles.gltf", soup(4).asText());
  write(dir / "strip.glb", soup(5).asBinary());
  write(dir / "fan.gltf", soup(6).asText());
  write(dir / "sceneless.gltf", sceneless().asText());

  // Malformed, one rule each, so mutations start next to every check.
  Document outOfRange = fullCube(false);
  {
    const Cube cube;
    std::vector<uint32_t> indices(cube.indices.begin(), cube.indices.end());
    indices[4] = 24;
    outOfRange.gltf["meshes"][0]["primitives"][0]["indices"] = outOfRange.accessor(indices, kUnsignedInt, "SCALAR", indices.size());
  }
  write(dir / "bad_index.glb", outOfRange.asBinary());

  Document nan;
  {
    std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 0, 1};
    positions[4] = std::numeric_limits<float>::quiet_NaN();
    const int mesh = nan.mesh({{"attributes", {{"POSITION", nan.accessor(positions, kFloat, "VEC3", 3)}}}});
    nan.node({{"mesh", mesh}});
  }
  write(dir / "bad_nan.gltf", nan.asText());

  Document cycle = soup(4);
  cycle.gltf["nodes"][0]["children"] = {1};
  write(dir / "bad_cycle.gltf", cycle.asText());

  Document wrongType = soup(4);
  wrongType.gltf["accessors"][0]["type"] = "VEC2";
  write(dir / "bad_type.gltf", wrongType.asText());

  Document pastEnd = soup(5);
  pastEnd.gltf["accessors"][0]["count"] = 600;
  write(dir / "bad_count.glb", pastEnd.asBinary());

  Bytes truncated = fullCube(false).asBinary();
  truncated.resize(truncated.size() / 2);
  write(dir / "bad_truncated.glb", truncated);

  write(dir / "bad_json.gltf", std::string(R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"));
  return 0;
}
