#pragma once
// Private to app: where a race's state comes from, as the run's one report writer reads it: a local
// simulation (RaceSimulation), a server's authoritative session (RaceServer), or a network player's
// snapshots and damage messages (the client). Each kind adds its own fields beside (`net`); the
// rest of the report is raceReport()'s.
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/options.hpp"
#include "crumple/app/report.hpp"
#include "crumple/game/session.hpp"

#include <optional>
#include <string>

namespace crumple::app {

// How the race's bodies are drawn: a network race's are the server's --no-deform and --warp, which
// its players take from the Welcome; a network race draws the crush (networkCar).
struct BodyDrawing {
  bool deform = true;
  bool naive = false;  // --warp naive: every vertex tested on each redraw, whole bodies uploaded
  warp::Mode mode = warp::Mode::Smooth;
};
BodyDrawing drawingOf(const Options& options);

// What this process knows of one car beyond its body.
struct CarFacts {
  glm::dvec3 world{0.0};                         // chassis position
  const physics::DamageState* damage = nullptr;  // never null
  long impacts = 0;                              // impact events this process saw
  std::string driver;                            // network races: "ai", "remote" or "me"
};

class RaceSource {
 public:
  virtual ~RaceSource() = default;
  // The race's scenario, names and rules; a network player's is never stepped (hasPhysics()).
  virtual const game::Session& session() const = 0;
  virtual const CarBodies& bodies() const = 0;
  // Car `car`'s model and fit.
  virtual const PreparedCar& preparedCar(int car) const = 0;
  virtual BodyDrawing drawing() const = 0;
  virtual CarFacts carFacts(int car) const = 0;
  // Whether session() is the race's physics (laps, places, state hash), not a player's scene.
  virtual bool hasPhysics() const { return true; }
  // Seconds of the race simulated (or drawn, on a player).
  virtual double simSeconds() const { return session().simSeconds(); }
  virtual std::optional<game::DerbyResult> derbyResult() const {
    return session().derby() ? std::optional(session().derby()->result()) : std::nullopt;
  }
};

// The report's fields that the race gives, whichever source: scenario, seed, sim_seconds, deform
// (but its timing and upload), lod levels, cars, derby, nan_resets, state_hash. Frames and their
// timing are the caller's (reportFrames, FrameProfile::fill), and so is `net`.
RunReport raceReport(const RaceSource& source);
// frames and fps over `wallSeconds`.
void reportFrames(RunReport& r, long frames, double wallSeconds);

}  // namespace crumple::app
