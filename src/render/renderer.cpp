#include "crumple/render/renderer.hpp"

#include "crumple/render/window.hpp"
#include "ogre_scene.hpp"

#include <Ogre.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace crumple::render {

namespace {

Ogre::Vector3 toOgre(const glm::vec3& v) { return {v.x, v.y, v.z}; }
Ogre::Quaternion toOgre(const glm::quat& q) { return {q.w, q.x, q.y, q.z}; }

constexpr size_t kVec3Bytes = sizeof(float) * 3;

// A deformable car body and its wheels in the scene.
struct CarVisual {
  Ogre::MeshPtr mesh;
  Ogre::SceneNode* bodyNode = nullptr;
  Ogre::SceneNode* shadowNode = nullptr;
  std::array<Ogre::SceneNode*, 4> wheelNodes{};
  Ogre::HardwareVertexBufferSharedPtr positions;  // dynamic: rewritten where the body dents
  Ogre::HardwareVertexBufferSharedPtr normals;    // dynamic
  Ogre::HardwareVertexBufferSharedPtr uvs;        // static
  Ogre::HardwareIndexBufferSharedPtr indices;     // static, shared by the parts' submeshes
  size_t vertexCount = 0;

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
  SurfaceLook look{part.baseColour, part.metallic, part.roughness, part.emissive, false, image};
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

}  // namespace

struct Renderer::Impl {
  OgreScene scene;
  std::vector<CarVisual> cars;
  Ogre::MeshPtr wheelMesh;
  Ogre::MeshPtr shadowMesh;

  Impl(Window& window, const RendererSettings& settings) : scene(window, settings) {
    wheelMesh = scene.createCylinderMesh("crumple/wheel", 24);
    shadowMesh = scene.createShadowBlobMesh("crumple/shadow");
  }

  ~Impl() {
    // Handles released while the managers that own them still exist (OgreScene's destructor).
    for (CarVisual& car : cars) {
      car.positions.reset();
      car.normals.reset();
      car.uvs.reset();
      car.indices.reset();
      car.mesh.reset();
    }
    wheelMesh.reset();
    shadowMesh.reset();
  }

  CarVisual& car(int index) {
    if (index < 0 || static_cast<size_t>(index) >= cars.size()) throw std::out_of_range("no such car visual");
    return cars[static_cast<size_t>(index)];
  }
};

Renderer::Renderer(Window& window, const RendererSettings& settings)
    : impl_(std::make_unique<Impl>(window, settings)) {}

Renderer::~Renderer() = default;

int Renderer::addCar(const CarModel& model, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                     const glm::vec3& paint, const WheelShape& wheel, float boundsPadding) {
  auto& hbm = Ogre::HardwareBufferManager::getSingleton();
  const int index = static_cast<int>(impl_->cars.size());
  const std::string name = "crumple/car" + std::to_string(index);
  if (model.mesh.positions.size() != positions.size())
    throw std::invalid_argument("car body of " + std::to_string(positions.size()) + " vertices for a model of " +
                                std::to_string(model.mesh.positions.size()));
  CarVisual car;
  car.vertexCount = positions.size();
  car.checkArrays(positions, normals);

  car.mesh = Ogre::MeshManager::getSingleton().createManual(name, Ogre::RGN_DEFAULT);
  auto* vertexData = new Ogre::VertexData();
  car.mesh->sharedVertexData = vertexData;
  vertexData->vertexCount = car.vertexCount;
  Ogre::VertexDeclaration* decl = vertexData->vertexDeclaration;
  decl->addElement(0, 0, Ogre::VET_FLOAT3, Ogre::VES_POSITION);
  decl->addElement(1, 0, Ogre::VET_FLOAT3, Ogre::VES_NORMAL);
  // Positions and normals each in their own dynamic source, straight from the warp module's arrays,
  // so a dent uploads the changed rows with no staging copy; UVs never change.
  car.positions = hbm.createVertexBuffer(kVec3Bytes, car.vertexCount, Ogre::HardwareBuffer::HBU_DYNAMIC_WRITE_ONLY);
  car.normals = hbm.createVertexBuffer(kVec3Bytes, car.vertexCount, Ogre::HardwareBuffer::HBU_DYNAMIC_WRITE_ONLY);
  car.positions->writeData(0, car.positions->getSizeInBytes(), positions.data(), true);
  car.normals->writeData(0, car.normals->getSizeInBytes(), normals.data(), true);
  vertexData->vertexBufferBinding->setBinding(0, car.positions);
  vertexData->vertexBufferBinding->setBinding(1, car.normals);
  const auto& uvs = model.mesh.uvs;
  if (uvs.size() == car.vertexCount) {
    decl->addElement(2, 0, Ogre::VET_FLOAT2, Ogre::VES_TEXTURE_COORDINATES);
    car.uvs = hbm.createVertexBuffer(sizeof(float) * 2, car.vertexCount, Ogre::HardwareBuffer::HBU_STATIC_WRITE_ONLY);
    car.uvs->writeData(0, car.uvs->getSizeInBytes(), uvs.data(), true);
    vertexData->vertexBufferBinding->setBinding(2, car.uvs);
  }

  // Parts of the same material draw as one submesh: a car of many named nodes would otherwise cost a
  // draw call per glTF primitive, and software GL pays for each.
  std::vector<std::vector<size_t>> groups;
  for (size_t p = 0; p < model.parts.size(); ++p) {
    auto group = std::find_if(groups.begin(), groups.end(), [&](const std::vector<size_t>& g) { return sameLook(model.parts[g[0]], model.parts[p]); });
    if (group == groups.end()) groups.push_back({p});
    else group->push_back(p);
  }
  std::vector<uint32_t> ordered;
  ordered.reserve(model.mesh.indices.size());
  std::vector<std::pair<size_t, size_t>> groupRanges;  // first index, index count
  for (const std::vector<size_t>& group : groups) {
    const size_t first = ordered.size();
    for (size_t p : group) {
      const ModelPart& part = model.parts[p];
      ordered.insert(ordered.end(), model.mesh.indices.begin() + part.firstIndex,
                     model.mesh.indices.begin() + part.firstIndex + part.indexCount);
    }
    groupRanges.emplace_back(first, ordered.size() - first);
  }
  car.indices = impl_->scene.createIndexBuffer(ordered, car.vertexCount);
  // A model that names no paint (one material, as most simple models) gets the livery everywhere.
  const bool livery = std::any_of(model.parts.begin(), model.parts.end(), [](const ModelPart& part) { return isPaint(part); });
  for (size_t g = 0; g < groups.size(); ++g) {
    const ModelPart& part = model.parts[groups[g][0]];
    Ogre::SubMesh* sub = car.mesh->createSubMesh();
    sub->useSharedVertices = true;
    sub->indexData->indexBuffer = car.indices;
    sub->indexData->indexStart = groupRanges[g].first;
    sub->indexData->indexCount = groupRanges[g].second;
    const Image* image = part.image >= 0 ? &model.images[static_cast<size_t>(part.image)] : nullptr;
    sub->setMaterial(impl_->scene.createSurfaceMaterial(name + "/part" + std::to_string(g), lookFor(part, image, paint, livery)));
  }

  // Padded once by the deepest dent allowed, so the bounds stay valid however the body deforms.
  glm::vec3 lo(0.0f), hi(0.0f);
  if (!positions.empty()) lo = hi = positions[0];
  for (const glm::vec3& v : positions) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  lo -= glm::vec3(boundsPadding);
  hi += glm::vec3(boundsPadding);
  car.mesh->_setBounds(Ogre::AxisAlignedBox(toOgre(lo), toOgre(hi)), false);
  car.mesh->_setBoundingSphereRadius(glm::length(glm::max(glm::abs(lo), glm::abs(hi))));
  car.mesh->load();

  Ogre::SceneManager* sm = impl_->scene.sceneManager();
  car.bodyNode = sm->getRootSceneNode()->createChildSceneNode();
  car.bodyNode->attachObject(sm->createEntity(car.mesh));
  for (auto& wheelNode : car.wheelNodes) {
    wheelNode = sm->getRootSceneNode()->createChildSceneNode();
    Ogre::Entity* tyre = sm->createEntity(impl_->wheelMesh);
    tyre->setMaterial(impl_->scene.tyreMaterial());
    wheelNode->attachObject(tyre);
    wheelNode->setScale(wheel.width, wheel.radius, wheel.radius);
  }
  if (impl_->scene.settings().shadows && !impl_->scene.settings().shadowMaps) {
    car.shadowNode = sm->getRootSceneNode()->createChildSceneNode();
    car.shadowNode->attachObject(sm->createEntity(impl_->shadowMesh));
    car.shadowNode->setScale(hi.x - lo.x, 1.0f, hi.z - lo.z);
  }
  impl_->cars.push_back(std::move(car));
  return index;
}

void Renderer::setCarPoses(int index, const CarPoses& poses) {
  CarVisual& car = impl_->car(index);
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
    const size_t offset = range.first * kVec3Bytes, length = range.count * kVec3Bytes;
    // discard=false: a partial write with discard would orphan (and lose) the rest of the buffer.
    car.positions->writeData(offset, length, &positions[range.first], false);
    car.normals->writeData(offset, length, &normals[range.first], false);
    bytes += 2 * length;
  }
  return bytes;
}

size_t Renderer::uploadWholeBody(int index, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
  CarVisual& car = impl_->car(index);
  car.checkArrays(positions, normals);
  car.positions->writeData(0, car.positions->getSizeInBytes(), positions.data(), true);
  car.normals->writeData(0, car.normals->getSizeInBytes(), normals.data(), true);
  return car.positions->getSizeInBytes() + car.normals->getSizeInBytes();
}

std::vector<glm::vec3> Renderer::readBackPositions(int index) { return readBack(*impl_->car(index).positions); }
std::vector<glm::vec3> Renderer::readBackNormals(int index) { return readBack(*impl_->car(index).normals); }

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
void Renderer::renderFrame() { impl_->scene.renderFrame(); }
void Renderer::saveScreenshot(const std::string& path) { impl_->scene.saveScreenshot(path); }

}  // namespace crumple::render
