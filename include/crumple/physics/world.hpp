#pragma once
// Crumple physics: ODE world, static track geometry, vehicles, impact events.
// Units: metres, kilograms, seconds, radians, N, N·m, N·s. World frame: +Y up.
// Car-local frame: +X left, +Y up, +Z forward (a car with heading 0 faces world +Z).
// Other modules see car indices and plain structs, never ODE handles.
#include "crumple/physics/damage.hpp"
#include "crumple/physics/parts.hpp"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace crumple::physics {

// Per-car parameters; defaults make a ~1.2 t car that is fun at 30-60 m/s.
struct VehicleSettings {
  double mass = 1200.0;                                  // kg, chassis (wheels extra)
  // m, the lower body's collision box (x lateral, y up, z forward). It is built as five blocks, a
  // crumple block at each front and rear corner and the middle section, whose outer faces move in
  // as the zones crush (CrashSettings::zoneDepth long at the front and rear).
  glm::dvec3 chassisHalfExtents{0.90, 0.40, 2.10};
  // m, the greenhouse (pillars and roof) above it: half extents and centre relative to the lower
  // box's centre. Its top moves down as the roof crushes.
  glm::dvec3 cabinHalfExtents{0.68, 0.16, 1.00};
  glm::dvec3 cabinOffset{0.0, 0.56, -0.30};
  double chassisCentreHeight = 0.75;                     // m, box centre above ground at rest
  // m, centre of mass below the box centre. 0.35 (was 0.25) puts it 0.40 m above the ground:
  // with the 0.80 m half track the car tips only beyond 2 g, safely above the tyre grip.
  double centreOfMassDrop = 0.35;
  double wheelRadius = 0.34;                             // m
  double wheelWidth = 0.24;                              // m
  double wheelMass = 20.0;                               // kg
  double wheelTrackHalf = 0.80;                          // m, lateral offset of wheel centres
  double wheelBaseFront = 1.30;                          // m, front axle ahead of chassis centre
  double wheelBaseRear = 1.25;                           // m, rear axle behind chassis centre
  double suspensionStiffness = 45000.0;                  // N/m per wheel
  double suspensionDamping = 3500.0;                     // N·s/m per wheel
  double maxSteer = 0.55;                                // rad, at standstill
  // rad, limit at highSpeed. Was 0.12: at 50 m/s that asks for ~10 g of cornering; 0.07 still
  // saturates the front tyres but no longer snaps the car into a slide it cannot recover from.
  double steerAtSpeed = 0.07;
  double highSpeed = 50.0;                               // m/s, where the steering limit reaches steerAtSpeed
  double steerRate = 3.0;                                // rad/s, how fast the wheels turn to the target
  std::vector<std::array<double, 2>> torqueCurve{{{1000, 220}, {3000, 320}, {5000, 340}, {6500, 300}, {7200, 250}}};  // rpm, N·m
  std::vector<double> gearRatios{3.2, 2.1, 1.5, 1.15, 0.92, 0.76};  // forward gears
  double reverseRatio = 3.0;
  double finalDrive = 3.7;
  double shiftUpRpm = 6600.0;
  double shiftDownRpm = 2800.0;
  double idleRpm = 900.0;
  bool allWheelDrive = false;                            // false: rear-wheel drive
  double brakeTorque = 2600.0;                           // N·m per wheel at full brake
  double handbrakeTorque = 3000.0;                       // N·m per rear wheel
  double antiRollStiffness = 18000.0;                    // N/m between wheels of one axle
  double tyreFriction = 1.6;                             // mu along the tyre heading
  double tyreLateralFriction = 1.35;                     // mu across (was 1.5: full lock at 15 m/s rolled the car)
  // Rear mu across = tyreLateralFriction × this. ODE's friction scales each axle's grip with its
  // load, so with equal tyres the car is neutral at the limit and any overshoot spins it; a grippier
  // rear lets the front go first (understeer), and the handbrake takes rear grip away to drift.
  double rearLateralFrictionScale = 1.1;
  double handbrakeLateralFrictionScale = 0.45;           // rear mu across × this while the handbrake is on
  // ODE slip2 ((m/s)/N) per m/s of wheel speed; 1/(this) is the tyre's cornering stiffness,
  // N/rad. Was 0.00012 (8 kN/rad, a third of a real tyre's): the car slid 30 degrees sideways in a
  // slalom and rolled when it gripped again. 0.00002 (50 kN/rad) tracks and still slides at the limit.
  double tyreSlipPerSpeed = 0.00002;
  double tyreLongitudinalSlipPerSpeed = 0.00001;         // ODE slip1 ((m/s)/N) per m/s of wheel speed
  double tyreStiffness = 250000.0;                       // N/m, radial tyre stiffness at the ground contact
  double tyreDamping = 5000.0;                           // N·s/m, radial tyre damping
  double rollingResistanceTorque = 12.0;                 // N·m per wheel, always opposing wheel spin
  double shiftDelay = 0.30;                              // s, minimum time between automatic shifts
  double reverseEngageSpeed = 0.5;                       // m/s, below this a held brake selects reverse
  double aeroDrag = 0.45;                                // N per (m/s)^2 (was 0.38: top speed 76 m/s, now ~72)
  CrashSettings crash;                                   // how the body crushes in impacts
  // Body parts that tear off at their own crush, each a kind at most once; empty: the car loses
  // none (its model names no such parts). defaultParts makes them for this body.
  std::vector<PartSettings> parts;
};

// rad, the front wheels' steering angle at full lock at this speed (m/s): it shrinks with speed.
double steerLimit(const VehicleSettings& s, double speed);

// Parts of the given kinds for a car of these settings, sized from its lower box and cabin (so they
// scale with the car) and torn off by crush in proportion to their zone's depth: bumpers at 0.35 of
// the front or rear zone (0.35 m on the default 1 m), bonnet and boot lid at 0.6, doors at 0.83 of
// the side zone (0.25 m of 0.3), mirrors at 1/6 (5 cm). Masses for a 1200 kg car, scaled with
// the mass: bumper 8 kg, bonnet 15, boot lid 12, door 22, mirror 1.5.
std::vector<PartSettings> defaultParts(const VehicleSettings& s, std::span<const PartKind> kinds);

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
  std::array<Pose, 4> wheels;   // front-left, front-right, rear-left, rear-right
  glm::dvec3 velocity{0.0};     // m/s, world
  double speed = 0.0;           // m/s, signed along the car's forward axis
  int gear = 1;                 // 1.. forward, -1 reverse
  double rpm = 0.0;
  double steerAngle = 0.0;      // rad, front wheels
  // m/s, how fast each tyre's contact patch slides over the ground (0 when rolling true or in the
  // air): for tyre smoke, skid marks and squeal.
  std::array<double, 4> wheelSlip{};
  std::array<bool, 4> wheelOnGround{};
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
  // and detached-part mask and (once it has any) scraped area, then every part debris body (hanging or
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
