// The controls of a car: steering, engine and gearbox, brakes, anti-roll bars, aero drag and the
// tyres' contact surface, each reading its own settings and state.
#include "ode_math.hpp"
#include "vehicle.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace crumple::physics {
namespace {

constexpr double kPedalOn = 0.1;  // pedal travel that counts as pressed for gear selection

// ODE ignores a low stop above the high stop (some versions) so the stop on the side the angle
// moves towards is set first; lo == hi pins the steering angle exactly.
void setSteerStops(dJointID j, double angle) {
  if (angle > dJointGetHinge2Param(j, dParamHiStop)) {
    dJointSetHinge2Param(j, dParamHiStop, angle);
    dJointSetHinge2Param(j, dParamLoStop, angle);
  } else {
    dJointSetHinge2Param(j, dParamLoStop, angle);
    dJointSetHinge2Param(j, dParamHiStop, angle);
  }
}

// N·m at full throttle; flat below the first point, zero above the last (rev limiter).
double engineTorque(const EngineSettings& e, double rpm) {
  const auto& c = e.torqueCurve;
  if (rpm <= c.front()[0]) return c.front()[1];
  if (rpm > c.back()[0]) return 0.0;
  const auto hi = std::find_if(c.begin(), c.end(), [rpm](const auto& p) { return p[0] >= rpm; });
  const auto lo = hi - 1;
  const double t = (rpm - (*lo)[0]) / ((*hi)[0] - (*lo)[0]);
  return (*lo)[1] + t * ((*hi)[1] - (*lo)[1]);
}

double overallRatio(const GearboxSettings& g, int gear) {
  return (gear > 0 ? g.ratios[static_cast<size_t>(gear - 1)] : g.reverseRatio) * g.finalDrive;
}

double rpmFromSpin(double wheelSpin, double ratio) { return std::abs(wheelSpin) * ratio * 60.0 / (2.0 * std::numbers::pi); }

// The lowest forward gear that is not past the up-shift point at this speed (most torque).
int gearForSpeed(const GearboxSettings& g, double wheelRadius, double speed) {
  const int top = static_cast<int>(g.ratios.size());
  for (int gear = 1; gear < top; ++gear)
    if (rpmFromSpin(speed / wheelRadius, overallRatio(g, gear)) < g.shiftUpRpm) return gear;
  return top;
}

// The engine speed the driven wheels' mean spin (rad/s) makes in this gear (no clutch slip).
double engineRpm(const VehicleSettings& s, int gear, double meanSpin) {
  return std::max(s.engine.idleRpm, rpmFromSpin(meanSpin, overallRatio(s.gearbox, gear)));
}

// The chassis' motion at the start of the step, which the controls read.
struct ChassisMotion {
  glm::dvec3 forward{0.0};   // unit, world
  glm::dvec3 up{0.0};        // unit, world
  glm::dvec3 velocity{0.0};  // m/s
  glm::dvec3 spin{0.0};      // rad/s
  double speed = 0.0;        // m/s along forward
};

ChassisMotion chassisMotion(dBodyID chassis) {
  ChassisMotion m;
  m.forward = bodyAxis(chassis, 0, 0, 1);
  m.up = bodyAxis(chassis, 0, 1, 0);
  m.velocity = toGlm(dBodyGetLinearVel(chassis));
  m.spin = toGlm(dBodyGetAngularVel(chassis));
  m.speed = glm::dot(m.velocity, m.forward);
  return m;
}

// The wheels turn towards the target (the input times the limit at this speed) at a limited rate.
void steer(Vehicle& v, double speed, double h) {
  const SteeringSettings& s = v.settings.steering;
  const double target = v.input.steer * steerLimit(v.settings, speed);
  v.steering.angle += std::clamp(target - v.steering.angle, -s.rate * h, s.rate * h);
  // ODE measures hinge2 angle 1 as the chassis turning relative to the wheel, so a wheel turned
  // left (positive about the car's +Y) is a negative joint angle.
  // A bent wheel keeps its toe on top of the steering (the rear ones only that).
  for (int i = 0; i < kWheels; ++i) {
    if (!wheelAttached(v, i)) continue;
    const double steered = isRearWheel(i) ? 0.0 : v.steering.angle;
    setSteerStops(v.suspension[size_t(i)].get(), -(steered + v.damage.wheels[size_t(i)].toe));
  }
}

// A brake held at (near) standstill selects reverse, so a stuck car can back out; throttle near
// standstill goes back to first gear.
void selectDirection(GearboxState& box, const GearboxSettings& g, const VehicleInput& in, double speed) {
  if (box.gear > 0 && in.brake > kPedalOn && in.throttle < kPedalOn && speed < g.reverseEngageSpeed) {
    box.gear = -1;
  } else if (box.gear < 0 && in.throttle > kPedalOn && speed > -g.reverseEngageSpeed) {
    box.gear = 1;
  }
}

// 0..1 each; in reverse the pedals swap roles.
struct Pedals {
  double drive = 0.0;
  double brake = 0.0;
};

Pedals pedals(const VehicleInput& in, int gear) { return {gear > 0 ? in.throttle : in.brake, gear > 0 ? in.brake : in.throttle}; }

// Each wheel's axle (world, unit; zero for a torn-off wheel) and its spin about it relative to the
// chassis, rad/s.
struct WheelSpins {
  std::array<glm::dvec3, kWheels> axles;
  std::array<double, kWheels> spins;
};

WheelSpins wheelSpins(const Vehicle& v, const glm::dvec3& chassisSpin) {
  WheelSpins w;
  for (int i = 0; i < kWheels; ++i) {
    w.axles[static_cast<size_t>(i)] = wheelAttached(v, i) ? hingeAxle(v.suspension[static_cast<size_t>(i)].get()) : glm::dvec3(0.0);
    w.spins[static_cast<size_t>(i)] =
        glm::dot(toGlm(dBodyGetAngularVel(v.wheels[static_cast<size_t>(i)].get())) - chassisSpin, w.axles[static_cast<size_t>(i)]);
  }
  return w;
}

// The driven wheels still on: wheels first..3, how many of them and their mean spin (rad/s).
struct DrivenWheels {
  int first = 0;
  int count = 0;
  double meanSpin = 0.0;
};

DrivenWheels drivenWheels(const Vehicle& v, const WheelSpins& w) {
  DrivenWheels driven;
  driven.first = v.settings.gearbox.allWheelDrive ? 0 : 2;
  double spinSum = 0.0;
  for (int i = driven.first; i < kWheels; ++i) {
    if (!wheelAttached(v, i)) continue;
    ++driven.count;
    spinSum += w.spins[static_cast<size_t>(i)];
  }
  driven.meanSpin = driven.count > 0 ? spinSum / driven.count : 0.0;
  return driven;
}

// Engine speed follows the driven wheels; a forward gear shifts past the shift points, at most once
// per shiftDelay.
void runGearbox(Vehicle& v, double meanSpin, double h) {
  const VehicleSettings& s = v.settings;
  GearboxState& box = v.gearbox;
  v.engine.rpm = engineRpm(s, box.gear, meanSpin);
  box.shiftTimer = std::max(0.0, box.shiftTimer - h);
  if (!(box.gear > 0 && box.shiftTimer == 0.0)) return;
  const double rpm = v.engine.rpm;
  const int top = static_cast<int>(s.gearbox.ratios.size());
  const int shifted = rpm > s.gearbox.shiftUpRpm && box.gear < top ? box.gear + 1 : rpm < s.gearbox.shiftDownRpm && box.gear > 1 ? box.gear - 1 : box.gear;
  if (shifted == box.gear) return;
  box.gear = shifted;
  box.shiftTimer = s.gearbox.shiftDelay;
  v.engine.rpm = engineRpm(s, box.gear, meanSpin);
}

// N·m on each driven wheel: the engine's torque through the gears, shared by the driven wheels still
// on. A crushed front costs power (radiator, mounts, the engine itself).
double driveTorque(const Vehicle& v, double drivePedal, int drivenCount) {
  const VehicleSettings& s = v.settings;
  const int gear = v.gearbox.gear;
  return drivenCount == 0 ? 0.0
                          : engineTorque(s.engine, v.engine.rpm) * (1.0 - v.damage.engineLoss) * drivePedal *
                                overallRatio(s.gearbox, gear) * (gear > 0 ? 1.0 : -1.0) / drivenCount;
}

// Positive spin about the axle (car-local +X) rolls the wheel forward; the chassis takes the
// reaction torque, as a car body does through its engine mounts.
void applyDriveTorque(Vehicle& v, const WheelSpins& w, const DrivenWheels& driven, double wheelTorque) {
  for (int i = driven.first; i < kWheels; ++i) {
    if (!wheelAttached(v, i)) continue;
    const glm::dvec3 torque = wheelTorque * w.axles[static_cast<size_t>(i)];
    dBodyAddTorque(v.wheels[static_cast<size_t>(i)].get(), torque.x, torque.y, torque.z);
    dBodyAddTorque(v.chassis.get(), -torque.x, -torque.y, -torque.z);
  }
}

// Brakes are the axis-2 motor driven to zero relative spin with a torque limit: a friction brake
// that holds a stopped wheel without the overshoot an opposing torque would have. Rolling
// resistance is the same motor's least torque.
void applyBrakes(Vehicle& v, double brakePedal) {
  const VehicleSettings& s = v.settings;
  for (int i = 0; i < kWheels; ++i) {
    if (!wheelAttached(v, i)) continue;
    const double brake = s.tyres.rollingResistanceTorque + brakePedal * s.brakes.torque +
                         (isRearWheel(i) && v.input.handbrake ? s.brakes.handbrakeTorque : 0.0);
    dJointSetHinge2Param(v.suspension[static_cast<size_t>(i)].get(), dParamFMax2, brake);
  }
}

// The wheels' finite rotation (see makeVehicle) turns each about its axle as it lies this step.
void alignFiniteRotation(Vehicle& v, const WheelSpins& w) {
  for (int i = 0; i < kWheels; ++i) {
    if (!wheelAttached(v, i)) continue;
    const glm::dvec3 axle = w.axles[static_cast<size_t>(i)];
    dBodySetFiniteRotationAxis(v.wheels[static_cast<size_t>(i)].get(), axle.x, axle.y, axle.z);
  }
}

// Anti-roll bar: a force pair between the wheels of an axle proportional to the difference in
// suspension compression, pushing the more compressed corner's chassis up and its wheel down.
void applyAntiRoll(Vehicle& v, const glm::dvec3& up) {
  dBodyID chassis = v.chassis.get();
  for (int left = 0; left < kWheels; left += 2) {
    if (!wheelAttached(v, left) || !wheelAttached(v, left + 1)) continue;  // no bar to a missing wheel
    std::array<glm::dvec3, 2> chassisPoint;
    std::array<double, 2> compression;
    for (int side = 0; side < 2; ++side) {
      dVector3 onChassis, onWheel;
      dJointGetHinge2Anchor(v.suspension[static_cast<size_t>(left + side)].get(), onChassis);
      dJointGetHinge2Anchor2(v.suspension[static_cast<size_t>(left + side)].get(), onWheel);
      chassisPoint[static_cast<size_t>(side)] = toGlm(onChassis);
      compression[static_cast<size_t>(side)] = glm::dot(toGlm(onWheel) - toGlm(onChassis), up);
    }
    const glm::dvec3 force = v.settings.suspension.antiRollStiffness * (compression[0] - compression[1]) * up;
    for (int side = 0; side < 2; ++side) {
      const glm::dvec3 f = side == 0 ? force : -force;
      const glm::dvec3& p = chassisPoint[static_cast<size_t>(side)];
      dBodyAddForceAtPos(chassis, f.x, f.y, f.z, p.x, p.y, p.z);
      dBodyAddForce(v.wheels[static_cast<size_t>(left + side)].get(), -f.x, -f.y, -f.z);
    }
  }
}

void applyAeroDrag(Vehicle& v, const glm::dvec3& velocity) {
  const glm::dvec3 drag = -v.settings.aeroDrag * glm::length(velocity) * velocity;
  dBodyAddForce(v.chassis.get(), drag.x, drag.y, drag.z);
}

}  // namespace

void resetControls(Vehicle& v) {
  v.steering = {};
  v.gearbox = {};
  v.engine.rpm = v.settings.engine.idleRpm;
  for (const auto& j : v.suspension)
    if (j) setSteerStops(j.get(), 0.0);
}

void driveVehicle(Vehicle& v, double h) {
  const ChassisMotion chassis = chassisMotion(v.chassis.get());
  steer(v, chassis.speed, h);
  selectDirection(v.gearbox, v.settings.gearbox, v.input, chassis.speed);
  const Pedals pedal = pedals(v.input, v.gearbox.gear);
  const WheelSpins wheels = wheelSpins(v, chassis.spin);
  const DrivenWheels driven = drivenWheels(v, wheels);
  runGearbox(v, driven.meanSpin, h);
  applyDriveTorque(v, wheels, driven, driveTorque(v, pedal.drive, driven.count));
  applyBrakes(v, pedal.brake);
  alignFiniteRotation(v, wheels);
  applyAntiRoll(v, chassis.up);
  applyAeroDrag(v, chassis.velocity);
}

void setVehicleSpeed(Vehicle& v, double forwardSpeed) {
  const glm::dvec3 velocity = forwardSpeed * bodyAxis(v.chassis.get(), 0, 0, 1);
  dBodySetLinearVel(v.chassis.get(), velocity.x, velocity.y, velocity.z);
  dBodySetAngularVel(v.chassis.get(), 0, 0, 0);
  for (int i = 0; i < kWheels; ++i) {
    if (!wheelAttached(v, i)) continue;
    dBodyID wheel = v.wheels[static_cast<size_t>(i)].get();
    const glm::dvec3 spin = (forwardSpeed / v.settings.wheelRadius) * hingeAxle(v.suspension[static_cast<size_t>(i)].get());
    dBodySetLinearVel(wheel, velocity.x, velocity.y, velocity.z);
    dBodySetAngularVel(wheel, spin.x, spin.y, spin.z);
  }
  v.gearbox.gear = forwardSpeed < 0.0 ? -1 : gearForSpeed(v.settings.gearbox, v.settings.wheelRadius, forwardSpeed);
  v.gearbox.shiftTimer = 0.0;
}

void setTyreSurface(const Vehicle& v, int wheel, double h, dContact& contact) {
  const TyreSettings& t = v.settings.tyres;
  const SoftConstraint tyre = springDamper(t.stiffness, t.damping, h);
  const double wheelSpeed = length3(dBodyGetLinearVel(v.wheels[static_cast<size_t>(wheel)].get()));
  dSurfaceParameters& surface = contact.surface;
  surface.mode = dContactMu2 | dContactSlip1 | dContactSlip2 | dContactSoftERP | dContactSoftCFM | dContactApprox1;
  surface.mu = t.friction;
  surface.mu2 = t.lateralFriction;
  if (isRearWheel(wheel)) surface.mu2 *= t.rearLateralFrictionScale * (v.input.handbrake ? t.handbrakeLateralFrictionScale : 1.0);
  // Force-dependent slip, (m/s)/N: growing with speed, the tyre gives progressively at speed
  // instead of gripping like a rail; zero at rest, so a parked car does not creep.
  surface.slip1 = t.longitudinalSlipPerSpeed * wheelSpeed;
  surface.slip2 = t.slipPerSpeed * wheelSpeed;
  surface.soft_erp = tyre.erp;
  surface.soft_cfm = tyre.cfm;
  // First friction direction: the wheel's heading in the contact plane (axle × normal). A wheel
  // lying flat on the surface has no heading; ODE then picks the directions itself.
  const glm::dvec3 heading = glm::cross(hingeAxle(v.suspension[static_cast<size_t>(wheel)].get()), toGlm(contact.geom.normal));
  const double length = glm::length(heading);
  if (length > 1e-3) {
    surface.mode |= dContactFDir1;
    const glm::dvec3 dir = heading / length;
    contact.fdir1[0] = dir.x;
    contact.fdir1[1] = dir.y;
    contact.fdir1[2] = dir.z;
  }
}

}  // namespace crumple::physics
