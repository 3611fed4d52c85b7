#pragma once
// Private to app: one race or crash test on the loop's screen stack. It ties the race's simulation
// (session, bodies, replay: race_simulation.hpp), its view (renderer, camera, HUD, effects, sound:
// race_view.hpp) and the profile of its frames together, takes the player's keys, and writes the
// run's report and frame times.
#include "crumple/app/options.hpp"
#include "crumple/app/replay.hpp"
#include "crumple/game/controls.hpp"
#include "frame_profile.hpp"
#include "race_simulation.hpp"
#include "race_view.hpp"
#include "screen.hpp"

#include <memory>

namespace crumple::app {

class RaceScreen : public Screen, public RaceRun {
 public:
  // options: the race's set-up (scenario, car, colour, deformation, camera, report paths, replay).
  // playback: the replay to play, or null. Throws std::invalid_argument for settings the session or
  // the warp refuse.
  // car: the player's (car 0); field: the bodies the other cars take in turn (empty: the player's).
  RaceScreen(Loop& loop, const Options& options, std::shared_ptr<const PreparedCar> car,
             const std::vector<std::shared_ptr<const PreparedCar>>& field, std::shared_ptr<const Replay> playback);

  void frame(Loop& loop, const FrameInput& input, double dt) override;
  void draw(double dt) override;
  render::Renderer* renderer() override { return view_.renderer(); }
  RaceScreen* race() override { return this; }
  void rebuildScene() override { view_.rebuildScene(); }
  void leave() override { simulation_.leave(profile_.frames()); }

  // Simulated time passes: the player's input (none: AI or replay), physics, dents, sound.
  void simulate(double dt, const game::ControlState* controls);
  void apply(const CarAction& action) { simulation_.apply(action); }
  void cycleCamera() { view_.cycleCamera(); }
  void silence() { view_.silence(); }
  CameraMode cameraMode() const { return view_.cameraMode(); }
  // The scene as it stands, with a menu (pause, results) over it.
  void drawWith(const render::HudContent::Menu& menu);
  // Poses and dents of a past moment (instant replay), from a free camera; restore() returns to now.
  void drawMoment(const RaceMoment& moment, const render::CameraView& view, const std::string& banner);
  void restore() { simulation_.restore(); }
  const RaceHistory& history() const { return simulation_.history(); }
  const render::CameraView& view() const { return view_.camera(); }
  const game::Session& session() const { return simulation_.session(); }
  const Options& options() const { return simulation_.options(); }
  // The car the player drives (and resets, repairs); the camera follows options().follow.
  int playerCar() const { return simulation_.playerCar(); }
  std::string resultsText() const { return app::resultsText(session()); }
  std::string resultsTitle() const { return app::resultsTitle(session()); }

  void noteFrameTime(double ms, double swapMs, double cpuMs) override;
  // The replay ended, or a derby without a window has its winner.
  bool runOver() const override;
  void writeOutputs(double wallSeconds) override;

 private:
  void handle(Loop& loop, PlayerAction action);

  Loop& loop_;
  FrameProfile profile_;
  RaceSimulation simulation_;
  RaceView view_;
  game::InputMapper mapper_;
  bool resultsShown_ = false;
};

}  // namespace crumple::app
