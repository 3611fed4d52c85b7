// Soak: the pile-up scenario wired as the headless game wires it (src/app/game.cpp: Session ->
// takeImpacts -> CarBodies -> dirty ranges), run for a long stretch of simulated carnage. Every
// body vertex, normal and physics value stays finite, no vertex goes beyond maxDepth from rest,
// memory stays flat after warm-up, and two runs end in the same state hash.
//
// CI runs 2000 frames (33 s simulated). The long run, about 3 minutes of simulated time:
//   CRUMPLE_SOAK_FRAMES=10000 build/tests/soak/soak_tests
#include "crumple/app/car_bodies.hpp"
#include "crumple/game/session.hpp"
#include "crumple/app/car_setup.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace crumple {
namespace {

constexpr double kFrameSeconds = 1.0 / 60.0;  // one --frames frame
constexpr long kWarmupFrames = 1000;          // RSS is sampled here and at the end
constexpr long kCheckEvery = 50;              // frames between full scans of every body

#if defined(__SANITIZE_ADDRESS__)
// ASan keeps freed blocks in quarantine (up to 256 MB), so RSS grows with churn, not with leaks;
// LeakSanitizer checks leaks in that build instead.
constexpr bool kMeasureRss = false;
#else
constexpr bool kMeasureRss = true;
#endif

long framesToRun() {
  const char* text = std::getenv("CRUMPLE_SOAK_FRAMES");
  if (!text || !*text) return 2000;
  const long frames = std::strtol(text, nullptr, 10);
  return frames > kWarmupFrames ? frames : 2000;
}

// Resident set size from /proc/self/status, kB.
long residentKb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  long value = 0;
  while (status >> key) {
    if (key == "VmRSS:") {
      status >> value;
      return value;
    }
    status.ignore(1 << 12, '\n');
  }
  return -1;
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const physics::Pose& p) {
  return finite(p.position) && std::isfinite(p.rotation.w) && std::isfinite(p.rotation.x) &&
         std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z);
}

// Empty when every value of every car is finite, else what was not.
std::string physicsProblem(const physics::World& world) {
  for (int car = 0; car < world.carCount(); ++car) {
    const physics::VehicleState s = world.car(car);
    bool ok = finite(s.chassis) && finite(s.velocity) && std::isfinite(s.speed) && std::isfinite(s.rpm) &&
              std::isfinite(s.steerAngle);
    for (const physics::Pose& wheel : s.wheels) ok = ok && finite(wheel);
    if (!ok) return "car " + std::to_string(car) + " has a non-finite physics value";
  }
  return "";
}

// Empty when the body is finite and within maxDepth of its rest pose everywhere, else the first fault.
std::string bodyProblem(const warp::DeformableBody& body) {
  const float limit = body.settings().maxDepth * (1.0f + 1e-5f);
  const auto positions = body.positions();
  const auto normals = body.normals();
  const auto rest = body.restPositions();
  for (size_t v = 0; v < positions.size(); ++v) {
    if (!finite(positions[v])) return "position " + std::to_string(v) + " is not finite";
    if (!finite(normals[v])) return "normal " + std::to_string(v) + " is not finite";
    const float depth = glm::length(positions[v] - rest[v]);
    if (!(depth <= limit)) return "vertex " + std::to_string(v) + " is " + std::to_string(depth) + " m from rest";
  }
  return "";
}

struct SoakResult {
  long frames = 0;
  long impactEvents = 0;
  long dents = 0;
  long rejected = 0;
  float maxDisplacement = 0.0f;
  int nanResets = 0;
  int flipResets = 0;
  long rssWarmKb = -1;
  long rssEndKb = -1;
  double seconds = 0.0;
  std::string hash;
};


SoakResult soak(long frames) {
  game::ScenarioSettings scenario;
  scenario.kind = game::ScenarioKind::Pileup;
  // The default car, fitted and set up as the game does it.
  const app::PreparedCar car = app::prepareCar(CRUMPLE_MEDIA_DIR "/car.glb", {});
  scenario.vehicle = app::vehicleSettingsFor(car, scenario.vehicle);
  const crumple::model::CarModel& model = car.model;
  game::Session session(scenario);
  app::CarBodies bodies(model.mesh, session.carCount(), warp::WarpSettings{});
  SoakResult result;
  const auto start = std::chrono::steady_clock::now();
  for (long frame = 1; frame <= frames; ++frame) {
    session.advance(kFrameSeconds);
    const std::vector<physics::ImpactEvent> impacts = session.takeImpacts();
    result.impactEvents += long(impacts.size());
    bodies.apply(impacts, false);
    // The renderer takes these every frame; they must not pile up between frames either.
    for (int car = 0; car < bodies.count(); ++car) bodies.body(car).takeDirtyRanges();

    const std::string physics = physicsProblem(session.world());
    if (!physics.empty()) {
      ADD_FAILURE() << "frame " << frame << ": " << physics;
      break;
    }
    if (frame % kCheckEvery == 0 || frame == frames) {
      std::string problem;
      for (int car = 0; car < bodies.count() && problem.empty(); ++car) {
        problem = bodyProblem(bodies.body(car));
        if (!problem.empty()) problem = "car " + std::to_string(car) + " " + problem;
      }
      if (!problem.empty()) {
        ADD_FAILURE() << "frame " << frame << ": " << problem;
        break;
      }
    }
    if (frame == kWarmupFrames) result.rssWarmKb = residentKb();
    result.frames = frame;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.rssEndKb = residentKb();
  result.dents = bodies.stats().impacts;
  result.rejected = bodies.stats().rejected;
  for (int car = 0; car < bodies.count(); ++car) {
    result.maxDisplacement = std::max(result.maxDisplacement, bodies.body(car).maxDisplacement());
  }
  result.nanResets = session.world().nanResets();
  result.flipResets = session.flipResets();
  result.hash = session.world().stateHash();
  return result;
}

void print(const char* label, const SoakResult& r) {
  std::printf("soak %s: %ld frames in %.1f s, %ld impact events, %ld dents, %ld rejected, max displacement %.4f m, "
              "%d nan resets, %d flip resets, RSS %ld kB at frame %ld -> %ld kB at the end, hash %s\n",
              label, r.frames, r.seconds, r.impactEvents, r.dents, r.rejected, r.maxDisplacement, r.nanResets,
              r.flipResets, r.rssWarmKb, kWarmupFrames, r.rssEndKb, r.hash.c_str());
}

TEST(Soak, PileupStaysFiniteBoundedFlatAndDeterministic) {
  const long frames = framesToRun();
  const SoakResult first = soak(frames);
  print("run 1", first);
  ASSERT_EQ(first.frames, frames);
  // A pile-up that never dents would make every check below vacuous.
  EXPECT_GT(first.dents, 100);
  EXPECT_GT(first.maxDisplacement, 0.05f);
  EXPECT_EQ(first.rejected, 0) << "physics reported impacts with non-finite data";
  EXPECT_EQ(first.nanResets, 0) << "the solver blew up during an ordinary pile-up";
  if (kMeasureRss) {
    ASSERT_GT(first.rssWarmKb, 0);
    // Flat: allocator noise and the bodies' dent bookkeeping (bounded by the vertex count) fit in 4 MB.
    EXPECT_LE(first.rssEndKb - first.rssWarmKb, 4 * 1024) << "memory grew after warm-up";
  }

  const SoakResult second = soak(frames);
  print("run 2", second);
  EXPECT_EQ(first.hash, second.hash);
  EXPECT_EQ(first.impactEvents, second.impactEvents);
  EXPECT_EQ(first.dents, second.dents);
  EXPECT_EQ(first.maxDisplacement, second.maxDisplacement);
}

}  // namespace
}  // namespace crumple
