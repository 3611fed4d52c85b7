#include "ogre_scene.hpp"

#include "damage_diagram.hpp"

#include <Overlay/OgreFontManager.h>
#include <Overlay/OgreOverlayContainer.h>
#include <Overlay/OgreOverlayManager.h>
#include <Overlay/OgreTextAreaOverlayElement.h>

#include <algorithm>
#include <cstdio>

namespace crumple::render {

namespace {

constexpr const char* kFont = "crumple/hudFont";
constexpr float kMinimapSize = 190.0f;  // pixels
constexpr float kMargin = 16.0f;        // pixels
constexpr float kBackingPad = 6.0f;     // pixels between a backing's edge and its text
constexpr float kMenuTitleHeight = 44.0f;   // pixels, character heights of the menu's texts
constexpr float kMenuLineHeight = 32.0f;
constexpr float kMenuFooterHeight = 20.0f;

void setTextHeight(Ogre::TextAreaOverlayElement* text, float height) {
  text->setCharHeight(height);
  // The space has no glyph in the font texture, so Ogre would make it as wide as a capital A (twice
  // DejaVu's). DejaVu's space advance is exactly half a digit's, and a glyph's aspect ratio is its advance.
  const Ogre::FontPtr font = Ogre::FontManager::getSingleton().getByName(kFont, Ogre::RGN_INTERNAL);
  text->setSpaceWidth(0.5f * font->getGlyphAspectRatio('0') * height);
}

Ogre::TextAreaOverlayElement* makeText(Ogre::OverlayContainer* parent, const std::string& name, float height) {
  auto* text = static_cast<Ogre::TextAreaOverlayElement*>(
      Ogre::OverlayManager::getSingleton().createOverlayElement("TextArea", name));
  text->setMetricsMode(Ogre::GMM_PIXELS);
  text->setFontName(kFont);
  setTextHeight(text, height);
  text->setColour(Ogre::ColourValue(1.0f, 1.0f, 1.0f));
  parent->addChild(text);
  return text;
}

}  // namespace

Hud::Hud(int viewportWidth, int viewportHeight) : width_(viewportWidth), height_(viewportHeight) {
  Ogre::FontPtr font = Ogre::FontManager::getSingleton().create(kFont, Ogre::RGN_INTERNAL);
  font->setType(Ogre::FT_TRUETYPE);
  font->setSource("DejaVuSans-Bold.ttf");
  font->setTrueTypeSize(20);
  font->setTrueTypeResolution(96);
  // Printable ASCII without the space, which has no bitmap (Ogre would log a warning for it); the
  // text areas set its width.
  font->addCodePointRange(Ogre::Font::CodePointRange(33, 126));
  font->load();

  auto& overlays = Ogre::OverlayManager::getSingleton();
  overlay_ = overlays.create("crumple/hud");
  root_ = static_cast<Ogre::OverlayContainer*>(overlays.createOverlayElement("Panel", "crumple/hud/root"));
  root_->setMetricsMode(Ogre::GMM_PIXELS);

  // The corner texts sit inside translucent backings (containers draw before their children).
  topLeftBacking_ = makeBacking("crumple/hud/topLeftBacking");
  bottomLeftBacking_ = makeBacking("crumple/hud/bottomLeftBacking");
  topLeft_ = makeText(topLeftBacking_, "crumple/hud/topLeft", 22.0f);
  topLeft_->setPosition(kBackingPad, kBackingPad);
  centre_ = makeText(root_, "crumple/hud/centre", 56.0f);
  centre_->setAlignment(Ogre::TextAreaOverlayElement::Center);
  centre_->setColour(Ogre::ColourValue(1.0f, 0.85f, 0.2f));
  bottomLeft_ = makeText(bottomLeftBacking_, "crumple/hud/bottomLeft", 20.0f);
  bottomLeft_->setPosition(kBackingPad, kBackingPad);

  minimap_ = static_cast<Ogre::OverlayContainer*>(overlays.createOverlayElement("Panel", "crumple/hud/minimap"));
  minimap_->setMetricsMode(Ogre::GMM_PIXELS);
  minimap_->setDimensions(kMinimapSize, kMinimapSize);
  minimap_->setMaterial(colourMaterial(glm::vec4(0.0f, 0.0f, 0.0f, 0.35f)));
  root_->addChild(minimap_);
  damage_ = std::make_unique<DamageDiagramPanel>(*root_, float(width_) - kMargin - DamageDiagramPanel::kWidth,
                                                 float(height_) - kMargin - DamageDiagramPanel::kHeight,
                                                 [this](const glm::vec4& colour) { return colourMaterial(colour); });

  // The menu: a container draws before its children, and children in the order of their names (see
  // add2D below), so the highlight bar ("1") lies under the texts ("2".."4").
  menuBacking_ = makeBacking("crumple/hud/zmenu");  // last of the root's children: over the rest
  menuBacking_->setMaterial(colourMaterial(glm::vec4(0.02f, 0.03f, 0.06f, 0.78f)));
  menuHighlight_ = static_cast<Ogre::OverlayContainer*>(overlays.createOverlayElement("Panel", "crumple/hud/menu/1highlight"));
  menuHighlight_->setMetricsMode(Ogre::GMM_PIXELS);
  menuHighlight_->setMaterial(colourMaterial(glm::vec4(0.95f, 0.55f, 0.10f, 0.85f)));
  menuBacking_->addChild(menuHighlight_);
  menuTitle_ = makeText(menuBacking_, "crumple/hud/menu/2title", kMenuTitleHeight);
  menuTitle_->setAlignment(Ogre::TextAreaOverlayElement::Center);
  menuTitle_->setColour(Ogre::ColourValue(1.0f, 0.85f, 0.2f));
  menuItems_ = makeText(menuBacking_, "crumple/hud/menu/3items", kMenuLineHeight);
  menuItems_->setAlignment(Ogre::TextAreaOverlayElement::Center);
  menuFooter_ = makeText(menuBacking_, "crumple/hud/menu/4footer", kMenuFooterHeight);
  menuFooter_->setAlignment(Ogre::TextAreaOverlayElement::Center);
  menuFooter_->setColour(Ogre::ColourValue(0.8f, 0.85f, 0.9f));
  menuBacking_->hide();
  layOut();
  // Added last: add2D numbers the whole tree's z-orders (children by name), while a child added to an
  // overlay already shown only gets its parent's + 1, level with its siblings, drawn in any order.
  overlay_->add2D(root_);
  overlay_->show();
}

// Everything whose place depends on the viewport's size.
void Hud::layOut() {
  root_->setDimensions(float(width_), float(height_));
  centre_->setPosition(float(width_) / 2.0f, float(height_) * 0.3f);
  minimap_->setPosition(float(width_) - kMinimapSize - kMargin, kMargin);
}

void Hud::placeMenu(const HudContent::Menu& menu) {
  if (menu.title.empty() && menu.items.empty()) {
    menuBacking_->hide();
    return;
  }
  std::string items, footer = menu.footer;
  size_t footerLines = footer.empty() ? 0 : 1;
  for (const char c : footer) footerLines += c == '\n';
  for (const std::string& item : menu.items) items += item + "\n";
  // Full size when it fits, else everything scaled down to the viewport's height (a small window).
  const float natural = 24.0f + kMenuTitleHeight + 18.0f + float(menu.items.size()) * kMenuLineHeight +
                        (footerLines > 0 ? 18.0f + float(footerLines) * kMenuFooterHeight : 0.0f) + 20.0f;
  const float scale = std::min(1.0f, (float(height_) - 2.0f * kMargin) / natural);
  const float pad = 24.0f * scale, gap = 18.0f * scale, line = kMenuLineHeight * scale;
  const float width = std::min(float(width_) - 2.0f * kMargin, 620.0f);
  const float titleBlock = kMenuTitleHeight * scale + gap;
  const float itemsBlock = float(menu.items.size()) * line;
  const float height = natural * scale;
  menuBacking_->setPosition((float(width_) - width) / 2.0f, std::max(kMargin, (float(height_) - height) / 2.0f));
  menuBacking_->setDimensions(width, height);
  setTextHeight(menuTitle_, kMenuTitleHeight * scale);
  menuTitle_->setPosition(width / 2.0f, pad);
  menuTitle_->setCaption(menu.title);
  setTextHeight(menuItems_, line);
  menuItems_->setPosition(width / 2.0f, pad + titleBlock);
  menuItems_->setCaption(items);
  setTextHeight(menuFooter_, kMenuFooterHeight * scale);
  menuFooter_->setPosition(width / 2.0f, pad + titleBlock + itemsBlock + gap);
  menuFooter_->setCaption(footer);
  if (menu.selected >= 0 && size_t(menu.selected) < menu.items.size()) {
    menuHighlight_->setPosition(12.0f, pad + titleBlock + float(menu.selected) * line - 3.0f * scale);
    menuHighlight_->setDimensions(width - 24.0f, line + 2.0f * scale);
    menuHighlight_->show();
  } else {
    menuHighlight_->hide();
  }
  menuBacking_->show();
}

Hud::~Hud() {
  Ogre::OverlayManager::getSingleton().destroyAll();
  materials_.clear();
  textures_.clear();
}

Ogre::MaterialPtr Hud::colourMaterial(const glm::vec4& colour) {
  char name[64];
  std::snprintf(name, sizeof name, "crumple/hud/colour/%02x%02x%02x%02x", int(colour.r * 255), int(colour.g * 255),
                int(colour.b * 255), int(colour.a * 255));
  auto& manager = Ogre::MaterialManager::getSingleton();
  if (Ogre::MaterialPtr existing = manager.getByName(name, Ogre::RGN_INTERNAL)) return existing;
  Ogre::MaterialPtr material = manager.create(name, Ogre::RGN_INTERNAL);
  Ogre::Pass* pass = material->getTechnique(0)->getPass(0);
  // RTSS ignores the diffuse and self-illumination colours of an unlit pass (it draws white), and
  // overlay panels have no vertex colours: the colour comes from a 1x1 texture instead.
  pass->setLightingEnabled(false);
  const uint8_t texel[4] = {uint8_t(colour.r * 255.0f + 0.5f), uint8_t(colour.g * 255.0f + 0.5f),
                            uint8_t(colour.b * 255.0f + 0.5f), uint8_t(colour.a * 255.0f + 0.5f)};
  Ogre::Image image;
  image.loadDynamicImage(const_cast<uint8_t*>(texel), 1, 1, 1, Ogre::PF_BYTE_RGBA);
  textures_.push_back(Ogre::TextureManager::getSingleton().loadImage(std::string(name) + "/texture", Ogre::RGN_INTERNAL, image));
  pass->createTextureUnitState()->setTexture(textures_.back());
  pass->setSceneBlending(Ogre::SBT_TRANSPARENT_ALPHA);
  pass->setDepthCheckEnabled(false);
  pass->setDepthWriteEnabled(false);
  materials_.push_back(material);
  return material;
}

Ogre::OverlayContainer* Hud::makeBacking(const std::string& name) {
  auto* panel = static_cast<Ogre::OverlayContainer*>(Ogre::OverlayManager::getSingleton().createOverlayElement("Panel", name));
  panel->setMetricsMode(Ogre::GMM_PIXELS);
  panel->setMaterial(colourMaterial(glm::vec4(0.0f, 0.0f, 0.0f, 0.45f)));
  root_->addChild(panel);
  return panel;
}

void Hud::fitBacking(Ogre::OverlayContainer* backing, const std::string& text, float x, float y, float lineHeight) {
  size_t lines = 0, longest = 0, length = 0;
  for (const char c : text + "\n") {
    if (c != '\n') {
      ++length;
      continue;
    }
    if (length > 0) lines = lines + 1;
    longest = std::max(longest, length);
    length = 0;
  }
  if (lines == 0) {
    backing->hide();
    return;
  }
  // Bold DejaVu averages about half the line height per character.
  backing->setPosition(x - kBackingPad, y - kBackingPad);
  backing->setDimensions(float(longest) * lineHeight * 0.5f + 2.0f * kBackingPad,
                         float(lines) * lineHeight + 2.0f * kBackingPad);
  backing->show();
}

Ogre::OverlayContainer* Hud::dot(std::vector<Ogre::OverlayContainer*>& pool, size_t index, float size) {
  while (pool.size() <= index) {
    const std::string name = "crumple/hud/dot" + std::to_string(trackDots_.size() + carDots_.size());
    auto* panel = static_cast<Ogre::OverlayContainer*>(
        Ogre::OverlayManager::getSingleton().createOverlayElement("Panel", name));
    panel->setMetricsMode(Ogre::GMM_PIXELS);
    panel->setDimensions(size, size);
    minimap_->addChild(panel);
    pool.push_back(panel);
  }
  return pool[index];
}

void Hud::placeDots(std::vector<Ogre::OverlayContainer*>& pool, std::span<const HudContent::Dot> dots, float size) {
  for (size_t i = 0; i < dots.size(); ++i) {
    Ogre::OverlayContainer* panel = dot(pool, i, size);
    panel->setPosition(dots[i].u * (kMinimapSize - size), dots[i].v * (kMinimapSize - size));
    panel->setMaterial(colourMaterial(dots[i].colour));
    panel->show();
  }
  for (size_t i = dots.size(); i < pool.size(); ++i) pool[i]->hide();
}

void Hud::update(const HudContent& content) {
  topLeft_->setCaption(content.topLeft);
  centre_->setCaption(content.centre);
  bottomLeft_->setCaption(content.bottomLeft);
  fitBacking(topLeftBacking_, content.topLeft, kMargin, kMargin, 22.0f);
  fitBacking(bottomLeftBacking_, content.bottomLeft, kMargin, float(height_) - kMargin - 2.0f * 22.0f, 20.0f);
  placeDots(trackDots_, content.trackDots, 3.0f);
  placeDots(carDots_, content.carDots, 8.0f);
  damage_->update(content.damage);
  placeMenu(content.menu);
  if (content.trackDots.empty() && content.carDots.empty()) minimap_->hide();
  else minimap_->show();
}

void Hud::setVisible(bool visible) {
  if (visible) overlay_->show();
  else overlay_->hide();
}

}  // namespace crumple::render
