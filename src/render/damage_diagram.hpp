#pragma once
// Private to the render module: the HUD's damage diagram, a top view of the car (front up, its
// left on the left) in overlay panels: five zones coloured green -> yellow -> red by crush, four
// wheels, a missing one drawn as an empty red outline.
#include "crumple/render/effects.hpp"
#include "crumple/vocab.hpp"

#include <Overlay/OgreOverlayContainer.h>

#include <glm/vec4.hpp>

#include <array>
#include <functional>
#include <optional>
#include <string>

namespace crumple::render {

// The colour of a zone crushed by `share` of its depth (0..1), in 1/8 steps so the HUD's colour
// materials stay few.
glm::vec4 crushColour(float share);

class DamageDiagramPanel {
 public:
  static constexpr float kWidth = 88.0f;   // pixels, wheels included
  static constexpr float kHeight = 124.0f;
  using ColourMaterial = std::function<Ogre::MaterialPtr(const glm::vec4&)>;

  // Adds its panels to `parent` with the top-left corner at (x, y) pixels; hidden until update().
  DamageDiagramPanel(Ogre::OverlayContainer& parent, float x, float y, ColourMaterial colourMaterial);
  // Draws the diagram, or hides it when there is none.
  void update(const std::optional<DamageDiagram>& diagram);

 private:
  Ogre::OverlayContainer* panel(Ogre::OverlayContainer& parent, const std::string& name, float x, float y, float w, float h,
                                const std::optional<glm::vec4>& colour);

  ColourMaterial colourMaterial_;
  Ogre::OverlayContainer* frame_ = nullptr;  // places the pieces; draws nothing itself
  std::array<Ogre::OverlayContainer*, vocab::kZones> zones_{};
  std::array<Ogre::OverlayContainer*, vocab::kWheels> tyres_{};   // a present wheel: solid black
  std::array<Ogre::OverlayContainer*, vocab::kWheels> outlines_{};  // a missing one: a red outline
};

}  // namespace crumple::render
