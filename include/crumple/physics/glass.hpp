#pragma once
// Windows and lamps that break: which panes a car has, where they sit on its zones and how much
// crush under them cracks and then shatters them. Breakage is a pure function of the crush (which
// only grows until a repair), so it is physics state without any state of its own: replays,
// --no-deform runs and network clients that agree on the crush agree on the glass.
// Units: metres. Car-local frame: +X left, +Y up, +Z forward, origin at the lower box's centre.
#include "crumple/physics/damage.hpp"

#include <cstdint>

namespace crumple::physics {

struct VehicleSettings;

enum class Pane { HeadlightLeft, HeadlightRight, TaillightLeft, TaillightRight, Windscreen, RearWindow, WindowLeft, WindowRight };
inline constexpr int kPanes = 8;

// "headlight_l", "headlight_r", "taillight_l", "taillight_r", "windscreen", "rear_window",
// "window_l", "window_r".
const char* paneName(Pane pane);
inline constexpr uint32_t paneBit(Pane pane) { return 1u << unsigned(pane); }

// Where a pane sits and the crush that breaks it. A lamp breaks under the crush of its own corner; a
// window breaks when the body around its frame bends: the deepest crush of its zone (a front crush
// bends the A-pillars) or the roof's.
struct PaneSettings {
  Zone zone = Zone::Front;
  double spanLow = 0.0, spanHigh = 0.0;  // m along the zone's lateral axis the pane feels
  bool lamp = true;                       // lamps: mean crush over the span; windows: the zone's deepest
  double crackCrush = 0.03;               // m: cracked past this
  double shatterCrush = 0.08;             // m: gone past this (a lamp goes dark)
  double roofCrackCrush = 1e9, roofShatterCrush = 1e9;  // m of roof crush that does the same to a window
};

// The panes of a car of these settings, sized from its lower box and cabin.
PaneSettings paneSettings(const VehicleSettings& s, Pane pane);

// Sets damage.crackedPanes and damage.brokenPanes from its crush (a broken pane is cracked too).
void deriveGlassDamage(const VehicleSettings& s, DamageState& damage);

}  // namespace crumple::physics
