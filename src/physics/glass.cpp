#include "crumple/physics/glass.hpp"

#include "crumple/physics/world.hpp"

#include <array>

namespace crumple::physics {
namespace {

constexpr std::array<const char*, kPanes> kPaneNames{"headlight_l", "headlight_r", "taillight_l", "taillight_r",
                                                     "windscreen",  "rear_window", "window_l",    "window_r"};

}  // namespace

const char* paneName(Pane pane) { return kPaneNames[size_t(pane)]; }

PaneSettings paneSettings(const VehicleSettings& s, Pane pane) {
  const glm::dvec3 h = s.chassisHalfExtents;
  const double cabinRear = s.cabinOffset.z - s.cabinHalfExtents.z, cabinFront = s.cabinOffset.z + s.cabinHalfExtents.z;
  PaneSettings p;
  switch (pane) {
    case Pane::HeadlightLeft:
    case Pane::HeadlightRight:
    case Pane::TaillightLeft:
    case Pane::TaillightRight: {
      // The outer half of each side of the end: a lamp's plastic lens gives at a few centimetres.
      const bool left = pane == Pane::HeadlightLeft || pane == Pane::TaillightLeft;
      const bool rear = pane == Pane::TaillightLeft || pane == Pane::TaillightRight;
      p.zone = rear ? Zone::Rear : Zone::Front;
      p.spanLow = left ? 0.45 * h.x : -0.95 * h.x;
      p.spanHigh = left ? 0.95 * h.x : -0.45 * h.x;
      break;
    }
    case Pane::Windscreen:
    case Pane::RearWindow:
      // Laminated glass in a frame: it cracks when the end crush reaches the pillars' feet and
      // goes when the frame folds; a roof pressed in breaks it sooner.
      p.zone = pane == Pane::Windscreen ? Zone::Front : Zone::Rear;
      p.spanLow = -h.x, p.spanHigh = h.x;
      p.lamp = false;
      p.crackCrush = 0.25 * s.crash.zoneDepth[size_t(p.zone)];
      p.shatterCrush = 0.40 * s.crash.zoneDepth[size_t(p.zone)];
      p.roofCrackCrush = 0.04, p.roofShatterCrush = 0.10;
      break;
    case Pane::WindowLeft:
    case Pane::WindowRight:
      // Toughened side glass over the cabin's length: it bursts when the door is pushed in.
      p.zone = pane == Pane::WindowLeft ? Zone::Left : Zone::Right;
      p.spanLow = cabinRear, p.spanHigh = cabinFront;
      p.crackCrush = 0.2 * s.crash.zoneDepth[size_t(p.zone)];
      p.shatterCrush = 0.4 * s.crash.zoneDepth[size_t(p.zone)];
      p.roofCrackCrush = 0.08, p.roofShatterCrush = 0.15;
      break;
  }
  return p;
}

void deriveGlassDamage(const VehicleSettings& s, DamageState& d) {
  uint32_t cracked = 0, broken = 0;
  const double roof = d.zone(Zone::Roof).deepest();
  for (int i = 0; i < kPanes; ++i) {
    const Pane pane = Pane(i);
    const PaneSettings p = paneSettings(s, pane);
    const ZoneCrush& zone = d.zone(p.zone);
    const double crush = p.lamp ? meanCrush(zone, p.spanLow, p.spanHigh) : zone.deepest();
    if (crush > p.crackCrush || roof > p.roofCrackCrush) cracked |= paneBit(pane);
    if (crush > p.shatterCrush || roof > p.roofShatterCrush) broken |= paneBit(pane);
  }
  d.crackedPanes = cracked | broken;
  d.brokenPanes = broken;
}

}  // namespace crumple::physics
