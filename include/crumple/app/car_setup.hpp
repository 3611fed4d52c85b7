#pragma once
// The player's car model made into a car: loaded, fitted (model/car_fit.hpp), and the physics
// settings that follow from the fit.
#include "crumple/model/car_fit.hpp"
#include "crumple/physics/world.hpp"

#include <optional>
#include <string>

namespace crumple::app {

// What the command line says of the car; each given field wins over the model's sidecar.
struct CarOverrides {
  std::optional<model::Axis> forward;  // --car-forward
  std::optional<double> length;        // --car-length, m
};

struct PreparedCar {
  model::CarModel model;  // fitted: body in the car-local frame, vertices reordered for locality
  model::CarFit fit;
};

// Loads the model and its sidecar, fits the car and reorders the body's vertices once so dents
// touch short ranges. Throws model::ModelError (one line naming the model or sidecar file).
PreparedCar prepareCar(const std::string& path, const CarOverrides& overrides);
// The same for a run: a bad model or sidecar is written to stderr as one line ("crumple: ...") and
// gives nullopt, for exit status 2.
std::optional<PreparedCar> prepareCarOrSay(const std::string& path, const CarOverrides& overrides);

// `base` with the fields the car's shape decides: mass, collision box, wheel layout (physics takes
// one symmetric layout, so left/right and the two wheels of an axle are averaged), and the
// suspension stiffened with the mass so every car sags and rides alike.
physics::VehicleSettings vehicleSettingsFor(const model::CarFit& fit, physics::VehicleSettings base);

}  // namespace crumple::app
