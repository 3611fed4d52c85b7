#include "debris.hpp"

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

glm::dvec3 toGlm(const dReal* v) { return {v[0], v[1], v[2]}; }

}  // namespace

void DebrisPile::tearOff(const Vehicle& v, int car, const PartSettings& part) {
  Piece piece;
  piece.car = car;
  piece.kind = part.kind;
  piece.localOffset = part.offset - outwardOf(part.zone) * crushUnder(part, v.damage);
  dBodyID chassis = v.chassis.get();
  const glm::dvec3 fromBody = piece.localOffset + glm::dvec3(0.0, v.settings.centreOfMassDrop, 0.0);
  const glm::dvec3 fling = v.settings.crash.partFlingSpeed * flingDirection(part, v.damage.zone(part.zone));
  dVector3 at, velocity, flung;
  dBodyGetRelPointPos(chassis, fromBody.x, fromBody.y, fromBody.z, at);
  dBodyGetRelPointVel(chassis, fromBody.x, fromBody.y, fromBody.z, velocity);
  dBodyVectorToWorld(chassis, fling.x, fling.y, fling.z, flung);
  const dReal* spin = dBodyGetAngularVel(chassis);
  const glm::dvec3 size = 2.0 * part.halfExtents;

  piece.body.reset(dBodyCreate(dBodyGetWorld(chassis)));
  dMass mass;
  dMassSetBoxTotal(&mass, part.mass, size.x, size.y, size.z);
  dBodySetMass(piece.body.get(), &mass);
  dBodySetPosition(piece.body.get(), at[0], at[1], at[2]);
  dBodySetQuaternion(piece.body.get(), dBodyGetQuaternion(chassis));
  dBodySetLinearVel(piece.body.get(), velocity[0] + flung[0], velocity[1] + flung[1], velocity[2] + flung[2]);
  dBodySetAngularVel(piece.body.get(), spin[0], spin[1], spin[2]);
  dBodySetMaxAngularSpeed(piece.body.get(), kMaxBodySpin);

  piece.geom.reset(dCreateBox(dGeomGetSpace(v.blockGeoms[0].get()), size.x, size.y, size.z));
  dGeomSetBody(piece.geom.get(), piece.body.get());
  dGeomSetCategoryBits(piece.geom.get(), category::flung);
  dGeomSetCollideBits(piece.geom.get(), category::ground | category::wall | category::debris | category::flung);
  dGeomSetData(piece.geom.get(), geomTag(car));
  pieces_.push_back(std::move(piece));
  if (pieces_.size() > capacity_) pieces_.pop_front();
}

void DebrisPile::age(double stepSeconds, const std::vector<Vehicle>& cars) {
  for (Piece& piece : pieces_) {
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
