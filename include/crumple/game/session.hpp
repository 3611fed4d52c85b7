#pragma once
// A running game: world, track or arena, drivers, race. The same scenes serve the demo, the tests
// and the benchmarks, so a crash measured in bench/ is the crash a player sees.
#include "crumple/game/drivers.hpp"
#include "crumple/game/race.hpp"
#include "crumple/game/track.hpp"
#include "crumple/physics/world.hpp"

#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace crumple::game {

enum class ScenarioKind {
  Race,    // the circuit, AI opponents, laps
  Headon,  // cars 0 and 1 drive into each other at `speed` closing speed
  Pileup,  // 8 cars (or opponents + 1) converge in a walled arena and keep ramming
  Wall,    // car 0 drives into a wall at `speed`
  Tbone,   // car 0 drives into the side of car 1 (standing across its path) at `speed`
  Rear,    // car 0 drives into the rear of car 1 (standing ahead of it) at `speed`
};

// "race", "headon", "pileup", "wall", "tbone", "rear"; nullopt for anything else.
std::optional<ScenarioKind> parseScenarioKind(const std::string& name);
const char* scenarioName(ScenarioKind kind);

struct ScenarioSettings {
  ScenarioKind kind = ScenarioKind::Race;
  double speed = 30.0;      // m/s, closing speed of the scripted scenarios
  double overlap = 0.5;     // headon: share of the width the two fronts overlap, 0..1 (0.5: offset test)
  int opponents = -1;       // -1: the scenario's default (race 3, pileup 7, headon 1, wall 0)
  int laps = 3;
  uint32_t seed = 1;
  physics::VehicleSettings vehicle;
  physics::WorldSettings world;
};

// Largest number of opponents a session accepts.
constexpr int kMaxOpponents = 11;

class Session {
 public:
  // Throws std::invalid_argument for settings out of range.
  explicit Session(const ScenarioSettings& settings);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const ScenarioSettings& settings() const { return settings_; }
  physics::World& world() { return *world_; }
  const physics::World& world() const { return *world_; }
  const Track* track() const { return track_.get(); }
  const Race* race() const { return race_.get(); }
  const std::vector<physics::StaticBox>& walls() const { return walls_; }

  int carCount() const { return world_->carCount(); }
  const std::string& carName(int car) const { return names_[size_t(car)]; }
  glm::vec3 carPaint(int car) const;

  // A human-driven car takes the input last set for it instead of its driver's, and is left on its
  // roof for its driver to reset. Any car can be: the local player's car 0, remote players' cars.
  void setHumanDriven(int car, bool on);
  bool humanDriven(int car) const { return human_[size_t(car)]; }
  void setCarInput(int car, const physics::VehicleInput& input) { humanInput_[size_t(car)] = input; }

  // The local player: car 0.
  void setPlayerControl(bool on) { setHumanDriven(0, on); }
  bool playerControl() const { return humanDriven(0); }
  void setPlayerInput(const physics::VehicleInput& input) { setCarInput(0, input); }

  // One physics step: drivers decide, the world steps, the race counts.
  void step();
  // As many whole steps as fit in `seconds` (plus what was left over last time).
  void advance(double seconds);
  double simSeconds() const;

  // Impacts since the last call; the drivers of the hit cars have been told.
  std::vector<physics::ImpactEvent> takeImpacts();

  // Puts a car back on the track (nearest centreline point, facing the driving direction), or at its
  // starting place in an arena.
  void resetCar(int car);
  // Cars the session put back by itself after lying on their side or roof.
  int flipResets() const { return flipResets_; }

 private:
  void recoverFlippedCars(double dt);
  void buildRace();
  void buildArena(double halfSize);
  void addCar(const Placement& placement, std::string name, std::unique_ptr<Driver> driver);
  std::vector<glm::dvec2> groundPositions() const;

  ScenarioSettings settings_;
  std::unique_ptr<physics::World> world_;
  std::unique_ptr<Track> track_;
  std::unique_ptr<Race> race_;
  std::vector<physics::StaticBox> walls_;
  std::vector<std::unique_ptr<Driver>> drivers_;
  std::vector<std::string> names_;
  std::vector<Placement> starts_;
  std::vector<physics::ImpactEvent> pending_;
  std::vector<physics::VehicleInput> humanInput_;  // per car
  std::vector<bool> human_;                        // per car
  double leftover_ = 0.0;
  std::vector<double> flippedFor_;  // s each car has been lying on its side or roof
  int flipResets_ = 0;
};

}  // namespace crumple::game
