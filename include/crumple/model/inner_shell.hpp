#pragma once
// A closed dark inner surface for a car drawn as a bare shell: a tube just inside the body's skin,
// section by section along its length, with a bulkhead behind the engine bay and one ahead of the
// boot, facing inwards (the tube's ends are closed by the body's nose and tail). Whole, the body hides
// it; where a panel has come off (a bonnet, a bumper) or the skin is open, it is seen from inside:
// a dark bay and cabin instead of the far wheel through an empty shell. It is part of the body, so
// the warp crushes it with the skin.
#include "crumple/model/model.hpp"

#include <cstddef>

namespace crumple::model {

// The material the tube is drawn with (dark, matt, one-sided, no livery); the renderer knows it.
inline constexpr const char* kInnerShellMaterial = "crumple_inner_shell";

struct InnerShellSettings {
  int sections = 40;      // along the length
  int around = 32;        // points round each section
  float inset = 0.05f;    // m inside the skin
  float bulkheadShare = 0.22f;  // of the length in from each end: the bulkheads behind the bay and ahead of the boot
};

// Whether the model closes its insides already: a part whose node, mesh or material is named for
// one (engine, underbody, floor, radiator, firewall, chassis_frame; any case). Seats and a dashboard
// do not close a car: they are drawn inside the tube.
bool hasInterior(const CarModel& model);

// Appends the tube to a fitted model (car-local metres) as a part of node "body", unless the body
// has an interior. Returns the vertices added (0: none).
size_t addInnerShell(CarModel& model, const InnerShellSettings& settings = {});

}  // namespace crumple::model
