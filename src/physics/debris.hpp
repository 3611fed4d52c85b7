#pragma once
// Torn-off body parts lying loose, all cars together: ODE box bodies, flung clear of the cars first
// (category::flung), then debris (they collide with everything and dent nothing). Internal to the
// physics module.
#include "vehicle.hpp"

#include <deque>
#include <memory>
#include <utility>
#include <vector>

namespace crumple::physics {

class DebrisPile {
 public:
  // At most `capacity` pieces: one more clears the oldest.
  explicit DebrisPile(int capacity) : capacity_(size_t(capacity)) {}

  // The part leaves car `car`: a box where the part is on the crushed car now (pushed in by the
  // crush under it), turned as the car is and moving as that point of the car moves.
  void tearOff(const Vehicle& v, int car, const PartSettings& part);
  // The part comes loose: a piece as tearOff makes it, but not flung, and held to the chassis by a
  // hinge (hingeOf) until release or until the hinge carries more than its break force.
  void hang(const Vehicle& v, int car, const PartSettings& part);
  // Breaks the hinge of the car's hanging part of that kind: it lies loose now. False when none hangs.
  bool release(int car, PartKind kind);
  // Breaks the hinges that carried more than their part's break force in the last step; returns
  // the (car, kind) of each.
  std::vector<std::pair<int, PartKind>> breakOverloadedHinges(const std::vector<Vehicle>& cars);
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
    ode::Joint hinge;  // while the part hangs
    std::unique_ptr<dJointFeedback> load;  // the hinge's force, written by the step
  };
  // Makes the piece's body and geom where the part is on the car now, moving with the car plus `kick`
  // (car-local, m/s).
  Piece makePiece(const Vehicle& v, int car, const PartSettings& part, const glm::dvec3& kick) const;
  std::deque<Piece> pieces_;
  size_t capacity_;
};

}  // namespace crumple::physics
