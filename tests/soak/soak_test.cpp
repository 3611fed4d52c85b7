// Soak: the pile-up scenario wired as the windowed game wires it (src/app/race_simulation.cpp: Session ->
// damage state -> CarBodies' crush redraws handed to the helper thread, then settled -> dirty
// ranges), run for a long stretch of simulated carnage. Every body vertex, normal and physics value
// stays finite, no triangle edge stretches past the contract's bound, every body ends equal to a
// fresh redraw of its final damage state (the redraws of what changed never drift), memory stays
// flat after warm-up, and two runs end in the same state and bodies.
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
#include <thread>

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

// The contract's bound on spikes: deform.max_edge_stretch <= 3 (docs/CONTRACT.md).
constexpr float kMaxEdgeStretch = 3.0f;

// Empty when the body is finite and no edge stretched past the bound, else the first fault.
std::string bodyProblem(const warp::DeformableBody& body) {
  const auto positions = body.positions();
  const auto normals = body.normals();
  for (size_t v = 0; v < positions.size(); ++v) {
    if (!finite(positions[v])) return "position " + std::to_string(v) + " is not finite";
    if (!finite(normals[v])) return "normal " + std::to_string(v) + " is not finite";
  }
  const float stretch = body.maxEdgeStretch();
  if (!(stretch <= kMaxEdgeStretch)) return "an edge stretched " + std::to_string(stretch) + " times its rest length";
  return "";
}

// Empty when the soaked body equals one drawn at once from the same damage state, else how many
// vertices differ.
std::string driftProblem(const warp::SurfaceMesh& mesh, const warp::DeformableBody& soaked,
                         const physics::DamageState& damage) {
  app::CarBodies fresh(mesh, 1, warp::WarpSettings{});
  fresh.drawDamage(0, damage, false);
  const auto a = soaked.positions();
  const auto b = fresh.body(0).positions();
  size_t differ = 0;
  for (size_t v = 0; v < a.size(); ++v) differ += a[v] == b[v] ? 0 : 1;
  return differ == 0 ? "" : std::to_string(differ) + " vertices differ from a fresh redraw of the same damage";
}

struct SoakResult {
  long frames = 0;
  long impactEvents = 0;
  long redraws = 0;
  double helperCpuMs = 0.0;  // CPU time the helper thread spent on the redraws handed to it
  float maxDisplacement = 0.0f;
  int nanResets = 0;
  int flipResets = 0;
  long rssWarmKb = -1;
  long rssEndKb = -1;
  double seconds = 0.0;
  std::string hash;
  std::vector<uint64_t> bodyHashes;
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
    // As a drawn frame does it: the redraws go to the helper, the caller settles them after its own
    // work (here none), then the renderer takes the dirty ranges, which must not pile up either.
    bodies.beginDrawDamage(session.world(), false);
    bodies.finishDrawDamage();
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
  result.redraws = bodies.stats().impacts;
  result.helperCpuMs = bodies.stats().helperCpuMs;
  for (int car = 0; car < bodies.count(); ++car) {
    const warp::DeformableBody& body = bodies.body(car);
    result.maxDisplacement = std::max(result.maxDisplacement, body.maxDisplacement());
    result.bodyHashes.push_back(app::bodyHash(body));
    const std::string drift = driftProblem(model.mesh, body, session.world().damage(car));
    if (!drift.empty()) ADD_FAILURE() << "car " << car << ": " << drift;
  }
  result.nanResets = session.world().nanResets();
  result.flipResets = session.flipResets();
  result.hash = session.world().stateHash();
  return result;
}

void print(const char* label, const SoakResult& r) {
  std::printf("soak %s: %ld frames in %.1f s, %ld impact events, %ld crush redraws, max displacement %.4f m, "
              "%d nan resets, %d flip resets, RSS %ld kB at frame %ld -> %ld kB at the end, hash %s\n",
              label, r.frames, r.seconds, r.impactEvents, r.redraws, r.maxDisplacement, r.nanResets,
              r.flipResets, r.rssWarmKb, kWarmupFrames, r.rssEndKb, r.hash.c_str());
}

TEST(Soak, PileupStaysFiniteBoundedFlatAndDeterministic) {
  const long frames = framesToRun();
  const SoakResult first = soak(frames);
  print("run 1", first);
  ASSERT_EQ(first.frames, frames);
  // A pile-up that never dents would make every check below vacuous.
  EXPECT_GT(first.redraws, 50);
  EXPECT_GT(first.maxDisplacement, 0.05f);
  EXPECT_EQ(first.nanResets, 0) << "the solver blew up during an ordinary pile-up";
  // With more than one CPU the game hands its redraws to a helper thread: so does the soak.
  if (std::thread::hardware_concurrency() > 1) {
    EXPECT_GT(first.helperCpuMs, 0.0) << "no redraw ran on the helper thread";
  }
  if (kMeasureRss) {
    ASSERT_GT(first.rssWarmKb, 0);
    // Flat: allocator noise and the bodies' dent bookkeeping (bounded by the vertex count) fit in 4 MB.
    EXPECT_LE(first.rssEndKb - first.rssWarmKb, 4 * 1024) << "memory grew after warm-up";
  }

  const SoakResult second = soak(frames);
  print("run 2", second);
  EXPECT_EQ(first.hash, second.hash);
  EXPECT_EQ(first.impactEvents, second.impactEvents);
  EXPECT_EQ(first.redraws, second.redraws);
  EXPECT_EQ(first.bodyHashes, second.bodyHashes);
}

}  // namespace
}  // namespace crumple
