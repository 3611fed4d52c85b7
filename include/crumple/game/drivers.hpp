#pragma once
// Who drives a car when the player does not: the racing AI and the autopilots of scripted crashes.
#include "crumple/game/track.hpp"
#include "crumple/physics/world.hpp"

#include <glm/vec2.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace crumple::game {

// Another car as a derby driver sees it.
struct CarView {
  glm::dvec2 position{0.0};  // m, ground (x, z)
  glm::dvec2 velocity{0.0};  // m/s, ground
  double heading = 0.0;      // rad (carHeading)
  double health = 1.0;       // 1 undamaged .. 0 wrecked: what a hunter of the weakest goes by
  bool active = true;        // still in the game (a wreck is only an obstacle)
};

// How a car with this state and damage looks to a derby driver; `active` as the caller knows it.
CarView carViewOf(const physics::VehicleState& state, const physics::DamageState& damage, const physics::CrashSettings& crash,
                  bool active);

// What a driver sees each step.
struct DriverView {
  const physics::VehicleState& self;
  const std::vector<glm::dvec2>& carPositions;  // every car's ground position (x, z), self included
  int selfIndex = 0;
  bool raceStarted = true;
  double dt = 0.0;  // s since the last call
  const physics::DamageState* damage = nullptr;  // its own car's, when the driver may know it
  std::span<const CarView> cars = {};             // every car, self included; derby only
  const physics::VehicleSettings* vehicle = nullptr;  // its own car's, with `damage`
};

// What a driver makes of its car's damage.
struct DamageSense {
  bool damaged = false;  // anything to correct for; false leaves an undamaged car's driving bit for bit
  double toe = 0.0;      // rad the car turns by itself: the front wheels' mean toe less the rear's
  double grip = 1.0;     // share of the tyre grip left (a torn-off wheel takes some)
};
DamageSense senseDamage(const physics::DamageState& damage);

// The steering input that cancels the car's own toe, for a driver that knows its damage.
double correctedSteer(double steer, const DriverView& view, const DamageSense& sense);


class Driver {
 public:
  virtual ~Driver() = default;
  virtual physics::VehicleInput drive(const DriverView& view) = 0;
  // Told about every impact on its own car.
  virtual void onImpact() {}
};

// Notices a car that wants to move but does not (against a wall, in a pile) and backs it out.
class StuckRecovery {
 public:
  // True while the car should reverse. wantsToMove: the driver is asking for throttle.
  bool update(double speed, bool wantsToMove, bool turnedAround, double dt);

 private:
  double stuckTime_ = 0.0;    // s the car has been held up
  double reverseTime_ = 0.0;  // s of reversing left
};

// Character of one AI driver; varied per driver from the race seed.
struct DriverProfile {
  double lookahead = 8.0;          // m, aim point distance at standstill
  double lookaheadPerSpeed = 0.45; // s, added aim distance per m/s
  double cornerGrip = 10.5;        // m/s^2 of lateral acceleration it dares in corners
  double braking = 11.0;           // m/s^2 it plans to brake with
  double steerGain = 2.4;          // steering input per rad of aim angle
  double lineOffset = 0.0;         // m, preferred offset from the centreline (> 0 left)
  double topSpeed = 75.0;          // m/s
};

// A profile with per-driver variation (about ±10 %) drawn deterministically from seed and index.
DriverProfile variedProfile(uint32_t seed, int driverIndex);

// Follows the racing line through look-ahead waypoints; throttle and brake from the curvature ahead;
// reverses out when stuck or turned around, then rejoins.
class AiDriver : public Driver {
 public:
  AiDriver(const Track& track, const DriverProfile& profile);
  physics::VehicleInput drive(const DriverView& view) override;

 private:
  double targetSpeed(double distance, double speed, double grip) const;

  const Track& track_;
  DriverProfile profile_;
  int sample_ = -1;
  StuckRecovery recovery_;
};

// The pull test's driver: holds the heading at the approach speed (into the post it clips, or
// alongside it); after a hit it backs off and moves over to a lane beside the post; it settles onto
// the heading at the window speed, then holds the steering centred and the speed for the window and
// measures how far the car turns by itself.
class PullAutopilot : public Driver {
 public:
  struct Timing {
    double approach = 1.5;      // s at the approach speed, the hit included
    double backOff = 1.0;       // s reversing away from the post after a hit
    double straighten = 4.0;    // s to move over and settle onto the heading
    double window = 5.0;        // s with the steering centred
    double windowSpeed = 15.0;  // m/s held from the straightening on
    double laneShift = 3.0;     // m to the right of the approach line a hit car drives on
  };
  PullAutopilot(double heading, double approachSpeed, const Timing& timing);
  physics::VehicleInput drive(const DriverView& view) override;
  void onImpact() override { hit_ = true; }
  // Degrees the heading changed over the window, + = to the left; empty until the window is over.
  std::optional<double> driftDegrees() const;

 private:
  double heading_;
  double approachSpeed_;
  Timing timing_;
  double time_ = 0.0;           // s since the start
  bool hit_ = false;
  std::optional<glm::dvec2> start_;  // ground position at the start
  double turned_ = 0.0;         // rad of heading change in the window so far
  double lastHeading_ = 0.0;    // rad, at the previous step of the window
  bool windowOver_ = false;
};

// Holds a heading and a speed until it hits something (head-on and wall scenarios); then it stops,
// backs off a couple of metres so the crumpled front can be seen, and stops again.
class CruiseAutopilot : public Driver {
 public:
  CruiseAutopilot(double heading, double speed);
  physics::VehicleInput drive(const DriverView& view) override;
  void onImpact() override { impacted_ = true; }

 private:
  double heading_;
  double speed_;
  bool impacted_ = false;
  double sinceImpact_ = 0.0;  // s
};

// Drives at the nearest other car (or the arena centre) and keeps ramming; backs out when stuck.
class RamAutopilot : public Driver {
 public:
  RamAutopilot(double speed, double aimJitter);
  physics::VehicleInput drive(const DriverView& view) override;

 private:
  double speed_;
  double aimJitter_;  // m, sideways offset of the aim point, so the cars don't all meet dead centre
  StuckRecovery recovery_;
};

// A demolition derby driver. It hunts a target (the nearest, or the weakest when it has the taste
// for it) and charges the target's nearer axle with its own front (a wheel knocked off is what
// wrecks a car; its own wheels sit at its corners, so it slows to line up rather than hit off its
// nose). It pins the target against whatever holds it (a pin that only shoves the pair along is
// broken off for another charge), turns its front towards a car about to hit its side (or outruns
// one from behind), backs out when stuck and drives into the open for a run-up. Difficulty scales
// its ramming speed (aggression) and how often it looks around (reaction).
struct DerbyProfile {
  double ramSpeed = 21.0;       // m/s it charges at
  double reaction = 0.3;        // s between looks around
  double threatHorizon = 1.4;   // s of closing time within which a charging car is a threat
  double steerGain = 2.4;       // steering input per rad of aim angle
  bool huntsWeakest = false;    // picks the weakest car within reach rather than the nearest
  glm::dvec2 arenaCentre{0.0};  // m, where the open space is
};

// Varied deterministically per seed and driver; skill (the difficulty) scales speed and reaction.
DerbyProfile derbyProfile(uint32_t seed, int driverIndex, double skill);

class DerbyDriver : public Driver {
 public:
  explicit DerbyDriver(const DerbyProfile& profile);
  physics::VehicleInput drive(const DriverView& view) override;
  int target() const { return target_; }

 private:
  void lookAround(const DriverView& view);

  DerbyProfile profile_;
  StuckRecovery recovery_;
  int target_ = -1;
  int threat_ = -1;
  double sinceLook_ = 1e9;  // s since the last look around
  double pinTime_ = 0.0;    // s the target has been shoved along on our nose
  double backOff_ = 0.0;    // s of reversing left before the next charge
  double regroup_ = 0.0;    // s left of driving into the open after backing out of a jam
};

// Brings a car to rest and holds it there. The foot brake is released near standstill, where
// holding it would select reverse; the handbrake holds the car.
physics::VehicleInput stopping(double speed);

// Splitmix64 of a key, in [0, 1): a small, well-mixed, platform-independent source of the
// per-driver and per-scenario variation drawn from the seed.
double unitRandom(uint64_t key);

// Heading (rad about +Y, 0 = +Z) of a car's forward axis.
double carHeading(const physics::VehicleState& state);

}  // namespace crumple::game
