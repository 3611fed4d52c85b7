#pragma once
// Private to app: one race or crash test. It owns the session, the cars' deformable bodies, the
// renderer's scene, the camera and the HUD's content, feeds the mixer, records or plays back a replay,
// keeps the last seconds for the instant replay, and writes the run's report.
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/effects_feed.hpp"
#include "crumple/app/options.hpp"
#include "crumple/app/replay.hpp"
#include "crumple/app/report.hpp"
#include "crumple/app/visuals.hpp"
#include "crumple/game/controls.hpp"
#include "crumple/game/session.hpp"
#include "crumple/render/renderer.hpp"
#include "race_history.hpp"
#include "screen.hpp"
#include "sound_feed.hpp"

#include <memory>
#include <optional>

namespace crumple::app {

// A player action that changes physics, naming the car it acts on.
struct CarAction {
  ReplayAction::Kind kind = ReplayAction::ResetCar;
  int car = 0;
};

class RaceScreen : public Screen {
 public:
  // options: the race's set-up (scenario, car, colour, deformation, camera, report paths, replay).
  // playback: the replay to play, or null. Throws std::invalid_argument for settings the session or
  // the warp refuse.
  // car: the player's (car 0); field: the bodies the other cars take in turn (empty: the player's).
  RaceScreen(Loop& loop, const Options& options, std::shared_ptr<const PreparedCar> car,
             std::vector<std::shared_ptr<const PreparedCar>> field, std::shared_ptr<const Replay> playback);
  ~RaceScreen() override;

  void frame(Loop& loop, const FrameInput& input, double dt) override;
  void draw(double dt) override;
  render::Renderer* renderer() override { return renderer_ ? &*renderer_ : nullptr; }
  RaceScreen* race() override { return this; }
  void rebuildScene() override;
  void leave() override;

  // Simulated time passes: the player's input (none: AI or replay), physics, dents, sound.
  void simulate(double dt, const game::ControlState* controls);
  void apply(const CarAction& action);
  void perform(ReplayAction::Kind kind, int car);
  void cycleCamera() { camera_.cycle(); }
  // The cars' voices off while the race stands still (pause, instant replay).
  void silence();
  CameraMode cameraMode() const { return camera_.mode(); }
  // The scene as it stands, with a menu (pause, results) over it.
  void drawWith(const render::HudContent::Menu& menu);
  // Poses and dents of a past moment (instant replay), from a free camera; restore() returns to now.
  void drawMoment(const RaceMoment& moment, const render::CameraView& view, const std::string& banner);
  void restore();
  const RaceHistory& history() const { return history_; }
  const render::CameraView& view() const { return view_; }
  const game::Session& session() const { return session_; }
  const Options& options() const { return options_; }
  // The car the player drives (and resets, repairs); the camera follows options().follow.
  int playerCar() const { return session_.playerCar(); }
  // Lines of the results table (race position, name, time).
  std::string resultsText() const;

  // The frame just shown took `ms` of wall time, `swapMs` of it presenting, and `cpuMs` of the main
  // thread's CPU time (the --frame-times columns the loop measures).
  void noteFrameTime(double ms, double swapMs, double cpuMs);
  bool playbackDone() const;
  // The run has nothing left to show: the replay ended, or a derby without a window has its winner.
  bool runOver() const;
  // The results screen's title: the player's finishing place, or the derby's winner.
  std::string resultsTitle() const;
  // Report and frame times, as the options ask.
  void writeOutputs(double wallSeconds);

 private:
  CameraMode startCamera() const;
  std::string derbyResultsText(const game::Derby& derby) const;
  void addCarsToScene();
  void beforeStep();
  void deform(const std::vector<physics::ImpactEvent>& impacts);
  void uploadDirty();
  // Waits for the crush redraws deform() started, and uploads them.
  void settleBodies();
  void feedEffects(const std::vector<physics::ImpactEvent>& impacts, double dt);
  render::RendererSettings rendererSettings() const;
  void handle(Loop& loop, PlayerAction action);
  render::HudContent hudContent() const;
  RunReport report(double wallSeconds) const;

  Loop& loop_;
  Options options_;
  game::Session session_;
  std::vector<std::shared_ptr<const PreparedCar>> cars_;  // each car's body, model and fit
  CarBodies bodies_;
  std::vector<long> impactsPerCar_;
  CameraRig camera_;
  render::CameraView view_;
  std::optional<render::Renderer> renderer_;
  game::InputMapper mapper_;
  physics::VehicleInput playerInput_;
  std::shared_ptr<const Replay> playback_;  // played back; null when the player (or the AI) drives
  size_t playbackAction_ = 0;
  std::optional<Replay> recording_;         // --record
  RaceHistory history_;
  struct ShownImpact {
    physics::ImpactEvent event;
    double shownUntil = 0.0;  // sim seconds
  };
  std::vector<ShownImpact> shownImpacts_;
  // Where one drawn frame's time went: the --frame-times columns beside its wall time.
  struct FrameTimes {
    double physicsMs = 0.0;  // drivers, world steps, race rules
    double warpMs = 0.0;     // finding and moving vertices, normals: what this thread spent on them or waited
    double redrawMs = 0.0;   // the crush redraws from hand-over to the last body drawn, beside the present
    double uploadMs = 0.0;   // writing them to the vertex buffers
    double sceneMs = 0.0;    // car poses, camera, debug lines and HUD handed to Ogre
    double renderMs = 0.0;   // Ogre's renderFrame: culling, state, draw calls
    double swapMs = 0.0;     // presenting: software GL finishes rasterising here, a GPU driver may wait
    double cpuMs = 0.0;      // CPU time of the main thread over the whole frame, and of the redraws' helpers
    double deformCpuMs = 0.0;  // CPU time of the redraws on all threads, and of the upload
    long impacts = 0;        // body redraws (smooth) or impacts (paper) that moved vertices
    long events = 0;         // impact events physics reported
  };
  std::vector<long> framesAtLevel_;  // cars drawn at each level of detail, over the drawn frames
  std::vector<double> frameMs_;
  std::vector<FrameTimes> frameTimes_;
  FrameTimes current_;  // the frame being timed
  DeformStats statsBefore_;
  double uploadMsBefore_ = 0.0;
  long long uploadBytes_ = 0;
  double uploadMs_ = 0.0;
  double fps_ = 0.0;
  SoundFeed sound_;
  EffectsFeed effects_;
  RunReport::Effects effectsEmitted_;
  bool deformEnabled_ = true;
  bool showContacts_ = false;
  bool resultsShown_ = false;
};

}  // namespace crumple::app
