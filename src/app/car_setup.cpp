#include "crumple/app/car_setup.hpp"

#include "crumple/model/sidecar.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace crumple::app {

PreparedCar prepareCar(const std::string& path, const CarOverrides& overrides) {
  PreparedCar car;
  car.model = model::loadCarModel(path);
  model::FitSettings settings = model::readSidecar(path);
  if (overrides.forward) settings.forward = overrides.forward;
  if (overrides.length) settings.length = overrides.length;
  car.fit = model::fitCar(car.model, settings);
  warp::reorderForLocality(car.model.mesh);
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
  base.suspensionStiffness = defaults.suspensionStiffness * fit.mass / defaults.mass;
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
  base.centreOfMassDrop = std::max(0.0, base.chassisCentreHeight - kMassHeightShare * fit.bodySize.y);
  return base;
}

}  // namespace crumple::app
