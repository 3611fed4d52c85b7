#include "ogre_scene.hpp"

#include "crumple/render/window.hpp"

#include <OgreRTShaderSystem.h>

#include <cmath>
#include <stdexcept>

namespace crumple::render {

namespace {

// RTSS generates a shader technique for any material that has none for the viewport's scheme.
class ShaderGeneratorListener : public Ogre::MaterialManager::Listener {
 public:
  Ogre::Technique* handleSchemeNotFound(unsigned short, const Ogre::String& scheme, Ogre::Material* material,
                                        unsigned short, const Ogre::Renderable*) override {
    if (scheme != Ogre::RTShader::ShaderGenerator::DEFAULT_SCHEME_NAME) return nullptr;
    auto& generator = Ogre::RTShader::ShaderGenerator::getSingleton();
    if (!generator.createShaderBasedTechnique(*material, Ogre::MaterialManager::DEFAULT_SCHEME_NAME, scheme))
      return nullptr;
    generator.validateMaterial(scheme, material->getName(), material->getGroup());
    for (Ogre::Technique* technique : material->getTechniques())
      if (technique->getSchemeName() == scheme) return technique;
    return nullptr;
  }
};

Ogre::ColourValue toColour(const glm::vec4& c) { return Ogre::ColourValue(c.r, c.g, c.b, c.a); }
Ogre::Vector3 toOgre(const glm::vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

OgreScene::OgreScene(Window& window, const RendererSettings& settings) : settings_(settings) {
  // A constructor that throws runs no destructor: tear down what was built here, in Ogre's order, or
  // Root's shutdown calls into the freed RTSS listener.
  try {
    start(window);
  } catch (const Ogre::Exception& e) {
    shutDown();
    throw std::runtime_error("Ogre: " + e.getDescription());
  } catch (...) {
    shutDown();
    throw;
  }
}

OgreScene::~OgreScene() { shutDown(); }

void OgreScene::start(Window& window) {
  logs_ = std::make_unique<Ogre::LogManager>();
  logs_->createLog(settings_.logPath, true, false, false);
  root_ = std::make_unique<Ogre::Root>("", "", "");
  root_->loadPlugin(std::string(OGRE_PLUGIN_DIR) + "/RenderSystem_GL3Plus");
  root_->loadPlugin(std::string(OGRE_PLUGIN_DIR) + "/Codec_STBI");  // PNG screenshots, textures
  root_->loadPlugin(std::string(OGRE_PLUGIN_DIR) + "/Plugin_ParticleFX");  // the effects' particle affectors
  if (root_->getAvailableRenderers().empty()) throw std::runtime_error("Ogre has no GL3Plus render system");
  root_->setRenderSystem(root_->getAvailableRenderers().front());
  root_->initialise(false);
  overlaySystem_ = std::make_unique<Ogre::OverlaySystem>();

  // GLFW made the window and its context; Ogre adopts both and leaves swapping to us.
  Ogre::NameValuePairList misc{{"currentGLContext", "true"}, {"externalGLControl", "true"}};
  renderWindow_ = root_->createRenderWindow("crumple", window.width(), window.height(), false, &misc);

  setUpResources();
  setUpShaderGenerator();
  Ogre::ResourceGroupManager::getSingleton().initialiseAllResourceGroups();
  setUpScene();
  hud_ = std::make_unique<Hud>(window.width(), window.height());
}

// Handles first, then the overlay system and RTSS, then Root: each step only if it was reached.
void OgreScene::shutDown() noexcept {
  hud_.reset();
  if (sceneManager_ && overlaySystem_) sceneManager_->removeRenderQueueListener(overlaySystem_.get());
  materials_.clear();
  textures_.clear();
  vertexColourMaterial_.reset();
  unlitColourMaterial_.reset();
  tyreMaterial_.reset();
  overlaySystem_.reset();
  if (shaderListener_) Ogre::MaterialManager::getSingleton().removeListener(shaderListener_.get());
  if (Ogre::RTShader::ShaderGenerator::getSingletonPtr()) Ogre::RTShader::ShaderGenerator::destroy();
  shaderListener_.reset();
  root_.reset();
  logs_.reset();
}

void OgreScene::setUpResources() {
  auto& groups = Ogre::ResourceGroupManager::getSingleton();
  const std::string media = OGRE_MEDIA_DIR;
  groups.addResourceLocation(media + "/RTShaderLib/GLSL", "FileSystem", Ogre::RGN_INTERNAL);
  groups.addResourceLocation(media + "/RTShaderLib/materials", "FileSystem", Ogre::RGN_INTERNAL);
  // Debian ships OgreUnifiedShader.h, which the RTSS GLSL library includes, in Media/ShadowVolume.
  groups.addResourceLocation(media + "/ShadowVolume", "FileSystem", Ogre::RGN_INTERNAL);
  groups.addResourceLocation(CRUMPLE_FONT_DIR, "FileSystem", Ogre::RGN_INTERNAL);
}

void OgreScene::setUpShaderGenerator() {
  if (!Ogre::RTShader::ShaderGenerator::initialize()) throw std::runtime_error("RTSS failed to initialise");
  auto& generator = Ogre::RTShader::ShaderGenerator::getSingleton();
  // Per-pixel lighting for every generated material: the dents show in the highlights.
  Ogre::RTShader::RenderState* state =
      generator.getRenderState(Ogre::RTShader::ShaderGenerator::DEFAULT_SCHEME_NAME);
  state->addTemplateSubRenderState(generator.createSubRenderState(Ogre::RTShader::PerPixelLighting::Type));
  shaderListener_ = std::make_unique<ShaderGeneratorListener>();
  Ogre::MaterialManager::getSingleton().addListener(shaderListener_.get());
}

void OgreScene::setUpScene() {
  sceneManager_ = root_->createSceneManager();
  Ogre::RTShader::ShaderGenerator::getSingleton().addSceneManager(sceneManager_);
  sceneManager_->addRenderQueueListener(overlaySystem_.get());
  sceneManager_->setAmbientLight(Ogre::ColourValue(0.45f, 0.47f, 0.52f));
  const glm::vec3& sky = settings_.skyColour;
  sceneManager_->setFog(Ogre::FOG_LINEAR, Ogre::ColourValue(sky.r, sky.g, sky.b), 0.0f, 180.0f, 700.0f);

  Ogre::Light* sun = sceneManager_->createLight("sun");
  sun->setType(Ogre::Light::LT_DIRECTIONAL);
  sun->setDiffuseColour(1.0f, 0.96f, 0.88f);
  sun->setSpecularColour(1.0f, 1.0f, 1.0f);
  Ogre::SceneNode* sunNode = sceneManager_->getRootSceneNode()->createChildSceneNode();
  sunNode->attachObject(sun);
  sunNode->setDirection(Ogre::Vector3(-0.55f, -0.75f, -0.35f).normalisedCopy(), Ogre::Node::TS_WORLD);

  camera_ = sceneManager_->createCamera("camera");
  camera_->setNearClipDistance(0.1f);
  camera_->setFarClipDistance(1200.0f);
  camera_->setAutoAspectRatio(true);
  Ogre::SceneNode* cameraNode = sceneManager_->getRootSceneNode()->createChildSceneNode();
  // lookAt keeps +Y up; without a fixed yaw axis it turns by the shortest arc and the horizon rolls.
  cameraNode->setFixedYawAxis(true, Ogre::Vector3::UNIT_Y);
  cameraNode->attachObject(camera_);
  Ogre::Viewport* viewport = renderWindow_->addViewport(camera_);
  viewport->setBackgroundColour(Ogre::ColourValue(sky.r, sky.g, sky.b));
  viewport->setMaterialScheme(Ogre::RTShader::ShaderGenerator::DEFAULT_SCHEME_NAME);

  vertexColourMaterial_ = createMaterial("crumple/vertexColour");
  vertexColourMaterial_->getTechnique(0)->getPass(0)->setVertexColourTracking(Ogre::TVC_AMBIENT | Ogre::TVC_DIFFUSE);
  unlitColourMaterial_ = createMaterial("crumple/unlitColour");
  Ogre::Pass* unlit = unlitColourMaterial_->getTechnique(0)->getPass(0);
  unlit->setLightingEnabled(false);
  unlit->setVertexColourTracking(Ogre::TVC_DIFFUSE);
  unlit->setSceneBlending(Ogre::SBT_TRANSPARENT_ALPHA);
  unlit->setDepthWriteEnabled(false);
  tyreMaterial_ = createPaintMaterial("crumple/tyre", glm::vec4(0.06f, 0.06f, 0.07f, 1.0f), nullptr);
  tyreMaterial_->getTechnique(0)->getPass(0)->setShininess(8.0f);

  debugLines_ = sceneManager_->createManualObject("crumple/debugLines");
  debugLines_->setDynamic(true);
  debugLines_->setRenderQueueGroup(Ogre::RENDER_QUEUE_OVERLAY - 1);
  sceneManager_->getRootSceneNode()->attachObject(debugLines_);
}

Ogre::MaterialPtr OgreScene::createMaterial(const std::string& name) {
  Ogre::MaterialPtr material = Ogre::MaterialManager::getSingleton().create(name, Ogre::RGN_DEFAULT);
  materials_.push_back(material);
  return material;
}

Ogre::MaterialPtr OgreScene::createPaintMaterial(const std::string& name, const glm::vec4& colour, const model::Image* image) {
  Ogre::MaterialPtr material = createMaterial(name);
  Ogre::Pass* pass = material->getTechnique(0)->getPass(0);
  pass->setDiffuse(toColour(colour));
  pass->setAmbient(toColour(colour * 0.8f));
  pass->setSpecular(0.9f, 0.9f, 0.9f, 1.0f);
  pass->setShininess(70.0f);
  if (image && image->width > 0 && image->height > 0) {
    Ogre::Image picture;
    // Ogre copies the pixels into the texture; the model keeps its own copy.
    picture.loadDynamicImage(const_cast<uint8_t*>(image->rgba.data()), static_cast<uint32_t>(image->width),
                             static_cast<uint32_t>(image->height), 1, Ogre::PF_BYTE_RGBA);
    Ogre::TexturePtr texture = Ogre::TextureManager::getSingleton().loadImage(name + "/texture", Ogre::RGN_DEFAULT, picture);
    textures_.push_back(texture);
    pass->createTextureUnitState()->setTexture(texture);
  }
  return material;
}

Ogre::HardwareIndexBufferSharedPtr OgreScene::createIndexBuffer(std::span<const uint32_t> indices, size_t vertexCount) {
  auto& hbm = Ogre::HardwareBufferManager::getSingleton();
  if (vertexCount <= 0xFFFF) {  // 16-bit indices halve the index bandwidth of small bodies
    std::vector<uint16_t> narrow(indices.begin(), indices.end());
    auto buffer = hbm.createIndexBuffer(Ogre::HardwareIndexBuffer::IT_16BIT, narrow.size(), Ogre::HardwareBuffer::HBU_STATIC_WRITE_ONLY);
    buffer->writeData(0, buffer->getSizeInBytes(), narrow.data(), true);
    return buffer;
  }
  auto buffer = hbm.createIndexBuffer(Ogre::HardwareIndexBuffer::IT_32BIT, indices.size(), Ogre::HardwareBuffer::HBU_STATIC_WRITE_ONLY);
  buffer->writeData(0, buffer->getSizeInBytes(), indices.data(), true);
  return buffer;
}

Ogre::MeshPtr OgreScene::createCylinderMesh(const std::string& name, int segments) {
  // Unit radius, unit width along X (the axle), centred; scaled per car to the wheel's size.
  Ogre::ManualObject builder("cylinderBuilder");
  builder.begin(tyreMaterial_->getName(), Ogre::RenderOperation::OT_TRIANGLE_LIST, Ogre::RGN_DEFAULT);
  for (int side = 0; side < 2; ++side) {  // tread
    for (int i = 0; i <= segments; ++i) {
      const float a = 2.0f * float(M_PI) * float(i) / float(segments);
      builder.position(side ? 0.5f : -0.5f, std::cos(a), std::sin(a));
      builder.normal(0.0f, std::cos(a), std::sin(a));
    }
  }
  for (int i = 0; i < segments; ++i) {
    const int a = i, b = i + 1, c = segments + 1 + i, d = c + 1;
    builder.quad(a, b, d, c);
  }
  for (int side = 0; side < 2; ++side) {  // the two flat faces, as fans
    const float x = side ? 0.5f : -0.5f;
    const int centre = static_cast<int>(builder.getCurrentVertexCount());
    builder.position(x, 0.0f, 0.0f);
    builder.normal(side ? 1.0f : -1.0f, 0.0f, 0.0f);
    for (int i = 0; i <= segments; ++i) {
      const float a = 2.0f * float(M_PI) * float(i) / float(segments);
      builder.position(x, std::cos(a), std::sin(a));
      builder.normal(side ? 1.0f : -1.0f, 0.0f, 0.0f);
    }
    for (int i = 0; i < segments; ++i) {
      if (side) builder.triangle(centre, centre + 1 + i, centre + 2 + i);
      else builder.triangle(centre, centre + 2 + i, centre + 1 + i);
    }
  }
  builder.end();
  return builder.convertToMesh(name);
}

Ogre::MeshPtr OgreScene::createShadowBlobMesh(const std::string& name) {
  // A unit square on the ground, dark in the middle and fading to nothing at the rim.
  Ogre::ManualObject builder("shadowBuilder");
  builder.begin(unlitColourMaterial_->getName(), Ogre::RenderOperation::OT_TRIANGLE_LIST, Ogre::RGN_DEFAULT);
  constexpr int kRing = 16;
  builder.position(0.0f, 0.0f, 0.0f);
  builder.colour(0.0f, 0.0f, 0.0f, 0.55f);
  for (int i = 0; i <= kRing; ++i) {
    const float a = 2.0f * float(M_PI) * float(i) / float(kRing);
    builder.position(0.6f * std::cos(a), 0.0f, 0.6f * std::sin(a));
    builder.colour(0.0f, 0.0f, 0.0f, 0.0f);
  }
  for (int i = 0; i < kRing; ++i) builder.triangle(0, 2 + i, 1 + i);
  builder.end();
  return builder.convertToMesh(name);
}

void OgreScene::addStaticMesh(const StaticMesh& mesh) {
  Ogre::ManualObject* object = sceneManager_->createManualObject("crumple/static" + std::to_string(staticMeshes_++));
  object->begin(vertexColourMaterial_->getName(), Ogre::RenderOperation::OT_TRIANGLE_LIST, Ogre::RGN_DEFAULT);
  object->estimateVertexCount(mesh.positions.size());
  object->estimateIndexCount(mesh.indices.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    object->position(toOgre(mesh.positions[i]));
    object->normal(toOgre(mesh.normals[i]));
    object->colour(toColour(mesh.colours[i]));
  }
  for (uint32_t index : mesh.indices) object->index(index);
  object->end();
  sceneManager_->getRootSceneNode()->attachObject(object);
}

void OgreScene::setDebugLines(std::span<const LineSegment> lines) {
  debugLines_->clear();
  if (lines.empty()) return;
  debugLines_->begin(unlitColourMaterial_->getName(), Ogre::RenderOperation::OT_LINE_LIST, Ogre::RGN_DEFAULT);
  for (const LineSegment& line : lines) {
    debugLines_->position(toOgre(line.from));
    debugLines_->colour(toColour(line.colour));
    debugLines_->position(toOgre(line.to));
    debugLines_->colour(toColour(line.colour));
  }
  debugLines_->end();
}

void OgreScene::renderFrame() { root_->renderOneFrame(); }

void OgreScene::saveScreenshot(const std::string& path) {
  try {
    // Read the back buffer while it holds a frame: after the caller's swap its contents are undefined.
    renderFrame();
    renderWindow_->writeContentsToFile(path);
  } catch (const Ogre::Exception& e) {
    throw std::runtime_error(path + ": cannot write screenshot: " + e.getDescription());
  }
}

}  // namespace crumple::render
