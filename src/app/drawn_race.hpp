#pragma once
// Private to app: a race as the race view (race_view.hpp) draws it, wherever its state comes from:
// the local simulation, or a network player's snapshots. What the report reads is RaceSource's; the
// drawing adds each car as it is now, its damage and its poses, by default the session's world.
#include "crumple/render/renderer.hpp"
#include "race_source.hpp"

#include <string>
#include <utility>
#include <vector>

namespace crumple::app {

class DrawnRace : public RaceSource {
 public:
  virtual physics::VehicleState carState(int car) const { return session().world().car(car); }
  virtual const physics::DamageState& carDamage(int car) const { return session().world().damage(car); }
  // Parts off, panes broken, and where torn-off parts lie.
  virtual std::vector<render::CarPoses> poses() const;
  // The panes (physics::paneBit) of `car` broken now that this process did not see break (a network
  // player's join brings the race's damage so far): the effects throw no shards for them.
  virtual uint32_t panesBrokenUnseen(int) const { return 0; }
  // Whether dents are drawn now (a local race toggles them), and a line the HUD adds for this kind
  // of race (a replay, the car a network player drives).
  virtual bool deforming() const { return drawing().deform; }
  virtual std::string hudNote() const { return {}; }
};

// Any race source drawn as its session's world stands (the window of a served race), with a note
// its screen writes.
class DrawnSource : public DrawnRace {
 public:
  explicit DrawnSource(const RaceSource& source) : source_(source) {}
  const game::Session& session() const override { return source_.session(); }
  const CarBodies& bodies() const override { return source_.bodies(); }
  const PreparedCar& preparedCar(int car) const override { return source_.preparedCar(car); }
  BodyDrawing drawing() const override { return source_.drawing(); }
  CarFacts carFacts(int car) const override { return source_.carFacts(car); }
  std::string hudNote() const override { return note_; }
  void setNote(std::string note) { note_ = std::move(note); }

 private:
  const RaceSource& source_;
  std::string note_;
};

}  // namespace crumple::app
