#include "damage_diagram.hpp"

#include <Overlay/OgreOverlayManager.h>

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>

namespace crumple::render {

namespace {

const glm::vec4 kUndamaged{0.20f, 0.72f, 0.28f, 0.9f};
const glm::vec4 kHalfCrushed{0.95f, 0.80f, 0.15f, 0.9f};
const glm::vec4 kCrushed{0.88f, 0.10f, 0.08f, 0.9f};
const glm::vec4 kTyre{0.05f, 0.05f, 0.05f, 0.95f};
const glm::vec4 kMissing{1.0f, 0.15f, 0.10f, 1.0f};
const glm::vec4 kBacking{0.0f, 0.0f, 0.0f, 0.45f};

struct Box {
  float x, y, w, h;  // pixels, relative to the diagram's top-left corner
};

// Body 60 x 116 px between wheel columns 12 px wide; zones in physics' order: front, rear, left,
// right, roof. The car's left is the viewer's left (seen from above, front up).
constexpr Box kBody{14.0f, 4.0f, 60.0f, 116.0f};
constexpr std::array<Box, 5> kZones{{{18.0f, 6.0f, 52.0f, 20.0f},
                                     {18.0f, 98.0f, 52.0f, 20.0f},
                                     {16.0f, 28.0f, 11.0f, 68.0f},
                                     {61.0f, 28.0f, 11.0f, 68.0f},
                                     {31.0f, 44.0f, 26.0f, 36.0f}}};
constexpr std::array<Box, 4> kWheels{{{0.0f, 18.0f, 11.0f, 24.0f},
                                      {77.0f, 18.0f, 11.0f, 24.0f},
                                      {0.0f, 82.0f, 11.0f, 24.0f},
                                      {77.0f, 82.0f, 11.0f, 24.0f}}};
constexpr float kFrame = 2.0f;  // pixels of red left around a missing wheel

}  // namespace

glm::vec4 crushColour(float share) {
  const float s = std::round(std::clamp(share, 0.0f, 1.0f) * 8.0f) / 8.0f;
  return s < 0.5f ? glm::mix(kUndamaged, kHalfCrushed, s * 2.0f) : glm::mix(kHalfCrushed, kCrushed, s * 2.0f - 1.0f);
}

DamageDiagramPanel::DamageDiagramPanel(Ogre::OverlayContainer& parent, float x, float y, ColourMaterial colourMaterial)
    : colourMaterial_(std::move(colourMaterial)) {
  // A panel without material draws nothing: it only places the diagram's pieces.
  frame_ = static_cast<Ogre::OverlayContainer*>(Ogre::OverlayManager::getSingleton().createOverlayElement("Panel", "crumple/hud/damage"));
  frame_->setMetricsMode(Ogre::GMM_PIXELS);
  frame_->setPosition(x, y);
  frame_->setDimensions(kWidth, kHeight);
  parent.addChild(frame_);
  panel(*frame_, "crumple/hud/damage/body", kBody.x, kBody.y, kBody.w, kBody.h, kBacking);
  for (size_t z = 0; z < zones_.size(); ++z) {
    const Box& b = kZones[z];
    zones_[z] = panel(*frame_, "crumple/hud/damage/zone" + std::to_string(z), b.x, b.y, b.w, b.h, kUndamaged);
  }
  for (size_t w = 0; w < wheels_.size(); ++w) {
    const Box& b = kWheels[w];
    const std::string name = "crumple/hud/damage/wheel" + std::to_string(w);
    wheels_[w] = panel(*frame_, name, b.x, b.y, b.w, b.h, kTyre);
    holes_[w] = panel(*wheels_[w], name + "/hole", kFrame, kFrame, b.w - 2.0f * kFrame, b.h - 2.0f * kFrame, kBacking);
  }
  frame_->hide();
}

Ogre::OverlayContainer* DamageDiagramPanel::panel(Ogre::OverlayContainer& parent, const std::string& name, float x, float y,
                                                  float w, float h, const glm::vec4& colour) {
  auto* p = static_cast<Ogre::OverlayContainer*>(Ogre::OverlayManager::getSingleton().createOverlayElement("Panel", name));
  p->setMetricsMode(Ogre::GMM_PIXELS);
  p->setPosition(x, y);
  p->setDimensions(w, h);
  p->setMaterial(colourMaterial_(colour));
  parent.addChild(p);
  return p;
}

void DamageDiagramPanel::update(const std::optional<DamageDiagram>& diagram) {
  if (!diagram) {
    frame_->hide();
    return;
  }
  frame_->show();
  for (size_t z = 0; z < zones_.size(); ++z) zones_[z]->setMaterial(colourMaterial_(crushColour(diagram->crush[z])));
  for (size_t w = 0; w < wheels_.size(); ++w) {
    const bool missing = diagram->wheelMissing[w];
    wheels_[w]->setMaterial(colourMaterial_(missing ? kMissing : kTyre));
    if (missing) holes_[w]->show();
    else holes_[w]->hide();
  }
}

}  // namespace crumple::render
