// Physics tests: everything runs on simulated time (fixed steps), so every figure is reproducible.
#include "crumple/physics/world.hpp"
#include "wall_crash.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <array>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <numbers>

namespace crumple::physics {
namespace {

int steps(const World& w, double seconds) { return static_cast<int>(std::lround(seconds / w.stepSeconds())); }

glm::dvec3 forwardOf(const VehicleState& s) { return s.chassis.rotation * glm::dvec3{0, 0, 1}; }
glm::dvec3 upOf(const VehicleState& s) { return s.chassis.rotation * glm::dvec3{0, 1, 0}; }
double headingOf(const VehicleState& s) {
  const glm::dvec3 f = forwardOf(s);
  return std::atan2(f.x, f.z);
}

bool finite(const VehicleState& s) {
  const auto ok = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  bool all = ok(s.chassis.position) && ok(s.velocity) && std::isfinite(s.speed);
  for (const Pose& p : s.wheels) all = all && ok(p.position);
  return all;
}

// Two cars facing each other on the z axis, front bumpers 10 m apart, each at half the closing speed.
struct HeadOn {
  World world;
  std::vector<ImpactEvent> events;

  explicit HeadOn(double closingSpeed) {
    const VehicleSettings car;
    const double gap = 10.0 + 2.0 * car.chassisHalfExtents.z;
    world.addCar(car, {0, 0, -gap / 2}, 0.0);
    world.addCar(car, {0, 0, gap / 2}, kPi);
    run(world, 0.5);  // settle on the suspension
    world.setCarSpeed(0, closingSpeed / 2);
    world.setCarSpeed(1, closingSpeed / 2);
    for (int i = 0, n = steps(world, 2.0); i < n; ++i) {
      world.step();
      for (const ImpactEvent& e : world.takeImpacts()) events.push_back(e);
    }
  }

  double totalImpulse(int car) const {
    double sum = 0;
    for (const ImpactEvent& e : events) sum += e.car == car ? e.impulse : 0.0;
    return sum;
  }
  double firstImpulse(int car) const {
    double sum = 0;
    const uint64_t first = events.empty() ? 0 : events.front().step;
    for (const ImpactEvent& e : events) sum += e.car == car && e.step == first ? e.impulse : 0.0;
    return sum;
  }
};

TEST(Vehicle, SettlesAtItsRideHeightWithoutCreeping) {
  World w;
  const VehicleSettings car;
  w.addCar(car, {3, 0, 4}, 0.3);
  run(w, 3.0);
  const VehicleState s = w.car(0);
  EXPECT_NEAR(s.chassis.position.y, car.chassisCentreHeight, 0.03);
  EXPECT_NEAR(s.chassis.position.x, 3.0, 0.02);
  EXPECT_NEAR(s.chassis.position.z, 4.0, 0.02);
  EXPECT_NEAR(headingOf(s), 0.3, 1e-3);
  EXPECT_GT(upOf(s).y, 0.999);
  EXPECT_LT(glm::length(s.velocity), 0.01);
}

TEST(Vehicle, FullThrottleReachesPlausibleTopSpeedGoingForward) {
  World w;
  w.addCar({}, {0, 0, 0}, 0.0);
  w.setInput(0, {.throttle = 1.0});
  double to100 = -1.0;
  int maxGear = 1;
  double top = 0.0;
  for (int i = 0, n = steps(w, 50.0); i < n; ++i) {
    w.step();
    const VehicleState s = w.car(0);
    if (to100 < 0 && s.speed >= 100.0 / 3.6) to100 = (i + 1) * w.stepSeconds();
    maxGear = std::max(maxGear, s.gear);
    top = std::max(top, s.speed);
  }
  const VehicleState s = w.car(0);
  std::printf("[ measured ] 0-100 km/h %.2f s, top speed %.1f m/s (%.0f km/h) in gear %d, rpm %.0f\n", to100, top, top * 3.6, s.gear,
              s.rpm);
  EXPECT_GT(s.chassis.position.z, 1000.0);          // heading 0 drives along +Z
  EXPECT_LT(std::abs(s.chassis.position.x), 5.0);   // and straight
  EXPECT_GE(to100, 4.0);
  EXPECT_LE(to100, 7.0);
  EXPECT_GE(top, 55.0);
  EXPECT_LE(top, 75.0);
  EXPECT_EQ(maxGear, static_cast<int>(w.carSettings(0).gearbox.ratios.size()));
  EXPECT_EQ(w.nanResets(), 0);
}

TEST(Vehicle, BrakingFrom30StopsWithinPlausibleDistance) {
  World w;
  w.addCar({}, {0, 0, 0}, 0.0);
  run(w, 0.5);
  w.setCarSpeed(0, 30.0);
  const double z0 = w.car(0).chassis.position.z;
  w.setInput(0, {.brake = 1.0});
  double distance = -1.0;
  double time = 0.0;
  for (int i = 0, n = steps(w, 10.0); i < n && distance < 0; ++i) {
    w.step();
    if (w.car(0).speed < 0.1) {
      distance = w.car(0).chassis.position.z - z0;
      time = (i + 1) * w.stepSeconds();
    }
  }
  std::printf("[ measured ] braking 30 m/s -> 0: %.1f m in %.2f s\n", distance, time);
  EXPECT_GT(distance, 20.0);
  EXPECT_LT(distance, 80.0);
  EXPECT_LT(std::abs(w.car(0).chassis.position.x), 1.0);
}

TEST(Vehicle, BrakeHeldAtStandstillBacksOut) {
  World w;
  w.addCar({}, {0, 0, 0}, 0.0);
  run(w, 0.5);
  w.setInput(0, {.brake = 1.0});
  run(w, 2.0);
  const VehicleState s = w.car(0);
  EXPECT_EQ(s.gear, -1);
  EXPECT_LT(s.speed, -2.0);
  EXPECT_LT(s.chassis.position.z, -1.0);
  // Throttle brakes the reversing car, then first gear takes it forward again.
  w.setInput(0, {.throttle = 1.0});
  run(w, 3.0);
  EXPECT_EQ(w.car(0).gear > 0, true);
  EXPECT_GT(w.car(0).speed, 2.0);
}

TEST(Vehicle, SteeringLeftTurnsLeft) {
  World w;
  w.addCar({}, {0, 0, 0}, 0.0);
  run(w, 0.5);
  w.setCarSpeed(0, 15.0);
  w.setInput(0, {.throttle = 0.3, .steer = 1.0});
  run(w, 1.5);
  const VehicleState s = w.car(0);
  std::printf("[ measured ] steer left 1.5 s from 15 m/s: heading %.2f rad, x %.1f m, z %.1f m, steer %.3f rad\n", headingOf(s),
              s.chassis.position.x, s.chassis.position.z, s.steerAngle);
  EXPECT_GT(s.steerAngle, 0.0);
  EXPECT_GT(headingOf(s), 0.3);
  EXPECT_GT(s.chassis.position.x, 2.0);  // +X is the car's left
  EXPECT_GT(upOf(s).y, 0.95);            // and it stays on its wheels
}

// Full-throttle slaloms at racing speeds: the car may slide, it must not roll or spin out.
TEST(Vehicle, HighSpeedSlalomStaysOnItsWheels) {
  for (const auto& [speed, amplitude, radPerSecond] : {std::array{45.0, 1.0, 2.0}, std::array{60.0, 1.0, 3.5}, std::array{60.0, 0.6, 2.0},
                                                       std::array{30.0, 1.0, 4.0}}) {
    World w;
    w.addCar({}, {0, 0, 0}, 0.0);
    run(w, 0.5);
    w.setCarSpeed(0, speed);
    double lowestUp = 1.0;
    double worstSlip = 0.0;
    for (int i = 0, n = steps(w, 5.0); i < n; ++i) {
      w.setInput(0, {.throttle = 1.0, .steer = amplitude * std::sin(radPerSecond * i * w.stepSeconds())});
      w.step();
      const VehicleState s = w.car(0);
      lowestUp = std::min(lowestUp, upOf(s).y);
      worstSlip = std::max(worstSlip, std::abs(glm::dot(s.velocity, s.chassis.rotation * glm::dvec3{1, 0, 0})) / glm::length(s.velocity));
    }
    std::printf("[ measured ] slalom %.0f m/s, steer %.1f at %.1f rad/s: lowest up.y %.2f, worst sideways/speed %.2f\n", speed,
                amplitude, radPerSecond, lowestUp, worstSlip);
    EXPECT_GT(lowestUp, 0.9);
    EXPECT_LT(worstSlip, 0.7);  // slides of up to ~45 degrees are allowed, a spin goes past 90
    EXPECT_GT(w.car(0).speed, 0.5 * speed);
  }
}

TEST(Vehicle, SteeringLimitShrinksWithSpeed) {
  World slow, fast;
  for (World* w : {&slow, &fast}) {
    w->addCar({}, {0, 0, 0}, 0.0);
    run(*w, 0.5);
  }
  fast.setCarSpeed(0, 50.0);
  for (World* w : {&slow, &fast}) w->setInput(0, {.steer = 1.0});
  run(slow, 0.05);
  EXPECT_NEAR(slow.car(0).steerAngle, 0.05 * slow.carSettings(0).steering.rate, 1e-9);  // rate limited
  run(slow, 0.5);
  run(fast, 0.55);
  EXPECT_NEAR(slow.car(0).steerAngle, slow.carSettings(0).steering.maxAngle, 1e-3);
  EXPECT_NEAR(fast.car(0).steerAngle, fast.carSettings(0).steering.angleAtSpeed, 0.02);
}

TEST(Impacts, HeadOnGivesOpposedEventsOnBothCarsGrowingWithSpeed) {
  const HeadOn slow(10.0);
  const HeadOn fast(25.0);
  for (const HeadOn* h : {&slow, &fast}) {
    ASSERT_FALSE(h->events.empty());
    bool seen[2] = {false, false};
    const uint64_t first = h->events.front().step;
    glm::dvec3 normalSum[2] = {glm::dvec3{0.0}, glm::dvec3{0.0}};
    for (const ImpactEvent& e : h->events) {
      ASSERT_TRUE(e.car == 0 || e.car == 1);
      EXPECT_EQ(e.other, 1 - e.car);
      EXPECT_GE(e.impulse, WorldSettings{}.minEventImpulse);
      EXPECT_NEAR(glm::length(e.worldNormal), 1.0, 1e-9);
      if (e.step != first) continue;
      seen[e.car] = true;
      normalSum[e.car] += e.worldNormal;
      // Both are hit on the front, pushed backwards (into the body).
      EXPECT_GT(e.localPoint.z, 1.5);
      EXPECT_LT(e.localNormal.z, -0.9);
    }
    EXPECT_TRUE(seen[0] && seen[1]);
    EXPECT_LT(glm::dot(glm::normalize(normalSum[0]), glm::normalize(normalSum[1])), -0.99);
    EXPECT_LT(normalSum[0].z, 0.0);  // car 0 faces +Z and is pushed back along -Z
  }
  std::printf("[ measured ] head-on first-contact impulse per car: %.0f N*s at 10 m/s, %.0f N*s at 25 m/s; all events %.0f / %.0f N*s\n",
              slow.firstImpulse(0), fast.firstImpulse(0), slow.totalImpulse(0), fast.totalImpulse(0));
  EXPECT_GT(fast.firstImpulse(0), 2.0 * slow.firstImpulse(0));
  EXPECT_NEAR(slow.firstImpulse(0), slow.firstImpulse(1), 1e-6 * slow.firstImpulse(0));
  // A perfectly inelastic pair at 10 m/s: reduced mass * closing speed.
  const double reduced = 0.5 * (VehicleSettings{}.mass + 4 * VehicleSettings{}.wheelMass);
  EXPECT_NEAR(slow.firstImpulse(0), reduced * 10.0, 0.15 * reduced * 10.0);
}

TEST(Impacts, PairCooldownSpacesReports) {
  const HeadOn h(25.0);
  const auto cooldownSteps = static_cast<uint64_t>(std::ceil(WorldSettings{}.pairCooldown * WorldSettings{}.stepHz - 1e-9));
  for (int car = 0; car < 2; ++car) {
    uint64_t last = 0;
    bool any = false;
    for (const ImpactEvent& e : h.events) {
      if (e.car != car || e.step == last) continue;
      if (any) {
        EXPECT_GE(e.step - last, cooldownSteps);
      }
      last = e.step;
      any = true;
    }
  }
}

TEST(Impacts, WallHitReportsOnlyThatCar) {
  World w;
  const VehicleSettings car;
  w.addWall({.centre = {0, 1, 20}, .halfExtents = {10, 1, 0.5}, .heading = 0.0});
  w.addCar(car, {0, 0, 0}, 0.0);
  w.addCar(car, {6, 0, 0}, kPi);  // a bystander facing away
  run(w, 0.5);
  w.setCarSpeed(0, 20.0);
  std::vector<ImpactEvent> events;
  for (int i = 0, n = steps(w, 2.0); i < n; ++i) {
    w.step();
    for (const ImpactEvent& e : w.takeImpacts()) events.push_back(e);
  }
  ASSERT_FALSE(events.empty());
  const uint64_t first = events.front().step;
  double impulse = 0;
  for (const ImpactEvent& e : events) {
    EXPECT_EQ(e.car, 0);
    EXPECT_EQ(e.other, -1);
    if (e.step != first) continue;
    impulse += e.impulse;
    EXPECT_GT(e.localPoint.z, 1.5);     // front of the car
    EXPECT_LT(e.worldNormal.z, -0.9);   // pushed back, away from the wall
    EXPECT_NEAR(e.relativeSpeed, 20.0, 2.0);
  }
  std::printf("[ measured ] wall hit at 20 m/s: first-contact impulse %.0f N*s\n", impulse);
  EXPECT_NEAR(impulse, (car.mass + 4 * car.wheelMass) * 20.0, 0.15 * car.mass * 20.0);
}

TEST(Impacts, PushingAgainstAWallIsNotAnImpact) {
  World w;
  const VehicleSettings car;
  w.addWall({.centre = {0, 1, 8}, .halfExtents = {10, 1, 0.5}});
  w.addCar(car, {0, 0, 7.5 - car.chassisHalfExtents.z - 0.002}, 0.0);  // bumper touching the wall
  run(w, 0.5);
  w.setInput(0, {.throttle = 0.6});
  run(w, 3.0);
  EXPECT_TRUE(w.takeImpacts().empty());
  EXPECT_LT(w.car(0).chassis.position.z, 7.5 - car.chassisHalfExtents.z + 0.05);
}

// Two cars, one steering into the other's path: a script with driving, steering and a crash.
void scriptedScene(World& w, double steer) {
  w.addWall({.centre = {0, 1, 60}, .halfExtents = {30, 1, 0.5}, .heading = 0.1});
  w.addCar({}, {-2, 0, 0}, 0.0);
  w.addCar({}, {3, 0, 40}, kPi);
  w.setInput(0, {.throttle = 1.0, .steer = steer});
  w.setInput(1, {.throttle = 0.8, .steer = -0.2});
}

TEST(Determinism, IdenticalRunsHashIdenticallyEveryStep) {
  World a, b;
  scriptedScene(a, 0.1);
  scriptedScene(b, 0.1);
  size_t impactsA = 0, impactsB = 0;
  for (int i = 0, n = steps(a, 6.0); i < n; ++i) {
    a.step();
    b.step();
    ASSERT_EQ(a.stateHash(), b.stateHash()) << "step " << i;
    const auto ea = a.takeImpacts();
    const auto eb = b.takeImpacts();
    ASSERT_EQ(ea.size(), eb.size());
    for (size_t k = 0; k < ea.size(); ++k) ASSERT_EQ(ea[k].impulse, eb[k].impulse);
    impactsA += ea.size();
    impactsB += eb.size();
  }
  EXPECT_GT(impactsA, 0u);  // the script does crash
  std::printf("[ measured ] scripted scene: %zu impacts, final hash %s\n", impactsA, a.stateHash().c_str());
}

// FNV-1a 64 of raw bytes, written out here from its definition (offset basis, prime), as hex.
struct Fnv1a {
  uint64_t hash = 14695981039346656037ull;
  void mixBytes(const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  }
  void mix(const double* values, int count) { mixBytes(values, size_t(count) * sizeof(double)); }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
  }
};

TEST(Determinism, StateHashIsFnv1aOfTheStateAsDocumented) {
  // Nothing mixed in: the offset basis itself.
  EXPECT_EQ(World().stateHash(), "cbf29ce484222325");
  // One car put at rest at a known pose: every value the hash covers is known here, the chassis
  // body (the centre of mass, centreOfMassDrop below the box centre) and wheels in place, all
  // velocities, all crush and the detached-part mask zero, no debris.
  World world;
  const VehicleSettings settings;
  world.addCar(settings, {0.0, 0.0, 0.0}, 0.0);
  world.setCarPose(0, Pose{{0.0, 1.0, 0.0}, glm::dquat(1.0, 0.0, 0.0, 0.0)});
  const VehicleState state = world.car(0);
  const double zero[24] = {}, identity[4] = {1.0, 0.0, 0.0, 0.0};
  const double chassis[3] = {0.0, 1.0 - settings.centreOfMassDrop, 0.0};
  Fnv1a expected;
  expected.mix(chassis, 3);
  expected.mix(identity, 4);
  expected.mix(zero, 3);
  expected.mix(zero, 3);
  for (const Pose& wheel : state.wheels) {
    const double p[3] = {wheel.position.x, wheel.position.y, wheel.position.z};
    expected.mix(p, 3);
    expected.mix(identity, 4);
    expected.mix(zero, 3);
    expected.mix(zero, 3);
  }
  for (int zone = 0; zone < kZones; ++zone) expected.mix(zero, kCrushBins);
  const uint32_t noPartsOff = 0;
  expected.mixBytes(&noPartsOff, sizeof noPartsOff);
  EXPECT_EQ(world.stateHash(), expected.hex());
}

// Scraped paint moves nothing, yet a replay or a client that lost some would end with other damage:
// the hash sees it, and a car with none hashes as documented above.
TEST(Determinism, ScrapedPaintAloneChangesTheHash) {
  World a, b;
  scriptedScene(a, 0.1);
  scriptedScene(b, 0.1);
  run(a, 0.5);
  run(b, 0.5);
  ASSERT_EQ(a.damage(0).scrapedArea, 0.0);
  ASSERT_EQ(a.stateHash(), b.stateHash());
  b.debugScrape(0, 1e-9);
  EXPECT_NE(a.stateHash(), b.stateHash());
  a.debugScrape(0, 1e-9);
  EXPECT_EQ(a.stateHash(), b.stateHash());
}

// A car glancing along a wall on its left scrapes a track along its left side, where the contacts
// lay: bounded, on that face, as long as the contact slid along it; the hash sees where it lies.
TEST(Scrapes, AGlanceAlongAWallLeavesAStrokeOnThatSide) {
  const auto glance = [](World& w) {
    w.addWall({.centre = {4.0, 1.0, 40.0}, .halfExtents = {0.5, 1.0, 60.0}, .heading = 0.0});
    w.addCar(VehicleSettings{}, {0, 0, 0}, 0.26);  // 15 degrees towards the wall on its left (+x)
    run(w, 0.3);
    w.setCarSpeed(0, 20.0);
    run(w, 2.0);
  };
  World a, b;
  glance(a);
  glance(b);
  const DamageState& d = a.damage(0);
  ASSERT_GT(d.scrapedArea, 0.0);
  ASSERT_GE(d.strokeCount, 1);
  ASSERT_LE(d.strokeCount, kMaxScrapeStrokes);
  const double halfWidth = VehicleSettings{}.chassisHalfExtents.x;
  for (int i = 0; i < d.strokeCount; ++i) {
    const ScrapeStroke& s = d.strokes[size_t(i)];
    std::printf("[ measured ] stroke %d: %s, z %.2f..%.2f at height %.2f, x %.2f, %.2f m wide\n", i, zoneName(s.zone), s.from[2],
                s.to[2], s.from[1], s.from[0], s.width);
    EXPECT_EQ(s.zone, Zone::Left);
    EXPECT_LE(s.from[2], s.to[2]);
    EXPECT_GE(s.length(), 0.5 - 1e-9);
    EXPECT_GE(s.width, 0.08 - 1e-12);
    EXPECT_LE(s.width, 0.3 + 1e-12);
    EXPECT_GT(s.from[0], 0.5 * halfWidth);  // on the left skin, not across the car
  }
  for (int i = d.strokeCount; i < kMaxScrapeStrokes; ++i) EXPECT_EQ(d.strokes[size_t(i)], ScrapeStroke{});
  EXPECT_EQ(a.damage(0).strokes, b.damage(0).strokes);
  EXPECT_EQ(a.stateHash(), b.stateHash());
  DamageState moved = b.damage(0);
  moved.strokes[0].to[2] += 0.01;
  b.setDamage(0, moved);
  EXPECT_NE(a.stateHash(), b.stateHash());
  a.repairCar(0);
  EXPECT_EQ(a.damage(0).strokeCount, 0);
}

TEST(Determinism, DifferentInputsHashDifferently) {
  World a, b;
  scriptedScene(a, 0.1);
  scriptedScene(b, 0.1001);
  run(a, 1.0);
  run(b, 1.0);
  EXPECT_NE(a.stateHash(), b.stateHash());
}

TEST(Determinism, InterleavedWorldsDoNotDisturbEachOther) {
  World alone;
  scriptedScene(alone, 0.1);
  run(alone, 3.0);
  World a, other;
  scriptedScene(a, 0.1);
  scriptedScene(other, -0.3);
  for (int i = 0, n = steps(a, 3.0); i < n; ++i) {
    a.step();
    other.step();
  }
  EXPECT_EQ(a.stateHash(), alone.stateHash());
}

TEST(Stability, HeadOnAt80StaysFinite) {
  const HeadOn h(80.0);
  for (int car = 0; car < 2; ++car) {
    const VehicleState s = h.world.car(car);
    EXPECT_TRUE(finite(s));
    EXPECT_LT(glm::length(s.velocity), 60.0);
    EXPECT_LT(std::abs(s.chassis.position.z), 60.0);
    EXPECT_LT(s.chassis.position.y, 20.0);
  }
  EXPECT_FALSE(h.events.empty());
  EXPECT_EQ(h.world.nanResets(), 0);
}

TEST(Stability, UpsideDownCarComesToRestOnItsRoof) {
  World w;
  const VehicleSettings car;
  w.addCar(car, {0, 0, 0}, 0.0);
  w.setCarPose(0, {.position = {0, 2.0, 0}, .rotation = glm::angleAxis(kPi, glm::dvec3{0, 0, 1})});
  w.setInput(0, {.throttle = 1.0, .steer = 1.0});  // wheels spin in the air
  run(w, 5.0);
  const VehicleState s = w.car(0);
  EXPECT_TRUE(finite(s));
  EXPECT_LT(upOf(s).y, -0.9);
  // Resting on the greenhouse's top: the roof is its highest point above the lower box's centre.
  EXPECT_NEAR(s.chassis.position.y, car.cabinOffset.y + car.cabinHalfExtents.y, 0.05);
  EXPECT_LT(glm::length(s.velocity), 0.1);
  EXPECT_EQ(w.nanResets(), 0);
}

TEST(Stability, ThreeMetreDropLandsOnItsWheels) {
  World w;
  const VehicleSettings car;
  w.addCar(car, {0, 0, 0}, 0.0);
  w.setCarPose(0, {.position = {0, car.chassisCentreHeight + 3.0, 0}});
  double lowest = 10.0;
  for (int i = 0, n = steps(w, 4.0); i < n; ++i) {
    w.step();
    lowest = std::min(lowest, w.car(0).chassis.position.y);
  }
  const VehicleState s = w.car(0);
  std::printf("[ measured ] 3 m drop: lowest box centre %.2f m, rest %.3f m\n", lowest, s.chassis.position.y);
  EXPECT_TRUE(finite(s));
  EXPECT_GT(upOf(s).y, 0.99);
  EXPECT_NEAR(s.chassis.position.y, car.chassisCentreHeight, 0.05);
  EXPECT_GT(lowest, car.chassisHalfExtents.y * 0.5);
  EXPECT_EQ(w.nanResets(), 0);
}

TEST(Stability, NonFiniteCarIsPutBackAndCounted) {
  World w;
  w.addCar({}, {0, 0, 0}, 0.0);
  w.addCar({}, {10, 0, 0}, 0.0);
  w.setInput(0, {.throttle = 1.0});
  run(w, 1.0);
  const VehicleState before = w.car(0);
  w.debugCorruptCar(0);
  w.step();
  EXPECT_EQ(w.nanResets(), 1);
  const VehicleState after = w.car(0);
  EXPECT_TRUE(finite(after));
  EXPECT_LT(glm::length(after.chassis.position - before.chassis.position), 0.01);  // one step from there
  EXPECT_LT(glm::length(after.velocity), 0.2);  // at rest, plus one step of gravity
  EXPECT_TRUE(finite(w.car(1)));
  run(w, 1.0);
  EXPECT_TRUE(finite(w.car(0)));
  EXPECT_EQ(w.nanResets(), 1);
}

TEST(World, RejectsBadArguments) {
  EXPECT_THROW(World(WorldSettings{.stepHz = 0.0}), std::invalid_argument);
  World w;
  VehicleSettings bad;
  bad.gearbox.ratios.clear();
  EXPECT_THROW(w.addCar(bad, {0, 0, 0}, 0.0), std::invalid_argument);
  EXPECT_EQ(w.carCount(), 0);
  EXPECT_THROW(w.car(0), std::out_of_range);
  w.addCar({}, {0, 0, 0}, 0.0);
  EXPECT_THROW(w.setCarSpeed(0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(w.addWall({.halfExtents = {0, 1, 1}}), std::invalid_argument);
  w.setInput(0, {.throttle = std::nan(""), .brake = 3.0});  // clamped, never stored as NaN
  w.step();
  EXPECT_TRUE(finite(w.car(0)));
  EXPECT_EQ(w.nanResets(), 0);
}

}  // namespace
}  // namespace crumple::physics
