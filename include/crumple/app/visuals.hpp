#pragma once
// What the session looks like: track or arena geometry, car poses, camera rig, minimap.
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/options.hpp"
#include "crumple/game/session.hpp"
#include "crumple/render/renderer.hpp"
#include "crumple/render/window.hpp"

namespace crumple::app {

// Ground, road, kerbs, start line, walls and posts (or the arena floor and walls), as static meshes.
std::vector<render::StaticMesh> sceneryFor(const game::Session& session);

render::CarPoses carPoses(const physics::VehicleState& state);

// The window the options ask for (size, vsync).
render::WindowSettings windowSettingsFor(const Options& options);
// Every car of the session, its body as drawn now and its wheels, and the session's scenery, into
// a renderer.
void addScene(render::Renderer& renderer, const model::CarModel& model, const game::Session& session, const CarBodies& bodies,
              float maxDepth);

// Minimap dots of the track (empty for arenas) and of every car.
void fillMinimap(const game::Session& session, render::HudContent& hud);

// Chase, hood, orbit and crash cameras, smoothed where a jump would be jarring.
class CameraRig {
 public:
  explicit CameraRig(CameraMode mode) : mode_(mode) {}
  void cycle();
  CameraMode mode() const { return mode_; }
  render::CameraView update(const game::Session& session, int focusCar, double dt);
  // The same around a car whose state comes from elsewhere (a network snapshot); the crash view,
  // which reads the session's damage, frames that car as the chase view does.
  render::CameraView update(const game::Session& session, const physics::VehicleState& focus, double dt);

 private:
  render::CameraView chase(const game::Session& session, const physics::VehicleState& car, double dt);
  render::CameraView crash(const game::Session& session) const;

  CameraMode mode_;
  bool placed_ = false;
  glm::dvec3 eye_{0.0};
  double orbitAngle_ = 0.6;
};

}  // namespace crumple::app
