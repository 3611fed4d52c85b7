#include "crumple/model/model.hpp"

#include "crumple/files/bounded_read.hpp"

#include <stb_image.h>
#include <tiny_gltf.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <map>

namespace crumple::model {
namespace {

// Limits that keep any input, however hostile, to a bounded load time (well under a second) and
// memory: a file of a few kilobytes can instance one large accessor from thousands of nodes, or
// hold a PNG that decodes to gigabytes.
constexpr size_t kMaxVertices = 4'000'000;
constexpr size_t kMaxIndices = 24'000'000;
constexpr int kMaxImageSide = 8192;

// tinygltf's errors run over several lines, the first non-blank one says what went wrong.
std::string firstLine(const std::string& text) {
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, end - start);
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (!line.empty()) return line;
    start = end + 1;
  }
  return {};
}

// Parsers quote the bytes they choked on, which in a binary file are not text at all.
std::string asciiOnly(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) >= 0x80) c = '?';
  }
  return text;
}

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw ModelError(files::escapeControl(path) + ": " + files::escapeControl(reason));
}

template <int N>
bool isFinite(const glm::vec<N, float>& v) {
  for (int c = 0; c < N; ++c) {
    if (!std::isfinite(v[c])) return false;
  }
  return true;
}

// Decodes an image only when its header declares a sane size: stb would otherwise allocate
// whatever a tiny, hostile PNG asks for.
bool loadImageWithinLimits(tinygltf::Image* image, const int imageIndex, std::string* err, std::string* warn,
                           int requiredWidth, int requiredHeight, const unsigned char* bytes, int size, void*) {
  int width = 0, height = 0, channels = 0;
  if (stbi_info_from_memory(bytes, size, &width, &height, &channels) &&
      (width > kMaxImageSide || height > kMaxImageSide)) {
    *err += "image " + std::to_string(imageIndex) + " is " + std::to_string(width) + "x" + std::to_string(height) +
            ", larger than " + std::to_string(kMaxImageSide) + " pixels a side";
    return false;
  }
  // A null user pointer selects tinygltf's defaults: decoded to 4 channels.
  return tinygltf::LoadImageData(image, imageIndex, err, warn, requiredWidth, requiredHeight, bytes, size, nullptr);
}

std::vector<unsigned char> readModelFile(const std::string& path) {
  try {
    return files::readBounded(path, kMaxModelFileBytes, "car model");
  } catch (const files::FileError& e) {
    throw ModelError(e.what());
  }
}

// Buffer and image URIs are read like the model itself: regular files only, bounded; and a URI
// is a plain path (tinygltf's default expands it with wordexp, as a shell would).
bool fileExists(const std::string& path, void*) { return files::pathExists(path); }
std::string samePath(const std::string& path, void*) { return path; }
bool readReferencedFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  try {
    *out = files::readBounded(path, kMaxModelFileBytes, "file the model refers to");
    return true;
  } catch (const files::FileError& e) {
    *err += e.what();
    return false;
  }
}
bool refuseWriting(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  *err += "loading a car model writes no files";
  return false;
}

// tinygltf parses JSON, decodes buffers (data URIs, the .glb BIN chunk, .bin files relative to the
// model) and images. It checks little of what it returns; the Loader below does.
tinygltf::Model parseGltf(const std::string& path) {
  const std::vector<unsigned char> bytes = readModelFile(path);
  if (bytes.empty()) fail(path, "empty file, not glTF");
  const std::string baseDir = std::filesystem::path(path).parent_path().string();
  tinygltf::TinyGLTF parser;
  parser.SetImageLoader(loadImageWithinLimits, nullptr);
  parser.SetFsCallbacks({fileExists, samePath, readReferencedFile, refuseWriting, nullptr});
  tinygltf::Model model;
  std::string error, warning;
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const bool parsed =
      binary ? parser.LoadBinaryFromMemory(&model, &error, &warning, bytes.data(),
                                           static_cast<unsigned>(bytes.size()), baseDir)
             : parser.LoadASCIIFromString(&model, &error, &warning, reinterpret_cast<const char*>(bytes.data()),
                                          static_cast<unsigned>(bytes.size()), baseDir);
  if (!parsed) fail(path, "cannot load as glTF: " + (error.empty() ? "unreadable" : asciiOnly(firstLine(error))));
  return model;
}

// Bytes of one accessor after every offset, stride and size was checked against its buffer.
struct ElementView {
  const unsigned char* first = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int componentType = 0;
  int componentCount = 0;
  bool normalized = false;
};

// Any glTF component type as a number; normalized integers map to [0, 1] or [-1, 1].
double readComponent(const unsigned char* at, int componentType, bool normalized) {
  const auto read = [at]<typename T>(T, double scale) {
    T value;
    std::memcpy(&value, at, sizeof(T));
    return scale > 0.0 ? std::max(static_cast<double>(value) / scale, -1.0) : static_cast<double>(value);
  };
  const auto scale = [normalized](double maximum) { return normalized ? maximum : 0.0; };
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return read(int8_t{}, scale(127.0));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return read(uint8_t{}, scale(255.0));
    case TINYGLTF_COMPONENT_TYPE_SHORT: return read(int16_t{}, scale(32767.0));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return read(uint16_t{}, scale(65535.0));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return read(uint32_t{}, 0.0);
    default: return read(float{}, 0.0);  // FLOAT, the only other type viewAccessor lets through
  }
}

std::string typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    default: return "type " + std::to_string(type);
  }
}

glm::dmat4 localTransform(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major, as glTF
  glm::dmat4 transform(1.0);
  if (node.translation.size() == 3) transform[3] = glm::dvec4(glm::make_vec3(node.translation.data()), 1.0);
  if (node.rotation.size() == 4) {
    const std::vector<double>& q = node.rotation;  // glTF order x, y, z, w
    transform *= glm::dmat4(glm::normalize(glm::dquat(q[3], q[0], q[1], q[2])));
  }
  if (node.scale.size() == 3) transform = glm::scale(transform, glm::make_vec3(node.scale.data()));
  return transform;
}

bool allFinite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// A mesh drawn by a node of the scene, with the node's transform to car-local space.
struct DrawnMesh {
  int mesh = -1;
  glm::dmat4 toCar{1.0};
  std::string nodePath;  // names of the node and its ancestors, root first, '/'-separated
};

// Merges everything the scene draws into one CarModel, validating each piece of the file as it
// is used.
class Loader {
 public:
  Loader(std::string path, tinygltf::Model gltf) : path_(std::move(path)), gltf_(std::move(gltf)) {}

  CarModel load() {
    car_.path = path_;
    for (const DrawnMesh& drawn : drawnMeshes()) appendMesh(drawn);
    if (car_.mesh.indices.empty()) fail("no triangles: the scene draws no triangle primitives");
    if (!hasUvs_) car_.mesh.uvs.clear();
    return std::move(car_);
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const { model::fail(path_, reason); }

  std::vector<int> sceneRoots() const {
    if (gltf_.scenes.empty()) return parentlessNodes();
    const int scene = gltf_.defaultScene >= 0 ? gltf_.defaultScene : 0;
    if (scene >= static_cast<int>(gltf_.scenes.size())) fail("default scene " + std::to_string(scene) + " is missing");
    return gltf_.scenes[scene].nodes;
  }

  // Without a scene, every node that is nobody's child is a root.
  std::vector<int> parentlessNodes() const {
    std::vector<bool> isChild(gltf_.nodes.size(), false);
    for (const tinygltf::Node& node : gltf_.nodes) {
      for (int child : node.children) {
        if (child >= 0 && child < static_cast<int>(isChild.size())) isChild[child] = true;
      }
    }
    std::vector<int> roots;
    for (size_t i = 0; i < isChild.size(); ++i) {
      if (!isChild[i]) roots.push_back(static_cast<int>(i));
    }
    return roots;
  }

  // Depth-first walk with an explicit stack, each node's transform to the car computed once from its
  // parent's. Nodes must form trees: a node reached twice is either its own ancestor (a cycle) or has
  // two parents, and both would multiply the work without end. Nesting and instancing are bounded
  // (kMaxNodeDepth, kMaxMeshInstances) so the work stays linear in the file.
  std::vector<DrawnMesh> drawnMeshes() const {
    struct Visit {
      int node;
      int parent;
      int depth;
    };
    std::vector<Visit> pending;
    const std::vector<int> roots = sceneRoots();
    for (auto root = roots.rbegin(); root != roots.rend(); ++root) pending.push_back({*root, -1, 1});
    std::vector<int> parentOf(gltf_.nodes.size(), -1);
    std::vector<bool> visited(gltf_.nodes.size(), false);
    std::vector<glm::dmat4> toCar(gltf_.nodes.size(), glm::dmat4(1.0));
    std::vector<DrawnMesh> drawn;
    while (!pending.empty()) {
      const Visit visit = pending.back();
      pending.pop_back();
      checkNodeReference(visit.node, visit.parent);
      if (visited[visit.node]) failRevisit(visit.node, visit.parent, parentOf);
      if (visit.depth > kMaxNodeDepth) {
        fail("node " + std::to_string(visit.node) + " is nested " + std::to_string(visit.depth) + " deep (limit " +
             std::to_string(kMaxNodeDepth) + ")");
      }
      visited[visit.node] = true;
      parentOf[visit.node] = visit.parent;
      const tinygltf::Node& node = gltf_.nodes[visit.node];
      toCar[visit.node] = (visit.parent < 0 ? glm::dmat4(1.0) : toCar[visit.parent]) * checkedLocalTransform(visit.node);
      if (node.mesh >= 0) {
        if (drawn.size() == kMaxMeshInstances) {
          fail("more than " + std::to_string(kMaxMeshInstances) + " nodes draw a mesh (limit " +
               std::to_string(kMaxMeshInstances) + ")");
        }
        drawn.push_back({node.mesh, toCar[visit.node], nodePath(visit.node, parentOf)});
      }
      for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) {
        pending.push_back({*child, visit.node, visit.depth + 1});
      }
    }
    return drawn;
  }

  // Names of the node and its ancestors, root first, '/'-separated; a name longer than any a part
  // is known by is cut, so a path stays a few kilobytes however long the file's names are.
  std::string nodePath(int node, const std::vector<int>& parentOf) const {
    constexpr size_t kLongestName = 256;
    std::vector<int> chain;
    for (int at = node; at >= 0; at = parentOf[at]) chain.push_back(at);
    std::string path;
    for (auto at = chain.rbegin(); at != chain.rend(); ++at) {
      if (!path.empty()) path += '/';
      path += gltf_.nodes[*at].name.substr(0, kLongestName);
    }
    return path;
  }

  void checkNodeReference(int node, int parent) const {
    if (node >= 0 && node < static_cast<int>(gltf_.nodes.size())) return;
    const std::string referrer = parent < 0 ? "the scene" : "node " + std::to_string(parent);
    fail(referrer + " refers to missing node " + std::to_string(node));
  }

  [[noreturn]] void failRevisit(int node, int parent, const std::vector<int>& parentOf) const {
    for (int ancestor = parent; ancestor >= 0; ancestor = parentOf[ancestor]) {
      if (ancestor == node) fail("recursive nodes: node " + std::to_string(node) + " is its own ancestor");
    }
    fail("node " + std::to_string(node) + " has more than one parent (nodes must form trees)");
  }

  glm::dmat4 checkedLocalTransform(int index) const {
    const tinygltf::Node& node = gltf_.nodes[index];
    const bool wellFormed = (node.matrix.empty() || node.matrix.size() == 16) &&
                            (node.translation.empty() || node.translation.size() == 3) &&
                            (node.rotation.empty() || node.rotation.size() == 4) &&
                            (node.scale.empty() || node.scale.size() == 3);
    const bool finite = allFinite(node.matrix) && allFinite(node.translation) && allFinite(node.rotation) &&
                        allFinite(node.scale);
    if (!wellFormed || !finite) fail("node " + std::to_string(index) + " has a malformed or non-finite transform");
    if (node.mesh >= static_cast<int>(gltf_.meshes.size())) {
      fail("node " + std::to_string(index) + " refers to missing mesh " + std::to_string(node.mesh));
    }
    return localTransform(node);
  }

  void appendMesh(const DrawnMesh& drawn) {
    const glm::dmat3 linear(drawn.toCar);
    const double determinant = glm::determinant(linear);
    if (!(std::abs(determinant) > 1e-30)) fail("mesh " + std::to_string(drawn.mesh) + " is drawn with a singular transform");
    const tinygltf::Mesh& mesh = gltf_.meshes[drawn.mesh];
    nodePath_ = drawn.nodePath;
    meshName_ = mesh.name;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      context_ = "mesh " + std::to_string(drawn.mesh) + " primitive " + std::to_string(p) + ": ";
      appendPrimitive(mesh.primitives[p], drawn.toCar, determinant < 0.0);
    }
  }

  void appendPrimitive(const tinygltf::Primitive& primitive, const glm::dmat4& toCar, bool mirrored) {
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      return;  // points and lines have no surface to dent or draw as a body
    }
    const auto attribute = [&](const char* name) {
      const auto found = primitive.attributes.find(name);
      return found == primitive.attributes.end() ? -1 : found->second;
    };
    if (attribute("POSITION") < 0) fail(context_ + "no POSITION attribute");
    const ElementView positionView = viewAccessor(attribute("POSITION"), "POSITION", TINYGLTF_TYPE_VEC3,
                                                  {TINYGLTF_COMPONENT_TYPE_FLOAT});
    const size_t vertexCount = positionView.count;
    if (car_.mesh.positions.size() + vertexCount > kMaxVertices) {
      fail("more than " + std::to_string(kMaxVertices) + " vertices in the scene");
    }
    std::vector<uint32_t> corners = triangleCorners(primitive, mode, vertexCount);
    if (corners.empty()) return;
    if (mirrored) {
      for (size_t t = 0; t < corners.size(); t += 3) std::swap(corners[t + 1], corners[t + 2]);
    }

    std::vector<glm::vec3> positions = transformedPositions(readVectors<3>(positionView, "POSITION"), toCar);
    std::vector<glm::vec3> normals;
    if (attribute("NORMAL") >= 0) {
      normals = readVectors<3>(sameCount(viewAccessor(attribute("NORMAL"), "NORMAL", TINYGLTF_TYPE_VEC3,
                                                      {TINYGLTF_COMPONENT_TYPE_FLOAT}),
                                         vertexCount, "NORMAL"),
                               "NORMAL");
      transformNormals(normals, toCar);
    }
    if (normals.empty()) normals = areaWeightedNormals(positions, corners);

    std::vector<glm::vec2> uvs(vertexCount, glm::vec2(0.0f));
    if (attribute("TEXCOORD_0") >= 0) {
      uvs = readVectors<2>(sameCount(viewAccessor(attribute("TEXCOORD_0"), "TEXCOORD_0", TINYGLTF_TYPE_VEC2,
                                                  {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}),
                                     vertexCount, "TEXCOORD_0"),
                           "TEXCOORD_0");
      hasUvs_ = true;
    }
    appendToMesh(positions, normals, uvs, corners, primitive.material);
  }

  void appendToMesh(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                    const std::vector<glm::vec2>& uvs, const std::vector<uint32_t>& corners, int material) {
    warp::SurfaceMesh& mesh = car_.mesh;
    if (mesh.indices.size() + corners.size() > kMaxIndices) {
      fail("more than " + std::to_string(kMaxIndices / 3) + " triangles in the scene");
    }
    ModelPart part = partFor(material);
    part.node = nodePath_;
    part.mesh = meshName_;
    part.firstIndex = static_cast<uint32_t>(mesh.indices.size());
    part.indexCount = static_cast<uint32_t>(corners.size());
    const auto base = static_cast<uint32_t>(mesh.positions.size());
    for (uint32_t corner : corners) mesh.indices.push_back(base + corner);
    mesh.positions.insert(mesh.positions.end(), positions.begin(), positions.end());
    mesh.normals.insert(mesh.normals.end(), normals.begin(), normals.end());
    mesh.uvs.insert(mesh.uvs.end(), uvs.begin(), uvs.end());
    car_.parts.push_back(part);
  }

  // The accessor's bytes, after checking its type, component type, count and every byte it
  // covers against its buffer view and buffer.
  ElementView viewAccessor(int index, const std::string& role, int type, std::initializer_list<int> componentTypes) const {
    const std::string name = context_ + role + " accessor " + std::to_string(index);
    if (index < 0 || index >= static_cast<int>(gltf_.accessors.size())) fail(name + " is missing");
    const tinygltf::Accessor& accessor = gltf_.accessors[index];
    if (accessor.type != type) fail(name + " is " + typeName(accessor.type) + ", expected " + typeName(type));
    if (std::find(componentTypes.begin(), componentTypes.end(), accessor.componentType) == componentTypes.end()) {
      fail(name + " has component type " + std::to_string(accessor.componentType) + ", not allowed for " + role);
    }
    if (accessor.sparse.isSparse) fail(name + " is sparse, which is not supported");
    if (accessor.count == 0) fail(name + " has no elements");
    if (accessor.bufferView < 0 || accessor.bufferView >= static_cast<int>(gltf_.bufferViews.size())) {
      fail(name + " refers to missing buffer view " + std::to_string(accessor.bufferView));
    }
    const tinygltf::BufferView& view = gltf_.bufferViews[accessor.bufferView];
    const std::vector<unsigned char>& buffer = bufferOf(view, name);
    const size_t componentSize = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(accessor.componentType));
    const size_t componentCount = static_cast<size_t>(tinygltf::GetNumComponentsInType(accessor.type));
    const size_t elementSize = componentSize * componentCount;
    const size_t stride = view.byteStride == 0 ? elementSize : view.byteStride;
    if (stride < elementSize) fail(name + ": buffer view byteStride " + std::to_string(stride) + " is smaller than an element");
    // byteOffset + stride * (count - 1) + elementSize <= byteLength, without overflow.
    const bool fits = accessor.byteOffset <= view.byteLength && elementSize <= view.byteLength - accessor.byteOffset &&
                      accessor.count - 1 <= (view.byteLength - accessor.byteOffset - elementSize) / stride;
    if (!fits) {
      fail(name + ": " + std::to_string(accessor.count) + " elements from byte " + std::to_string(accessor.byteOffset) +
           " run past the end of buffer view " + std::to_string(accessor.bufferView) + " (" +
           std::to_string(view.byteLength) + " bytes)");
    }
    return {buffer.data() + view.byteOffset + accessor.byteOffset, stride, accessor.count, accessor.componentType,
            static_cast<int>(componentCount), accessor.normalized};
  }

  const std::vector<unsigned char>& bufferOf(const tinygltf::BufferView& view, const std::string& name) const {
    if (view.buffer < 0 || view.buffer >= static_cast<int>(gltf_.buffers.size())) {
      fail(name + " refers to missing buffer " + std::to_string(view.buffer));
    }
    const std::vector<unsigned char>& buffer = gltf_.buffers[view.buffer].data;
    if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset) {
      fail(name + ": its buffer view reaches past the end of buffer " + std::to_string(view.buffer) + " (" +
           std::to_string(buffer.size()) + " bytes)");
    }
    return buffer;
  }

  const ElementView& sameCount(const ElementView& view, size_t vertexCount, const std::string& role) const {
    if (view.count != vertexCount) {
      fail(context_ + role + " has " + std::to_string(view.count) + " elements but POSITION has " +
           std::to_string(vertexCount));
    }
    return view;
  }

  template <int N>
  std::vector<glm::vec<N, float>> readVectors(const ElementView& view, const std::string& role) const {
    std::vector<glm::vec<N, float>> vectors(view.count);
    const size_t componentSize = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(view.componentType));
    for (size_t i = 0; i < view.count; ++i) {
      const unsigned char* element = view.first + i * view.stride;
      for (int c = 0; c < N; ++c) {
        vectors[i][c] = static_cast<float>(readComponent(element + c * componentSize, view.componentType, view.normalized));
      }
      if (!isFinite(vectors[i])) {
        fail(context_ + role + " element " + std::to_string(i) + " is not finite (NaN or Inf)");
      }
    }
    return vectors;
  }

  // Triangle corners (indices into the primitive's vertices), from an index accessor or, without
  // one, the vertices in order; strips and fans are converted to a triangle list.
  std::vector<uint32_t> triangleCorners(const tinygltf::Primitive& primitive, int mode, size_t vertexCount) const {
    std::vector<uint32_t> order;
    if (primitive.indices >= 0) {
      const ElementView view = viewAccessor(primitive.indices, "index", TINYGLTF_TYPE_SCALAR,
                                            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
      order.resize(view.count);
      for (size_t i = 0; i < view.count; ++i) {
        const double index = readComponent(view.first + i * view.stride, view.componentType, false);
        if (index >= static_cast<double>(vertexCount)) {
          fail(context_ + "index " + std::to_string(i) + " is " + std::to_string(static_cast<uint64_t>(index)) +
               ", out of range for " + std::to_string(vertexCount) + " vertices");
        }
        order[i] = static_cast<uint32_t>(index);
      }
    } else {
      order.resize(vertexCount);
      for (size_t i = 0; i < vertexCount; ++i) order[i] = static_cast<uint32_t>(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (order.size() % 3 != 0) fail(context_ + std::to_string(order.size()) + " triangle corners, not a multiple of 3");
      return order;
    }
    return triangulate(order, mode == TINYGLTF_MODE_TRIANGLE_STRIP);
  }

  // Strip: every three consecutive corners, every other triangle flipped to keep the winding.
  // Fan: the first corner with each consecutive pair.
  static std::vector<uint32_t> triangulate(const std::vector<uint32_t>& order, bool strip) {
    std::vector<uint32_t> corners;
    for (size_t i = 0; i + 2 < order.size(); ++i) {
      const bool flip = strip && i % 2 == 1;
      const uint32_t first = strip ? order[i] : order[0];
      corners.insert(corners.end(), {flip ? order[i + 1] : first, flip ? first : order[i + 1], order[i + 2]});
    }
    return corners;
  }

  std::vector<glm::vec3> transformedPositions(std::vector<glm::vec3> positions, const glm::dmat4& toCar) const {
    for (glm::vec3& p : positions) {
      p = glm::vec3(toCar * glm::dvec4(p, 1.0));
      if (!isFinite(p)) fail(context_ + "POSITION is not finite after the node transforms");
    }
    return positions;
  }

  // Normals go through the inverse transpose; a zero normal leaves the primitive to generated ones,
  // and so does one that overflows (a transform near the limits of double has a NaN inverse).
  static void transformNormals(std::vector<glm::vec3>& normals, const glm::dmat4& toCar) {
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(toCar)));
    for (glm::vec3& n : normals) {
      const glm::dvec3 transformed = normalMatrix * glm::dvec3(n);
      const double length = glm::length(transformed);
      if (!(length >= 1e-12 && std::isfinite(length))) {
        normals.clear();
        return;
      }
      n = glm::vec3(glm::normalize(transformed));
    }
  }

  // Sum of the (area-weighted) face normals around each vertex; corners wind counter-clockwise
  // seen from outside, so the result points out. A vertex on no triangle gets +Y. In double: the
  // cross product of float positions above ~1e19 apart overflows a float (Inf, then NaN once
  // normalised), and one of positions ~1e-23 apart underflows it; in double neither can happen.
  static std::vector<glm::vec3> areaWeightedNormals(const std::vector<glm::vec3>& positions,
                                                    const std::vector<uint32_t>& corners) {
    std::vector<glm::dvec3> sums(positions.size(), glm::dvec3(0.0));
    for (size_t t = 0; t < corners.size(); t += 3) {
      const glm::dvec3 a(positions[corners[t]]);
      const glm::dvec3 areaNormal =
          glm::cross(glm::dvec3(positions[corners[t + 1]]) - a, glm::dvec3(positions[corners[t + 2]]) - a);
      for (size_t k = 0; k < 3; ++k) sums[corners[t + k]] += areaNormal;
    }
    std::vector<glm::vec3> normals(sums.size());
    for (size_t v = 0; v < sums.size(); ++v) {
      normals[v] = glm::length(sums[v]) > 0.0 ? glm::vec3(glm::normalize(sums[v])) : glm::vec3(0.0f, 1.0f, 0.0f);
    }
    return normals;
  }

  ModelPart partFor(int materialIndex) {
    ModelPart part;
    if (materialIndex < 0) return part;
    if (materialIndex >= static_cast<int>(gltf_.materials.size())) {
      fail(context_ + "refers to missing material " + std::to_string(materialIndex));
    }
    const tinygltf::Material& material = gltf_.materials[materialIndex];
    const tinygltf::PbrMetallicRoughness& pbr = material.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4 || !allFinite(pbr.baseColorFactor)) {
      fail(context_ + "material " + std::to_string(materialIndex) + " has a malformed baseColorFactor");
    }
    part.baseColour = glm::vec4(glm::make_vec4(pbr.baseColorFactor.data()));
    part.material = material.name;
    // Out-of-range factors are clamped, as renderers do; non-finite ones keep glTF's defaults.
    if (std::isfinite(pbr.metallicFactor)) part.metallic = float(std::clamp(pbr.metallicFactor, 0.0, 1.0));
    if (std::isfinite(pbr.roughnessFactor)) part.roughness = float(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
    if (material.emissiveFactor.size() == 3 && allFinite(material.emissiveFactor))
      part.emissive = glm::clamp(glm::vec3(glm::make_vec3(material.emissiveFactor.data())), 0.0f, 1.0f);
    if (pbr.baseColorTexture.index >= 0) part.image = imageForTexture(pbr.baseColorTexture.index);
    return part;
  }

  // Index into car_.images; each glTF image is converted once however many parts use it.
  int imageForTexture(int textureIndex) {
    if (textureIndex >= static_cast<int>(gltf_.textures.size())) {
      fail(context_ + "refers to missing texture " + std::to_string(textureIndex));
    }
    const int source = gltf_.textures[textureIndex].source;
    if (source < 0 || source >= static_cast<int>(gltf_.images.size())) {
      fail(context_ + "texture " + std::to_string(textureIndex) + " refers to missing image " + std::to_string(source));
    }
    const auto [known, inserted] = imageSlots_.try_emplace(source, static_cast<int>(car_.images.size()));
    if (inserted) car_.images.push_back(rgba8(gltf_.images[source], source));
    return known->second;
  }

  // tinygltf decodes to 4 channels of 8 or 16 bits; 16-bit channels keep their high byte.
  Image rgba8(const tinygltf::Image& decoded, int index) const {
    const size_t pixels = static_cast<size_t>(std::max(decoded.width, 0)) * static_cast<size_t>(std::max(decoded.height, 0));
    const int bytesPerChannel = decoded.bits / 8;
    const bool usable = decoded.component == 4 && (bytesPerChannel == 1 || bytesPerChannel == 2) && pixels > 0 &&
                        decoded.image.size() == pixels * 4 * static_cast<size_t>(bytesPerChannel);
    if (!usable) fail("image " + std::to_string(index) + " (" + decoded.uri + ") could not be loaded or decoded");
    Image image{decoded.width, decoded.height, std::vector<uint8_t>(pixels * 4)};
    for (size_t i = 0; i < image.rgba.size(); ++i) {
      // Little-endian 16-bit channels: the high byte is the second.
      image.rgba[i] = decoded.image[i * bytesPerChannel + (bytesPerChannel - 1)];
    }
    return image;
  }

  std::string path_;
  tinygltf::Model gltf_;
  CarModel car_;
  bool hasUvs_ = false;
  std::map<int, int> imageSlots_;  // glTF image index -> CarModel::images index
  std::string context_;            // "mesh M primitive P: " while that primitive is read
  std::string nodePath_;           // the drawing node's path and the mesh's name, while its primitives are read
  std::string meshName_;
};

}  // namespace

CarModel loadCarModel(const std::string& path) { return Loader(path, parseGltf(path)).load(); }

}  // namespace crumple::model
