#pragma once
// Private to app: what a race shows and sounds like, wherever its state comes from (a DrawnRace: the
// local simulation, or a network player's snapshots). It draws the source's session and bodies (a
// window's renderer; none headless), moves the camera, writes the HUD, feeds the effects and the
// mixer (a race with physics: they need the world's contacts), and writes the bodies' changes to the
// vertex buffers, counted in the frame profile.
#include "crumple/app/effects_feed.hpp"
#include "crumple/app/report.hpp"
#include "crumple/app/visuals.hpp"
#include "crumple/render/renderer.hpp"
#include "drawn_race.hpp"
#include "frame_profile.hpp"
#include "race_simulation.hpp"
#include "sound_feed.hpp"

#include <optional>
#include <string>
#include <vector>

namespace crumple::app {

class Loop;

// The contact points of the impacts (F3): each shown for a moment as a push line and a cross.
class ContactMarks {
 public:
  void toggle();
  void add(const std::vector<physics::ImpactEvent>& impacts, double now);
  // The lines of the marks still shown at sim time `now`.
  std::vector<render::LineSegment> lines(double now);

 private:
  struct Mark {
    physics::ImpactEvent event;
    double shownUntil = 0.0;  // sim seconds
  };
  std::vector<Mark> marks_;
  bool on_ = false;
};

// The results table's title (the player's finishing place, or the derby's winner) and its lines
// (place, name, time or derby score).
std::string resultsTitle(const game::Session& session);
std::string resultsText(const game::Session& session);

class RaceView : public BodyOutlet {
 public:
  // A renderer when the loop has a window. `options`: the camera, --follow, --colour, effects and
  // shadows; `help`: the keys line at the bottom of the HUD. Both outlive the view.
  RaceView(Loop& loop, const DrawnRace& source, const Options& options, FrameProfile& profile, const char* help);
  ~RaceView() override;

  void uploadChanged(CarBodies& bodies) override;
  void uploadWhole(int car, warp::DeformableBody& body) override;

  // After a simulated frame: contact marks, effects, camera and sound follow it.
  void follow(const SimulatedFrame& frame);
  // The scene as it stands, with a menu (pause, results) over it, if any.
  void draw(const render::HudContent::Menu& menu);
  // Poses of a past moment (instant replay; its bodies drawn already), from a free camera.
  void drawMoment(const RaceMoment& moment, const render::CameraView& view, const std::string& banner);
  void rebuildScene();

  render::Renderer* renderer() { return renderer_ ? &*renderer_ : nullptr; }
  bool windowed() const { return renderer_.has_value(); }
  const render::CameraView& camera() const { return cameraView_; }
  CameraMode cameraMode() const { return camera_.mode(); }
  void cycleCamera() { camera_.cycle(); }
  void toggleContacts() { contacts_.toggle(); }
  // The cars' voices off while the race stands still (pause, instant replay).
  void silence();
  // The report's effects: what was emitted over the run.
  void fill(RunReport& r) const;

 private:
  render::RendererSettings rendererSettings() const;
  void addCarsToScene();
  void feedEffects(const std::vector<physics::ImpactEvent>& impacts, double dt);
  // The cars as the effects see them: the world's with physics, else as drawn and received.
  std::vector<FeedCar> feedCarsNow() const;
  render::HudContent hudContent() const;
  void addRaceLines(render::HudContent& hud, int focus) const;

  Loop& loop_;
  const DrawnRace& source_;
  const Options& options_;
  FrameProfile& profile_;
  const char* help_;
  CameraRig camera_;
  render::CameraView cameraView_;
  std::optional<render::Renderer> renderer_;
  EffectsFeed effects_;
  RunReport::Effects effectsEmitted_;
  SoundFeed sound_;
  ContactMarks contacts_;
};

}  // namespace crumple::app
