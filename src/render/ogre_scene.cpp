#include "ogre_scene.hpp"

#include "crumple/files/atomic_output.hpp"
#include "crumple/files/bounded_read.hpp"
#include "crumple/render/window.hpp"
#include "ogre_math.hpp"
#include "shadow_receiver.hpp"
#include "textures.hpp"

#include <OgreHighLevelGpuProgramManager.h>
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

  // GLFW made the window and its context; Ogre adopts both and leaves swapping to us. A renderer
  // before this one (the menu's, the last race's) left the context released.
  window.makeContextCurrent();
  // Ogre keeps the size the window had here: when it changes, the renderer is made anew (Renderer).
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
  sharedTextures_.clear();
  vertexColourMaterial_.reset();
  unlitColourMaterial_.reset();
  tyreMaterial_.reset();
  grassMaterial_.reset();
  asphaltMaterial_.reset();
  treeMaterial_.reset();
  environment_.reset();
  overlaySystem_.reset();
  if (shaderListener_) Ogre::MaterialManager::getSingleton().removeListener(shaderListener_.get());
  if (Ogre::RTShader::ShaderGenerator::getSingletonPtr()) Ogre::RTShader::ShaderGenerator::destroy();
  shadowReceivers_.reset();  // after the RTSS, which destroys its instances through it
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
  sunNode->setDirection(toOgre(settings_.sunDirection).normalisedCopy(), Ogre::Node::TS_WORLD);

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

  std::array<Image, 6> faces = environmentFaces(256);
  std::vector<uint8_t> cube;
  for (const Image& face : faces) cube.insert(cube.end(), face.rgba.begin(), face.rgba.end());
  Ogre::Image cubeImage;
  cubeImage.loadDynamicImage(cube.data(), 256, 256, 1, Ogre::PF_BYTE_RGBA, false, 6, 0);
  environment_ = Ogre::TextureManager::getSingleton().loadImage("crumple/environment", Ogre::RGN_DEFAULT, cubeImage,
                                                                 Ogre::TEX_TYPE_CUBE_MAP, 0);
  textures_.push_back(environment_);
  setUpSky();

  tyreMaterial_ = createSurfaceMaterial("crumple/tyre", asRubberPhotographs({glm::vec4(0.05f, 0.05f, 0.05f, 1.0f), 0.0f, 0.9f}));
  grassMaterial_ = createGroundMaterial("crumple/grass", grassTexture(256));
  asphaltMaterial_ = createGroundMaterial("crumple/asphalt", asphaltTexture(256));
  treeMaterial_ = createMaterial("crumple/tree");
  Ogre::Pass* tree = treeMaterial_->getTechnique(0)->getPass(0);
  tree->setLightingEnabled(false);  // billboards turn with the camera: shading them by the sun would flicker
  tree->setCullingMode(Ogre::CULL_NONE);
  tree->setAlphaRejectSettings(Ogre::CMPF_GREATER_EQUAL, 128);
  tree->createTextureUnitState()->setTexture(createTexture("crumple/tree", treeTexture(256)));
  if (settings_.shadowMaps) setUpShadowMaps();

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

Ogre::TexturePtr OgreScene::createTexture(const std::string& name, const model::Image& image) {
  Ogre::Image picture;
  // Ogre copies the pixels into the texture; the caller keeps its own copy.
  picture.loadDynamicImage(const_cast<uint8_t*>(image.rgba.data()), static_cast<uint32_t>(image.width),
                           static_cast<uint32_t>(image.height), 1, Ogre::PF_BYTE_RGBA);
  Ogre::TexturePtr texture = Ogre::TextureManager::getSingleton().loadImage(name, Ogre::RGN_DEFAULT, picture);
  textures_.push_back(texture);
  return texture;
}

Ogre::MaterialPtr OgreScene::createSurfaceMaterial(const std::string& name, const SurfaceLook& look) {
  Ogre::MaterialPtr material = createMaterial(name);
  Ogre::Pass* pass = material->getTechnique(0)->getPass(0);
  const glm::vec3 base(look.colour);
  const float smooth = 1.0f - look.roughness;
  const glm::vec3 diffuse(diffuseOf(look));
  pass->setDiffuse(diffuse.r, diffuse.g, diffuse.b, look.colour.a);
  pass->setAmbient(0.8f * diffuse.r, 0.8f * diffuse.g, 0.8f * diffuse.b);
  if (look.vertexColours) pass->setVertexColourTracking(Ogre::TVC_AMBIENT | Ogre::TVC_DIFFUSE);
  const glm::vec3 specular = look.clearCoat ? glm::vec3(1.0f) : glm::mix(glm::vec3(smooth * smooth), base, look.metallic);
  pass->setSpecular(specular.r, specular.g, specular.b, 1.0f);
  // A Blinn-Phong exponent whose highlight is about as wide as the GGX lobe of that roughness; the
  // clear coat is a separate smooth layer over the paint, so its highlight is tight whatever the base.
  const float roughness2 = std::max(1e-3f, look.roughness * look.roughness);
  pass->setShininess(look.clearCoat ? 96.0f : std::clamp(4.0f / roughness2, 4.0f, 128.0f));
  pass->setSelfIllumination(look.emissive.r, look.emissive.g, look.emissive.b);
  if (look.image && look.image->width > 0 && look.image->height > 0)
    pass->createTextureUnitState()->setTexture(createTexture(name + "/texture", *look.image));
  // The sky reflected by a per-vertex reflection vector (RTSS's FFP environment mapping): a dent
  // bends the tree line and the horizon across it, which is what makes a crease read from afar.
  const float reflectivity =
      look.metallic * 0.75f * smooth + (1.0f - look.metallic) * (look.clearCoat ? 0.24f : 0.3f * smooth * smooth);
  if (reflectivity > 0.04f) {
    Ogre::TextureUnitState* reflection = pass->createTextureUnitState();
    reflection->setTexture(environment_);
    reflection->setEnvironmentMap(true, Ogre::TextureUnitState::ENV_REFLECTION);
    reflection->setTextureAddressingMode(Ogre::TextureUnitState::TAM_CLAMP);
    reflection->setColourOperationEx(Ogre::LBX_BLEND_MANUAL, Ogre::LBS_TEXTURE, Ogre::LBS_CURRENT, Ogre::ColourValue::White,
                                     Ogre::ColourValue::White, reflectivity);
  }
  if (look.overlay) {
    Ogre::TextureUnitState* overlay = pass->createTextureUnitState();
    overlay->setTexture(sharedTexture(*look.overlay));
    overlay->setTextureCoordSet(0);
    overlay->setTextureAddressingMode(Ogre::TextureUnitState::TAM_CLAMP);
    overlay->setColourOperationEx(Ogre::LBX_BLEND_TEXTURE_ALPHA, Ogre::LBS_TEXTURE, Ogre::LBS_CURRENT);
  }
  if (look.twoSided) addBareMetalBackPass(*material);
  return material;
}

Ogre::TexturePtr OgreScene::sharedTexture(const Image& image) {
  for (const auto& [made, texture] : sharedTextures_)
    if (made == &image) return texture;
  Ogre::TexturePtr texture = createTexture("crumple/shared" + std::to_string(sharedTextures_.size()), image);
  sharedTextures_.emplace_back(&image, texture);
  return texture;
}

// The back faces only (the first pass culls them), after the front ones so that the depth test
// drops every back face a front face covers. Its normal points away from the eye, so the sun
// barely lights it: a glow of its own keeps even the shadowed side of a fold grey steel.
void OgreScene::addBareMetalBackPass(Ogre::Material& material) {
  Ogre::Pass* back = material.getTechnique(0)->createPass();
  back->setCullingMode(Ogre::CULL_ANTICLOCKWISE);
  back->setDiffuse(0.42f, 0.42f, 0.44f, 1.0f);
  back->setAmbient(0.42f, 0.42f, 0.44f);
  back->setSpecular(0.0f, 0.0f, 0.0f, 1.0f);
  back->setSelfIllumination(0.22f, 0.22f, 0.23f);
}

// Vertex colours (kerbs, lines, tints) modulated x2 by a texture of mean brightness 0.5.
Ogre::MaterialPtr OgreScene::createGroundMaterial(const std::string& name, const Image& image) {
  Ogre::MaterialPtr material = createMaterial(name);
  Ogre::Pass* pass = material->getTechnique(0)->getPass(0);
  pass->setVertexColourTracking(Ogre::TVC_AMBIENT | Ogre::TVC_DIFFUSE);
  pass->setSpecular(0.0f, 0.0f, 0.0f, 1.0f);
  Ogre::TextureUnitState* unit = pass->createTextureUnitState();
  unit->setTexture(createTexture(name + "/texture", image));
  unit->setColourOperationEx(Ogre::LBX_MODULATE_X2);
  unit->setTextureFiltering(Ogre::TFO_BILINEAR);  // mipmapped; trilinear costs llvmpipe a third more per ground pixel
  return material;
}

void OgreScene::setUpSky() {
  Ogre::MaterialPtr sky = createMaterial("crumple/sky");
  Ogre::Pass* pass = sky->getTechnique(0)->getPass(0);
  pass->setLightingEnabled(false);
  pass->setDepthWriteEnabled(false);
  pass->setFog(true, Ogre::FOG_NONE);
  Ogre::TextureUnitState* unit = pass->createTextureUnitState();
  unit->setTexture(environment_);
  unit->setTextureAddressingMode(Ogre::TextureUnitState::TAM_CLAMP);
  sceneManager_->setSkyBox(true, sky->getName(), 300.0f);
}

// Depth shadow maps from the sun in two splits (sharp near the camera, coarse to 80 m), applied
// inside every lit material's own shader by the RTSS (integrated PSSM): under GL3+ there is no
// fixed-function receiver pass for modulative texture shadows to fall back on. The maps are depth
// textures: casters write depth only.
void OgreScene::setUpShadowMaps() {
  constexpr int kSplits = 2;
  constexpr float kShadowFar = 80.0f;  // metres; beyond it the fog has washed shadows out
  sceneManager_->setShadowTechnique(Ogre::SHADOWTYPE_TEXTURE_ADDITIVE_INTEGRATED);
  sceneManager_->setShadowTextureCountPerLightType(Ogre::Light::LT_DIRECTIONAL, kSplits);
  sceneManager_->setShadowTextureSettings(2048, kSplits, Ogre::PF_DEPTH16);
  sceneManager_->setShadowTextureSelfShadow(true);
  sceneManager_->setShadowFarDistance(kShadowFar);
  auto* splits = new Ogre::PSSMShadowCameraSetup();
  splits->calculateSplitPoints(kSplits, camera_->getNearClipDistance(), kShadowFar);
  splits->setSplitPadding(camera_->getNearClipDistance());
  sceneManager_->setShadowCameraSetup(Ogre::ShadowCameraSetupPtr(splits));

  auto& generator = Ogre::RTShader::ShaderGenerator::getSingleton();
  shadowReceivers_ = std::make_unique<ShadowReceiverFactory>();
  generator.addSubRenderStateFactory(shadowReceivers_.get());
  auto* receiver = static_cast<ShadowReceiver*>(generator.createSubRenderState(ShadowReceiver::Type));
  const Ogre::PSSMShadowCameraSetup::SplitPointList& points = splits->getSplitPoints();
  receiver->setSplitPoints(Ogre::RTShader::IntegratedPSSM3::SplitPointList(points.begin(), points.end()));
  generator.getRenderState(Ogre::RTShader::ShaderGenerator::DEFAULT_SCHEME_NAME)->addTemplateSubRenderState(receiver);
  sceneManager_->setShadowTextureCasterMaterial(createShadowCasterMaterial());
}

// Casters only need to reach the depth buffer. The stock caster pass is fixed-function, which GL3+
// draws nothing with, and the RTSS never sees it (it replaces the pass after the technique is
// chosen): a two-line shader pair of our own.
Ogre::MaterialPtr OgreScene::createShadowCasterMaterial() {
  auto& programs = Ogre::HighLevelGpuProgramManager::getSingleton();
  Ogre::HighLevelGpuProgramPtr vertex =
      programs.createProgram("crumple/shadowCaster/vs", Ogre::RGN_DEFAULT, "glsl", Ogre::GPT_VERTEX_PROGRAM);
  vertex->setSource(
      "#version 330\nuniform mat4 worldViewProj;\nin vec4 vertex;\n"
      "void main() { gl_Position = worldViewProj * vertex; }\n");
  Ogre::HighLevelGpuProgramPtr fragment =
      programs.createProgram("crumple/shadowCaster/fs", Ogre::RGN_DEFAULT, "glsl", Ogre::GPT_FRAGMENT_PROGRAM);
  fragment->setSource("#version 330\nout vec4 colour;\nvoid main() { colour = vec4(1.0); }\n");
  Ogre::MaterialPtr caster = createMaterial("crumple/shadowCaster");
  Ogre::Pass* pass = caster->getTechnique(0)->getPass(0);
  pass->setVertexProgram(vertex->getName());
  pass->setFragmentProgram(fragment->getName());
  pass->getVertexProgramParameters()->setNamedAutoConstant("worldViewProj",
                                                           Ogre::GpuProgramParameters::ACT_WORLDVIEWPROJ_MATRIX);
  caster->load();
  return caster;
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
  const bool textured = mesh.surface != Surface::Plain && mesh.uvs.size() == mesh.positions.size();
  const Ogre::MaterialPtr& material =
      !textured ? vertexColourMaterial_ : mesh.surface == Surface::Grass ? grassMaterial_ : asphaltMaterial_;
  object->begin(material->getName(), Ogre::RenderOperation::OT_TRIANGLE_LIST, Ogre::RGN_DEFAULT);
  // The ground receives shadow maps; nothing lies under it to cast on, so it stays out of the depth passes.
  object->setCastShadows(!textured);
  object->estimateVertexCount(mesh.positions.size());
  object->estimateIndexCount(mesh.indices.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    object->position(toOgre(mesh.positions[i]));
    object->normal(toOgre(mesh.normals[i]));
    object->colour(toColour(mesh.colours[i]));
    if (textured) object->textureCoord(mesh.uvs[i].x, mesh.uvs[i].y);
  }
  for (uint32_t index : mesh.indices) object->index(index);
  object->end();
  sceneManager_->getRootSceneNode()->attachObject(object);
}

void OgreScene::addTrees(std::span<const TreeVisual> trees) {
  if (trees.empty()) return;
  Ogre::BillboardSet* set = sceneManager_->createBillboardSet("crumple/trees", static_cast<unsigned>(trees.size()));
  set->setMaterial(treeMaterial_);
  set->setBillboardOrigin(Ogre::BBO_BOTTOM_CENTER);
  // Upright: turned towards the camera about the vertical only, so trunks stay on the ground.
  set->setBillboardType(Ogre::BBT_ORIENTED_COMMON);
  set->setCommonDirection(Ogre::Vector3::UNIT_Y);
  set->setCastShadows(false);
  for (const TreeVisual& tree : trees) set->createBillboard(toOgre(tree.base))->setDimensions(0.9f * tree.height, tree.height);
  sceneManager_->getRootSceneNode()->attachObject(set);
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
    Ogre::Image image(renderWindow_->suggestPixelFormat(), renderWindow_->getWidth(), renderWindow_->getHeight());
    const Ogre::PixelBox pixels = image.getPixelBox();
    renderWindow_->copyContentsToMemory(pixels, pixels);
    // Encoded in memory and written whole: a failed write leaves the old picture, never half a PNG.
    const Ogre::DataStreamPtr png = image.encode("png");
    files::writeFileAtomically(path, png->getAsString(), "the screenshot");
  } catch (const Ogre::Exception& e) {
    throw files::OutputError(files::escapeControl(path) + ": cannot write the screenshot: " + e.getDescription());
  }
}

}  // namespace crumple::render
