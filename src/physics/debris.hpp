#pragma once
// Torn-off body parts lying loose, all cars together: ODE box bodies, flung clear of the cars first
// (category::flung), then debris (they collide with everything and dent nothing). Internal to the
// physics module.
#include "vehicle.hpp"

#include <deque>
#include <vector>

namespace crumple::physics {

class DebrisPile {
 public:
  // At most `capacity` pieces: one more clears the oldest.
  explicit DebrisPile(int capacity) : capacity_(size_t(capacity)) {}

  // The part leaves car `car`: a box where the part is on the crushed car now (pushed in by the
  // crush under it), turned as the car is and moving as that point of the car moves.
  void tearOff(const Vehicle& v, int car, const PartSettings& part);
  // Ages every piece and clears those that have lain longer than their car's debrisLifetime.
  void age(double stepSeconds, const std::vector<Vehicle>& cars);
  // Clears a car's pieces (it was repaired).
  void clearCar(int car);
  // Clears pieces with a non-finite or absurd state (a solver blow-up), so they reach no car.
  void clearBlownUp();

  std::vector<PartDebris> pieces() const;
  // The pieces' bodies, oldest first: the state hash covers them.
  std::vector<dBodyID> bodies() const;

 private:
  struct Piece {
    int car = -1;
    PartKind kind = PartKind::FrontBumper;
    glm::dvec3 localOffset{0.0};
    double age = 0.0;  // s
    ode::Body body;
    ode::Geom geom;    // declared after the body: destroyed first
  };
  std::deque<Piece> pieces_;
  size_t capacity_;
};

}  // namespace crumple::physics
