#include "crumple/physics/parts.hpp"

#include "crumple/physics/world.hpp"

#include "checks.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::physics {
namespace {

// A box from its low and high corners.
void setBox(PartSettings& part, const glm::dvec3& low, const glm::dvec3& high) {
  part.halfExtents = 0.5 * (high - low);
  part.offset = 0.5 * (low + high);
}

// Shares of a 1200 kg car's mass.
constexpr double kReferenceMass = 1200.0;

}  // namespace

const char* partName(PartKind kind) { return vocab::kPartNames[kind]; }

std::optional<PartKind> partNamed(std::string_view name) {
  for (int k = 0; k < kPartKinds; ++k) {
    const std::string_view known = vocab::kPartNames.spelled[size_t(k)];
    const bool same = known.size() == name.size() && std::equal(known.begin(), known.end(), name.begin(), [](char a, char b) {
                        return a == std::tolower(static_cast<unsigned char>(b));
                      });
    if (same) return PartKind(k);
  }
  return std::nullopt;
}

void validate(const PartSettings& p) {
  const Check require{"PartSettings"};
  require(std::isfinite(p.spanLow) && std::isfinite(p.spanHigh) && p.spanLow <= p.spanHigh, "span must be finite, low <= high");
  require(std::isfinite(p.detachCrush) && p.detachCrush > 0.0, "detachCrush must be > 0");
  require(std::isfinite(p.hangCrush) && p.hangCrush >= 0.0 && p.hangCrush <= p.detachCrush, "hangCrush must be in [0, detachCrush]");
  require(std::isfinite(p.hingeBreakForce) && p.hingeBreakForce > 0.0, "hingeBreakForce must be > 0");
  require(finite(p.halfExtents) && p.halfExtents.x > 0.0 && p.halfExtents.y > 0.0 && p.halfExtents.z > 0.0,
          "halfExtents must be > 0");
  require(finite(p.offset), "offset must be finite");
  require(std::isfinite(p.mass) && p.mass > 0.0, "mass must be > 0");
  require(p.zone != Zone::Roof, "no part hangs on the roof zone");
}

double crushUnder(const PartSettings& part, const DamageState& damage) {
  return meanCrush(damage.zone(part.zone), part.spanLow, part.spanHigh);
}

bool tearsOff(const PartSettings& part, const DamageState& damage) { return crushUnder(part, damage) > part.detachCrush; }

bool comesLoose(const PartSettings& part, const DamageState& damage) {
  return part.hangCrush > 0.0 && crushUnder(part, damage) > part.hangCrush;
}

Hinge hingeOf(const PartSettings& part, const DamageState& damage) {
  const glm::dvec3 low = part.offset - part.halfExtents, high = part.offset + part.halfExtents;
  const bool rearEnd = part.zone == Zone::Rear;
  Hinge h;
  if (part.kind == PartKind::Bonnet || part.kind == PartKind::Boot) {
    // The edge nearest the cabin, on top; the panel's free end lifts (turning about -x lifts +z).
    h.point = {part.offset.x, high.y, rearEnd ? high.z : low.z};
    h.axis = rearEnd ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(-1.0, 0.0, 0.0);
    h.low = -0.05, h.high = 1.2;
    return h;
  }
  // A bumper keeps the end that crushed less; the other drops and drags.
  const ZoneCrush& crush = damage.zone(part.zone);
  const double lowEnd = meanCrush(crush, part.spanLow, 0.5 * (part.spanLow + part.spanHigh));
  const double highEnd = meanCrush(crush, 0.5 * (part.spanLow + part.spanHigh), part.spanHigh);
  h.point = {lowEnd <= highEnd ? low.x : high.x, part.offset.y, part.offset.z};
  h.axis = {0.0, 0.0, 1.0};
  h.low = -1.2, h.high = 1.2;
  return h;
}

std::vector<PartSettings> defaultParts(const VehicleSettings& s, std::span<const PartKind> kinds) {
  const glm::dvec3 h = s.chassisHalfExtents;
  const double cabinFront = std::min(s.cabinOffset.z + s.cabinHalfExtents.z, 0.9 * h.z);
  const double cabinRear = std::max(s.cabinOffset.z - s.cabinHalfExtents.z, -0.9 * h.z);
  const double cabinMiddle = 0.5 * (cabinFront + cabinRear);
  const double massScale = s.mass / kReferenceMass;
  const auto depth = [&s](Zone z) { return s.crash.zoneDepth[size_t(z)]; };
  // Thicknesses as shares of the box, so a bigger car has bigger parts.
  const double bumperDepth = 0.08 * h.z, panelThickness = 0.10 * h.y, doorThickness = 0.11 * h.x;
  std::vector<PartSettings> parts;
  for (PartKind kind : kinds) {
    PartSettings p;
    p.kind = kind;
    const bool rear = kind == PartKind::RearBumper || kind == PartKind::Boot;
    const double end = rear ? -1.0 : 1.0;  // the end of the car (z) a bumper, bonnet or boot is on
    switch (kind) {
      case PartKind::FrontBumper:
      case PartKind::RearBumper:
        // The lower half of the end, nearly full width.
        p.zone = rear ? Zone::Rear : Zone::Front;
        p.spanLow = -0.95 * h.x, p.spanHigh = 0.95 * h.x;
        p.detachCrush = 0.35 * depth(p.zone);
        p.hangCrush = 0.5 * p.detachCrush;
        p.hingeBreakForce = 5000.0 * massScale;
        setBox(p, {-0.95 * h.x, -0.8 * h.y, std::min(end * h.z, end * (h.z - bumperDepth))},
               {0.95 * h.x, 0.2 * h.y, std::max(end * h.z, end * (h.z - bumperDepth))});
        p.mass = 8.0 * massScale;
        break;
      case PartKind::Bonnet:
      case PartKind::Boot: {
        // A panel on top of the lower box, from the screen (or the rear window) to the bumper.
        p.zone = rear ? Zone::Rear : Zone::Front;
        p.spanLow = -0.85 * h.x, p.spanHigh = 0.85 * h.x;
        p.detachCrush = 0.6 * depth(p.zone);
        p.hangCrush = 0.3 * depth(p.zone);  // the bonnet pops at 0.3 m on the default car
        p.hingeBreakForce = 8000.0 * massScale;
        const double inner = rear ? cabinRear : cabinFront, outer = end * (h.z - bumperDepth);
        setBox(p, {-0.85 * h.x, h.y - panelThickness, std::min(inner, outer)}, {0.85 * h.x, h.y, std::max(inner, outer)});
        p.mass = (rear ? 12.0 : 15.0) * massScale;
        break;
      }
      case PartKind::DoorFrontLeft:
      case PartKind::DoorFrontRight:
      case PartKind::DoorRearLeft:
      case PartKind::DoorRearRight: {
        // The cabin's length split in two; from above the sill to the belt line.
        const bool left = kind == PartKind::DoorFrontLeft || kind == PartKind::DoorRearLeft;
        const bool front = kind == PartKind::DoorFrontLeft || kind == PartKind::DoorFrontRight;
        p.zone = left ? Zone::Left : Zone::Right;
        p.spanLow = front ? cabinMiddle : cabinRear, p.spanHigh = front ? cabinFront : cabinMiddle;
        p.detachCrush = 0.25 / 0.30 * depth(p.zone);
        const double outer = left ? h.x : -h.x, inner = left ? h.x - doorThickness : -h.x + doorThickness;
        setBox(p, {std::min(inner, outer), -0.6 * h.y, p.spanLow}, {std::max(inner, outer), h.y, p.spanHigh});
        p.mass = 22.0 * massScale;
        break;
      }
      case PartKind::MirrorLeft:
      case PartKind::MirrorRight: {
        // Just behind the windscreen's foot, on top of the door, sticking out a little.
        const double side = kind == PartKind::MirrorLeft ? 1.0 : -1.0;
        const glm::dvec3 half(0.07 * h.x, 0.15 * h.y, 0.04 * h.z);
        const glm::dvec3 centre(side * (h.x - half.x), h.y + half.y, cabinFront - half.z);
        p.zone = side > 0.0 ? Zone::Left : Zone::Right;
        p.spanLow = centre.z - 2.0 * half.z, p.spanHigh = centre.z + 2.0 * half.z;
        p.detachCrush = depth(p.zone) / 6.0;
        setBox(p, centre - half, centre + half);
        p.mass = 1.5 * massScale;
        break;
      }
    }
    parts.push_back(p);
  }
  return parts;
}

}  // namespace crumple::physics
