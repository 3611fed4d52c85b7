#pragma once
// Crumple physics: ODE world, static track geometry, vehicles, impact events.
// Units: metres, kilograms, seconds, radians, N, N·m, N·s. World frame: +Y up.
// Car-local frame: +X left, +Y up, +Z forward (a car with heading 0 faces world +Z).
// Other modules see car indices and plain structs, never ODE handles.
#include "crumple/physics/damage.hpp"
#include "crumple/physics/parts.hpp"
#include "crumple/physics/vehicle_settings.hpp"
#include "crumple/vocab.hpp"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace crumple::physics {

struct VehicleInput {
  double throttle = 0.0;   // 0..1
  double brake = 0.0;      // 0..1; at standstill a held brake selects reverse
  double steer = 0.0;      // -1 (right) .. +1 (left)
  bool handbrake = false;
};

struct Pose {
  glm::dvec3 position{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
};

struct VehicleState {
  Pose chassis;                 // world pose of the chassis box centre
  std::array<Pose, vocab::kWheels> wheels;  // in vocab::Wheel order: front-left, front-right, rear-left, rear-right
  glm::dvec3 velocity{0.0};     // m/s, world
  double speed = 0.0;           // m/s, signed along the car's forward axis
  int gear = 1;                 // 1.. forward, -1 reverse
  double rpm = 0.0;
  double steerAngle = 0.0;      // rad, front wheels
  // m/s, how fast each tyre's contact patch slides over the ground (0 when rolling true or in the
  // air): for tyre smoke, skid marks and squeal.
  std::array<double, vocab::kWheels> wheelSlip{};
  std::array<bool, vocab::kWheels> wheelOnGround{};
};

// One contact point of an impact, for one car. A car-car contact yields one event per car.
struct ImpactEvent {
  int car = -1;                 // the car whose body is hit
  int other = -1;               // the other car, or -1 for a wall / static geometry
  glm::dvec3 worldPoint{0.0};   // m
  glm::dvec3 worldNormal{0.0};  // unit, the direction this car's surface is pushed (into the body)
  glm::dvec3 localPoint{0.0};   // m, the same point in the car-local frame at contact time
  glm::dvec3 localNormal{0.0};  // unit, car-local
  // Impulse estimate, known before the solver runs: closing speed along the normal at this point
  // times the pair's reduced mass (a wall counts as infinite mass, so the car's mass), shared by the
  // points this pair reported in the step in proportion to their closing speeds (the fastest point's
  // speed sets the pair's total). It needs no dJointFeedback kept alive
  // across the step and depends only on the pre-step state, so it is deterministic.
  double impulse = 0.0;         // N·s at this point
  double relativeSpeed = 0.0;   // m/s, closing speed along the normal
  uint64_t step = 0;            // stepCount() right after the step in which the contact was found
};

// A torn-off part lying loose. Its body started at `localOffset` in its car's frame, turned as the
// car was: a drawing of the part in car-local coordinates, moved by -localOffset and then by `pose`,
// follows the piece.
struct PartDebris {
  int car = -1;
  PartKind kind = PartKind::FrontBumper;
  Pose pose;                     // world pose of the debris box's centre
  glm::dvec3 localOffset{0.0};   // m, car-local centre of the box when it came off
};

struct WorldSettings {
  double stepHz = 120.0;          // fixed step rate; every step is 1/stepHz s
  double gravity = 9.81;          // m/s^2
  int solverIterations = 30;      // QuickStep iterations
  double minEventImpulse = 150.0; // N·s; weaker contacts are not reported as impacts
  double pairCooldown = 0.10;     // s; after a reported impact, the same pair reports again only after this
  int maxDebris = 24;             // torn-off parts lying about, all cars together; more clear the oldest
};

// Axis-aligned in the box's own frame, rotated about +Y by heading (rad).
struct StaticBox {
  glm::dvec3 centre{0.0};
  glm::dvec3 halfExtents{0.5};
  double heading = 0.0;
};

// The ODE world. Known limits: no Ackermann geometry (both front wheels steer by the same
// angle); wheels are spheres, so a car on its side rolls on them; the tyre model is ODE's
// friction pyramid with force-dependent slip, not a slip-curve model. ODE's collision and
// QuickStep use process-global state (its random seed is saved and restored per World), so
// Worlds must not be stepped from several threads at once.
class World {
 public:
  explicit World(const WorldSettings& settings = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Track geometry (ground is the plane y = 0, always present).
  void addWall(const StaticBox& box);

  // Adds a car standing on its wheels at ground position (x, z), facing heading (rad about +Y,
  // 0 = world +Z). Returns its index (0, 1, ...).
  int addCar(const VehicleSettings& settings, glm::dvec3 groundPosition, double heading);
  int carCount() const;

  void setInput(int car, const VehicleInput& input);
  // Puts a car back upright at rest at a ground position and heading.
  void resetCar(int car, glm::dvec3 groundPosition, double heading);
  // Puts a car's chassis box centre at any pose (e.g. upside down, in the air), wheels at their
  // rest places below it, everything at rest, steering centred, first gear.
  void setCarPose(int car, const Pose& chassis);
  // Sets a car's forward speed (m/s) without other change: scripted scenarios start moving.
  void setCarSpeed(int car, double forwardSpeed);

  // One fixed step of 1/stepHz s.
  void step();
  double stepSeconds() const;
  uint64_t stepCount() const;

  // Impacts found since the last call, in the order they were found.
  std::vector<ImpactEvent> takeImpacts();

  VehicleState car(int index) const;
  const VehicleSettings& carSettings(int index) const;

  // Cars whose state became non-finite and were put back where they last were finite.
  int nanResets() const;

  // The car's crush per zone, grown by every impact since the last repair.
  const DamageState& damage(int car) const;
  // J of crush this car's contacts have put into other cars' bodies since it was added (its share of
  // every car-car crash's energy that the other car absorbed; walls count for nobody). Repairs keep it.
  double crushEnergyCaused(int car) const;
  // Puts the car in this damage state (crush, wheels, engine, parts), as if its crashes had happened:
  // the body's blocks, wheel mountings and torn-off wheels follow. For tests and tools that need a
  // known damage without staging the crash.
  void setDamage(int car, const DamageState& damage);
  // Torn-off parts still lying about, oldest first.
  std::vector<PartDebris> debris() const;
  // Undoes all crush: the body's blocks return to their undamaged size, wheels and parts go back on
  // (their debris is cleared).
  void repairCar(int car);

  // FNV-1a over position, rotation, linear and angular velocity of every body, every car's crush
  // and detached-part mask and (once it has any) scraped area and scrape strokes, then every part debris body (hanging or
  // loose), as hex.
  std::string stateHash() const;

  // Test hook only: writes NaN into the car's chassis velocity, as a solver blow-up would,
  // so tests can check that the next step() puts the car back and counts it in nanResets().
  void debugCorruptCar(int car);
  // Test hook only: adds to the car's scraped area as a slide would, moving nothing, so tests can
  // check that the hash sees paint damage alone.
  void debugScrape(int car, double area);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crumple::physics
