#include "crumple/app/car_setup.hpp"

#include "crumple/model/inner_shell.hpp"
#include "crumple/model/lod.hpp"

#include "crumple/model/sidecar.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace crumple::app {

PreparedCar prepareCar(const std::string& path, const CarOverrides& overrides) {
  PreparedCar car;
  car.model = model::loadCarModel(path);
  model::FitSettings settings = model::readSidecar(path);
  if (overrides.forward) settings.forward = overrides.forward;
  if (overrides.length) settings.length = overrides.length;
  car.fit = model::fitCar(car.model, settings);
  model::addInnerShell(car.model);  // after the fit: physics is fitted to the car as it came
  warp::reorderForLocality(car.model.mesh);
  car.model.levels = model::makeLodLevels(car.model.mesh, car.model.parts);  // on the final vertex order
  return car;
}

std::optional<PreparedCar> prepareCarOrSay(const std::string& path, const CarOverrides& overrides) {
  try {
    return prepareCar(path, overrides);
  } catch (const model::ModelError& e) {
    std::cerr << "crumple: " << e.what() << '\n';
    return std::nullopt;
  }
}

physics::VehicleSettings vehicleSettingsFor(const model::CarFit& fit, physics::VehicleSettings base) {
  const physics::VehicleSettings defaults;
  const auto& w = fit.wheels;  // FL, FR, RL, RR
  base.suspension.stiffness = defaults.suspension.stiffness * fit.mass / defaults.mass;
  base.mass = fit.mass;
  base.chassisHalfExtents = fit.lowerBody.halfExtents;
  // The greenhouse; a body with none (a flatbed, a toy) gets a thin one on its top, where a roof hit
  // would land.
  const bool hasCabin = fit.cabin.halfExtents.x > 0.0 && fit.cabin.halfExtents.y > 0.0 && fit.cabin.halfExtents.z > 0.0;
  constexpr double kThinRoof = 0.02;  // m, half height
  base.cabinHalfExtents = hasCabin ? fit.cabin.halfExtents
                                   : glm::dvec3(0.5, 0.0, 0.5) * fit.lowerBody.halfExtents + glm::dvec3(0.0, kThinRoof, 0.0);
  base.cabinOffset = hasCabin ? fit.cabin.centre : glm::dvec3(0.0, fit.lowerBody.halfExtents.y + kThinRoof, 0.0);
  if (fit.zoneStiffness) base.crash.stiffness = *fit.zoneStiffness;
  base.wheelRadius = (w[0].radius + w[1].radius + w[2].radius + w[3].radius) / 4.0;
  base.wheelWidth = (w[0].width + w[1].width + w[2].width + w[3].width) / 4.0;
  base.wheelTrackHalf = (std::abs(w[0].centre.x) + std::abs(w[1].centre.x) + std::abs(w[2].centre.x) + std::abs(w[3].centre.x)) / 4.0;
  base.wheelBaseFront = (w[0].centre.z + w[1].centre.z) / 2.0;
  base.wheelBaseRear = -(w[2].centre.z + w[3].centre.z) / 2.0;
  // The box centre rests as high above the ground as the ground lies below it in the model.
  base.chassisCentreHeight = -fit.groundY;
  // The defaults put the centre of mass 0.40 m up on a 1.45 m tall car; any car keeps that share
  // of its height (the engine, floor and axles are low, the roof is light).
  constexpr double kMassHeightShare = 0.40 / 1.45;
  // Within the chassis box whatever the body's shape: a low, flat body on tall wheels would put the
  // share's height below the box, where no mass of the car can be.
  constexpr double kLowestMassShare = 0.9;  // of the box's half height, below its centre
  base.centreOfMassDrop = std::clamp(base.chassisCentreHeight - kMassHeightShare * fit.bodySize.y, 0.0,
                                     kLowestMassShare * base.chassisHalfExtents.y);
  // The suspension mounts at the box centre: a wheel as tall as the ride height (a low body on big
  // wheels) is simulated a little smaller, so its axle hangs below the mount.
  constexpr double kLargestWheelShare = 0.95;  // of the ride height
  base.wheelRadius = std::min(base.wheelRadius, kLargestWheelShare * base.chassisCentreHeight);
  return base;
}

namespace {

std::optional<physics::PartKind> kindOnPath(const std::string& nodePath) {
  std::istringstream path(nodePath);
  std::optional<physics::PartKind> found;
  for (std::string node; std::getline(path, node, '/');)
    if (const auto kind = physics::partNamed(node)) found = kind;  // the nearest named node wins
  return found;
}

// Axis-aligned bounds of the vertices of the model's parts that draw `kind`.
struct Bounds {
  glm::dvec3 low{1e300}, high{-1e300};
  bool empty() const { return low.x > high.x; }
};

Bounds boundsOf(const model::CarModel& model, const std::vector<std::optional<physics::PartKind>>& kinds, physics::PartKind kind) {
  Bounds b;
  for (size_t p = 0; p < model.parts.size(); ++p) {
    if (kinds[p] != kind) continue;
    const model::ModelPart& part = model.parts[p];
    for (uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i) {
      const glm::dvec3 v(model.mesh.positions[model.mesh.indices[i]]);
      b.low = glm::min(b.low, v);
      b.high = glm::max(b.high, v);
    }
  }
  return b;
}

}  // namespace

std::vector<std::optional<physics::PartKind>> detachableKinds(const model::CarModel& model) {
  std::vector<std::optional<physics::PartKind>> kinds;
  kinds.reserve(model.parts.size());
  for (const model::ModelPart& part : model.parts) kinds.push_back(kindOnPath(part.node));
  return kinds;
}

std::vector<physics::PartSettings> partSettingsFor(const model::CarModel& model, const physics::VehicleSettings& vehicle) {
  const std::vector<std::optional<physics::PartKind>> kinds = detachableKinds(model);
  std::vector<physics::PartKind> present;
  for (const auto& kind : kinds)
    if (kind && std::find(present.begin(), present.end(), *kind) == present.end()) present.push_back(*kind);
  std::sort(present.begin(), present.end());  // the same order whatever order the file has them in
  std::vector<physics::PartSettings> parts = physics::defaultParts(vehicle, present);
  constexpr double kThinnest = 0.01;  // m, half thickness of a debris box: ODE needs some
  for (physics::PartSettings& part : parts) {
    const Bounds b = boundsOf(model, kinds, part.kind);
    if (b.empty()) continue;
    part.halfExtents = glm::max(0.5 * (b.high - b.low), glm::dvec3(kThinnest));
    part.offset = 0.5 * (b.low + b.high);
    const bool acrossTheEnd = part.zone == physics::Zone::Front || part.zone == physics::Zone::Rear;
    part.spanLow = acrossTheEnd ? b.low.x : b.low.z;
    part.spanHigh = acrossTheEnd ? b.high.x : b.high.z;
  }
  return parts;
}

physics::VehicleSettings vehicleSettingsFor(const PreparedCar& car, const physics::VehicleSettings& base) {
  physics::VehicleSettings vehicle = vehicleSettingsFor(car.fit, base);
  vehicle.parts = partSettingsFor(car.model, vehicle);
  return vehicle;
}

}  // namespace crumple::app
