#include "debris.hpp"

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

glm::dvec3 toGlm(const dReal* v) { return {v[0], v[1], v[2]}; }

}  // namespace

void DebrisPile::tearOff(const Vehicle& v, int car, const PartSettings& part) {
  Piece piece;
  piece.car = car;
  piece.kind = part.kind;
  piece.localOffset = part.offset - outwardOf(part.zone) * crushUnder(part, v.damage);
  dBodyID chassis = v.chassis.get();
  const glm::dvec3 fromBody = piece.localOffset + glm::dvec3(0.0, v.settings.centreOfMassDrop, 0.0);
  dVector3 at, velocity;
  dBodyGetRelPointPos(chassis, fromBody.x, fromBody.y, fromBody.z, at);
  dBodyGetRelPointVel(chassis, fromBody.x, fromBody.y, fromBody.z, velocity);
  const dReal* spin = dBodyGetAngularVel(chassis);
  const glm::dvec3 size = 2.0 * part.halfExtents;

  piece.body.reset(dBodyCreate(dBodyGetWorld(chassis)));
  dMass mass;
  dMassSetBoxTotal(&mass, part.mass, size.x, size.y, size.z);
  dBodySetMass(piece.body.get(), &mass);
  dBodySetPosition(piece.body.get(), at[0], at[1], at[2]);
  dBodySetQuaternion(piece.body.get(), dBodyGetQuaternion(chassis));
  dBodySetLinearVel(piece.body.get(), velocity[0], velocity[1], velocity[2]);
  dBodySetAngularVel(piece.body.get(), spin[0], spin[1], spin[2]);
  dBodySetMaxAngularSpeed(piece.body.get(), kMaxBodySpin);

  piece.geom.reset(dCreateBox(dGeomGetSpace(v.blockGeoms[0].get()), size.x, size.y, size.z));
  dGeomSetBody(piece.geom.get(), piece.body.get());
  dGeomSetCategoryBits(piece.geom.get(), category::debris);
  dGeomSetCollideBits(piece.geom.get(), category::all);
  dGeomSetData(piece.geom.get(), geomTag(car));
  pieces_.push_back(std::move(piece));
  if (pieces_.size() > capacity_) pieces_.pop_front();
}

void DebrisPile::age(double stepSeconds, const std::vector<Vehicle>& cars) {
  for (Piece& piece : pieces_) piece.age += stepSeconds;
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
