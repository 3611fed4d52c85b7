// Runtime faults end to end: physics event -> app::CarBodies -> warp body -> report. Each bad value
// is counted, ignored or clamped, and none reaches a vertex, a normal or the JSON report as NaN. The
// whole-crash tests drive the path the game ships (damage state -> crush redraws on the helper
// thread); the event tests drive the paper's dent per contact (--mode paper).
// The warp module's own checks of bad impacts are in tests/warp/bad_input_test.cpp and the
// physics NaN recovery in tests/physics/world_test.cpp; these tests cover the wiring between them.
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/report.hpp"
#include "crumple/game/session.hpp"
#include "crumple/app/car_setup.hpp"
#include "finite.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

namespace crumple {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFrameSeconds = 1.0 / 60.0;

const warp::SurfaceMesh& carMesh() {
  static const warp::SurfaceMesh mesh = [] {
    return app::prepareCar(CRUMPLE_MEDIA_DIR "/car.glb", {}).model.mesh;
  }();
  return mesh;
}

// The settings of --mode paper, whose bodies CarBodies::apply dents event by event.
warp::WarpSettings paperSettings() {
  warp::WarpSettings s;
  s.mode = warp::Mode::Paper;
  return s;
}

// Every position and normal finite, and within |T| of rest: as far as one paper dent moves a vertex.
void expectSound(const warp::DeformableBody& body) {
  const float limit = glm::length(body.settings().tolerance) * (1.0f + 1e-5f);
  size_t bad = 0;
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    const bool ok = finite(body.positions()[v]) && finite(body.normals()[v]) &&
                    glm::length(body.positions()[v] - body.restPositions()[v]) <= limit;
    bad += ok ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u) << "vertices non-finite or beyond one dent's reach";
  EXPECT_TRUE(std::isfinite(body.maxDisplacement()));
  EXPECT_TRUE(finite(body.dentCentroid()));
}

// What the game's crush drawing must keep, whatever physics went through: every position and normal
// finite, and no edge stretched past the contract's bound (deform.max_edge_stretch <= 3).
void expectSoundCrush(const warp::DeformableBody& body) {
  size_t bad = 0;
  for (size_t v = 0; v < body.vertexCount(); ++v) bad += finite(body.positions()[v]) && finite(body.normals()[v]) ? 0 : 1;
  EXPECT_EQ(bad, 0u) << "vertices non-finite";
  EXPECT_LE(body.maxEdgeStretch(), 3.0f);
  EXPECT_TRUE(std::isfinite(body.maxDisplacement()));
}

// One drawn frame's deformation, as the windowed game does it: the crush redraws handed to the
// helper thread, then settled.
void drawFrame(app::CarBodies& bodies, const physics::World& world) {
  bodies.beginDrawDamage(world, false);
  bodies.finishDrawDamage();
}

// With more than one CPU some of those redraws ran on the helper thread, as in the game.
void expectHelperDrew(const app::CarBodies& bodies) {
  if (std::thread::hardware_concurrency() > 1) {
    EXPECT_GT(bodies.stats().helperCpuMs, 0.0) << "no redraw ran on the helper thread";
  }
}

bool atRest(const warp::DeformableBody& body) {
  return std::equal(body.positions().begin(), body.positions().end(), body.restPositions().begin());
}

// A hit on the middle of the nose, as physics reports it for car 0 (car-local, pushed backwards).
physics::ImpactEvent noseHit(double impulse) {
  const warp::SurfaceMesh& mesh = carMesh();
  float nose = -1e9f, low = 1e9f, high = -1e9f;
  for (const glm::vec3& p : mesh.positions) {
    nose = std::max(nose, p.z);
    low = std::min(low, p.y);
    high = std::max(high, p.y);
  }
  physics::ImpactEvent event;
  event.car = 0;
  event.other = 1;
  event.localPoint = glm::dvec3(0.0, 0.5 * (low + high), nose);
  event.localNormal = glm::dvec3(0.0, 0.0, -1.0);
  event.worldPoint = event.localPoint;
  event.worldNormal = event.localNormal;
  event.impulse = impulse;
  event.relativeSpeed = 10.0;
  return event;
}

// The report the game writes, from these bodies; every number in it must be finite (nlohmann
// writes NaN and Inf as null). drift_deg is null by design outside the pull scenario.
void expectFiniteReport(const app::CarBodies& bodies) {
  app::RunReport report;
  report.deformImpacts = bodies.stats().impacts;
  report.verticesMoved = bodies.stats().verticesMoved;
  report.rejectedImpacts = bodies.stats().rejected;
  report.deformCpuMs = bodies.stats().cpuMs;
  for (int car = 0; car < bodies.count(); ++car) {
    app::CarReport c;
    c.vertices = long(bodies.body(car).vertexCount());
    c.maxDisplacement = bodies.body(car).maxDisplacement();
    c.dentCentroid = glm::dvec3(bodies.body(car).dentCentroid());
    report.cars.push_back(c);
  }
  const nlohmann::json json = nlohmann::json::parse(app::toJson(report));
  std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& j) {
    EXPECT_FALSE(j.is_null()) << "a NaN or Inf reached the report: " << json.dump();
    if (j.is_number_float()) {
      EXPECT_TRUE(std::isfinite(j.get<double>()));
    }
    if (j.is_object()) {
      for (const auto& [key, child] : j.items())
        if (key != "drift_deg") walk(child);
    } else if (j.is_array()) {
      for (const nlohmann::json& child : j) walk(child);
    }
  };
  walk(json);
}

TEST(Faults, NonFiniteEventsAreRejectedCountedAndLeaveTheBodyAtRest) {
  app::CarBodies bodies(carMesh(), 2, paperSettings());
  std::vector<physics::ImpactEvent> events;
  for (int field = 0; field < 6; ++field) {
    physics::ImpactEvent e = noseHit(8000.0);
    switch (field) {
      case 0: e.localPoint.x = kNaN; break;
      case 1: e.localPoint.z = kInf; break;
      case 2: e.localNormal.y = kNaN; break;
      case 3: e.localNormal.z = -kInf; break;
      case 4: e.impulse = kNaN; break;
      case 5: e.impulse = kInf; break;
    }
    events.push_back(e);
  }
  bodies.apply(events, false);
  bodies.apply(events, true);
  EXPECT_EQ(bodies.stats().rejected, 12);
  EXPECT_EQ(bodies.stats().impacts, 0);
  EXPECT_TRUE(atRest(bodies.body(0)));
  EXPECT_TRUE(bodies.body(0).takeDirtyRanges().empty());
  expectFiniteReport(bodies);
}

TEST(Faults, NaNInThePhysicsNeverReachesAnEventOrABody) {
  game::ScenarioSettings scenario;
  scenario.kind = game::ScenarioKind::Headon;
  game::Session session(scenario);
  app::CarBodies bodies(carMesh(), session.carCount(), warp::WarpSettings{});
  long events = 0;
  int corrupted = 0;
  for (int frame = 0; frame < 300; ++frame) {
    // The solver blowing up on the approach (the car stops and drives on) and among the wrecks
    // after the crash; a blown-up car stops where it was, so corrupting more often would stop the
    // crash from happening at all.
    if (frame == 10 || frame == 30 || frame == 240 || frame == 260) {
      session.world().debugCorruptCar(frame % 20 == 10 ? 0 : 1);
      ++corrupted;
    }
    session.advance(kFrameSeconds);
    const std::vector<physics::ImpactEvent> impacts = session.takeImpacts();
    for (const physics::ImpactEvent& e : impacts) {
      EXPECT_TRUE(finite(e.localPoint) && finite(e.localNormal) && std::isfinite(e.impulse)) << "frame " << frame;
    }
    events += long(impacts.size());
    drawFrame(bodies, session.world());
    for (int car = 0; car < session.carCount(); ++car) {
      EXPECT_TRUE(finite(session.world().car(car).chassis.position)) << "frame " << frame;
    }
  }
  EXPECT_EQ(session.world().nanResets(), corrupted);
  EXPECT_EQ(bodies.stats().rejected, 0);
  EXPECT_GT(bodies.stats().impacts, 0) << "the crash was never drawn";
  for (int car = 0; car < bodies.count(); ++car) expectSoundCrush(bodies.body(car));
  expectHelperDrew(bodies);
  expectFiniteReport(bodies);
  RecordProperty("impact_events", int(events));
}

// The paper's displacement has no impulse term: a solver spike dents as an ordinary hit does.
TEST(Faults, HugeImpulsesDentAsAnOrdinaryHitAndBeyondFloatAreRejected) {
  app::CarBodies bodies(carMesh(), 2, paperSettings());
  bodies.apply({noseHit(1e12)}, false);
  physics::ImpactEvent ordinary = noseHit(8000.0);
  ordinary.car = 1;
  bodies.apply({ordinary}, false);
  EXPECT_EQ(bodies.stats().impacts, 2);
  EXPECT_GT(bodies.body(0).maxDisplacement(), 0.0f);
  EXPECT_TRUE(std::equal(bodies.body(0).positions().begin(), bodies.body(0).positions().end(),
                         bodies.body(1).positions().begin()));
  // One beyond float range becomes Inf and is rejected.
  bodies.apply({noseHit(1e300)}, false);
  EXPECT_EQ(bodies.stats().rejected, 1);
  expectSound(bodies.body(0));
  expectFiniteReport(bodies);
}

TEST(Faults, ContactsFarOutsideOrBesideTheBodyMoveNothing) {
  app::CarBodies bodies(carMesh(), 1, paperSettings());
  const warp::Bounds bounds = bodies.body(0).bounds();
  std::vector<physics::ImpactEvent> events;
  for (const glm::dvec3& point : {glm::dvec3(0.0, 0.0, 1e4), glm::dvec3(-1e30, 2e30, 0.0),
                                  // Just clear of the roof and of the flank: the zone holds no vertex.
                                  glm::dvec3(0.0, bounds.max.y + 0.5, 0.0), glm::dvec3(bounds.max.x + 0.3, 0.0, 0.0)}) {
    physics::ImpactEvent e = noseHit(20000.0);
    e.localPoint = point;
    events.push_back(e);
  }
  bodies.apply(events, false);
  bodies.apply(events, true);
  EXPECT_EQ(bodies.stats().impacts, 0);
  EXPECT_EQ(bodies.stats().rejected, 0);
  EXPECT_TRUE(atRest(bodies.body(0)));
  // A point beyond float range is Inf in the car's float frame: rejected, not searched for.
  physics::ImpactEvent beyond = noseHit(20000.0);
  beyond.localPoint.z = 1e39;
  bodies.apply({beyond}, false);
  EXPECT_EQ(bodies.stats().rejected, 1);
  EXPECT_TRUE(atRest(bodies.body(0)));
  expectFiniteReport(bodies);
}

TEST(Faults, ZeroLengthDirectionIsRejectedAndCounted) {
  app::CarBodies bodies(carMesh(), 1, paperSettings());
  physics::ImpactEvent zero = noseHit(20000.0);
  zero.localNormal = glm::dvec3(0.0);
  // Non-zero as a double, zero once it is a float.
  physics::ImpactEvent underflow = noseHit(20000.0);
  underflow.localNormal = glm::dvec3(0.0, 0.0, -1e-300);
  bodies.apply({zero, underflow}, false);
  bodies.apply({zero, underflow}, true);
  EXPECT_EQ(bodies.stats().rejected, 4);
  EXPECT_TRUE(atRest(bodies.body(0)));
  // A short direction (well above the warp module's 1e-12 floor) is normalised and dents like a unit one.
  physics::ImpactEvent tiny = noseHit(20000.0);
  tiny.localNormal = glm::dvec3(0.0, 0.0, -1e-6);
  bodies.apply({tiny}, false);
  EXPECT_EQ(bodies.stats().impacts, 1);
  expectSound(bodies.body(0));
  expectFiniteReport(bodies);
}

TEST(Faults, HeadonAtTheHighestSpeedStaysFiniteAndBounded) {
  game::ScenarioSettings scenario;
  scenario.kind = game::ScenarioKind::Headon;
  scenario.speed = 200.0;  // m/s closing, the most a scenario accepts: impulses far above referenceImpulse
  game::Session session(scenario);
  app::CarBodies bodies(carMesh(), session.carCount(), warp::WarpSettings{});
  double largest = 0.0;
  for (int frame = 0; frame < 180; ++frame) {
    session.advance(kFrameSeconds);
    const std::vector<physics::ImpactEvent> impacts = session.takeImpacts();
    for (const physics::ImpactEvent& e : impacts) largest = std::max(largest, e.impulse);
    drawFrame(bodies, session.world());
  }
  EXPECT_GT(largest, 1e4) << "the crash did not happen";
  EXPECT_GT(bodies.stats().impacts, 0);
  EXPECT_EQ(bodies.stats().rejected, 0);
  for (int car = 0; car < bodies.count(); ++car) expectSoundCrush(bodies.body(car));
  expectHelperDrew(bodies);
  expectFiniteReport(bodies);
}

}  // namespace
}  // namespace crumple
