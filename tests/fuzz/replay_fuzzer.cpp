// libFuzzer target for the replay reader (src/app/replay.cpp): any bytes as a replay file are
// either refused in one line naming the file, or read into a set-up within the command line's
// ranges (set_up_ranges.hpp) whose every input is in range. Never a crash, a hang or a huge
// allocation: the file's sizes are checked against the file before anything is allocated.
#include "crumple/app/replay.hpp"
#include "crumple/app/set_up_ranges.hpp"
#include "fuzz_input.hpp"

#include <stdexcept>

namespace {

constexpr const char* kTarget = "replay_fuzzer";

bool within(double value, double lo, double hi) { return value >= lo && value <= hi; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace ranges = crumple::app::ranges;
  const std::string& path = crumple::fuzz::inputFile("replay");
  crumple::fuzz::writeInput(kTarget, path, data, size);
  crumple::app::Replay r;
  try {
    r = crumple::app::readReplay(path);
  } catch (const std::runtime_error& e) {
    crumple::fuzz::checkRefusal(kTarget, path, e.what());
    return 0;
  }
  const bool setUpInRange =
      within(r.speed, ranges::kMinSpeed, ranges::kMaxSpeed) && within(r.overlap, ranges::kMinOverlap, ranges::kMaxOverlap) &&
      (r.opponents == -1 || within(r.opponents, ranges::kMinOpponents, ranges::kMaxOpponents)) &&
      within(r.laps, ranges::kMinLaps, ranges::kMaxLaps) && within(r.k, ranges::kMinK, ranges::kMaxK) &&
      (r.carLength == 0.0 || within(r.carLength, ranges::kMinCarLength, ranges::kMaxCarLength)) &&
      within(double(r.frames), 0, double(ranges::kMaxFrames)) && within(r.playerCar, 0, ranges::kMaxOpponents);
  if (!setUpInRange) crumple::fuzz::finding(kTarget, "a set-up out of range was read");
  for (const double t : r.tolerance) {
    if (!within(t, ranges::kMinTolerance, ranges::kMaxTolerance)) crumple::fuzz::finding(kTarget, "a tolerance out of range was read");
  }
  for (const crumple::physics::VehicleInput& input : r.inputs) {
    if (!within(input.throttle, 0, 1) || !within(input.brake, 0, 1) || !within(input.steer, -1, 1))
      crumple::fuzz::finding(kTarget, "an input out of range was read");
  }
  for (const crumple::app::ReplayAction& action : r.actions) {
    if (action.step > r.inputs.size()) crumple::fuzz::finding(kTarget, "an action past the last step was read");
  }
  return 0;
}
