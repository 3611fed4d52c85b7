#include "crumple/game/controls.hpp"

#include <algorithm>
#include <cmath>

namespace crumple::game {

physics::VehicleInput InputMapper::update(const ControlState& state, double dt) {
  constexpr double kSteerRate = 4.0;   // full lock in a quarter of a second
  constexpr double kReturnRate = 6.0;  // back to centre faster than it goes out
  const double wanted = (state.left ? 1.0 : 0.0) - (state.right ? 1.0 : 0.0);
  const double rate = wanted == 0.0 || wanted * keySteer_ < 0.0 ? kReturnRate : kSteerRate;
  const double step = rate * dt;
  keySteer_ += std::clamp(wanted - keySteer_, -step, step);

  physics::VehicleInput input;
  input.steer = std::clamp(keySteer_ + state.padSteer, -1.0, 1.0);
  input.throttle = std::max(state.accelerate ? 1.0 : 0.0, state.padThrottle);
  input.brake = std::max(state.brake ? 1.0 : 0.0, state.padBrake);
  input.handbrake = state.handbrake;
  return input;
}

}  // namespace crumple::game
