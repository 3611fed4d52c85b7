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

// Body 60 x 116 px between wheel columns 12 px wide; zones and wheels in the vocabulary's order
// (front, rear, left, right, roof; front-left, front-right, rear-left, rear-right). The car's left
// is the viewer's left (seen from above, front up).
constexpr Box kBody{14.0f, 4.0f, 60.0f, 116.0f};
constexpr std::array<Box, vocab::kZones> kZoneBoxes{{{18.0f, 6.0f, 52.0f, 20.0f},
                                     {18.0f, 98.0f, 52.0f, 20.0f},
                                     {16.0f, 28.0f, 11.0f, 68.0f},
                                     {61.0f, 28.0f, 11.0f, 68.0f},
                                     {31.0f, 44.0f, 26.0f, 36.0f}}};
constexpr std::array<Box, vocab::kWheels> kWheelBoxes{{{0.0f, 18.0f, 11.0f, 24.0f},
                                      {77.0f, 18.0f, 11.0f, 24.0f},
                                      {0.0f, 82.0f, 11.0f, 24.0f},
                                      {77.0f, 82.0f, 11.0f, 24.0f}}};
constexpr float kOutline = 2.0f;  // pixels, a missing wheel's red outline

}  // namespace

glm::vec4 crushColour(float share) {
  const float s = std::round(std::clamp(share, 0.0f, 1.0f) * 8.0f) / 8.0f;
  return s < 0.5f ? glm::mix(kUndamaged, kHalfCrushed, s * 2.0f) : glm::mix(kHalfCrushed, kCrushed, s * 2.0f - 1.0f);
}

DamageDiagramPanel::DamageDiagramPanel(Ogre::OverlayContainer& parent, float x, float y, ColourMaterial colourMaterial)
    : colourMaterial_(std::move(colourMaterial)) {
  frame_ = panel(parent, "crumple/hud/damage", x, y, kWidth, kHeight, std::nullopt);
  // Overlapping siblings do not reliably draw in the order they were added, but a container always
  // draws before its children: the zones are children of the body's backing.
  Ogre::OverlayContainer* body = panel(*frame_, "crumple/hud/damage/body", kBody.x, kBody.y, kBody.w, kBody.h, kBacking);
  for (size_t z = 0; z < zones_.size(); ++z) {
    const Box& b = kZoneBoxes[z];
    zones_[z] = panel(*body, "crumple/hud/damage/zone" + std::to_string(z), b.x - kBody.x, b.y - kBody.y, b.w, b.h, kUndamaged);
  }
  for (size_t w = 0; w < tyres_.size(); ++w) {
    const Box& b = kWheelBoxes[w];
    const std::string name = "crumple/hud/damage/wheel" + std::to_string(w);
    Ogre::OverlayContainer* wheel = panel(*frame_, name, b.x, b.y, b.w, b.h, std::nullopt);
    tyres_[w] = panel(*wheel, name + "/tyre", 0.0f, 0.0f, b.w, b.h, kTyre);
    // A missing wheel: only its outline, in red, with the scene showing through.
    outlines_[w] = panel(*wheel, name + "/outline", 0.0f, 0.0f, b.w, b.h, std::nullopt);
    const std::array<Box, 4> edges{{{0.0f, 0.0f, b.w, kOutline},
                                    {0.0f, b.h - kOutline, b.w, kOutline},
                                    {0.0f, kOutline, kOutline, b.h - 2.0f * kOutline},
                                    {b.w - kOutline, kOutline, kOutline, b.h - 2.0f * kOutline}}};
    for (size_t e = 0; e < edges.size(); ++e)
      panel(*outlines_[w], name + "/outline" + std::to_string(e), edges[e].x, edges[e].y, edges[e].w, edges[e].h, kMissing);
    outlines_[w]->hide();
  }
  frame_->hide();
}

Ogre::OverlayContainer* DamageDiagramPanel::panel(Ogre::OverlayContainer& parent, const std::string& name, float x, float y,
                                                  float w, float h, const std::optional<glm::vec4>& colour) {
  auto* p = static_cast<Ogre::OverlayContainer*>(Ogre::OverlayManager::getSingleton().createOverlayElement("Panel", name));
  p->setMetricsMode(Ogre::GMM_PIXELS);
  p->setPosition(x, y);
  p->setDimensions(w, h);
  if (colour) p->setMaterial(colourMaterial_(*colour));  // a panel without material only places its children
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
  for (size_t w = 0; w < tyres_.size(); ++w) {
    const bool missing = diagram->wheelMissing[w];
    if (missing) {
      tyres_[w]->hide();
      outlines_[w]->show();
    } else {
      tyres_[w]->show();
      outlines_[w]->hide();
    }
  }
}

}  // namespace crumple::render
