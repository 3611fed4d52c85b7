#pragma once
// What a car is made of: its body and wheels, and the engine, gearbox, brakes, tyres, suspension
// and steering that turn a VehicleInput into forces. Plain settings with their units and defaults;
// World::addCar validates them once (each validate throws std::invalid_argument naming the first
// field that makes no sense). The defaults make a ~1.2 t rear-wheel-drive car that is fun at
// 30-60 m/s.
// Units: metres, kilograms, seconds, radians, N, N·m, N·s, rpm. Car-local frame: +X left, +Y up,
// +Z forward.
#include "crumple/physics/damage.hpp"
#include "crumple/physics/parts.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <span>
#include <vector>

namespace crumple::physics {

// Full-throttle torque as a curve over engine speed, and the speed it idles at.
struct EngineSettings {
  // (rpm, N·m) points with rising rpm: flat below the first point, zero above the last (the rev
  // limiter), linear between.
  std::vector<std::array<double, 2>> torqueCurve{{{1000, 220}, {3000, 320}, {5000, 340}, {6500, 300}, {7200, 250}}};
  double idleRpm = 900.0;  // rpm, the engine never turns slower (no clutch: it stands in for one)
};
void validate(const EngineSettings& engine);

// An automatic gearbox with a reverse gear, and which wheels it drives.
struct GearboxSettings {
  std::vector<double> ratios{3.2, 2.1, 1.5, 1.15, 0.92, 0.76};  // forward gears, first to top
  double reverseRatio = 3.0;
  double finalDrive = 3.7;           // times every gear's ratio
  double shiftUpRpm = 6600.0;        // rpm, shifts up above this
  double shiftDownRpm = 2800.0;      // rpm, shifts down below this
  double shiftDelay = 0.30;          // s, minimum time between automatic shifts
  double reverseEngageSpeed = 0.5;   // m/s, below this a held brake selects reverse
  bool allWheelDrive = false;        // false: the rear wheels only
};
void validate(const GearboxSettings& gearbox);

struct BrakeSettings {
  double torque = 2600.0;           // N·m per wheel at full brake
  double handbrakeTorque = 3000.0;  // N·m per rear wheel
};
void validate(const BrakeSettings& brakes);

// The tyre at its ground contact: ODE's friction pyramid with force-dependent slip, and a soft
// radial spring.
struct TyreSettings {
  double friction = 1.6;  // mu along the tyre heading
  // mu across, lower than along: more grip across lets full lock at 15 m/s roll the car (1.5 does).
  double lateralFriction = 1.35;
  // Rear mu across = lateralFriction × this. ODE's friction scales each axle's grip with its load,
  // so with equal tyres the car is neutral at the limit and any overshoot spins it; a grippier rear
  // lets the front go first (understeer), and the handbrake takes rear grip away to drift.
  double rearLateralFrictionScale = 1.1;
  double handbrakeLateralFrictionScale = 0.45;  // rear mu across × this while the handbrake is on
  // ODE slip2 ((m/s)/N) per m/s of wheel speed; 1/(this) is the tyre's cornering stiffness, N/rad.
  // 0.00002 is 50 kN/rad, about a real tyre's: the car tracks through a slalom and still slides at
  // the limit. A third of that (8 kN/rad) lets it slide 30 degrees sideways in a slalom and roll
  // when it grips again.
  double slipPerSpeed = 0.00002;
  double longitudinalSlipPerSpeed = 0.00001;  // ODE slip1 ((m/s)/N) per m/s of wheel speed
  double stiffness = 250000.0;                // N/m, radial, at the ground contact
  double damping = 5000.0;                    // N·s/m, radial
  double rollingResistanceTorque = 12.0;      // N·m per wheel, always opposing wheel spin
};
void validate(const TyreSettings& tyres);

struct SuspensionSettings {
  double stiffness = 45000.0;          // N/m per wheel
  double damping = 3500.0;             // N·s/m per wheel
  double antiRollStiffness = 18000.0;  // N/m between the wheels of one axle
};
void validate(const SuspensionSettings& suspension);

// The front wheels' reachable angle shrinks with speed (a full lock at 50 m/s would spin the car),
// and they turn towards the target at a limited rate (keyboard input is all-or-nothing).
struct SteeringSettings {
  double maxAngle = 0.55;  // rad, full lock at standstill
  // rad, full lock at highSpeed and above. At 50 m/s this still asks more of the front tyres than
  // they grip (the car understeers); a larger lock snaps it into a slide it cannot recover from.
  double angleAtSpeed = 0.07;
  double highSpeed = 50.0;  // m/s, where the limit reaches angleAtSpeed (linear from standstill)
  double rate = 3.0;        // rad/s, how fast the wheels turn to the target
};
void validate(const SteeringSettings& steering);

struct VehicleSettings {
  double mass = 1200.0;  // kg, chassis (wheels extra)
  // m, the lower body's collision box (x lateral, y up, z forward). It is built as five blocks, a
  // crumple block at each front and rear corner and the middle section, whose outer faces move in
  // as the zones crush (CrashSettings::zoneDepth long at the front and rear).
  glm::dvec3 chassisHalfExtents{0.90, 0.40, 2.10};
  // m, the greenhouse (pillars and roof) above it: half extents and centre relative to the lower
  // box's centre. Its top moves down as the roof crushes.
  glm::dvec3 cabinHalfExtents{0.68, 0.16, 1.00};
  glm::dvec3 cabinOffset{0.0, 0.56, -0.30};
  double chassisCentreHeight = 0.75;  // m, box centre above ground at rest
  // m, centre of mass below the box centre. 0.35 puts it 0.40 m above the ground: with the 0.80 m
  // half track the car tips only beyond 2 g, safely above what the tyres grip, so a car at the limit
  // slides instead of rolling.
  double centreOfMassDrop = 0.35;
  double wheelRadius = 0.34;     // m
  double wheelWidth = 0.24;      // m
  double wheelMass = 20.0;       // kg
  double wheelTrackHalf = 0.80;  // m, lateral offset of wheel centres
  double wheelBaseFront = 1.30;  // m, front axle ahead of chassis centre
  double wheelBaseRear = 1.25;   // m, rear axle behind chassis centre
  // N per (m/s)^2. With the default engine and gearbox it holds the top speed to about 72 m/s.
  double aeroDrag = 0.45;
  EngineSettings engine;
  GearboxSettings gearbox;
  BrakeSettings brakes;
  TyreSettings tyres;
  SuspensionSettings suspension;
  SteeringSettings steering;
  CrashSettings crash;  // how the body crushes in impacts
  // Body parts that tear off at their own crush, each a kind at most once; empty: the car loses
  // none (its model names no such parts). defaultParts makes them for this body.
  std::vector<PartSettings> parts;
};
// Also validates every part of it.
void validate(const VehicleSettings& vehicle);

// rad, the front wheels' steering angle at full lock at this speed (m/s): it shrinks with speed.
double steerLimit(const VehicleSettings& s, double speed);

// Parts of the given kinds for a car of these settings, sized from its lower box and cabin (so they
// scale with the car) and torn off by crush in proportion to their zone's depth: bumpers at 0.35 of
// the front or rear zone (0.35 m on the default 1 m), bonnet and boot lid at 0.6, doors at 0.83 of
// the side zone (0.25 m of 0.3), mirrors at 1/6 (5 cm). Masses for a 1200 kg car, scaled with
// the mass: bumper 8 kg, bonnet 15, boot lid 12, door 22, mirror 1.5.
std::vector<PartSettings> defaultParts(const VehicleSettings& s, std::span<const PartKind> kinds);

}  // namespace crumple::physics
