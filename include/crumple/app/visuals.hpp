#pragma once
// What the session looks like: track or arena geometry, car poses, camera rig, minimap.
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/options.hpp"
#include "crumple/game/session.hpp"
#include "crumple/render/renderer.hpp"
#include "crumple/render/window.hpp"

#include <span>

namespace crumple::app {

// Grass, asphalt with kerbs and lines, start line and gantry, armco walls, posts and a grandstand (or
// the arena floor and walls), as static meshes.
std::vector<render::StaticMesh> sceneryFor(const game::Session& session);
// Trees scattered over the fields, clear of the track.
std::vector<render::TreeVisual> treesFor(const game::Session& session);

render::CarPoses carPoses(const physics::VehicleState& state);
// The same with what its damage shows on the body: parts off or hanging hidden, glass cracked and
// broken, scrapes. Where the pieces lie or swing is not here (a network player is not sent it).
render::CarPoses carPoses(const physics::VehicleState& state, const physics::DamageState& damage);
// The same with the car's torn-off parts: not drawn on the body, drawn where their debris lies
// (a part is the renderer's piece int(kind)).
render::CarPoses carPoses(const physics::World& world, int car, std::span<const physics::PartDebris> debris);

// m:ss.ss, or -:--.-- for no time (0 or less).
std::string formatLapTime(double seconds);
// The HUD's first line: speed and gear of the car the camera follows.
std::string speedText(const physics::VehicleState& car);
// The window the options ask for (size, vsync).
render::WindowSettings windowSettingsFor(const Options& options);
// The session's liveries, one per car.
std::vector<glm::vec3> carPaints(const game::Session& session);
// Every car of the session in its paint, its body as drawn now and its wheels, and the session's
// scenery and trees, into a renderer.
// models: each car's.
void addScene(render::Renderer& renderer, const std::vector<const model::CarModel*>& models, const game::Session& session,
              const CarBodies& bodies, const std::vector<glm::vec3>& paints, float boundsPadding);

// Minimap dots of the track (empty for arenas) and of every car.
void fillMinimap(const game::Session& session, render::HudContent& hud);

// Whether the straight sight line from eye to target passes through a wall or a car other than
// `targetCar` (its lower box and greenhouse). The last metre before the target is not tested: in a
// crash another car touches the zone looked at.
bool sightBlocked(const game::Session& session, int targetCar, const glm::dvec3& eye, const glm::dvec3& target);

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
