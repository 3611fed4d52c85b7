#pragma once
// Turns what the player holds (keys, gamepad) into vehicle input. Keys are all-or-nothing, so the
// steering ramps in and out instead of snapping; a gamepad's analogue values pass straight through.
#include "crumple/physics/world.hpp"

namespace crumple::game {

struct ControlState {
  bool accelerate = false, brake = false, left = false, right = false, handbrake = false;  // keys
  double padSteer = 0.0;     // -1 (right) .. +1 (left), after the dead zone
  double padThrottle = 0.0;  // 0..1
  double padBrake = 0.0;     // 0..1
};

class InputMapper {
 public:
  physics::VehicleInput update(const ControlState& state, double dt);

 private:
  double keySteer_ = 0.0;
};

}  // namespace crumple::game
