#include "vehicle.hpp"

#include "ode_math.hpp"

#include "crumple/physics/glass.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

namespace crumple::physics {
namespace {

// Wheels need ~240 rad/s at 80 m/s, plus room for wheelspin (the chassis: kMaxBodySpin).
constexpr double kMaxWheelSpin = 450.0;    // rad/s
// Beyond these a body has blown up even if its numbers are still finite.
constexpr double kMaxSanePosition = 1e6;   // m
constexpr double kMaxSaneSpeed = 1e3;      // m/s
constexpr double kMaxSaneSpin = 1e4;       // rad/s

void setBodyAtRest(dBodyID b, const BodyPose& p) {
  dBodySetPosition(b, p.position[0], p.position[1], p.position[2]);
  dBodySetQuaternion(b, p.quaternion.data());
  dBodySetLinearVel(b, 0, 0, 0);
  dBodySetAngularVel(b, 0, 0, 0);
  dBodySetForce(b, 0, 0, 0);
  dBodySetTorque(b, 0, 0, 0);
}

bool allFinite(const dReal* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

constexpr double kThinnestBlock = 0.05;  // m; a crushed block keeps this much so ODE's box stays valid

}  // namespace

DamageState undamaged(const VehicleSettings& s) {
  DamageState d;
  const glm::dvec3 h = s.chassisHalfExtents;
  for (Zone z : {Zone::Front, Zone::Rear}) d.zone(z).spanLow = -h.x, d.zone(z).spanHigh = h.x;
  for (Zone z : {Zone::Left, Zone::Right}) d.zone(z).spanLow = -h.z, d.zone(z).spanHigh = h.z;
  d.zone(Zone::Roof).spanLow = s.cabinOffset.z - s.cabinHalfExtents.z;
  d.zone(Zone::Roof).spanHigh = s.cabinOffset.z + s.cabinHalfExtents.z;
  return d;
}

std::array<BlockBox, kBlocks> blockBoxes(const VehicleSettings& s, const DamageState& d) {
  const glm::dvec3 h = s.chassisHalfExtents;
  // Crumple blocks at most 40 % of the length each, so the middle section always exists.
  const double frontLength = std::min(s.crash.zoneDepth[size_t(Zone::Front)], 0.8 * h.z);
  const double rearLength = std::min(s.crash.zoneDepth[size_t(Zone::Rear)], 0.8 * h.z);
  const double frontCut = h.z - frontLength, rearCut = -h.z + rearLength;
  const auto crush = [&d](Zone zone, double low, double high) { return meanCrush(d.zone(zone), low, high); };
  const double frontLeft = crush(Zone::Front, 0.0, h.x), frontRight = crush(Zone::Front, -h.x, 0.0);
  const double rearLeft = crush(Zone::Rear, 0.0, h.x), rearRight = crush(Zone::Rear, -h.x, 0.0);
  // A crush past the crumple block reaches the middle section (the cabin cell's end).
  const double middleFront = std::min(frontCut, h.z - 0.5 * (frontLeft + frontRight));
  const double middleRear = std::max(rearCut, -h.z + 0.5 * (rearLeft + rearRight));
  // x of the left (+x) and right (-x) faces over a length of the body.
  const auto leftFace = [&](double low, double high) { return h.x - crush(Zone::Left, low, high); };
  const auto rightFace = [&](double low, double high) { return -h.x + crush(Zone::Right, low, high); };
  // A block between two faces; when crush has brought them closer than the thinnest block, the
  // crushed face stays and the other gives way.
  struct Span {
    double low, high;
    bool crushedAtLow;
  };
  const auto thick = [](Span a) {
    if (a.high - a.low >= kThinnestBlock) return std::pair{a.low, a.high};
    return a.crushedAtLow ? std::pair{a.low, a.low + kThinnestBlock} : std::pair{a.high - kThinnestBlock, a.high};
  };
  const auto block = [&](Span x, Span y, Span z) {
    const auto [x0, x1] = thick(x);
    const auto [y0, y1] = thick(y);
    const auto [z0, z1] = thick(z);
    return BlockBox{{x0, y0, z0}, {x1, y1, z1}};
  };
  const Span height{-h.y, h.y, false};
  std::array<BlockBox, kBlocks> boxes;
  boxes[size_t(Block::FrontLeft)] = block({0.0, leftFace(frontCut, h.z), false}, height, {frontCut, h.z - frontLeft, false});
  boxes[size_t(Block::FrontRight)] = block({rightFace(frontCut, h.z), 0.0, true}, height, {frontCut, h.z - frontRight, false});
  boxes[size_t(Block::Middle)] =
      block({rightFace(rearCut, frontCut), leftFace(rearCut, frontCut), false}, height, {middleRear, middleFront, false});
  boxes[size_t(Block::RearLeft)] = block({0.0, leftFace(-h.z, rearCut), false}, height, {-h.z + rearLeft, rearCut, true});
  boxes[size_t(Block::RearRight)] = block({rightFace(-h.z, rearCut), 0.0, true}, height, {-h.z + rearRight, rearCut, true});
  const glm::dvec3 cabinLow = s.cabinOffset - s.cabinHalfExtents, cabinHigh = s.cabinOffset + s.cabinHalfExtents;
  const double roof = cabinHigh.y - crush(Zone::Roof, cabinLow.z, cabinHigh.z);
  // The greenhouse never reaches past the crushed ends of the middle section.
  boxes[size_t(Block::Cabin)] = block({cabinLow.x, cabinHigh.x, false}, {cabinLow.y, roof, false},
                                      {std::max(cabinLow.z, middleRear), std::min(cabinHigh.z, middleFront), false});
  return boxes;
}

namespace {

void resizeBlocks(Vehicle& v) {
  const std::array<BlockBox, kBlocks> boxes = blockBoxes(v.settings, v.damage);
  for (int i = 0; i < kBlocks; ++i) {
    const BlockBox& b = boxes[size_t(i)];
    const glm::dvec3 size = b.high - b.low, centre = 0.5 * (b.low + b.high);
    dGeomID g = v.blockGeoms[size_t(i)].get();
    dGeomBoxSetLengths(g, size.x, size.y, size.z);
    dGeomSetOffsetPosition(g, centre.x, centre.y + v.settings.centreOfMassDrop, centre.z);
  }
}

// The wheel's body where its mounting now is on the chassis, moving with the chassis, and its hinge2
// (axis 1: steering and suspension along the chassis' up, axis 2: the axle along its x).
void mountWheel(Vehicle& v, int i) {
  const VehicleSettings& s = v.settings;
  dBodyID chassis = v.chassis.get();
  dBodyID wheel = v.wheels[size_t(i)].get();
  dVector3 centre, velocity;
  const glm::dvec3 offset = wheelOffset(v, i) + glm::dvec3(0.0, s.centreOfMassDrop, 0.0);  // from the body origin
  dBodyGetRelPointPos(chassis, offset.x, offset.y, offset.z, centre);
  dBodyGetRelPointVel(chassis, offset.x, offset.y, offset.z, velocity);
  dBodySetPosition(wheel, centre[0], centre[1], centre[2]);
  dBodySetQuaternion(wheel, dBodyGetQuaternion(chassis));
  dBodySetLinearVel(wheel, velocity[0], velocity[1], velocity[2]);
  dBodySetAngularVel(wheel, 0, 0, 0);
  dGeomSetCategoryBits(v.wheelGeoms[size_t(i)].get(), category::wheel);
  dGeomSetCollideBits(v.wheelGeoms[size_t(i)].get(), category::all);
  ode::Joint& joint = v.suspension[size_t(i)];
  joint.reset(dJointCreateHinge2(dBodyGetWorld(chassis), nullptr));
  dJointAttach(joint.get(), chassis, wheel);
  dJointSetHinge2Anchor(joint.get(), centre[0], centre[1], centre[2]);
  dVector3 steerAxis, spinAxis;
  dBodyVectorToWorld(chassis, 0, 1, 0, steerAxis);
  dBodyVectorToWorld(chassis, 1, 0, 0, spinAxis);
  dJointSetHinge2Axes(joint.get(), steerAxis, spinAxis);
  const SoftConstraint suspension = springDamper(s.suspension.stiffness, s.suspension.damping, v.stepSeconds);
  dJointSetHinge2Param(joint.get(), dParamSuspensionERP, suspension.erp);
  dJointSetHinge2Param(joint.get(), dParamSuspensionCFM, suspension.cfm);
  dJointSetHinge2Param(joint.get(), dParamVel2, 0.0);  // axis-2 motor at zero speed = brake
}

// The hinge goes; the wheel is a loose body that collides with everything, its own car included.
void tearOff(Vehicle& v, int i) {
  v.suspension[size_t(i)].reset();
  dGeomSetCategoryBits(v.wheelGeoms[size_t(i)].get(), category::debris);
  dGeomSetCollideBits(v.wheelGeoms[size_t(i)].get(), category::all);
  v.debrisAge[size_t(i)] = 0.0;
}

// Moves a bent wheel's mounting along the car by `shift` metres (car-local z): the wheel body goes
// with it and the hinge is anchored anew where the wheel now is.
void shiftMounting(Vehicle& v, int i, double shift) {
  dBodyID wheel = v.wheels[size_t(i)].get();
  dVector3 along;
  dBodyVectorToWorld(v.chassis.get(), 0, 0, shift, along);
  const dReal* p = dBodyGetPosition(wheel);
  dBodySetPosition(wheel, p[0] + along[0], p[1] + along[1], p[2] + along[2]);
  dJointSetHinge2Anchor(v.suspension[size_t(i)].get(), p[0], p[1], p[2]);
}

}  // namespace

bool wheelAttached(const Vehicle& v, int wheel) { return v.suspension[size_t(wheel)] != nullptr; }

glm::dvec3 wheelOffset(const Vehicle& v, int wheel) {
  const double setback = v.damage.wheels[size_t(wheel)].setback;
  return v.wheelOffsets[size_t(wheel)] + glm::dvec3(0.0, 0.0, isRearWheel(wheel) ? setback : -setback);
}

void deriveRunningGearDamage(const VehicleSettings& s, DamageState& d) {
  const CrashSettings& c = s.crash;
  const glm::dvec3 h = s.chassisHalfExtents;
  for (int i = 0; i < kWheels; ++i) {
    const bool rear = isRearWheel(i), left = i % 2 == 0;  // +x is the left
    const double x = left ? s.wheelTrackHalf : -s.wheelTrackHalf;
    const double z = rear ? -s.wheelBaseRear : s.wheelBaseFront;
    const double endCrush = meanCrush(d.zone(rear ? Zone::Rear : Zone::Front), x - 0.5 * s.wheelWidth, x + 0.5 * s.wheelWidth);
    const double endClearance = std::max(0.0, h.z - std::abs(z) - s.wheelRadius);
    const double sideCrush = meanCrush(d.zone(left ? Zone::Left : Zone::Right), z - s.wheelRadius, z + s.wheelRadius);
    const double sideClearance = std::max(0.0, h.x - s.wheelTrackHalf - 0.5 * s.wheelWidth);
    WheelDamage& w = d.wheels[size_t(i)];
    w.setback = std::max(0.0, endCrush - endClearance);
    const double bend = w.setback + std::max(0.0, sideCrush - sideClearance);
    // A bent mounting turns the wheel towards the damaged side and leans its top out.
    w.toe = (left ? 1.0 : -1.0) * std::min(c.maxToe, c.toePerBend * bend);
    w.camber = std::min(c.maxCamber, c.camberPerBend * bend);
    w.detached = w.detached || bend > c.detachBend;
  }
  // The radiator and engine fill the middle of the front, between the wheels: a corner can be
  // wrecked and the engine still run.
  const double engineCrush = meanCrush(d.zone(Zone::Front), -0.5 * s.wheelTrackHalf, 0.5 * s.wheelTrackHalf);
  d.engineLoss = std::clamp((engineCrush - c.engineCrushStart) * c.engineLossPerCrush, 0.0, c.maxEngineLoss);
}

PartChanges detachParts(const VehicleSettings& s, DamageState& d) {
  PartChanges changes;
  for (const PartSettings& part : s.parts) {
    const uint32_t bit = partBit(part.kind);
    if (d.detachedPartMask & bit) continue;
    if (tearsOff(part, d)) changes.torn |= bit;
    else if (!(d.hangingPartMask & bit) && comesLoose(part, d)) changes.loose |= bit;
  }
  d.detachedPartMask |= changes.torn;
  d.hangingPartMask = (d.hangingPartMask | changes.loose) & ~d.detachedPartMask;
  d.detachedParts = std::popcount(d.detachedPartMask);
  return changes;
}

PartChanges followDamage(Vehicle& v) {
  if (v.shapedRevision == v.damage.revision) return {};
  std::array<double, kWheels> setbackBefore;
  for (int i = 0; i < kWheels; ++i) setbackBefore[size_t(i)] = v.damage.wheels[size_t(i)].setback;
  deriveRunningGearDamage(v.settings, v.damage);
  deriveGlassDamage(v.settings, v.damage);
  const PartChanges parts = detachParts(v.settings, v.damage);
  if (parts.torn || parts.loose) ++v.damage.revision;
  resizeBlocks(v);
  for (int i = 0; i < kWheels; ++i) {
    if (!wheelAttached(v, i)) continue;
    const WheelDamage& w = v.damage.wheels[size_t(i)];
    if (w.detached) {
      tearOff(v, i);
    } else if (w.setback != setbackBefore[size_t(i)]) {
      const double shift = w.setback - setbackBefore[size_t(i)];
      shiftMounting(v, i, isRearWheel(i) ? shift : -shift);
    }
  }
  v.shapedRevision = v.damage.revision;
  return parts;
}

void reattachWheels(Vehicle& v) {
  // Straightened: every mounting back where the wheel was built (the joint is made anew), and
  // wheels cleared away come back.
  for (int i = 0; i < kWheels; ++i) {
    dBodyEnable(v.wheels[size_t(i)].get());
    dGeomEnable(v.wheelGeoms[size_t(i)].get());
    mountWheel(v, i);
  }
  resetControls(v);
}

void ageDebris(Vehicle& v, double stepSeconds) {
  for (int i = 0; i < kWheels; ++i) {
    if (wheelAttached(v, i)) continue;
    dBodyID wheel = v.wheels[size_t(i)].get();
    if (!dBodyIsEnabled(wheel)) continue;
    v.debrisAge[size_t(i)] += stepSeconds;
    if (v.debrisAge[size_t(i)] > v.settings.crash.debrisLifetime) {
      dBodyDisable(wheel);
      dGeomDisable(v.wheelGeoms[size_t(i)].get());
    }
  }
}

Vehicle makeVehicle(dWorldID world, dSpaceID space, const VehicleSettings& settings, int carIndex, double gravity,
                    double stepSeconds) {
  validate(settings);
  const VehicleSettings& s = settings;
  Vehicle v;
  v.settings = s;
  v.totalMass = s.mass + kWheels * s.wheelMass;

  // Each axle carries the sprung mass in proportion to the other axle's distance from the centre.
  // The car is built with its wheels hanging that much lower than at rest, so that it settles
  // with the box centre at chassisCentreHeight.
  const double wheelBase = s.wheelBaseFront + s.wheelBaseRear;
  const double perWheelSag = s.mass * gravity / (2.0 * s.suspension.stiffness);
  const double frontSag = perWheelSag * s.wheelBaseRear / wheelBase;
  const double rearSag = perWheelSag * s.wheelBaseFront / wheelBase;
  v.spawnLift = s.chassisCentreHeight + 0.5 * (frontSag + rearSag);
  const double frontY = s.wheelRadius - s.chassisCentreHeight - frontSag;
  const double rearY = s.wheelRadius - s.chassisCentreHeight - rearSag;
  v.wheelOffsets = {glm::dvec3{s.wheelTrackHalf, frontY, s.wheelBaseFront}, glm::dvec3{-s.wheelTrackHalf, frontY, s.wheelBaseFront},
                    glm::dvec3{s.wheelTrackHalf, rearY, -s.wheelBaseRear}, glm::dvec3{-s.wheelTrackHalf, rearY, -s.wheelBaseRear}};

  // ODE puts the centre of mass at the body origin: the body sits centreOfMassDrop below the box
  // centre and the block geoms are offset up by as much, so the car-local frame's origin is the
  // lower box's centre the visual body is built around. The inertia is the lower box's, taken about
  // the lowered centre; crush moves no mass.
  v.chassis.reset(dBodyCreate(world));
  dMass mass;
  dMassSetBoxTotal(&mass, s.mass, 2 * s.chassisHalfExtents.x, 2 * s.chassisHalfExtents.y, 2 * s.chassisHalfExtents.z);
  dBodySetMass(v.chassis.get(), &mass);
  dBodySetMaxAngularSpeed(v.chassis.get(), kMaxBodySpin);
  for (ode::Geom& block : v.blockGeoms) {
    block.reset(dCreateBox(space, 1, 1, 1));
    dGeomSetBody(block.get(), v.chassis.get());
    dGeomSetCategoryBits(block.get(), category::chassis);
    dGeomSetCollideBits(block.get(), category::all);
    dGeomSetData(block.get(), geomTag(carIndex));
  }
  v.damage = undamaged(s);
  resizeBlocks(v);
  v.shapedRevision = v.damage.revision;
  dBodySetPosition(v.chassis.get(), 0, v.spawnLift - s.centreOfMassDrop, 0);

  v.stepSeconds = stepSeconds;
  for (int i = 0; i < kWheels; ++i) {
    const glm::dvec3 centre = v.wheelOffsets[static_cast<size_t>(i)] + glm::dvec3{0, v.spawnLift, 0};
    ode::Body& wheel = v.wheels[static_cast<size_t>(i)];
    wheel.reset(dBodyCreate(world));
    dMassSetCylinderTotal(&mass, s.wheelMass, 1, s.wheelRadius, s.wheelWidth);  // axis 1 = x, the axle
    dBodySetMass(wheel.get(), &mass);
    dBodySetPosition(wheel.get(), centre.x, centre.y, centre.z);
    dBodySetMaxAngularSpeed(wheel.get(), kMaxWheelSpin);
    // Fast-spinning wheels drift off their axle with ODE's infinitesimal rotation update; the
    // finite rotation mode about the axle (updated every step) keeps them true.
    dBodySetFiniteRotationMode(wheel.get(), 1);

    ode::Geom& geom = v.wheelGeoms[static_cast<size_t>(i)];
    geom.reset(dCreateSphere(space, s.wheelRadius));
    dGeomSetBody(geom.get(), wheel.get());
    dGeomSetData(geom.get(), geomTag(carIndex));

    mountWheel(v, i);
  }
  resetControls(v);
  return v;
}

void placeVehicle(Vehicle& v, const Pose& box) {
  const glm::dquat r = glm::normalize(box.rotation);
  const auto pose = [&r](const glm::dvec3& p) { return BodyPose{{p.x, p.y, p.z}, {r.w, r.x, r.y, r.z}}; };
  setBodyAtRest(v.chassis.get(), pose(box.position + r * glm::dvec3{0, -v.settings.centreOfMassDrop, 0}));
  for (int i = 0; i < kWheels; ++i)
    if (wheelAttached(v, i)) setBodyAtRest(v.wheels[static_cast<size_t>(i)].get(), pose(box.position + r * wheelOffset(v, i)));
  resetControls(v);
  rememberSanePose(v);
}

glm::dvec3 boxCentre(const Vehicle& v) {
  dVector3 p;
  dBodyGetRelPointPos(v.chassis.get(), 0, v.settings.centreOfMassDrop, 0, p);
  return toGlm(p);
}

glm::dvec3 worldToLocalPoint(const Vehicle& v, const glm::dvec3& p) {
  return worldToLocalVector(v, p - boxCentre(v));
}

glm::dvec3 worldToLocalVector(const Vehicle& v, const glm::dvec3& d) {
  dVector3 r;
  dBodyVectorFromWorld(v.chassis.get(), d.x, d.y, d.z, r);
  return toGlm(r);
}

VehicleState vehicleState(const Vehicle& v) {
  const auto rotation = [](dBodyID b) {
    const dReal* q = dBodyGetQuaternion(b);
    return glm::dquat{q[0], q[1], q[2], q[3]};
  };
  VehicleState st;
  st.chassis = {boxCentre(v), rotation(v.chassis.get())};
  for (int i = 0; i < kWheels; ++i) {
    dBodyID w = v.wheels[static_cast<size_t>(i)].get();
    st.wheels[static_cast<size_t>(i)] = {toGlm(dBodyGetPosition(w)), rotation(w)};
  }
  st.velocity = toGlm(dBodyGetLinearVel(v.chassis.get()));
  st.speed = glm::dot(st.velocity, bodyAxis(v.chassis.get(), 0, 0, 1));
  st.gear = v.gearbox.gear;
  st.rpm = v.engine.rpm;
  st.steerAngle = v.steering.angle;
  // The track is the ground plane y = 0: a tyre touches it when its lowest point is within a
  // couple of centimetres, and its contact point then moves at v + w x (-r up).
  constexpr double kGroundContact = 0.03;  // m
  for (int i = 0; i < kWheels; ++i) {
    dBodyID w = v.wheels[size_t(i)].get();
    const glm::dvec3 centre = toGlm(dBodyGetPosition(w));
    st.wheelOnGround[size_t(i)] = centre.y - v.settings.wheelRadius < kGroundContact;
    if (!st.wheelOnGround[size_t(i)]) continue;
    const glm::dvec3 patch = toGlm(dBodyGetLinearVel(w)) + glm::cross(toGlm(dBodyGetAngularVel(w)), glm::dvec3(0.0, -v.settings.wheelRadius, 0.0));
    st.wheelSlip[size_t(i)] = glm::length(glm::dvec2(patch.x, patch.z));
  }
  return st;
}

bool isSane(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* lin = dBodyGetLinearVel(b);
  const dReal* ang = dBodyGetAngularVel(b);
  if (!allFinite(p, 3) || !allFinite(dBodyGetQuaternion(b), 4) || !allFinite(lin, 3) || !allFinite(ang, 3)) return false;
  return length3(p) <= kMaxSanePosition && length3(lin) <= kMaxSaneSpeed && length3(ang) <= kMaxSaneSpin;
}

bool isSane(const Vehicle& v) {
  for (int i = 0; i < kBodies; ++i)
    if (!isSane(v.body(i))) return false;
  return true;
}

void rememberSanePose(Vehicle& v) {
  for (int i = 0; i < kBodies; ++i) {
    const dReal* p = dBodyGetPosition(v.body(i));
    const dReal* q = dBodyGetQuaternion(v.body(i));
    v.lastSanePose[static_cast<size_t>(i)] = {{p[0], p[1], p[2]}, {q[0], q[1], q[2], q[3]}};
  }
}

void restoreSanePose(Vehicle& v) {
  for (int i = 0; i < kBodies; ++i) setBodyAtRest(v.body(i), v.lastSanePose[static_cast<size_t>(i)]);
  resetControls(v);
}

}  // namespace crumple::physics
