#include "crumple/net/prediction.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace crumple::net {

namespace {
constexpr double kThrottleAccel = 6.0;   // m/s^2 at full throttle, low gears (torque and ratios give ~5-7)
constexpr double kBrakeAccel = 10.0;     // m/s^2 at full brake (tyre-limited)
constexpr double kHandbrakeShare = 0.4;  // of full braking: the rear wheels alone
constexpr double kUpright = 0.7;         // cos of the tilt beyond which the wheels are off the ground
constexpr size_t kPredictionsKept = 240; // 2 s of frames: more than any snapshot's delay
}  // namespace

OwnCarPrediction::OwnCarPrediction(const physics::VehicleSettings& vehicle, double stepSeconds)
    : vehicle_(vehicle), stepSeconds_(stepSeconds) {}

void OwnCarPrediction::record(double step, const physics::VehicleInput& input) { inputs_.push_back({step, input}); }

void OwnCarPrediction::forgetBefore(double step) {
  while (inputs_.size() > 1 && inputs_[1].step <= step) inputs_.pop_front();
}

CarSnapshot OwnCarPrediction::predict(const CarSnapshot& from, double fromStep, double step) const {
  return predictWith(from, fromStep, step, step + 1.0, {});
}

CarSnapshot OwnCarPrediction::predictWith(const CarSnapshot& from, double fromStep, double step, double replacedFrom,
                                          const physics::VehicleInput& replaced) const {
  CarSnapshot car = from;
  const glm::dvec3 up(0.0, 1.0, 0.0);
  const double wheelBase = vehicle_.wheelBaseFront + vehicle_.wheelBaseRear;
  size_t next = 0;
  physics::VehicleInput input;
  for (double t = fromStep; t < step;) {
    while (next < inputs_.size() && inputs_[next].step <= t) input = inputs_[next++].input;
    const physics::VehicleInput& applied = t >= replacedFrom ? replaced : input;
    // Whole steps, the last one shortened to land on `step` (and split where an input starts).
    double until = std::min(step, t + 1.0);
    if (next < inputs_.size()) until = std::min(until, std::max(inputs_[next].step, t + 1e-6));
    if (replacedFrom > t) until = std::min(until, replacedFrom);
    const double dt = (until - t) * stepSeconds_;
    glm::dvec3 forward = car.chassis.rotation * glm::dvec3(0.0, 0.0, 1.0);
    forward = glm::normalize(glm::dvec3(forward.x, 0.0, forward.z));
    double speed = glm::dot(car.velocity, forward);
    // A car on its side or roof goes where it was going: its wheels have no grip to answer with.
    if ((car.chassis.rotation * up).y < kUpright) {
      car.chassis.position += car.velocity * dt;
      t = until;
      continue;
    }
    const double limit = vehicle_.steering.maxAngle + (vehicle_.steering.angleAtSpeed - vehicle_.steering.maxAngle) * std::min(1.0, std::abs(speed) / vehicle_.steering.highSpeed);
    const double target = std::clamp(applied.steer, -1.0, 1.0) * limit;
    car.steerAngle += std::clamp(target - car.steerAngle, -vehicle_.steering.rate * dt, vehicle_.steering.rate * dt);
    const double braking = std::min(1.0, applied.brake + (applied.handbrake ? kHandbrakeShare : 0.0));
    double accel = applied.throttle * kThrottleAccel - braking * kBrakeAccel * (speed > 0.0 ? 1.0 : -1.0);
    if (car.gear < 0) accel = -accel;
    speed += accel * dt;
    const double yawRate = speed * std::tan(car.steerAngle) / wheelBase;
    const glm::dquat turn = glm::angleAxis(yawRate * dt, up);
    car.chassis.rotation = glm::normalize(turn * car.chassis.rotation);
    const glm::dvec3 heading = turn * forward;
    const glm::dvec3 sideways = car.velocity - glm::dot(car.velocity, forward) * forward - glm::dvec3(0.0, car.velocity.y, 0.0);
    car.velocity = heading * speed + turn * sideways + glm::dvec3(0.0, car.velocity.y, 0.0);
    car.chassis.position += car.velocity * dt;
    t = until;
  }
  return car;
}

void CorrectionLog::predicted(double step, const glm::dvec3& position) {
  if (!predictions_.empty() && step <= predictions_.back().step) return;
  predictions_.push_back({step, position});
  while (predictions_.size() > kPredictionsKept) predictions_.pop_front();
}

void CorrectionLog::authoritative(double step, const glm::dvec3& position) {
  for (size_t i = 1; i < predictions_.size(); ++i) {
    const Predicted &a = predictions_[i - 1], &b = predictions_[i];
    if (step < a.step || step > b.step) continue;
    const double t = b.step > a.step ? (step - a.step) / (b.step - a.step) : 0.0;
    corrections_.push_back(glm::length(a.position + (b.position - a.position) * t - position));
    predictions_.erase(predictions_.begin(), predictions_.begin() + long(i - 1));
    return;
  }
}

std::vector<double> CorrectionLog::percentiles() const {
  if (corrections_.empty()) return {0.0, 0.0};
  std::vector<double> sorted = corrections_;
  std::sort(sorted.begin(), sorted.end());
  auto at = [&](double q) { return sorted[size_t(std::min(double(sorted.size() - 1), std::floor(q * double(sorted.size()))))]; };
  return {at(0.50), at(0.99)};
}

}  // namespace crumple::net
