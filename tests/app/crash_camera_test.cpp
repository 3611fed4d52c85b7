// The crash camera sees the crash: in every scripted crash, at the end of a 240-frame run, the sight
// line from the camera to the crushed zone it frames passes through no wall and no other car, for
// each built-in body and for bodies of other proportions. Checked by sampling points along the line
// against the boxes, not with the camera's own test.
#include "crumple/app/visuals.hpp"
#include "crumple/game/session.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace crumple::app {
namespace {

bool insideBox(const glm::dvec3& p, const glm::dvec3& centre, const glm::dquat& rotation, const glm::dvec3& half) {
  const glm::dvec3 local = glm::inverse(rotation) * (p - centre);
  return std::abs(local.x) < half.x && std::abs(local.y) < half.y && std::abs(local.z) < half.z;
}

// The first point of eye -> target (but its last metre) inside a wall or another car, described.
std::string firstBlocker(const game::Session& session, int targetCar, const glm::dvec3& eye, const glm::dvec3& target) {
  const double length = glm::distance(eye, target);
  for (int i = 0; i <= 400; ++i) {
    const double along = (length - 1.0) * i / 400.0;
    const glm::dvec3 p = eye + (target - eye) * (along / length);
    for (const physics::StaticBox& wall : session.walls())
      if (insideBox(p, wall.centre, glm::angleAxis(wall.heading, glm::dvec3(0, 1, 0)), wall.halfExtents))
        return "a wall " + std::to_string(along) + " m from the camera";
    for (int c = 0; c < session.carCount(); ++c) {
      if (c == targetCar) continue;
      const physics::VehicleSettings& s = session.world().carSettings(c);
      const physics::VehicleState state = session.world().car(c);
      if (insideBox(p, state.chassis.position, state.chassis.rotation, s.chassisHalfExtents))
        return "car " + std::to_string(c) + " " + std::to_string(along) + " m from the camera";
    }
  }
  return "";
}

// The car whose zone is crushed deepest and that zone's outer face centre (what the view aims at).
int deepestCar(const game::Session& session) {
  const bool twoCars = session.settings().kind != game::ScenarioKind::Wall && session.carCount() > 1;
  int car = 0;
  double deepest = 0.0;
  for (int c = 0; c < (twoCars ? 2 : 1); ++c)
    for (const physics::ZoneCrush& z : session.world().damage(c).zones)
      if (z.deepest() > deepest) deepest = z.deepest(), car = c;
  return car;
}

physics::VehicleSettings proportioned(double length, double width, double height) {
  physics::VehicleSettings s;
  s.chassisHalfExtents = {width / 2.0, height / 4.0, length / 2.0};
  s.cabinHalfExtents = {0.75 * width / 2.0, height / 8.0, length / 4.5};
  s.cabinOffset = {0.0, height * 0.37, -length * 0.07};
  s.centreOfMassDrop = 0.8 * s.chassisHalfExtents.y;
  return s;
}

TEST(CrashCamera, SeesTheCrushedZoneInEveryScriptedCrash) {
  using game::ScenarioKind;
  const physics::VehicleSettings bodies[] = {physics::VehicleSettings{}, proportioned(3.0, 1.6, 1.5), proportioned(6.0, 2.4, 1.2)};
  int views = 0;
  for (const physics::VehicleSettings& body : bodies) {
    for (ScenarioKind kind : {ScenarioKind::Headon, ScenarioKind::Wall, ScenarioKind::Tbone, ScenarioKind::Rear,
                              ScenarioKind::Swipe, ScenarioKind::Pull}) {
      game::ScenarioSettings settings;
      settings.kind = kind;
      settings.seed = 4;
      settings.vehicle = body;
      game::Session session(settings);
      CameraRig rig(CameraMode::Crash);
      for (int frame = 0; frame < 240; ++frame) session.advance(1.0 / 60.0);
      const render::CameraView view = rig.update(session, 0, 1.0 / 60.0);
      const int car = deepestCar(session);
      double crushed = 0.0;
      for (const physics::ZoneCrush& z : session.world().damage(car).zones) crushed = std::max(crushed, z.deepest());
      ASSERT_GT(crushed, 0.02) << game::scenarioName(kind) << ": nothing crushed, so nothing to frame";
      const std::string blocker = firstBlocker(session, car, glm::dvec3(view.eye), glm::dvec3(view.target));
      EXPECT_EQ(blocker, "") << game::scenarioName(kind) << ", body " << body.chassisHalfExtents.z * 2.0 << " m long";
      EXPECT_FALSE(sightBlocked(session, car, glm::dvec3(view.eye), glm::dvec3(view.target)));
      ++views;
    }
  }
  EXPECT_EQ(views, 18);
}

}  // namespace
}  // namespace crumple::app
