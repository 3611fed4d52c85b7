#pragma once
// Private to the render module: the Ogre objects behind Renderer, and their lifetimes.
#include "crumple/render/renderer.hpp"

#include <Ogre.h>
#include <Overlay/OgreOverlay.h>
#include <Overlay/OgreOverlaySystem.h>
#include <Overlay/OgreTextAreaOverlayElement.h>
#include <RTShaderSystem/OgreShaderSubRenderState.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace crumple::render {

using model::Image;

class Window;
class DamageDiagramPanel;

// A surface's glTF metallic-roughness look, as the scene's materials draw it.
struct SurfaceLook {
  glm::vec4 colour{1.0f};        // base colour, linear RGBA
  float metallic = 0.0f;         // 0..1
  float roughness = 0.5f;        // 0..1
  glm::vec3 emissive{0.0f};      // lamps
  bool clearCoat = false;        // car paint: a tight white highlight and the sky reflected over the colour
  const Image* image = nullptr;  // base-colour texture
  // Bodywork that crush may fold over: its back faces are drawn too, as bare steel, so a fold
  // that turns a panel past itself shows metal, not a hole or a black wedge.
  bool twoSided = false;
  // Drawn over the lit surface by its alpha, through the first texture coordinates (a cracked
  // pane's cracks). One texture per image, however many materials draw it.
  const Image* overlay = nullptr;
  // Ambient and diffuse colour from the vertices (the body's wear colours) instead of `colour`.
  bool vertexColours = false;
};

// The diffuse colour a surface of this look is drawn with: metals colour their reflection and
// scatter little; dielectrics scatter their colour and reflect white.
inline glm::vec4 diffuseOf(const SurfaceLook& look) {
  return glm::vec4(glm::vec3(look.colour) * (1.0f - 0.85f * look.metallic), look.colour.a);
}

// Tyres and black plastic as they photograph: dark grey rubber whose round shape shows, not a
// black hole. The scene lights colours as they are shown, so rubber's few percent of reflectance
// comes out as black as a gap between panels, and in the sky's ambient alone (a tyre under its
// arch, a liner in the wheel well) it loses its shape. A rough, opaque, untextured dielectric
// darker than that grey is lifted to it, keeping its tint, and glows a little of its own, as the
// bare-metal back faces do: its shadowed side stays dark grey, its sunlit side nearly twice as light.
// Smooth dark surfaces (glass, gloss paint) show by their reflections and keep their colour.
inline SurfaceLook asRubberPhotographs(SurfaceLook look) {
  constexpr float kRubberGrey = 0.16f;   // the diffuse luminance of a rubber or black-plastic surface
  constexpr float kRubberGlow = 0.09f;   // its glow: about 40 of 255 where only the ambient reaches
  constexpr float kLeastRoughness = 0.4f;
  const float luminance = glm::dot(glm::vec3(diffuseOf(look)), glm::vec3(0.2126f, 0.7152f, 0.0722f));
  if (look.clearCoat || look.image || look.colour.a < 0.99f || look.metallic >= 0.5f || look.roughness < kLeastRoughness ||
      luminance >= kRubberGrey)
    return look;
  look.colour += glm::vec4(glm::vec3(kRubberGrey - luminance), 0.0f);
  look.emissive = glm::max(look.emissive, glm::vec3(kRubberGlow));
  return look;
}

// Overlay text and minimap dots.
class Hud {
 public:
  explicit Hud(int viewportWidth, int viewportHeight);
  ~Hud();
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;
  void update(const HudContent& content);
  void setVisible(bool visible);

 private:
  Ogre::OverlayContainer* dot(std::vector<Ogre::OverlayContainer*>& pool, size_t index, float size);
  void placeDots(std::vector<Ogre::OverlayContainer*>& pool, std::span<const HudContent::Dot> dots, float size);
  Ogre::MaterialPtr colourMaterial(const glm::vec4& colour);
  Ogre::OverlayContainer* makeBacking(const std::string& name);
  void fitBacking(Ogre::OverlayContainer* backing, const std::string& text, float x, float y, float lineHeight);
  void layOut();
  void placeMenu(const HudContent::Menu& menu);

  Ogre::Overlay* overlay_ = nullptr;
  Ogre::OverlayContainer* root_ = nullptr;
  Ogre::OverlayContainer* minimap_ = nullptr;
  Ogre::OverlayContainer* topLeftBacking_ = nullptr;     // translucent, so text reads on a white wall
  Ogre::OverlayContainer* bottomLeftBacking_ = nullptr;
  Ogre::TextAreaOverlayElement* topLeft_ = nullptr;
  Ogre::TextAreaOverlayElement* centre_ = nullptr;
  Ogre::TextAreaOverlayElement* bottomLeft_ = nullptr;
  Ogre::OverlayContainer* menuBacking_ = nullptr;
  Ogre::OverlayContainer* menuHighlight_ = nullptr;
  Ogre::TextAreaOverlayElement* menuTitle_ = nullptr;
  Ogre::TextAreaOverlayElement* menuItems_ = nullptr;
  Ogre::TextAreaOverlayElement* menuFooter_ = nullptr;
  std::vector<Ogre::OverlayContainer*> trackDots_;
  std::vector<Ogre::OverlayContainer*> carDots_;
  std::unique_ptr<DamageDiagramPanel> damage_;
  std::vector<Ogre::MaterialPtr> materials_;
  std::vector<Ogre::TexturePtr> textures_;
  int width_ = 0;
  int height_ = 0;
};

// Owns Ogre: log, root, GL3Plus window adopted from GLFW, RTSS, overlay system, scene manager,
// camera, lights. Destroys them in the order Ogre needs (handles first, RTSS, then root).
class OgreScene {
 public:
  OgreScene(Window& window, const RendererSettings& settings);
  ~OgreScene();
  OgreScene(const OgreScene&) = delete;
  OgreScene& operator=(const OgreScene&) = delete;

  const RendererSettings& settings() const { return settings_; }
  Ogre::SceneManager* sceneManager() const { return sceneManager_; }
  Ogre::Camera* camera() const { return camera_; }
  Hud& hud() { return *hud_; }

  Ogre::MeshPtr createCylinderMesh(const std::string& name, int segments);
  Ogre::MeshPtr createShadowBlobMesh(const std::string& name);
  Ogre::HardwareIndexBufferSharedPtr createIndexBuffer(std::span<const uint32_t> indices, size_t vertexCount);
  // Per-pixel Blinn-Phong (RTSS) with the highlight and the environment reflection that the
  // look's metallic and roughness imply.
  Ogre::MaterialPtr createSurfaceMaterial(const std::string& name, const SurfaceLook& look);
  const Ogre::MaterialPtr& tyreMaterial() const { return tyreMaterial_; }

  void addStaticMesh(const StaticMesh& mesh);
  void addTrees(std::span<const TreeVisual> trees);
  void setDebugLines(std::span<const LineSegment> lines);
  void renderFrame();
  void saveScreenshot(const std::string& path);

 private:
  void start(Window& window);
  void shutDown() noexcept;
  void setUpResources();
  void setUpShaderGenerator();
  void setUpScene();
  void setUpSky();
  void setUpShadowMaps();
  Ogre::MaterialPtr createShadowCasterMaterial();
  Ogre::MaterialPtr createMaterial(const std::string& name);
  Ogre::TexturePtr createTexture(const std::string& name, const Image& image);
  Ogre::TexturePtr sharedTexture(const Image& image);
  Ogre::MaterialPtr createGroundMaterial(const std::string& name, const Image& image);
  void addBareMetalBackPass(Ogre::Material& material);

  RendererSettings settings_;
  std::unique_ptr<Ogre::LogManager> logs_;
  std::unique_ptr<Ogre::Root> root_;
  std::unique_ptr<Ogre::OverlaySystem> overlaySystem_;
  std::unique_ptr<Ogre::MaterialManager::Listener> shaderListener_;
  std::unique_ptr<Ogre::RTShader::SubRenderStateFactory> shadowReceivers_;
  Ogre::RenderWindow* renderWindow_ = nullptr;
  Ogre::SceneManager* sceneManager_ = nullptr;
  Ogre::Camera* camera_ = nullptr;
  Ogre::ManualObject* debugLines_ = nullptr;
  std::unique_ptr<Hud> hud_;
  std::vector<Ogre::MaterialPtr> materials_;
  std::vector<Ogre::TexturePtr> textures_;
  std::vector<std::pair<const Image*, Ogre::TexturePtr>> sharedTextures_;
  Ogre::MaterialPtr vertexColourMaterial_;
  Ogre::MaterialPtr unlitColourMaterial_;
  Ogre::MaterialPtr tyreMaterial_;
  Ogre::MaterialPtr grassMaterial_;
  Ogre::MaterialPtr asphaltMaterial_;
  Ogre::MaterialPtr treeMaterial_;
  Ogre::TexturePtr environment_;  // the sky's cube map: the sky box and every reflection
  int staticMeshes_ = 0;
};

}  // namespace crumple::render
