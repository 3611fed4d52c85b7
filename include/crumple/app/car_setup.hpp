#pragma once
// The player's car model made into a car: loaded, fitted (model/car_fit.hpp), and the physics
// settings that follow from the fit.
#include "crumple/model/car_fit.hpp"
#include "crumple/physics/world.hpp"

#include <optional>
#include <string>
#include <vector>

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

// For each of the model's parts, the detachable part it draws: the kind named by a node on its path
// (physics::partName, any case: "front_bumper", "hood", "door_fl", ...); none for the rest of the body.
std::vector<std::optional<physics::PartKind>> detachableKinds(const model::CarModel& model);

// The parts the fitted model has, with physics' defaults for the car (thresholds, masses) except
// each one's box and span, which are its vertices' bounds: its debris is the size of its drawing.
// A model that names none of them gets none.
std::vector<physics::PartSettings> partSettingsFor(const model::CarModel& model, const physics::VehicleSettings& vehicle);

// The physics of a prepared car: `base` fitted to its shape (vehicleSettingsFor), with its named parts.
physics::VehicleSettings vehicleSettingsFor(const PreparedCar& car, const physics::VehicleSettings& base);

}  // namespace crumple::app
