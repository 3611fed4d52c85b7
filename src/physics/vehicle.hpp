#pragma once
// One car in the ODE world: chassis blocks + four sphere wheels on hinge2 joints, its crush, and the
// controls (steering, engine and gearbox, brakes, anti-roll, aero drag) that turn a
// VehicleInput into forces each step. Internal to the physics module.
#include "crumple/physics/world.hpp"
#include "ode_handles.hpp"

#include <array>
#include <cstdint>

namespace crumple::physics {

// Geom category bits. They keep static geometry from being tested against itself and the ground;
// a car's own chassis and wheels carry the same bits as other cars' and are told apart by the car
// index stored in the geom's data.
namespace category {
inline constexpr unsigned long chassis = 1u << 0;
inline constexpr unsigned long wheel = 1u << 1;
inline constexpr unsigned long wall = 1u << 2;
inline constexpr unsigned long ground = 1u << 3;
inline constexpr unsigned long debris = 1u << 4;  // torn-off pieces: collide with everything, report nothing
// A part just torn off, flung clear of the wreck it would otherwise stay wedged in: it meets only the
// ground, walls and other debris until it has flown CrashSettings::partClearTime, then it is debris.
inline constexpr unsigned long flung = 1u << 5;
inline constexpr unsigned long all = chassis | wheel | wall | ground | debris | flung;
}  // namespace category

// A geom's data is the index of the car it belongs to plus one (0: static geometry), never an
// address, so nothing depends on where things were allocated.
inline void* geomTag(int carIndex) { return reinterpret_cast<void*>(static_cast<uintptr_t>(carIndex + 1)); }
inline int carOfGeom(dGeomID g) { return static_cast<int>(reinterpret_cast<uintptr_t>(dGeomGetData(g))) - 1; }

// Angular speed cap of a chassis or a loose part (ODE clamps during integration): faster is a
// solver artefact, never driving or tumbling.
inline constexpr double kMaxBodySpin = 40.0;  // rad/s

inline constexpr int kWheels = vocab::kWheels;  // in vocab::Wheel order: front-left, front-right, rear-left, rear-right
inline constexpr int kBodies = 1 + kWheels;     // chassis first, then the wheels: hash and snapshot order

inline bool isRearWheel(int wheel) { return wheel >= 2; }

// The chassis body's box geoms: crumple blocks at the four corners of the lower body, its middle
// section, and the greenhouse on top.
enum class Block { FrontLeft, FrontRight, Middle, RearLeft, RearRight, Cabin };
inline constexpr int kBlocks = 6;

// A block as an axis-aligned box in the car-local frame (origin at the lower box's centre).
struct BlockBox {
  glm::dvec3 low{0.0};
  glm::dvec3 high{0.0};
};

struct BodyPose {
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{1.0, 0.0, 0.0, 0.0};  // ODE order: w, x, y, z
};

// The controls' runtime state, beside their settings in VehicleSettings.
struct SteeringState {
  double angle = 0.0;  // rad, current front wheel angle (+ = left)
};
struct EngineState {
  double rpm = 0.0;  // follows the driven wheels' spin (no clutch slip), never below idle
};
struct GearboxState {
  int gear = 1;             // 1.. forward, -1 reverse
  double shiftTimer = 0.0;  // s until the gearbox may shift again
};

struct Vehicle {
  VehicleSettings settings;
  double totalMass = 0.0;                        // kg, chassis + wheels: the car's mass in impacts
  double spawnLift = 0.0;                        // m, box centre above ground when placed (rest height + sag)
  std::array<glm::dvec3, kWheels> wheelOffsets;  // car-local wheel centres from the box centre, as built

  ode::Body chassis;
  std::array<ode::Body, kWheels> wheels;
  std::array<ode::Geom, kBlocks> blockGeoms;
  std::array<ode::Geom, kWheels> wheelGeoms;
  std::array<ode::Joint, kWheels> suspension;    // hinge2: axis 1 steering + suspension, axis 2 spin

  VehicleInput input;
  SteeringState steering;
  EngineState engine;
  GearboxState gearbox;
  std::array<BodyPose, kBodies> lastSanePose;    // where the car goes back to after a blow-up
  DamageState damage;                            // crush per zone since the last repair
  uint32_t shapedRevision = 0;                   // damage.revision the geoms and joints were last fitted to
  std::array<double, kWheels> debrisAge{};       // s each torn-off wheel has lain loose
  double stepSeconds = 0.0;                      // s, the world's step (the suspension's spring constants)

  dBodyID body(int i) const { return i == 0 ? chassis.get() : wheels[static_cast<size_t>(i - 1)].get(); }
};

// Builds the bodies, geoms (in `space`, tagged with `carIndex`) and joints; the car is not yet
// placed anywhere useful: call placeVehicle.
Vehicle makeVehicle(dWorldID world, dSpaceID space, const VehicleSettings& settings, int carIndex,
                    double gravity, double stepSeconds);

// Chassis box centre at `box`, wheels at their rest places, all at rest, controls reset.
void placeVehicle(Vehicle& v, const Pose& box);

// The blocks of an undamaged car, and of one crushed as `damage` says: every outer face moves in by
// the mean crush of its zone over the face, a block never gets thinner than a few centimetres, and a
// front or rear crush deeper than its crumple block pushes the middle section's end in too.
std::array<BlockBox, kBlocks> blockBoxes(const VehicleSettings& s, const DamageState& damage);

// Fresh damage state whose zone spans are the car's lower body (roof: the cabin's length).
DamageState undamaged(const VehicleSettings& s);

// The wheels' bend, toe, camber and setback and the engine's loss that the crush in `damage`
// implies; a wheel already off stays off.
void deriveRunningGearDamage(const VehicleSettings& s, DamageState& damage);

// Parts that changed in one fit to the damage: bits per PartKind.
struct PartChanges {
  uint32_t torn = 0;   // came off now
  uint32_t loose = 0;  // came loose now and hang on their hinge
};

// Marks the parts whose crush has torn them off (a part once off stays off; a hanging one is off
// its hinge then) or loosened them in the damage state; returns those that changed now.
PartChanges detachParts(const VehicleSettings& s, DamageState& damage);

// Fits the car to its current damage (a no-op when it has not changed since): resizes the block
// geoms, moves bent wheels' mountings, tears off wheels whose mounting gave way and marks parts
// torn off or loose. Returns the parts that changed now, for the world to hang or throw as debris.
PartChanges followDamage(Vehicle& v);

// Puts every wheel back on its mounting (after a repair cleared the damage).
void reattachWheels(Vehicle& v);

// Ages torn-off wheels and clears (disables) those that have lain longer than debrisLifetime.
void ageDebris(Vehicle& v, double stepSeconds);

// False once the wheel has been torn off (until repair).
bool wheelAttached(const Vehicle& v, int wheel);

// Car-local centre of wheel i as mounted now (its setback included).
glm::dvec3 wheelOffset(const Vehicle& v, int wheel);

// Turns the current input into joint settings, forces and torques for the coming step: steering,
// engine and gearbox, brakes, anti-roll bars and aero drag, in that order.
void driveVehicle(Vehicle& v, double stepSeconds);

// Steering centred, first gear, engine at idle.
void resetControls(Vehicle& v);

// Every body moves along the car's forward axis at `forwardSpeed`, wheels spinning to match.
void setVehicleSpeed(Vehicle& v, double forwardSpeed);

// Contact surface of wheel `wheel` of `v` touching the ground or static geometry.
void setTyreSurface(const Vehicle& v, int wheel, double stepSeconds, dContact& contact);

VehicleState vehicleState(const Vehicle& v);

// Car-local frame: origin at the chassis box centre, axes of the chassis body.
glm::dvec3 boxCentre(const Vehicle& v);
glm::dvec3 worldToLocalPoint(const Vehicle& v, const glm::dvec3& p);
glm::dvec3 worldToLocalVector(const Vehicle& v, const glm::dvec3& d);

// False if the body (any of the car's bodies) has a non-finite or absurd value (a solver blow-up).
bool isSane(dBodyID body);
bool isSane(const Vehicle& v);
void rememberSanePose(Vehicle& v);
// Back to the last sane pose, at rest.
void restoreSanePose(Vehicle& v);

}  // namespace crumple::physics
