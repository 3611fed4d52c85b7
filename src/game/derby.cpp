#include "crumple/game/derby.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <stdexcept>

namespace crumple::game {

bool engineDead(const physics::DamageState& damage, const physics::CrashSettings& crash) {
  return damage.engineLoss >= crash.maxEngineLoss - 1e-9;
}

bool axleLost(const physics::DamageState& damage) {
  const auto& w = damage.wheels;
  return (w[0].detached && w[1].detached) || (w[2].detached && w[3].detached);
}

bool StuckWatch::update(const glm::dvec2& position, bool trying, double dt) {
  if (!anchored_ || glm::distance(position, anchor_) >= distance_) {
    anchored_ = true;
    anchor_ = position;
    tried_ = 0.0;
  }
  if (trying) tried_ += dt;
  return tried_ >= window_;
}

Derby::Derby(int cars, const DerbySettings& settings)
    : settings_(settings), cars_(size_t(std::max(cars, 0))), stuck_(size_t(std::max(cars, 0)), StuckWatch(settings.stuckDistance, settings.stuckTime)) {
  if (cars < 2) throw std::invalid_argument("a derby needs at least 2 cars");
}

int Derby::carsLeft() const {
  return int(std::count_if(cars_.begin(), cars_.end(), [](const DerbyCar& c) { return !c.wrecked; }));
}

void Derby::update(double dt, const std::vector<DerbyCarInput>& cars) {
  if (over_) return;
  time_ += dt;
  std::vector<int> wreckedNow;
  for (size_t i = 0; i < cars_.size(); ++i) {
    DerbyCar& car = cars_[i];
    const DerbyCarInput& in = cars[i];
    car.damageDealt = in.crushEnergyCaused;
    if (car.wrecked) continue;
    car.survived = time_;
    const bool stuck = stuck_[i].update(in.position, in.trying, dt);
    if (in.engineDead || in.axleLost || stuck) {
      car.wrecked = true;
      car.wreckedAt = time_;
      wreckedNow.push_back(int(i));
    }
  }
  for (DerbyCar& car : cars_) car.score = settings_.pointsPerKj * car.damageDealt / 1000.0 + settings_.pointsPerSecond * car.survived;
  if (carsLeft() == 0 && !wreckedNow.empty()) {
    // The last cars went out together: the best score among them outlasted the others.
    const int best = *std::max_element(wreckedNow.begin(), wreckedNow.end(),
                                       [&](int a, int b) { return cars_[size_t(a)].score < cars_[size_t(b)].score; });
    cars_[size_t(best)].wrecked = false;
    std::erase(wreckedNow, best);
  }
  order_.insert(order_.end(), wreckedNow.begin(), wreckedNow.end());
  if (carsLeft() <= 1) finish();
}

void Derby::finish() {
  over_ = true;
  for (size_t i = 0; i < cars_.size(); ++i)
    if (!cars_[i].wrecked) winner_ = int(i);
}

}  // namespace crumple::game
