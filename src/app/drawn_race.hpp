#pragma once
// Private to app: a race as the race view (race_view.hpp) draws it, wherever its state comes from:
// the local simulation, or a network player's snapshots. What the report reads is RaceSource's; the
// drawing adds each car as it is now, its damage and its poses, by default the session's world.
#include "crumple/render/renderer.hpp"
#include "race_source.hpp"

#include <string>
#include <vector>

namespace crumple::app {

class DrawnRace : public RaceSource {
 public:
  virtual physics::VehicleState carState(int car) const { return session().world().car(car); }
  virtual const physics::DamageState& carDamage(int car) const { return session().world().damage(car); }
  // Parts off, panes broken, and where torn-off parts lie.
  virtual std::vector<render::CarPoses> poses() const;
  // Whether dents are drawn now (a local race toggles them), and a line the HUD adds for this kind
  // of race (a replay, the car a network player drives).
  virtual bool deforming() const { return drawing().deform; }
  virtual std::string hudNote() const { return {}; }
};

}  // namespace crumple::app
