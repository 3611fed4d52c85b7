#pragma once
// Body parts that tear off (bumpers, bonnet, boot lid, doors, mirrors): what each one is, where it
// hangs on the car and how much crush under it tears it off. Plain data, no ODE.
// Units: metres, kilograms. Car-local frame: +X left, +Y up, +Z forward, origin at the lower box's centre.
#include "crumple/physics/damage.hpp"
#include "crumple/vocab.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace crumple::physics {

// The parts and the model nodes that draw them: crumple/vocab.hpp.
using PartKind = vocab::PartKind;
inline constexpr int kPartKinds = vocab::kPartKinds;

// vocab::kPartNames: "front_bumper", "rear_bumper", "hood", "boot", "door_fl", ...
const char* partName(PartKind kind);
// The kind a node of that name (any case) is; nullopt for any other name.
std::optional<PartKind> partNamed(std::string_view name);

// A kind's bit in DamageState::detachedPartMask.
inline constexpr uint32_t partBit(PartKind kind) { return 1u << unsigned(kind); }

struct PartSettings {
  PartKind kind = PartKind::FrontBumper;
  Zone zone = Zone::Front;             // the zone whose crush tears it off
  double spanLow = 0.0, spanHigh = 0.0;  // m, where it hangs along the zone's lateral axis
  double detachCrush = 0.35;           // m, mean crush over its span beyond which it tears off
  // m, mean crush past which it comes loose and hangs on a hinge first (0: never, it goes at once):
  // a bonnet pops up at its front, a bumper drops at one end and drags.
  double hangCrush = 0.0;
  double hingeBreakForce = 4000.0;     // N on the hinge that tears the hanging part off
  glm::dvec3 halfExtents{0.1};         // m, the box of its debris body
  glm::dvec3 offset{0.0};              // m, the box's centre on the undamaged car, car-local
  double mass = 8.0;                   // kg of the debris body (the chassis keeps its mass)
};

// Throws std::invalid_argument naming the first field that makes no sense.
void validate(const PartSettings& part);

// Mean crush of the zone over the part's span, and whether that has torn it off (or loosened it).
double crushUnder(const PartSettings& part, const DamageState& damage);
bool tearsOff(const PartSettings& part, const DamageState& damage);
bool comesLoose(const PartSettings& part, const DamageState& damage);

// Where a hanging part's hinge is, car-local: a point on it and its axis. A bonnet hinges at the
// windscreen's foot, across the car; a bumper at the end of its span that crushed less, along the car.
struct Hinge {
  glm::dvec3 point{0.0};
  glm::dvec3 axis{1.0, 0.0, 0.0};
  double low = -1.0, high = 1.0;  // rad the part may turn about it from where it hung
};
Hinge hingeOf(const PartSettings& part, const DamageState& damage);

}  // namespace crumple::physics
