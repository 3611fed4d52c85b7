#pragma once
// Body parts that tear off (bumpers, bonnet, boot lid, doors, mirrors): what each one is, where it
// hangs on the car and how much crush under it tears it off. Plain data, no ODE.
// Units: metres, kilograms. Car-local frame: +X left, +Y up, +Z forward, origin at the lower box's centre.
#include "crumple/physics/damage.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace crumple::physics {

enum class PartKind {
  FrontBumper,
  RearBumper,
  Bonnet,
  Boot,
  DoorFrontLeft,
  DoorFrontRight,
  DoorRearLeft,
  DoorRearRight,
  MirrorLeft,
  MirrorRight,
};
inline constexpr int kPartKinds = 10;

// The model node each kind is drawn by: "front_bumper", "rear_bumper", "hood", "boot", "door_fl",
// "door_fr", "door_rl", "door_rr", "mirror_l", "mirror_r".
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
  glm::dvec3 halfExtents{0.1};         // m, the box of its debris body
  glm::dvec3 offset{0.0};              // m, the box's centre on the undamaged car, car-local
  double mass = 8.0;                   // kg of the debris body (the chassis keeps its mass)
};

// Throws std::invalid_argument naming the first field that makes no sense.
void validate(const PartSettings& part);

// Mean crush of the zone over the part's span, and whether that has torn it off.
double crushUnder(const PartSettings& part, const DamageState& damage);
bool tearsOff(const PartSettings& part, const DamageState& damage);

}  // namespace crumple::physics
