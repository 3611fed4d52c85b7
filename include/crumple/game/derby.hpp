#pragma once
// Demolition derby rules: who is wrecked, the scores, the order cars drop out and the winner.
// The last car still able to drive wins. Plain rules on plain data: the session feeds them what
// physics says after every step, tests feed them by hand.
#include "crumple/physics/damage.hpp"

#include <glm/vec2.hpp>

#include <vector>

namespace crumple::game {

struct DerbySettings {
  double stuckDistance = 1.0;  // m a car must move ...
  double stuckTime = 10.0;     // ... within this many seconds while trying, or it is wrecked
  double tryingInput = 0.1;    // throttle or brake (which reverses at a standstill) that counts as trying
  double pointsPerKj = 1.0;    // score per kJ of crush dealt to others
  double pointsPerSecond = 1.0;  // score per second survived
};

// Why a car cannot go on, from its damage alone (the stuck rule needs its motion too).
// The engine is at 0 when it has lost all the power the crash model lets it lose (maxEngineLoss:
// what is left is a limp, not a drive).
bool engineDead(const physics::DamageState& damage, const physics::CrashSettings& crash);
// Both wheels of the front axle, or both of the rear, are gone.
bool axleLost(const physics::DamageState& damage);

// Notices a car that tries to move (throttle or reverse held) and does not get `distance` metres
// from where it was within `window` seconds. Time not trying does not count.
class StuckWatch {
 public:
  StuckWatch(double distance, double window) : distance_(distance), window_(window) {}
  // True once the car has been held in place, trying, for the whole window.
  bool update(const glm::dvec2& position, bool trying, double dt);

 private:
  double distance_, window_;
  bool anchored_ = false;
  glm::dvec2 anchor_{0.0};
  double tried_ = 0.0;  // s of trying since the anchor was set
};

// What the rules need of one car after a step.
struct DerbyCarInput {
  glm::dvec2 position{0.0};        // m, ground (x, z)
  bool trying = false;             // its driver asks to move (see DerbySettings::tryingInput)
  bool engineDead = false;
  bool axleLost = false;
  double crushEnergyCaused = 0.0;  // J, physics' running total for this car
};

struct DerbyCar {
  bool wrecked = false;
  double wreckedAt = 0.0;    // s of derby time
  double damageDealt = 0.0;  // J of crush caused in other cars
  double survived = 0.0;     // s still driving
  double score = 0.0;
};

// A derby's outcome as plain data: what reports print and a server sends its players.
struct DerbyResult {
  int winner = -1;          // -1 while undecided
  std::vector<int> order;   // cars in the order they were wrecked
  double duration = 0.0;    // s of derby time
  std::vector<DerbyCar> cars;
};

class Derby {
 public:
  // Throws std::invalid_argument for fewer than 2 cars.
  explicit Derby(int cars, const DerbySettings& settings = {});

  // Advances derby time by dt seconds with every car's state after the step. Does nothing once over.
  void update(double dt, const std::vector<DerbyCarInput>& cars);

  bool over() const { return over_; }
  int winner() const { return winner_; }  // -1 until over
  const std::vector<int>& order() const { return order_; }  // cars in the order they were wrecked
  double time() const { return time_; }   // s since the start; frozen at the end
  int carsLeft() const;
  const std::vector<DerbyCar>& cars() const { return cars_; }
  const DerbySettings& settings() const { return settings_; }
  DerbyResult result() const { return {winner_, order_, time_, cars_}; }

 private:
  void finish();

  DerbySettings settings_;
  std::vector<DerbyCar> cars_;
  std::vector<StuckWatch> stuck_;
  std::vector<int> order_;
  double time_ = 0.0;
  bool over_ = false;
  int winner_ = -1;
};

}  // namespace crumple::game
