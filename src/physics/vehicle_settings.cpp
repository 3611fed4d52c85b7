#include "crumple/physics/vehicle_settings.hpp"

#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace crumple::physics {
namespace {

// Every part of a car's settings reports as the whole: "VehicleSettings: engine.idleRpm ...".
constexpr Check require{"VehicleSettings"};

bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool nonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

void validate(const EngineSettings& e) {
  require(!e.torqueCurve.empty(), "engine.torqueCurve must have at least one point");
  for (size_t i = 0; i < e.torqueCurve.size(); ++i) {
    require(nonNegative(e.torqueCurve[i][0]) && nonNegative(e.torqueCurve[i][1]), "engine.torqueCurve values must be finite and >= 0");
    require(i == 0 || e.torqueCurve[i][0] > e.torqueCurve[i - 1][0], "engine.torqueCurve rpm must increase");
  }
  require(positive(e.idleRpm), "engine.idleRpm must be > 0");
}

void validate(const GearboxSettings& g) {
  require(!g.ratios.empty(), "gearbox.ratios must not be empty");
  for (double r : g.ratios) require(positive(r), "gearbox.ratios must be > 0");
  require(positive(g.reverseRatio) && positive(g.finalDrive), "gearbox.reverseRatio and gearbox.finalDrive must be > 0");
  require(positive(g.shiftDownRpm) && g.shiftUpRpm > g.shiftDownRpm,
          "gearbox.shiftDownRpm must be > 0 and gearbox.shiftUpRpm > gearbox.shiftDownRpm");
  require(nonNegative(g.shiftDelay) && nonNegative(g.reverseEngageSpeed),
          "gearbox.shiftDelay and gearbox.reverseEngageSpeed must be >= 0");
}

void validate(const BrakeSettings& b) {
  require(nonNegative(b.torque) && nonNegative(b.handbrakeTorque), "brakes.torque and brakes.handbrakeTorque must be >= 0");
}

void validate(const TyreSettings& t) {
  require(nonNegative(t.friction) && nonNegative(t.lateralFriction) && nonNegative(t.rearLateralFrictionScale) &&
              nonNegative(t.handbrakeLateralFrictionScale),
          "tyre friction and its scales must be >= 0");
  require(nonNegative(t.slipPerSpeed) && nonNegative(t.longitudinalSlipPerSpeed), "tyre slip must be >= 0");
  require(positive(t.stiffness) && nonNegative(t.damping), "tyres.stiffness must be > 0, tyres.damping >= 0");
  require(nonNegative(t.rollingResistanceTorque), "tyres.rollingResistanceTorque must be >= 0");
}

void validate(const SuspensionSettings& s) {
  require(positive(s.stiffness) && nonNegative(s.damping), "suspension.stiffness must be > 0, suspension.damping >= 0");
  require(nonNegative(s.antiRollStiffness), "suspension.antiRollStiffness must be >= 0");
}

void validate(const SteeringSettings& s) {
  require(nonNegative(s.maxAngle) && nonNegative(s.angleAtSpeed) && positive(s.highSpeed) && positive(s.rate),
          "steering angles must be >= 0, steering.highSpeed and steering.rate > 0");
}

void validate(const VehicleSettings& s) {
  require(positive(s.mass), "mass must be > 0");
  require(positive(s.chassisHalfExtents.x) && positive(s.chassisHalfExtents.y) && positive(s.chassisHalfExtents.z),
          "chassisHalfExtents must be > 0");
  require(positive(s.chassisCentreHeight), "chassisCentreHeight must be > 0");
  require(nonNegative(s.centreOfMassDrop) && s.centreOfMassDrop < s.chassisHalfExtents.y,
          "centreOfMassDrop must be in [0, chassisHalfExtents.y)");
  require(positive(s.wheelRadius) && s.wheelRadius < s.chassisCentreHeight, "wheelRadius must be in (0, chassisCentreHeight)");
  require(positive(s.wheelWidth) && positive(s.wheelMass), "wheelWidth and wheelMass must be > 0");
  require(positive(s.wheelTrackHalf) && positive(s.wheelBaseFront) && positive(s.wheelBaseRear),
          "wheelTrackHalf, wheelBaseFront and wheelBaseRear must be > 0");
  require(nonNegative(s.aeroDrag), "aeroDrag must be >= 0");
  require(positive(s.cabinHalfExtents.x) && positive(s.cabinHalfExtents.y) && positive(s.cabinHalfExtents.z) &&
              std::isfinite(s.cabinOffset.x) && std::isfinite(s.cabinOffset.y) && std::isfinite(s.cabinOffset.z),
          "cabinHalfExtents must be > 0 and cabinOffset finite");
  validate(s.engine);
  validate(s.gearbox);
  validate(s.brakes);
  validate(s.tyres);
  validate(s.suspension);
  validate(s.steering);
  validate(s.crash);
  uint32_t kinds = 0;
  for (const PartSettings& part : s.parts) {
    validate(part);
    require(!(kinds & partBit(part.kind)), "parts must not repeat a kind");
    kinds |= partBit(part.kind);
  }
}

double steerLimit(const VehicleSettings& s, double speed) {
  const SteeringSettings& steering = s.steering;
  const double t = std::clamp(std::abs(speed) / steering.highSpeed, 0.0, 1.0);
  return steering.maxAngle + t * (steering.angleAtSpeed - steering.maxAngle);
}

}  // namespace crumple::physics
