#pragma once
// A running game: world, track or arena, drivers, race. The same scenes serve the demo, the tests
// and the benchmarks, so a crash measured in bench/ is the crash a player sees.
#include "crumple/game/derby.hpp"
#include "crumple/game/drivers.hpp"
#include "crumple/game/race.hpp"
#include "crumple/game/track.hpp"
#include "crumple/physics/world.hpp"
#include "crumple/vocab.hpp"

#include <glm/vec3.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace crumple::game {

// The scenarios and their names: crumple/vocab.hpp.
using ScenarioKind = vocab::ScenarioKind;

// A name of vocab::kScenarioNames ("race", "headon", ...); nullopt for anything else.
std::optional<ScenarioKind> parseScenarioKind(const std::string& name);
// "?" for a number that is no scenario.
const char* scenarioName(ScenarioKind kind);

// m/s, the closing speed a scenario runs at unless one is asked for: 30, and 23 for the pull test,
// whose post tears the front-left wheel off from about 26 m/s instead of bending it.
double defaultSpeed(ScenarioKind kind);

struct ScenarioSettings {
  ScenarioKind kind = ScenarioKind::Race;
  double speed = 30.0;      // m/s, closing speed of the scripted scenarios (pull: may be 0; see defaultSpeed)
  double overlap = 0.5;     // headon: share of the width the two fronts overlap, 0..1 (0.5: offset test)
  double angle = 15.0;      // swipe: degrees between car 0's heading and the wall, (0, 90]
  int opponents = -1;       // -1: the scenario's default (race 3, pileup 7, arena 11, headon 1, wall 0)
  int laps = 3;
  uint32_t seed = 1;
  // Race AI: scales the drivers' cornering grip, braking and top speed (kEasy, 1 normal, kHard).
  double aiSkill = 1.0;
  physics::VehicleSettings vehicle;
  // The other cars' bodies when they are not all `vehicle`: car i >= 1 is fieldVehicles[(i - 1) %
  // size] (a race field of several body styles); empty: every car is `vehicle`.
  std::vector<physics::VehicleSettings> fieldVehicles;
  physics::WorldSettings world;
  // The AI corrects for its car's damage (toe, lost grip). A test switch: off, it drives a damaged
  // car as if it were whole.
  bool aiKnowsDamage = true;
};

// The field body car `car` takes of `fieldSize` (see ScenarioSettings::fieldVehicles); -1: the
// player's body (car 0, or no field).
int fieldBodyOf(int car, size_t fieldSize);

constexpr double kEasyAiSkill = 0.85;
constexpr double kHardAiSkill = 1.08;

// The cars' colours, in the order cars take them: "red", "blue", ... (kMaxOpponents + 1 of them).
std::vector<std::string> liveryNames();
// The paint of a livery by name; nullopt for a name not in liveryNames().
std::optional<glm::vec3> liveryPaint(const std::string& name);

// Largest number of opponents a session accepts.
constexpr int kMaxOpponents = 15;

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
  const Derby* derby() const { return derby_.get(); }
  const std::vector<physics::StaticBox>& walls() const { return walls_; }

  int carCount() const { return world_->carCount(); }
  const std::string& carName(int car) const { return names_[size_t(car)]; }
  glm::vec3 carPaint(int car) const;

  // A human-driven car takes the input last set for it instead of its driver's, and is left on its
  // roof for its driver to reset. Any car can be: the local player's, remote players' cars.
  void setHumanDriven(int car, bool on);
  bool humanDriven(int car) const { return human_[size_t(car)]; }
  // A human-driven car with no one at the wheel (a headless network player, its input its own
  // driver's) is put back on its wheels as an AI car is: nobody is there to press reset.
  void setUnattended(int car, bool on);
  bool unattended(int car) const { return unattended_[size_t(car)]; }
  void setCarInput(int car, const physics::VehicleInput& input) { humanInput_[size_t(car)] = input; }

  // The driver of a car when no one drives it (a network client runs its own car's locally).
  Driver& driver(int car) { return *drivers_[size_t(car)]; }

  // The local player: car 0 unless told.
  void setPlayerControl(bool on, int playerCar = 0);
  bool playerControl() const { return humanDriven(playerCar_); }
  int playerCar() const { return playerCar_; }
  void setPlayerInput(const physics::VehicleInput& input) { setCarInput(playerCar_, input); }

  // One physics step: drivers decide, the world steps, the race counts.
  void step();
  // As many whole steps as fit in `seconds` (plus what was left over last time). beforeStep, when
  // given, runs before each step (recording or replaying the player's input per step).
  void advance(double seconds, const std::function<void()>& beforeStep = {});
  double simSeconds() const;

  // Impacts since the last call; the drivers of the hit cars have been told.
  std::vector<physics::ImpactEvent> takeImpacts();

  // Puts a car back on the track (nearest centreline point, facing the driving direction), or at its
  // starting place in an arena.
  void resetCar(int car);
  // Cars the session put back by itself after lying on their side or roof.
  int flipResets() const { return flipResets_; }
  // Pull scenario, car 0: degrees its heading turned over the straight-line window, + = left;
  // empty for other cars, other scenarios, and before the window has finished.
  std::optional<double> driftDegrees(int car) const;

 private:
  void recoverFlippedCars(double dt);
  void retireWrecks(const std::vector<physics::VehicleInput>& inputs);
  void checkSettings() const;
  void buildRace();
  void buildHeadon();
  void buildWall();
  void buildStandingTarget();  // tbone and rear: car 0 runs into car 1 standing still
  void buildPull();
  void buildPileup();
  // Cars first.. of the scenario's that take no part: parked in a row from (x, z), 6 m apart.
  void addWaitingCars(int first, double x, double z);
  void buildArena(double halfSize);
  void buildSpiralArena();
  void buildSwipe();
  void buildDerby();
  void updateDerby(const std::vector<physics::VehicleInput>& inputs);
  std::vector<CarView> carViews() const;
  void addCar(const Placement& placement, std::string name, std::unique_ptr<Driver> driver);
  std::vector<glm::dvec2> groundPositions() const;

  ScenarioSettings settings_;
  std::unique_ptr<physics::World> world_;
  std::unique_ptr<Track> track_;
  std::unique_ptr<Race> race_;
  std::unique_ptr<Derby> derby_;
  std::vector<StuckWatch> stuck_;  // race: per car, for retiring a car that cannot get anywhere
  std::vector<physics::StaticBox> walls_;
  std::vector<std::unique_ptr<Driver>> drivers_;
  std::vector<std::string> names_;
  std::vector<Placement> starts_;
  std::vector<physics::ImpactEvent> pending_;
  std::vector<physics::VehicleInput> humanInput_;  // per car
  std::vector<bool> human_;                        // per car
  std::vector<bool> unattended_;                   // per car (setUnattended)
  int playerCar_ = 0;
  double leftover_ = 0.0;
  std::vector<double> flippedFor_;  // s each car has been lying on its side or roof
  const PullAutopilot* pullDriver_ = nullptr;  // car 0's driver in the pull scenario
  int flipResets_ = 0;
};

}  // namespace crumple::game
