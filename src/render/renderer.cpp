#include "crumple/render/renderer.hpp"

#include "crumple/model/inner_shell.hpp"
#include "crumple/render/window.hpp"
#include "body_wear.hpp"
#include "effects.hpp"
#include "ogre_math.hpp"
#include "ogre_scene.hpp"
#include "textures.hpp"

#include <Ogre.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace crumple::render {

using model::Image;
using model::ModelPart;

namespace {

constexpr size_t kVec3Bytes = sizeof(float) * 3;

constexpr size_t kPanes = 8;  // windows and lamps that break (CarPoses::brokenPanes)
constexpr size_t kLamps = 4;  // the first panes are lamps: they go dark, windows go

// What a pane's overlay draws: nothing (the pane whole on the body, or a window gone), its glass
// cracked, or a broken lamp's dead housing.
enum class PaneLook { None, Cracked, DeadLamp };

// A detachable piece of a body: where its triangles are in the body's index buffer (hidden there
// once it is off) and its own mesh on the body's vertex buffers, drawn where it lies. Its glass
// (a door's window, a boot lid's rear window) breaks with the car's: hidden in its own indices
// while cracked or broken, and drawn cracked or dead by the car's pane overlay on its node.
struct PieceVisual {
  int id = 0;
  std::vector<std::pair<size_t, size_t>> runs;  // first index, index count
  Ogre::MeshPtr mesh;
  Ogre::SceneNode* node = nullptr;
  Ogre::HardwareIndexBufferSharedPtr indices;  // its own (full detail)
  std::vector<uint32_t> indexCopy;             // what they hold with every pane whole
  std::array<std::vector<size_t>, kPanes> paneTriangles;  // per pane, where each of its triangles on the piece starts
  uint32_t hiddenPanes = 0;
  std::array<Ogre::SubEntity*, kPanes> overlay{};  // the pane overlay drawn with the piece
  std::array<PaneLook, kPanes> shown{};
};

// The panes drawn apart from the body while they are cracked or broken: their triangles on the
// body's vertex buffers (so they dent with it), a submesh each, with texture coordinates laid flat
// across each pane for the crack texture.
struct PaneOverlay {
  Ogre::MeshPtr mesh;
  Ogre::HardwareVertexBufferSharedPtr uvs;
  std::array<Ogre::SubMesh*, kPanes> submeshes{};  // null for a pane the car has not got
  std::array<Ogre::SubEntity*, kPanes> subEntities{};
  std::array<std::vector<std::pair<size_t, size_t>>, kPanes> levelRuns;  // per pane, per level: first index, count
  std::array<uint32_t, kPanes> pieces{};  // per pane, the pieces its triangles are on: off, it goes with them
  std::array<Ogre::MaterialPtr, kPanes> cracked;  // the pane's own glass, cracks over it
  std::array<PaneLook, kPanes> shown{};
};

// A group of two-sided bodywork (SurfaceLook::twoSided) on the body: its material, which draws the
// back faces as bare steel in a pass of their own, and the same material without that pass.
struct TwoSidedGroup {
  Ogre::SubEntity* sub = nullptr;
  Ogre::MaterialPtr withBackFaces;
  Ogre::MaterialPtr frontOnly;
};

// A deformable car body and its wheels in the scene.
struct CarVisual {
  Ogre::MeshPtr mesh;
  Ogre::SceneNode* bodyNode = nullptr;
  Ogre::SceneNode* shadowNode = nullptr;
  std::array<Ogre::SceneNode*, 4> wheelNodes{};
  std::array<Ogre::MeshPtr, 4> wheelMeshes;       // the model's own wheels; null with generated ones
  Ogre::HardwareVertexBufferSharedPtr positions;  // dynamic: rewritten where the body dents
  Ogre::HardwareVertexBufferSharedPtr normals;    // dynamic
  Ogre::HardwareVertexBufferSharedPtr uvs;        // static
  Ogre::HardwareVertexBufferSharedPtr colours;    // dynamic: the wear, rewritten with the dents and scrapes
  std::optional<BodyWear> wear;
  Ogre::HardwareIndexBufferSharedPtr indices;     // static, shared by the parts' submeshes
  std::vector<uint32_t> indexCopy;                // what it holds with every piece on
  std::vector<PieceVisual> pieces;
  uint32_t piecesOff = 0;
  // Per pane (CarPoses::brokenPanes order), where each of its triangles starts in `indices`, at
  // every level; hidden on the body while the pane is cracked or broken.
  std::array<std::vector<size_t>, kPanes> paneTriangles;
  uint32_t hiddenPanes = 0;
  PaneOverlay overlay;
  size_t vertexCount = 0;
  // Levels of detail: each submesh's run in `indices` per level, and the level drawn.
  std::vector<Ogre::SubMesh*> submeshes;
  std::vector<std::vector<std::pair<size_t, size_t>>> levelRuns;
  std::vector<float> levelError;  // m, per level (0 for full detail)
  int level = 0;
  // The back-face pass runs the vertex stage over the whole body a second time, and a body shows
  // no back face but where it has folded past itself or to an eye inside it: it is drawn only then.
  std::vector<TwoSidedGroup> twoSided;
  bool backFaces = true;  // what the groups draw now
  bool dented = false;    // the body has left its rest pose (it stays so after a repair)

  void drawAtLevel(int l) {
    level = l;
    for (size_t g = 0; g < submeshes.size(); ++g) {
      submeshes[g]->indexData->indexStart = levelRuns[size_t(l)][g].first;
      submeshes[g]->indexData->indexCount = levelRuns[size_t(l)][g].second;
    }
    for (size_t pane = 0; pane < kPanes; ++pane)
      if (Ogre::SubMesh* sub = overlay.submeshes[pane]) {
        sub->indexData->indexStart = overlay.levelRuns[pane][size_t(l)].first;
        sub->indexData->indexCount = overlay.levelRuns[pane][size_t(l)].second;
      }
  }

  void drawBackFaces(bool draw) {
    if (draw == backFaces) return;
    backFaces = draw;
    for (TwoSidedGroup& group : twoSided) group.sub->setMaterial(draw ? group.withBackFaces : group.frontOnly);
  }

  void checkArrays(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) const {
    if (positions.size() != vertexCount || normals.size() != vertexCount)
      throw std::out_of_range("body arrays of " + std::to_string(positions.size()) + " positions and " +
                              std::to_string(normals.size()) + " normals for a body of " +
                              std::to_string(vertexCount) + " vertices");
  }
};

std::string lowerCase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return text;
}

// Users' cars name their materials; those with "paint" in the name (any case) take the livery.
bool isPaint(const ModelPart& part) { return lowerCase(part.material).find("paint") != std::string::npos; }
bool isStripe(const ModelPart& part) { return lowerCase(part.material).find("stripe") != std::string::npos; }

// The livery's second colour: light stripes on dark paint, dark ones on light paint.
glm::vec3 stripeColour(const glm::vec3& paint) {
  const float luminance = glm::dot(paint, glm::vec3(0.2126f, 0.7152f, 0.0722f));
  return luminance > 0.3f ? glm::vec3(0.05f, 0.05f, 0.06f) : glm::vec3(0.92f, 0.92f, 0.90f);
}

SurfaceLook lookFor(const ModelPart& part, const Image* image, const glm::vec3& paint, bool modelHasPaint) {
  // The inner shell is seen from inside only, in its own dark colour whatever the livery.
  if (part.material == model::kInnerShellMaterial) return {part.baseColour, part.metallic, part.roughness, part.emissive, false, image, false};
  SurfaceLook look{part.baseColour, part.metallic, part.roughness, part.emissive, false, image, true};
  if (modelHasPaint && !isPaint(part)) return look;
  look.colour *= glm::vec4(isStripe(part) ? stripeColour(paint) : paint, 1.0f);
  look.clearCoat = true;
  return look;
}

bool sameLook(const ModelPart& a, const ModelPart& b) {
  return a.material == b.material && a.baseColour == b.baseColour && a.image == b.image && a.metallic == b.metallic &&
         a.roughness == b.roughness && a.emissive == b.emissive;
}

std::vector<glm::vec3> readBack(Ogre::HardwareVertexBuffer& buffer) {
  std::vector<glm::vec3> out(buffer.getNumVertices());
  buffer.readData(0, buffer.getSizeInBytes(), out.data());
  return out;
}

// A vertex source of one vec3 attribute, filled and bound.
Ogre::HardwareVertexBufferSharedPtr bindSource(Ogre::VertexData& data, unsigned short source, Ogre::VertexElementSemantic semantic,
                                               std::span<const glm::vec3> values, Ogre::HardwareBuffer::Usage usage) {
  data.vertexDeclaration->addElement(source, 0, Ogre::VET_FLOAT3, semantic);
  auto buffer = Ogre::HardwareBufferManager::getSingleton().createVertexBuffer(kVec3Bytes, data.vertexCount, usage);
  buffer->writeData(0, buffer->getSizeInBytes(), values.data(), true);
  data.vertexBufferBinding->setBinding(source, buffer);
  return buffer;
}

// A colour per vertex in source 3, dynamic (the body's wear), written once the wear is known.
Ogre::HardwareVertexBufferSharedPtr bindColours(Ogre::VertexData& data) {
  data.vertexDeclaration->addElement(3, 0, Ogre::VET_UBYTE4_NORM, Ogre::VES_DIFFUSE);
  auto buffer = Ogre::HardwareBufferManager::getSingleton().createVertexBuffer(sizeof(uint32_t), data.vertexCount,
                                                                               Ogre::HardwareBuffer::HBU_DYNAMIC_WRITE_ONLY);
  data.vertexBufferBinding->setBinding(3, buffer);
  return buffer;
}

// Texture coordinates in source 2 when the mesh has one per vertex; null otherwise.
Ogre::HardwareVertexBufferSharedPtr bindUvs(Ogre::VertexData& data, const std::vector<glm::vec2>& uvs) {
  if (uvs.size() != data.vertexCount) return {};
  data.vertexDeclaration->addElement(2, 0, Ogre::VET_FLOAT2, Ogre::VES_TEXTURE_COORDINATES);
  auto buffer = Ogre::HardwareBufferManager::getSingleton().createVertexBuffer(sizeof(float) * 2, data.vertexCount,
                                                                               Ogre::HardwareBuffer::HBU_STATIC_WRITE_ONLY);
  buffer->writeData(0, buffer->getSizeInBytes(), uvs.data(), true);
  data.vertexBufferBinding->setBinding(2, buffer);
  return buffer;
}

// One level of detail of a body's triangles: its indices, and the run of them each part draws.
struct IndexLevel {
  std::span<const uint32_t> indices;
  std::span<const ModelPart> parts;
};

// Where addPartSubmeshes put the parts: the index buffer, what it holds (every level, one after
// another), where each part's run begins in it and each submesh's run, per level, and the material
// each part is drawn with.
struct PartLayout {
  Ogre::HardwareIndexBufferSharedPtr buffer;
  std::vector<uint32_t> indices;
  std::vector<std::vector<size_t>> partStart;                       // per level, per part
  std::vector<std::vector<std::pair<size_t, size_t>>> groupRanges;  // per level, per submesh: first index, count
  std::vector<Ogre::MaterialPtr> partMaterial;
  std::vector<SurfaceLook> partLook;
  std::vector<Ogre::SubMesh*> submeshes;
  // Per submesh (group of parts of one look), how it wears and its diffuse colour; per part, its group.
  std::vector<WearKind> groupWear;
  std::vector<glm::vec4> groupDiffuse;
  std::vector<uint16_t> partGroup;
};

// Glass and lamps keep their own look, however dark (a lamp's housing, a tinted pane).
bool namesGlassOrLamp(const ModelPart& part) {
  const std::string name = lowerCase(part.material);
  for (const char* word : {"glass", "window", "light", "lamp"})
    if (name.find(word) != std::string::npos) return true;
  return false;
}

// How a body part of this look wears: paint creases and scrapes, dark plastic whitens, and glass,
// lamps, chrome and light trim stay as they are.
WearKind wearKindOf(const ModelPart& part, const SurfaceLook& look) {
  if (look.clearCoat) return WearKind::Paint;
  if (namesGlassOrLamp(part)) return WearKind::None;
  const glm::vec4 diffuse = diffuseOf(look);
  const float luminance = glm::dot(glm::vec3(diffuse), glm::vec3(0.2126f, 0.7152f, 0.0722f));
  return diffuse.a > 0.99f && look.metallic < 0.5f && luminance < 0.12f ? WearKind::Plastic : WearKind::None;
}

// Submeshes by look: parts that share a material draw as one, since a car of many named nodes would
// otherwise cost a draw call per glTF primitive, and software GL pays for each. Their index runs are
// laid out group after group in a new index buffer. With a livery, paint parts take it (every part
// does in a model that names no paint); without one, parts keep their colours.
// Every level lays its parts out in the same groups, so a level switch only moves each submesh's run.
// A body that wears (`wears`) draws its paint and dark plastic with the vertex colours.
PartLayout addPartSubmeshes(OgreScene& scene, Ogre::Mesh& mesh, std::span<const IndexLevel> levels, size_t vertexCount,
                            const std::vector<Image>& images, const std::optional<glm::vec3>& livery, const std::string& name,
                            bool wears = false) {
  const std::span<const ModelPart> parts = levels[0].parts;
  std::vector<std::vector<size_t>> groups;
  for (size_t p = 0; p < parts.size(); ++p) {
    auto group = std::find_if(groups.begin(), groups.end(), [&](const std::vector<size_t>& g) { return sameLook(parts[g[0]], parts[p]); });
    if (group == groups.end()) groups.push_back({p});
    else group->push_back(p);
  }
  PartLayout layout;
  std::vector<uint32_t>& ordered = layout.indices;
  layout.partMaterial.resize(parts.size());
  layout.partLook.resize(parts.size());
  layout.partGroup.resize(parts.size());
  for (const IndexLevel& level : levels) {
    std::vector<size_t>& partStart = layout.partStart.emplace_back(parts.size());
    std::vector<std::pair<size_t, size_t>>& groupRanges = layout.groupRanges.emplace_back();
    for (const std::vector<size_t>& group : groups) {
      const size_t first = ordered.size();
      for (size_t p : group) {
        partStart[p] = ordered.size();
        const auto run = level.indices.begin() + level.parts[p].firstIndex;
        ordered.insert(ordered.end(), run, run + level.parts[p].indexCount);
      }
      groupRanges.emplace_back(first, ordered.size() - first);
    }
  }
  layout.buffer = scene.createIndexBuffer(ordered, vertexCount);
  const std::vector<std::pair<size_t, size_t>>& groupRanges = layout.groupRanges[0];
  const bool namesPaint = !livery || std::any_of(parts.begin(), parts.end(), [](const ModelPart& part) { return isPaint(part); });
  for (size_t g = 0; g < groups.size(); ++g) {
    const ModelPart& part = parts[groups[g][0]];
    Ogre::SubMesh* sub = mesh.createSubMesh();
    sub->useSharedVertices = true;
    sub->indexData->indexBuffer = layout.buffer;
    sub->indexData->indexStart = groupRanges[g].first;
    sub->indexData->indexCount = groupRanges[g].second;
    const Image* image = part.image >= 0 ? &images[static_cast<size_t>(part.image)] : nullptr;
    SurfaceLook look = lookFor(part, image, livery.value_or(glm::vec3(1.0f)), namesPaint);
    const WearKind wear = wears && g <= UINT16_MAX ? wearKindOf(part, look) : WearKind::None;
    look.vertexColours = wear != WearKind::None;
    if (part.material != model::kInnerShellMaterial && !namesGlassOrLamp(part)) look = asRubberPhotographs(look);
    const Ogre::MaterialPtr material = scene.createSurfaceMaterial(name + "/part" + std::to_string(g), look);
    sub->setMaterial(material);
    layout.submeshes.push_back(sub);
    layout.groupWear.push_back(wear);
    layout.groupDiffuse.push_back(diffuseOf(look));
    for (size_t p : groups[g]) layout.partMaterial[p] = material, layout.partLook[p] = look,
                                 layout.partGroup[p] = uint16_t(std::min<size_t>(g, UINT16_MAX));
  }
  return layout;
}

// The rest pose a model's bodies wear from, and how each vertex wears (its part's look, as laid out).
// restNormals: the model's own, or what the body was given when the model has none.
std::shared_ptr<const WearSurface> wearSurfaceOf(const model::CarModel& model, std::span<const glm::vec3> bodyNormals,
                                                 const PartLayout& layout) {
  auto surface = std::make_shared<WearSurface>();
  const size_t n = model.mesh.positions.size();
  surface->restPositions = model.mesh.positions;
  if (model.mesh.normals.size() == n) surface->restNormals = model.mesh.normals;
  else surface->restNormals.assign(bodyNormals.begin(), bodyNormals.end());
  surface->kind.assign(n, WearKind::None);
  surface->look.assign(n, 0);
  for (size_t p = 0; p < model.parts.size(); ++p) {
    const uint16_t group = layout.partGroup[p];
    const ModelPart& part = model.parts[p];
    for (size_t i = part.firstIndex; i < part.firstIndex + part.indexCount && i < model.mesh.indices.size(); ++i) {
      const uint32_t v = model.mesh.indices[i];
      surface->kind[v] = layout.groupWear[group];
      surface->look[v] = group;
    }
  }
  return surface;
}

// Writes runs of the wear colours to the body's colour source (discard=false: only those rows change).
size_t writeColours(CarVisual& car, std::span<const warp::VertexRange> runs) {
  size_t bytes = 0;
  const std::span<const uint32_t> colours = car.wear->colours();
  for (const warp::VertexRange& run : runs) {
    if (run.count == 0) continue;
    car.colours->writeData(run.first * sizeof(uint32_t), run.count * sizeof(uint32_t), &colours[run.first], false);
    bytes += run.count * sizeof(uint32_t);
  }
  return bytes;
}

// Bounds of the positions grown by padding on every side; returns them.
Ogre::AxisAlignedBox setBounds(Ogre::Mesh& mesh, std::span<const glm::vec3> positions, float padding) {
  glm::vec3 lo(0.0f), hi(0.0f);
  if (!positions.empty()) lo = hi = positions[0];
  for (const glm::vec3& v : positions) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  lo -= glm::vec3(padding);
  hi += glm::vec3(padding);
  const Ogre::AxisAlignedBox box(toOgre(lo), toOgre(hi));
  mesh._setBounds(box, false);
  mesh._setBoundingSphereRadius(glm::length(glm::max(glm::abs(lo), glm::abs(hi))));
  return box;
}

// Writes a run of an index buffer in the buffer's index width (discard=false: only that run changes).
void writeIndices(Ogre::HardwareIndexBuffer& buffer, size_t first, std::span<const uint32_t> values) {
  if (buffer.getType() == Ogre::HardwareIndexBuffer::IT_16BIT) {
    const std::vector<uint16_t> narrow(values.begin(), values.end());
    buffer.writeData(first * sizeof(uint16_t), narrow.size() * sizeof(uint16_t), narrow.data(), false);
  } else {
    buffer.writeData(first * sizeof(uint32_t), values.size() * sizeof(uint32_t), values.data(), false);
  }
}

// Which pane (CarPoses::brokenPanes order) a triangle of a part made of this material is, from its
// rest centroid and normal against the body's centre; -1 for bodywork. Lamps by their side; glass
// facing sideways by its side, the rest by its end (windscreen ahead of the centre).
int paneOf(const std::string& material, const glm::vec3& centroid, const glm::vec3& normal, const glm::vec3& centre) {
  const std::string name = lowerCase(material);
  const bool left = centroid.x >= centre.x;
  const auto has = [&name](const char* word) { return name.find(word) != std::string::npos; };
  if (has("headlight") || has("headlamp")) return left ? 0 : 1;
  if (has("taillight") || has("taillamp")) return left ? 2 : 3;
  if (!has("glass") && !has("window")) return -1;
  const float length = glm::length(normal);
  if (length > 0.0f && std::abs(normal.x) > 0.55f * length) return normal.x > 0.0f ? 6 : 7;
  return centroid.z >= centre.z ? 4 : 5;
}

// Each pane's triangles in the body's index buffer (laid out as `layout` says), per level of detail,
// the pieces they are on and the part whose look the pane has.
struct PaneTriangles {
  std::vector<std::array<std::vector<size_t>, kPanes>> levels;  // per level, per pane: where each triangle starts
  std::array<uint32_t, kPanes> pieces{};                         // per pane: a bit per piece its triangles are on
  std::array<int, kPanes> part{};                                // per pane: its first part; -1: the car has none

  std::array<std::vector<size_t>, kPanes> everyLevel() const {
    std::array<std::vector<size_t>, kPanes> all;
    for (const auto& level : levels)
      for (size_t pane = 0; pane < kPanes; ++pane) all[pane].insert(all[pane].end(), level[pane].begin(), level[pane].end());
    return all;
  }
};

PaneTriangles paneTriangles(const PartLayout& layout, std::span<const IndexLevel> levels, std::span<const glm::vec3> positions,
                            std::span<const int> pieceOfPart) {
  glm::vec3 low(INFINITY), high(-INFINITY);
  for (const glm::vec3& p : positions) low = glm::min(low, p), high = glm::max(high, p);
  const glm::vec3 centre = 0.5f * (low + high);
  PaneTriangles panes;
  panes.part.fill(-1);
  for (size_t l = 0; l < levels.size(); ++l) {
    std::array<std::vector<size_t>, kPanes>& byPane = panes.levels.emplace_back();
    const std::span<const ModelPart> parts = levels[l].parts;
    for (size_t p = 0; p < parts.size(); ++p) {
      const size_t start = layout.partStart[l][p];
      for (size_t i = start; i + 2 < start + parts[p].indexCount; i += 3) {
        const glm::vec3 &a = positions[layout.indices[i]], &b = positions[layout.indices[i + 1]], &c = positions[layout.indices[i + 2]];
        const int pane = paneOf(parts[p].material, (a + b + c) / 3.0f, glm::cross(b - a, c - a), centre);
        if (pane < 0) continue;
        byPane[size_t(pane)].push_back(i);
        if (panes.part[size_t(pane)] < 0) panes.part[size_t(pane)] = int(p);
        if (p < pieceOfPart.size() && pieceOfPart[p] >= 0) panes.pieces[size_t(pane)] |= 1u << unsigned(pieceOfPart[p]);
      }
    }
  }
  return panes;
}

// The triangles of the panes that lie in the body's run [from, from + count) of full detail, as
// they lie in the piece's indices from `at`.
void addPaneTriangles(PieceVisual& piece, const PaneTriangles& panes, size_t from, size_t count, size_t at) {
  for (size_t pane = 0; pane < kPanes; ++pane)
    for (const size_t t : panes.levels[0][pane])
      if (t >= from && t < from + count) piece.paneTriangles[pane].push_back(at + (t - from));
}

// Piece `id` of a body: its parts' runs in the body's index buffer, and their triangles as a mesh of
// their own on the body's vertex buffers (so the piece is drawn as crushed as the body is), with the
// body's materials. The node is hidden until the piece comes off.
// Hidden on the body, a piece is hidden at every level.
PieceVisual makePiece(OgreScene& scene, const std::string& name, const Ogre::Mesh& body, const PartLayout& layout,
                      std::span<const IndexLevel> levels, std::span<const int> pieceOfPart, int id,
                      std::span<const glm::vec3> positions, float boundsPadding, const PaneTriangles& panes) {
  const std::span<const ModelPart> parts = levels[0].parts;
  PieceVisual piece;
  piece.id = id;
  piece.mesh = Ogre::MeshManager::getSingleton().createManual(name, Ogre::RGN_DEFAULT);
  piece.mesh->sharedVertexData = body.sharedVertexData->clone(false);  // the same buffers, not a copy
  std::vector<uint32_t> indices;
  std::vector<Ogre::SubMesh*> submeshes;
  for (size_t p = 0; p < parts.size(); ++p) {
    if (pieceOfPart[p] != id) continue;
    for (size_t l = 0; l < levels.size(); ++l) piece.runs.emplace_back(layout.partStart[l][p], levels[l].parts[p].indexCount);
    Ogre::SubMesh* sub = piece.mesh->createSubMesh();
    sub->useSharedVertices = true;
    sub->indexData->indexStart = indices.size();
    sub->indexData->indexCount = parts[p].indexCount;
    sub->setMaterial(layout.partMaterial[p]);
    submeshes.push_back(sub);
    const size_t from = layout.partStart[0][p];
    addPaneTriangles(piece, panes, from, parts[p].indexCount, indices.size());
    const auto run = layout.indices.begin() + std::ptrdiff_t(from);
    indices.insert(indices.end(), run, run + parts[p].indexCount);
  }
  piece.indices = scene.createIndexBuffer(indices, positions.size());
  for (Ogre::SubMesh* sub : submeshes) sub->indexData->indexBuffer = piece.indices;
  std::vector<glm::vec3> corners;
  corners.reserve(indices.size());
  for (uint32_t i : indices) corners.push_back(positions[i]);
  setBounds(*piece.mesh, corners, boundsPadding);
  piece.mesh->load();
  Ogre::SceneManager* sm = scene.sceneManager();
  piece.node = sm->getRootSceneNode()->createChildSceneNode();
  piece.node->attachObject(sm->createEntity(piece.mesh));
  piece.node->setVisible(false);
  piece.indexCopy = std::move(indices);
  return piece;
}

// Texture coordinates laid flat across each pane (full detail) around its middle: the crack
// texture's circle reaches the pane's farthest vertex, so the cracks run out to its frame.
std::vector<glm::vec2> paneUvs(const PaneTriangles& panes, std::span<const uint32_t> indices, std::span<const glm::vec3> positions) {
  std::vector<glm::vec2> uvs(positions.size(), glm::vec2(0.5f));
  for (const std::vector<size_t>& triangles : panes.levels[0]) {
    glm::vec3 normal(0.0f), centre(0.0f);
    float area = 0.0f;
    for (size_t first : triangles) {
      const glm::vec3 &a = positions[indices[first]], &b = positions[indices[first + 1]], &c = positions[indices[first + 2]];
      const glm::vec3 n = glm::cross(b - a, c - a);
      normal += n, area += glm::length(n), centre += glm::length(n) * (a + b + c) / 3.0f;
    }
    if (!(area > 0.0f)) continue;
    centre /= area;
    normal = glm::length(normal) > 0.0f ? glm::normalize(normal) : glm::vec3(0.0f, 0.0f, 1.0f);
    const glm::vec3 across = glm::normalize(glm::cross(std::abs(normal.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), normal));
    const glm::vec3 upward = glm::cross(normal, across);
    float reach = 1e-6f;
    for (size_t first : triangles)
      for (size_t k = 0; k < 3; ++k) {
        const glm::vec3 d = positions[indices[first + k]] - centre;
        reach = std::max(reach, glm::length(d - glm::dot(d, normal) * normal));
      }
    for (size_t first : triangles)
      for (size_t k = 0; k < 3; ++k) {
        const glm::vec3 d = positions[indices[first + k]] - centre;
        uvs[indices[first + k]] = glm::vec2(0.5f) + (0.5f / reach) * glm::vec2(glm::dot(d, across), -glm::dot(d, upward));
      }
  }
  return uvs;
}

// The overlay's runs: every pane's triangles, level after level, copied from the body's indices.
std::vector<uint32_t> overlayIndices(PaneOverlay& overlay, const PaneTriangles& panes, std::span<const uint32_t> bodyIndices) {
  std::vector<uint32_t> indices;
  for (size_t pane = 0; pane < kPanes; ++pane)
    for (const auto& level : panes.levels) {
      const size_t first = indices.size();
      for (size_t t : level[pane]) indices.insert(indices.end(), bodyIndices.begin() + std::ptrdiff_t(t), bodyIndices.begin() + std::ptrdiff_t(t + 3));
      overlay.levelRuns[pane].emplace_back(first, indices.size() - first);
    }
  return indices;
}

// The car's panes as an overlay mesh on its vertex buffers (source 0 positions, 1 normals), each
// pane cracked in its own glass's look. Empty for a car with no panes.
PaneOverlay makePaneOverlay(OgreScene& scene, const std::string& name, const PartLayout& layout, const PaneTriangles& panes,
                            std::span<const glm::vec3> positions, const Ogre::VertexData& body, const Image& cracks, float boundsPadding) {
  PaneOverlay overlay;
  overlay.pieces = panes.pieces;
  const std::vector<uint32_t> indices = overlayIndices(overlay, panes, layout.indices);
  if (indices.empty()) return overlay;
  overlay.mesh = Ogre::MeshManager::getSingleton().createManual(name, Ogre::RGN_DEFAULT);
  auto* data = new Ogre::VertexData();
  overlay.mesh->sharedVertexData = data;
  data->vertexCount = positions.size();
  data->vertexDeclaration->addElement(0, 0, Ogre::VET_FLOAT3, Ogre::VES_POSITION);
  data->vertexDeclaration->addElement(1, 0, Ogre::VET_FLOAT3, Ogre::VES_NORMAL);
  data->vertexBufferBinding->setBinding(0, body.vertexBufferBinding->getBuffer(0));
  data->vertexBufferBinding->setBinding(1, body.vertexBufferBinding->getBuffer(1));
  overlay.uvs = bindUvs(*data, paneUvs(panes, layout.indices, positions));
  const Ogre::HardwareIndexBufferSharedPtr buffer = scene.createIndexBuffer(indices, positions.size());
  for (size_t pane = 0; pane < kPanes; ++pane) {
    if (panes.part[pane] < 0 || overlay.levelRuns[pane][0].second == 0) continue;
    Ogre::SubMesh* sub = overlay.mesh->createSubMesh();
    sub->useSharedVertices = true;
    sub->indexData->indexBuffer = buffer;
    sub->indexData->indexStart = overlay.levelRuns[pane][0].first;
    sub->indexData->indexCount = overlay.levelRuns[pane][0].second;
    SurfaceLook look = layout.partLook[size_t(panes.part[pane])];
    look.image = nullptr;  // the texture coordinates are the crack's
    look.overlay = &cracks;
    overlay.cracked[pane] = scene.createSurfaceMaterial(name + "/cracked" + std::to_string(pane), look);
    sub->setMaterial(overlay.cracked[pane]);
    overlay.submeshes[pane] = sub;
  }
  setBounds(*overlay.mesh, positions, boundsPadding);
  overlay.mesh->load();
  return overlay;
}

// The overlay drawn with `node` (the body's, or a torn-off piece's), each pane hidden until it cracks.
std::array<Ogre::SubEntity*, kPanes> attachPaneOverlay(const PaneOverlay& overlay, Ogre::SceneManager& sm, Ogre::SceneNode& node) {
  std::array<Ogre::SubEntity*, kPanes> subEntities{};
  if (!overlay.mesh) return subEntities;
  Ogre::Entity* entity = sm.createEntity(overlay.mesh);
  node.attachObject(entity);
  size_t next = 0;
  for (size_t pane = 0; pane < kPanes; ++pane)
    if (overlay.submeshes[pane]) {
      subEntities[pane] = entity->getSubEntity(next++);
      subEntities[pane]->setVisible(false);
    }
  return subEntities;
}

// The car's pane overlay drawn with its body, and with each piece that has glass, where it lies.
void attachPaneOverlays(CarVisual& car, Ogre::SceneManager& sm) {
  car.overlay.subEntities = attachPaneOverlay(car.overlay, sm, *car.bodyNode);
  for (PieceVisual& piece : car.pieces)
    if (std::any_of(piece.paneTriangles.begin(), piece.paneTriangles.end(), [](const auto& t) { return !t.empty(); }))
      piece.overlay = attachPaneOverlay(car.overlay, sm, *piece.node);
}

// A pane's triangles in an index buffer (the body's or a piece's): degenerate while the pane is
// cracked or broken (its overlay draws it), `whole` written back once it is whole again.
void writePaneTriangles(Ogre::HardwareIndexBuffer& buffer, std::span<const size_t> triangles, const std::vector<uint32_t>& whole, bool off) {
  constexpr uint32_t kGone[3] = {0u, 0u, 0u};
  for (const size_t first : triangles)
    writeIndices(buffer, first, off ? std::span<const uint32_t>(kGone) : std::span<const uint32_t>(whole.data() + first, 3));
}

void showLook(Ogre::SubEntity* sub, PaneLook look, PaneLook& shown, const Ogre::MaterialPtr& cracked, const Ogre::MaterialPtr& deadLamp) {
  if (!sub || look == shown) return;
  sub->setVisible(look != PaneLook::None);
  if (look != PaneLook::None) sub->setMaterial(look == PaneLook::Cracked ? cracked : deadLamp);
  shown = look;
}

// A cracked pane is drawn with cracks over its glass, a shattered lamp as its dead housing, a
// shattered window not at all; on the body they are hidden (their triangles degenerate, as a
// torn-off piece's), and whole again after a repair they are written back. A pane on a piece that
// is off is drawn so with the piece, where it lies. Runs after showPieces, which may have written
// the body's back.
void showPanes(CarVisual& car, const CarPoses& poses, bool piecesChanged, const Ogre::MaterialPtr& deadLamp) {
  const uint32_t hidden = poses.crackedPanes | poses.brokenPanes;
  for (size_t pane = 0; pane < kPanes; ++pane) {
    const uint32_t bit = 1u << unsigned(pane);
    const bool off = (hidden & bit) != 0;
    if (off != ((car.hiddenPanes & bit) != 0) || (off && piecesChanged))
      writePaneTriangles(*car.indices, car.paneTriangles[pane], car.indexCopy, off);
    PaneLook look = PaneLook::None;
    if (poses.brokenPanes & bit) look = pane < kLamps ? PaneLook::DeadLamp : PaneLook::None;
    else if (poses.crackedPanes & bit) look = PaneLook::Cracked;
    const Ogre::MaterialPtr& cracked = car.overlay.cracked[pane];
    const bool withPiece = (car.overlay.pieces[pane] & poses.piecesOff) != 0;
    showLook(car.overlay.subEntities[pane], withPiece ? PaneLook::None : look, car.overlay.shown[pane], cracked, deadLamp);
    for (PieceVisual& piece : car.pieces) {
      if (piece.paneTriangles[pane].empty()) continue;
      if (off != ((piece.hiddenPanes & bit) != 0)) writePaneTriangles(*piece.indices, piece.paneTriangles[pane], piece.indexCopy, off);
      const bool pieceOff = (poses.piecesOff >> unsigned(piece.id) & 1u) != 0;
      showLook(piece.overlay[pane], pieceOff ? look : PaneLook::None, piece.shown[pane], cracked, deadLamp);
    }
  }
  car.hiddenPanes = hidden;
  for (PieceVisual& piece : car.pieces) piece.hiddenPanes = hidden;
}

// Hides the pieces that are off on the body and shows them where they lie.
void showPieces(CarVisual& car, const CarPoses& poses) {
  // A piece that is off leaves degenerate triangles (every index 0) in the body's index buffer, so
  // the body draws as many batches as before; back on, its indices are written back.
  for (PieceVisual& piece : car.pieces) {
    const uint32_t bit = 1u << unsigned(piece.id);
    if ((car.piecesOff & bit) != (poses.piecesOff & bit))
      for (const auto& [first, count] : piece.runs) {
        const std::vector<uint32_t> hidden(count, 0u);
        const std::span<const uint32_t> on(car.indexCopy.data() + first, count);
        writeIndices(*car.indices, first, poses.piecesOff & bit ? std::span<const uint32_t>(hidden) : on);
      }
    piece.node->setVisible(false);
  }
  car.piecesOff = poses.piecesOff;
  for (const LoosePiece& loose : poses.loosePieces) {
    const auto piece = std::find_if(car.pieces.begin(), car.pieces.end(), [&](const PieceVisual& p) { return p.id == loose.piece; });
    if (piece == car.pieces.end()) continue;
    piece->node->setPosition(toOgre(loose.pose.position));
    piece->node->setOrientation(toOgre(loose.pose.rotation));
    piece->node->setVisible(true);
  }
}

// One of the model's own wheels as a static mesh with its own materials (wheels take no livery).
Ogre::MeshPtr wheelMesh(OgreScene& scene, const std::string& name, const model::WheelModel& wheel,
                        const std::vector<model::Image>& images) {
  Ogre::MeshPtr mesh = Ogre::MeshManager::getSingleton().createManual(name, Ogre::RGN_DEFAULT);
  auto* data = new Ogre::VertexData();
  mesh->sharedVertexData = data;
  data->vertexCount = wheel.mesh.positions.size();
  bindSource(*data, 0, Ogre::VES_POSITION, wheel.mesh.positions, Ogre::HardwareBuffer::HBU_STATIC_WRITE_ONLY);
  bindSource(*data, 1, Ogre::VES_NORMAL, wheel.mesh.normals, Ogre::HardwareBuffer::HBU_STATIC_WRITE_ONLY);
  bindUvs(*data, wheel.mesh.uvs);
  const IndexLevel level{wheel.mesh.indices, wheel.parts};
  addPartSubmeshes(scene, *mesh, {&level, 1}, data->vertexCount, images, std::nullopt, name);
  setBounds(*mesh, wheel.mesh.positions, 0.0f);
  mesh->load();
  return mesh;
}

// The body's two-sided groups, each with a copy of its material without the back-face pass (the
// passes that cull front faces). Made before the first frame, so the shader generator builds the
// copy's shaders with the original's.
std::vector<TwoSidedGroup> twoSidedGroups(Ogre::Entity& body) {
  std::vector<TwoSidedGroup> groups;
  for (size_t i = 0; i < body.getNumSubEntities(); ++i) {
    Ogre::SubEntity* sub = body.getSubEntity(i);
    const Ogre::MaterialPtr& material = sub->getMaterial();
    Ogre::Technique* technique = material->getTechnique(0);
    if (technique->getNumPasses() < 2) continue;
    Ogre::MaterialPtr frontOnly = material->clone(material->getName() + "/frontOnly");
    Ogre::Technique* copy = frontOnly->getTechnique(0);
    for (unsigned short pass = copy->getNumPasses(); pass-- > 0;)
      if (copy->getPass(pass)->getCullingMode() == Ogre::CULL_ANTICLOCKWISE) copy->removePass(pass);
    groups.push_back({sub, material, frontOnly});
  }
  return groups;
}

bool sameVertices(std::span<const glm::vec3> a, std::span<const glm::vec3> b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

}  // namespace

struct Renderer::Impl {
  OgreScene scene;
  Effects effects;  // destroyed before the scene that owns Ogre
  std::vector<CarVisual> cars;
  // Per model, the rest pose its bodies wear from (shared: a field of one model holds it once).
  std::vector<std::pair<const model::CarModel*, std::shared_ptr<const WearSurface>>> wearSurfaces;
  Ogre::MeshPtr wheelMesh;
  Ogre::MeshPtr shadowMesh;
  const Image cracks = crackTexture(256);  // every cracked pane's
  Ogre::MaterialPtr deadLamp;              // every broken lamp's
  bool drewFrame = false;

  Impl(Window& window, const RendererSettings& settings)
      : scene(window, settings), effects(*scene.sceneManager(), settings.effects) {
    wheelMesh = scene.createCylinderMesh("crumple/wheel", 24);
    shadowMesh = scene.createShadowBlobMesh("crumple/shadow");
    const Image housing = deadLampTexture(64);
    deadLamp = scene.createSurfaceMaterial("crumple/deadLamp", {glm::vec4(1.0f), 0.0f, 0.7f, glm::vec3(0.0f), false, &housing});
  }

  ~Impl() {
    // Handles released while the managers that own them still exist (OgreScene's destructor).
    for (CarVisual& car : cars) {
      car.positions.reset();
      car.normals.reset();
      car.uvs.reset();
      car.colours.reset();
      car.indices.reset();
      car.mesh.reset();
      for (PieceVisual& piece : car.pieces) {
        piece.indices.reset();
        piece.mesh.reset();
      }
      car.overlay = {};
      for (Ogre::MeshPtr& wheel : car.wheelMeshes) wheel.reset();
      car.twoSided.clear();
    }
    wheelMesh.reset();
    shadowMesh.reset();
    deadLamp.reset();
  }

  // The car's wear colours, from its model's rest pose (made once per model) and its livery.
  void startWear(CarVisual& car, const model::CarModel& model, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                 const PartLayout& layout) {
    auto surface = std::find_if(wearSurfaces.begin(), wearSurfaces.end(), [&](const auto& s) { return s.first == &model; });
    if (surface == wearSurfaces.end()) surface = wearSurfaces.insert(surface, {&model, wearSurfaceOf(model, normals, layout)});
    car.wear.emplace(surface->second, layout.groupDiffuse);
    car.dented = !sameVertices(positions, model.mesh.positions);  // the body may come dented (a late join)
    car.wear->redraw(0, uint32_t(car.vertexCount), positions, normals);
    car.colours->writeData(0, car.colours->getSizeInBytes(), car.wear->colours().data(), true);
  }

  CarVisual& car(int index) {
    if (index < 0 || static_cast<size_t>(index) >= cars.size()) throw std::out_of_range("no such car visual");
    return cars[static_cast<size_t>(index)];
  }
};

Renderer::Renderer(Window& window, const RendererSettings& settings)
    : impl_(std::make_unique<Impl>(window, settings)) {}

Renderer::~Renderer() = default;

int Renderer::addCar(const model::CarModel& model, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                     const glm::vec3& paint, const WheelShape& wheel, float boundsPadding, std::span<const int> pieceOfPart,
                     std::span<const model::LodLevel> lods) {
  const int index = static_cast<int>(impl_->cars.size());
  const std::string name = "crumple/car" + std::to_string(index);
  if (model.mesh.positions.size() != positions.size())
    throw std::invalid_argument("car body of " + std::to_string(positions.size()) + " vertices for a model of " +
                                std::to_string(model.mesh.positions.size()));
  if (!pieceOfPart.empty() && pieceOfPart.size() != model.parts.size())
    throw std::invalid_argument("pieces given for " + std::to_string(pieceOfPart.size()) + " parts of a model of " +
                                std::to_string(model.parts.size()));
  CarVisual car;
  car.vertexCount = positions.size();
  car.checkArrays(positions, normals);

  car.mesh = Ogre::MeshManager::getSingleton().createManual(name, Ogre::RGN_DEFAULT);
  auto* vertexData = new Ogre::VertexData();
  car.mesh->sharedVertexData = vertexData;
  vertexData->vertexCount = car.vertexCount;
  // Positions and normals each in their own dynamic source, straight from the warp module's arrays,
  // so a dent uploads the changed rows with no staging copy; UVs never change.
  car.positions = bindSource(*vertexData, 0, Ogre::VES_POSITION, positions, Ogre::HardwareBuffer::HBU_DYNAMIC_WRITE_ONLY);
  car.normals = bindSource(*vertexData, 1, Ogre::VES_NORMAL, normals, Ogre::HardwareBuffer::HBU_DYNAMIC_WRITE_ONLY);
  car.uvs = bindUvs(*vertexData, model.mesh.uvs);
  car.colours = bindColours(*vertexData);  // before any piece shares the vertex data
  std::vector<IndexLevel> levels = {{model.mesh.indices, model.parts}};
  for (const model::LodLevel& lod : lods) {
    if (lod.parts.size() != model.parts.size())
      throw std::invalid_argument("a level of detail of " + std::to_string(lod.parts.size()) + " parts for a model of " +
                                  std::to_string(model.parts.size()));
    levels.push_back({lod.indices, lod.parts});
  }
  PartLayout layout = addPartSubmeshes(impl_->scene, *car.mesh, levels, car.vertexCount, model.images, paint, name, true);
  impl_->startWear(car, model, positions, normals, layout);
  car.submeshes = layout.submeshes;
  car.levelRuns = layout.groupRanges;
  car.levelError = {0.0f};
  for (const model::LodLevel& lod : lods) car.levelError.push_back(lod.error);
  // Padded once by the deepest dent allowed, so the bounds stay valid however the body deforms.
  const Ogre::AxisAlignedBox bounds = setBounds(*car.mesh, positions, boundsPadding);
  car.mesh->load();
  const PaneTriangles panes = paneTriangles(layout, levels, positions, pieceOfPart);
  for (int id = 0; id < 32; ++id)
    if (std::find(pieceOfPart.begin(), pieceOfPart.end(), id) != pieceOfPart.end())
      car.pieces.push_back(makePiece(impl_->scene, name + "/piece" + std::to_string(id), *car.mesh, layout, levels, pieceOfPart, id,
                                     positions, boundsPadding, panes));
  car.paneTriangles = panes.everyLevel();
  car.overlay = makePaneOverlay(impl_->scene, name + "/panes", layout, panes, positions, *vertexData, impl_->cracks, boundsPadding);
  car.indices = std::move(layout.buffer);
  car.indexCopy = std::move(layout.indices);

  Ogre::SceneManager* sm = impl_->scene.sceneManager();
  car.bodyNode = sm->getRootSceneNode()->createChildSceneNode();
  Ogre::Entity* body = sm->createEntity(car.mesh);
  car.bodyNode->attachObject(body);
  car.twoSided = twoSidedGroups(*body);
  attachPaneOverlays(car, *sm);
  const bool ownWheels = model.wheels.size() == car.wheelNodes.size();
  for (size_t w = 0; w < car.wheelNodes.size(); ++w) {
    Ogre::SceneNode*& wheelNode = car.wheelNodes[w];
    wheelNode = sm->getRootSceneNode()->createChildSceneNode();
    if (ownWheels) {
      // The model's wheel, in car-local axes around its centre: the physics wheel's pose spins and steers it.
      car.wheelMeshes[w] = wheelMesh(impl_->scene, name + "/wheel" + std::to_string(w), model.wheels[w], model.images);
      wheelNode->attachObject(sm->createEntity(car.wheelMeshes[w]));
      continue;
    }
    Ogre::Entity* tyre = sm->createEntity(impl_->wheelMesh);
    tyre->setMaterial(impl_->scene.tyreMaterial());
    wheelNode->attachObject(tyre);
    wheelNode->setScale(wheel.width, wheel.radius, wheel.radius);
  }
  if (impl_->scene.settings().shadows && !impl_->scene.settings().shadowMaps) {
    car.shadowNode = sm->getRootSceneNode()->createChildSceneNode();
    car.shadowNode->attachObject(sm->createEntity(impl_->shadowMesh));
    car.shadowNode->setScale(bounds.getSize().x, 1.0f, bounds.getSize().z);
  }
  impl_->cars.push_back(std::move(car));
  return index;
}

void Renderer::setCarPoses(int index, const CarPoses& poses) {
  CarVisual& car = impl_->car(index);
  const bool piecesChanged = car.piecesOff != poses.piecesOff;
  showPieces(car, poses);
  showPanes(car, poses, piecesChanged, impl_->deadLamp);
  writeColours(car, car.wear->setScrapes(poses.scrapes));
  car.bodyNode->setPosition(toOgre(poses.body.position));
  car.bodyNode->setOrientation(toOgre(poses.body.rotation));
  for (size_t w = 0; w < car.wheelNodes.size(); ++w) {
    car.wheelNodes[w]->setPosition(toOgre(poses.wheels[w].position));
    car.wheelNodes[w]->setOrientation(toOgre(poses.wheels[w].rotation));
  }
  if (car.shadowNode) {
    // The blob lies on the ground under the body, turned with the car's heading only.
    const glm::vec3 forward = poses.body.rotation * glm::vec3(0.0f, 0.0f, 1.0f);
    car.shadowNode->setPosition(poses.body.position.x, 0.02f, poses.body.position.z);
    car.shadowNode->setOrientation(
        Ogre::Quaternion(Ogre::Radian(std::atan2(forward.x, forward.z)), Ogre::Vector3::UNIT_Y));
  }
}

size_t Renderer::uploadBodyRanges(int index, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                                  std::span<const warp::VertexRange> ranges) {
  CarVisual& car = impl_->car(index);
  car.checkArrays(positions, normals);
  size_t bytes = 0;
  for (const warp::VertexRange& range : ranges) {
    if (size_t(range.first) + range.count > car.vertexCount)
      throw std::out_of_range("vertex range " + std::to_string(range.first) + "+" + std::to_string(range.count) +
                              " beyond the body's " + std::to_string(car.vertexCount) + " vertices");
    if (range.count == 0) continue;
    car.dented = true;
    const size_t offset = range.first * kVec3Bytes, length = range.count * kVec3Bytes;
    // discard=false: a partial write with discard would orphan (and lose) the rest of the buffer.
    car.positions->writeData(offset, length, &positions[range.first], false);
    car.normals->writeData(offset, length, &normals[range.first], false);
    car.wear->redraw(range.first, range.count, positions, normals);
    bytes += 2 * length;
  }
  return bytes + writeColours(car, ranges);
}

size_t Renderer::uploadWholeBody(int index, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
  CarVisual& car = impl_->car(index);
  car.checkArrays(positions, normals);
  car.dented = true;
  car.positions->writeData(0, car.positions->getSizeInBytes(), positions.data(), true);
  car.normals->writeData(0, car.normals->getSizeInBytes(), normals.data(), true);
  car.wear->redraw(0, uint32_t(car.vertexCount), positions, normals);
  car.colours->writeData(0, car.colours->getSizeInBytes(), car.wear->colours().data(), true);
  return car.positions->getSizeInBytes() + car.normals->getSizeInBytes() + car.colours->getSizeInBytes();
}

std::vector<glm::vec3> Renderer::readBackPositions(int index) { return readBack(*impl_->car(index).positions); }
std::vector<glm::vec3> Renderer::readBackNormals(int index) { return readBack(*impl_->car(index).normals); }
std::vector<uint32_t> Renderer::readBackColours(int index) {
  Ogre::HardwareVertexBuffer& buffer = *impl_->car(index).colours;
  std::vector<uint32_t> out(buffer.getNumVertices());
  buffer.readData(0, buffer.getSizeInBytes(), out.data());
  return out;
}

void Renderer::addStaticMesh(const StaticMesh& mesh) { impl_->scene.addStaticMesh(mesh); }
void Renderer::addTrees(std::span<const TreeVisual> trees) { impl_->scene.addTrees(trees); }

void Renderer::setCamera(const CameraView& view) {
  Ogre::Camera* camera = impl_->scene.camera();
  Ogre::SceneNode* node = camera->getParentSceneNode();
  node->setPosition(toOgre(view.eye));
  node->lookAt(toOgre(view.target), Ogre::Node::TS_WORLD);
  camera->setFOVy(Ogre::Radian(view.fovY));
}

void Renderer::setDebugLines(std::span<const LineSegment> lines) { impl_->scene.setDebugLines(lines); }
void Renderer::setHud(const HudContent& hud) { impl_->scene.hud().update(hud); }
void Renderer::setHudVisible(bool visible) { impl_->scene.hud().setVisible(visible); }
void Renderer::setEffects(const EffectsFrame& frame, double dt) { impl_->effects.update(frame, float(dt)); }
// Each car at the coarsest level whose error spans at most kLodMaxPixelError pixels where it is
// (measured to the nearest point of its bounds as last drawn, so a long car seen end-on is as near
// as its nose).
void Renderer::renderFrame() {
  Ogre::Camera* camera = impl_->scene.camera();
  const Ogre::Vector3 eye = camera->getDerivedPosition();
  const float pixelsPerRadian = 0.5f * float(camera->getViewport()->getActualHeight()) / std::tan(0.5f * camera->getFOVy().valueRadians());
  for (CarVisual& car : impl_->cars) {
    const Ogre::AxisAlignedBox& bounds = car.bodyNode->_getWorldAABB();  // null before its first frame
    const float distance = std::max(1e-3f, bounds.isFinite() ? bounds.distance(eye) : car.bodyNode->_getDerivedPosition().distance(eye));
    int level = 0;
    while (level + 1 < int(car.levelError.size()) && car.levelError[size_t(level) + 1] / distance * pixelsPerRadian <= kLodMaxPixelError)
      ++level;
    if (level != car.level) car.drawAtLevel(level);
    // The first frame draws every pass, so that all their shaders are built while the race loads. A
    // coarser level's back faces come through its front in specks, and its folds are a few pixels.
    const bool eyeInside = bounds.isFinite() && bounds.contains(eye);
    car.drawBackFaces(!impl_->drewFrame || eyeInside || (car.dented && level == 0));
  }
  impl_->scene.renderFrame();
  impl_->drewFrame = true;
}

int Renderer::drawnLevel(int car) { return impl_->car(car).level; }
int Renderer::levelCount(int car) { return int(impl_->car(car).levelRuns.size()); }
bool Renderer::drewBackFaces(int car) { return impl_->car(car).backFaces; }
void Renderer::saveScreenshot(const std::string& path) { impl_->scene.saveScreenshot(path); }

}  // namespace crumple::render
