#pragma once
// The client's own car drawn ahead of the server. From the newest snapshot of it, a kinematic model
// (bicycle steering at the wheels' steering rate, throttle and brake as acceleration, the car
// following its heading) runs the inputs this client sent since, so the car answers the wheel in the
// frame that read it. The server stays the authority: each new snapshot restarts the prediction
// from its state; the damage is never predicted.
#include "crumple/net/protocol.hpp"
#include "crumple/physics/world.hpp"

#include <deque>
#include <vector>

namespace crumple::net {

class OwnCarPrediction {
 public:
  OwnCarPrediction(const physics::VehicleSettings& vehicle, double stepSeconds);

  // `input` drives the car from server step `step` on (steps increasing).
  void record(double step, const physics::VehicleInput& input);
  // The car at server step `step`, run from `from` (its state at server step `fromStep`) with the
  // inputs recorded. `replaced`: the inputs recorded from step `replacedFrom` on taken as that one
  // instead (what the car would have done had its input not changed).
  CarSnapshot predict(const CarSnapshot& from, double fromStep, double step) const;
  CarSnapshot predictWith(const CarSnapshot& from, double fromStep, double step, double replacedFrom,
                          const physics::VehicleInput& replaced) const;
  // Forgets the inputs a newer snapshot than `step` no longer needs (one is kept to run from).
  void forgetBefore(double step);

 private:
  struct Recorded {
    double step;
    physics::VehicleInput input;
  };
  physics::VehicleSettings vehicle_;
  double stepSeconds_;
  std::deque<Recorded> inputs_;
};

// How far the predictions fell from the server's state, m: each new snapshot of the own car against
// the prediction made earlier for its step.
class CorrectionLog {
 public:
  // The own car predicted at server step `step` (steps increasing).
  void predicted(double step, const glm::dvec3& position);
  // The server's position of the own car at `step`: logs the distance to the prediction for that step
  // (between the two predictions around it), when there is one.
  void authoritative(double step, const glm::dvec3& position);
  // {p50, p99}; {0, 0} with nothing logged.
  std::vector<double> percentiles() const;
  size_t count() const { return corrections_.size(); }

 private:
  struct Predicted {
    double step;
    glm::dvec3 position;
  };
  std::deque<Predicted> predictions_;
  std::vector<double> corrections_;
};

}  // namespace crumple::net
