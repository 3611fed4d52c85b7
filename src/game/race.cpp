#include "crumple/game/race.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace crumple::game {

Race::Race(const Track& track, int cars, const RaceSettings& settings)
    : track_(track), settings_(settings), cars_(size_t(cars)), justReset_(size_t(cars), true) {
  for (size_t i = 0; i < cars_.size(); ++i) cars_[i].position = int(i) + 1;
}

double Race::countdownLeft() const { return std::max(0.0, settings_.countdown - time_); }
double Race::raceTime() const { return std::max(0.0, time_ - settings_.countdown); }
bool Race::finished() const { return finishedCount_ == int(cars_.size()); }

void Race::carReset(int car) { justReset_[size_t(car)] = true; }

void Race::retire(int car) {
  RaceCar& c = cars_[size_t(car)];
  if (c.finished || c.retired) return;
  c.retired = true;
  ++finishedCount_;
  rankPositions();
}

double Race::progress(int car) const {
  const RaceCar& c = cars_[size_t(car)];
  const int count = track_.checkpointCount();
  const int passed = (c.nextCheckpoint + count - 1) % count;  // the last checkpoint passed
  const double base = track_.checkpointDistance(passed);
  return c.lapsCompleted * track_.length() + base + track_.deltaDistance(base, c.distance);
}

void Race::update(double dt, const std::vector<glm::dvec2>& carPositions) {
  time_ += dt;
  for (size_t i = 0; i < cars_.size(); ++i) {
    RaceCar& car = cars_[i];
    const TrackProjection p = track_.project(carPositions[i], car.sample);
    const double previous = car.distance;
    car.distance = p.distance;
    car.lateral = p.lateral;
    car.sample = p.sample;
    if (justReset_[i]) {
      justReset_[i] = false;
      continue;
    }
    if (started() && !car.finished && !car.retired) passCheckpoints(int(i), previous, p.distance, p.lateral);
  }
  rankPositions();
}

void Race::passCheckpoints(int index, double previousDistance, double newDistance, double lateral) {
  RaceCar& car = cars_[size_t(index)];
  const double moved = track_.deltaDistance(previousDistance, newDistance);
  // A checkpoint counts only when driven through: forward, on the track, in a plausible step.
  const bool onTrack = std::abs(lateral) <= track_.settings().width / 2.0 + 2.0;
  if (moved <= 0.0 || moved > settings_.maxCheckpointJump || !onTrack) return;
  const double gate = track_.checkpointDistance(car.nextCheckpoint);
  const bool crossed = track_.deltaDistance(previousDistance, gate) > 0.0 && track_.deltaDistance(newDistance, gate) <= 0.0;
  if (!crossed) return;
  if (car.nextCheckpoint == 0) {
    ++car.lapsCompleted;
    const double now = raceTime();
    car.lastLap = now - car.lapStart;
    car.bestLap = car.bestLap > 0.0 ? std::min(car.bestLap, car.lastLap) : car.lastLap;
    car.lapStart = now;
    if (car.lapsCompleted >= settings_.laps) {
      car.finished = true;
      car.finishTime = now;
      ++finishedCount_;
    }
  }
  car.nextCheckpoint = (car.nextCheckpoint + 1) % track_.checkpointCount();
}

void Race::rankPositions() {
  std::vector<int> order(cars_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const RaceCar& ca = cars_[size_t(a)];
    const RaceCar& cb = cars_[size_t(b)];
    if (ca.finished != cb.finished) return ca.finished;
    if (ca.finished) return ca.finishTime < cb.finishTime;
    if (ca.retired != cb.retired) return cb.retired;
    return progress(a) > progress(b);
  });
  for (size_t rank = 0; rank < order.size(); ++rank) cars_[size_t(order[rank])].position = int(rank) + 1;
}

}  // namespace crumple::game
