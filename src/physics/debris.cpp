#include "debris.hpp"

#include "ode_math.hpp"

#include <glm/geometric.hpp>

#include <algorithm>

namespace crumple::physics {
namespace {

// Car-local outward normal of a zone's undamaged face.
glm::dvec3 outwardOf(Zone zone) {
  switch (zone) {
    case Zone::Front: return {0.0, 0.0, 1.0};
    case Zone::Rear: return {0.0, 0.0, -1.0};
    case Zone::Left: return {1.0, 0.0, 0.0};
    case Zone::Right: return {-1.0, 0.0, 0.0};
    case Zone::Roof: return {0.0, 1.0, 0.0};
  }
  return {0.0, 0.0, 0.0};
}

// Car-local direction a torn-off part is flung in: up, and along its zone towards the end that
// crushed less than where the part hangs (+ when even).
glm::dvec3 flingDirection(const PartSettings& part, const ZoneCrush& crush) {
  double weighted = 0.0, total = 0.0;
  for (int bin = 0; bin < kCrushBins; ++bin) {
    weighted += crush.depth[size_t(bin)] * crush.samplePosition(bin);
    total += crush.depth[size_t(bin)];
  }
  const double crushCentre = total > 0.0 ? weighted / total : 0.0;
  const double side = 0.5 * (part.spanLow + part.spanHigh) >= crushCentre ? 1.0 : -1.0;
  const bool acrossTheEnd = part.zone == Zone::Front || part.zone == Zone::Rear;
  const glm::dvec3 along = acrossTheEnd ? glm::dvec3(side, 0.0, 0.0) : glm::dvec3(0.0, 0.0, side);
  return glm::normalize(glm::dvec3(0.0, 1.0, 0.0) + along);
}

}  // namespace

DebrisPile::Piece DebrisPile::makePiece(const Vehicle& v, int car, const PartSettings& part, const glm::dvec3& kick) const {
  Piece piece;
  piece.car = car;
  piece.kind = part.kind;
  piece.localOffset = part.offset - outwardOf(part.zone) * crushUnder(part, v.damage);
  dBodyID chassis = v.chassis.get();
  const glm::dvec3 fromBody = piece.localOffset + glm::dvec3(0.0, v.settings.centreOfMassDrop, 0.0);
  dVector3 at, velocity, kicked;
  dBodyGetRelPointPos(chassis, fromBody.x, fromBody.y, fromBody.z, at);
  dBodyGetRelPointVel(chassis, fromBody.x, fromBody.y, fromBody.z, velocity);
  dBodyVectorToWorld(chassis, kick.x, kick.y, kick.z, kicked);
  const dReal* spin = dBodyGetAngularVel(chassis);
  const glm::dvec3 size = 2.0 * part.halfExtents;

  piece.body.reset(dBodyCreate(dBodyGetWorld(chassis)));
  dMass mass;
  dMassSetBoxTotal(&mass, part.mass, size.x, size.y, size.z);
  dBodySetMass(piece.body.get(), &mass);
  dBodySetPosition(piece.body.get(), at[0], at[1], at[2]);
  dBodySetQuaternion(piece.body.get(), dBodyGetQuaternion(chassis));
  dBodySetLinearVel(piece.body.get(), velocity[0] + kicked[0], velocity[1] + kicked[1], velocity[2] + kicked[2]);
  dBodySetAngularVel(piece.body.get(), spin[0], spin[1], spin[2]);
  dBodySetMaxAngularSpeed(piece.body.get(), kMaxBodySpin);

  piece.geom.reset(dCreateBox(dGeomGetSpace(v.blockGeoms[0].get()), size.x, size.y, size.z));
  dGeomSetBody(piece.geom.get(), piece.body.get());
  dGeomSetCategoryBits(piece.geom.get(), category::flung);
  dGeomSetCollideBits(piece.geom.get(), category::ground | category::wall | category::debris | category::flung);
  dGeomSetData(piece.geom.get(), geomTag(car));
  return piece;
}

void DebrisPile::tearOff(const Vehicle& v, int car, const PartSettings& part) {
  pieces_.push_back(makePiece(v, car, part, v.settings.crash.partFlingSpeed * flingDirection(part, v.damage.zone(part.zone))));
  if (pieces_.size() > capacity_) pieces_.pop_front();
}

void DebrisPile::hang(const Vehicle& v, int car, const PartSettings& part) {
  Piece piece = makePiece(v, car, part, glm::dvec3(0.0));
  dBodyID chassis = v.chassis.get();
  const Hinge h = hingeOf(part, v.damage);
  const glm::dvec3 fromBody = h.point + glm::dvec3(0.0, v.settings.centreOfMassDrop, 0.0);
  dVector3 at, axis;
  dBodyGetRelPointPos(chassis, fromBody.x, fromBody.y, fromBody.z, at);
  dBodyVectorToWorld(chassis, h.axis.x, h.axis.y, h.axis.z, axis);
  piece.hinge.reset(dJointCreateHinge(dBodyGetWorld(chassis), nullptr));
  dJointAttach(piece.hinge.get(), piece.body.get(), chassis);
  dJointSetHingeAnchor(piece.hinge.get(), at[0], at[1], at[2]);
  dJointSetHingeAxis(piece.hinge.get(), axis[0], axis[1], axis[2]);
  dJointSetHingeParam(piece.hinge.get(), dParamLoStop, h.low);
  dJointSetHingeParam(piece.hinge.get(), dParamHiStop, h.high);
  piece.load = std::make_unique<dJointFeedback>();
  dJointSetFeedback(piece.hinge.get(), piece.load.get());
  // A sprung bonnet catch lets go with a jolt: the panel flips up about its hinge.
  constexpr double kPopSpin = 4.0;  // rad/s
  const dReal* spin = dBodyGetAngularVel(chassis);
  dBodySetAngularVel(piece.body.get(), spin[0] + kPopSpin * axis[0], spin[1] + kPopSpin * axis[1], spin[2] + kPopSpin * axis[2]);
  pieces_.push_back(std::move(piece));
  if (pieces_.size() > capacity_) pieces_.pop_front();
}

bool DebrisPile::release(int car, PartKind kind) {
  for (Piece& piece : pieces_) {
    if (piece.car != car || piece.kind != kind || !piece.hinge) continue;
    piece.hinge.reset();
    piece.load.reset();
    piece.age = 0.0;  // it starts lying about now
    return true;
  }
  return false;
}

std::vector<std::pair<int, PartKind>> DebrisPile::breakOverloadedHinges(const std::vector<Vehicle>& cars) {
  std::vector<std::pair<int, PartKind>> broken;
  for (Piece& piece : pieces_) {
    if (!piece.hinge) continue;
    const glm::dvec3 force = toGlm(piece.load->f2);  // on the chassis; the part feels the opposite
    const std::vector<PartSettings>& parts = cars[size_t(piece.car)].settings.parts;
    const auto part = std::find_if(parts.begin(), parts.end(), [&](const PartSettings& p) { return p.kind == piece.kind; });
    if (part == parts.end() || !(glm::length(force) <= part->hingeBreakForce)) {
      piece.hinge.reset();
      piece.load.reset();
      piece.age = 0.0;
      broken.emplace_back(piece.car, piece.kind);
    }
  }
  return broken;
}

void DebrisPile::age(double stepSeconds, const std::vector<Vehicle>& cars) {
  for (Piece& piece : pieces_) {
    if (piece.hinge) continue;  // still on the car
    piece.age += stepSeconds;
    if (dGeomGetCategoryBits(piece.geom.get()) == category::flung && piece.age >= cars[size_t(piece.car)].settings.crash.partClearTime) {
      dGeomSetCategoryBits(piece.geom.get(), category::debris);
      dGeomSetCollideBits(piece.geom.get(), category::all);
    }
  }
  std::erase_if(pieces_, [&cars](const Piece& piece) { return piece.age > cars[size_t(piece.car)].settings.crash.debrisLifetime; });
}

void DebrisPile::clearCar(int car) {
  std::erase_if(pieces_, [car](const Piece& piece) { return piece.car == car; });
}

void DebrisPile::clearBlownUp() {
  std::erase_if(pieces_, [](const Piece& piece) { return !isSane(piece.body.get()); });
}

std::vector<PartDebris> DebrisPile::pieces() const {
  std::vector<PartDebris> out;
  out.reserve(pieces_.size());
  for (const Piece& piece : pieces_) {
    const dReal* q = dBodyGetQuaternion(piece.body.get());
    out.push_back({piece.car, piece.kind, {toGlm(dBodyGetPosition(piece.body.get())), glm::dquat(q[0], q[1], q[2], q[3])},
                   piece.localOffset});
  }
  return out;
}

std::vector<dBodyID> DebrisPile::bodies() const {
  std::vector<dBodyID> out;
  out.reserve(pieces_.size());
  for (const Piece& piece : pieces_) out.push_back(piece.body.get());
  return out;
}

}  // namespace crumple::physics
