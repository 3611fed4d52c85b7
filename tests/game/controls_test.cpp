// Keys ramp the steering in and out; a gamepad's analogue values pass straight through.
#include "crumple/game/controls.hpp"

#include <gtest/gtest.h>

namespace crumple::game {
namespace {

constexpr double kInputFrame = 1.0 / 60.0;

class Mapper : public ::testing::Test {
 protected:
  // Holds `state` for `seconds`, returns the last input.
  physics::VehicleInput hold(const ControlState& state, double seconds) {
    physics::VehicleInput input = mapper.update(state, kInputFrame);
    for (double t = kInputFrame; t < seconds - 1e-9; t += kInputFrame) input = mapper.update(state, kInputFrame);
    return input;
  }
  InputMapper mapper;
};

TEST_F(Mapper, HeldKeyRampsSteeringInsteadOfSnapping) {
  ControlState left;
  left.left = true;
  const double first = mapper.update(left, kInputFrame).steer;
  EXPECT_GT(first, 0.0);
  EXPECT_LT(first, 0.2) << "one frame of a key must not give (nearly) full lock";
  const double second = mapper.update(left, kInputFrame).steer;
  EXPECT_GT(second, first);
  EXPECT_DOUBLE_EQ(hold(left, 1.0).steer, 1.0);  // full lock once held long enough

  mapper = InputMapper{};  // a fresh mapper, centred
  ControlState right;
  right.right = true;
  EXPECT_LT(hold(right, 2.0 * kInputFrame).steer, 0.0);
  EXPECT_DOUBLE_EQ(hold(right, 1.0).steer, -1.0);
}

TEST_F(Mapper, ReleasingTheKeyReturnsToCentre) {
  ControlState left;
  left.left = true;
  ASSERT_DOUBLE_EQ(hold(left, 1.0).steer, 1.0);
  const ControlState none;
  const double afterOneFrame = mapper.update(none, kInputFrame).steer;
  EXPECT_LT(afterOneFrame, 1.0);
  EXPECT_GT(afterOneFrame, 0.0) << "the return is a ramp too";
  EXPECT_DOUBLE_EQ(hold(none, 1.0).steer, 0.0) << "exactly centred, no drift left over";
  // Both keys at once cancel out and also centre.
  ASSERT_DOUBLE_EQ(hold(left, 1.0).steer, 1.0);
  ControlState both;
  both.left = both.right = true;
  EXPECT_DOUBLE_EQ(hold(both, 1.0).steer, 0.0);
}

TEST_F(Mapper, PadValuesPassThrough) {
  ControlState pad;
  pad.padSteer = -0.37;
  pad.padThrottle = 0.62;
  pad.padBrake = 0.25;
  const physics::VehicleInput input = mapper.update(pad, kInputFrame);  // no ramp for analogue input
  EXPECT_DOUBLE_EQ(input.steer, -0.37);
  EXPECT_DOUBLE_EQ(input.throttle, 0.62);
  EXPECT_DOUBLE_EQ(input.brake, 0.25);
  EXPECT_FALSE(input.handbrake);
  pad.padSteer = 0.0;
  EXPECT_DOUBLE_EQ(mapper.update(pad, kInputFrame).steer, 0.0);
}

TEST_F(Mapper, KeysAreAllOrNothingForPedals) {
  ControlState keys;
  keys.accelerate = true;
  keys.handbrake = true;
  physics::VehicleInput input = mapper.update(keys, kInputFrame);
  EXPECT_DOUBLE_EQ(input.throttle, 1.0);
  EXPECT_DOUBLE_EQ(input.brake, 0.0);
  EXPECT_TRUE(input.handbrake);
  keys = {};
  keys.brake = true;
  keys.padThrottle = 0.3;  // a pad and a key together: the stronger wins
  input = mapper.update(keys, kInputFrame);
  EXPECT_DOUBLE_EQ(input.brake, 1.0);
  EXPECT_DOUBLE_EQ(input.throttle, 0.3);
}

TEST_F(Mapper, SteeringStaysWithinFullLockWithKeyAndPadTogether) {
  ControlState both;
  both.left = true;
  both.padSteer = 0.8;
  EXPECT_DOUBLE_EQ(hold(both, 1.0).steer, 1.0);
}

}  // namespace
}  // namespace crumple::game
