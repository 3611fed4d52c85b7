// Crash damage as physics state: the crash model's arithmetic against hand-derived numbers, then
// crashes in the world (crush grows with speed, the body gets shorter, the wheels and engine follow).
#include "crumple/physics/damage.hpp"
#include "crumple/physics/world.hpp"
#include "wall_crash.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace crumple::physics {
namespace {

// ---- the crash model on its own ----------------------------------------------------------------

TEST(CrashModel, LinearZoneGivesTheReconstructionFormula) {
  // C = dv * sqrt(m / k): 1200 kg stopped from 15 m/s by 1 MN/m holds E = 1200 * 15^2 / 2 = 135 kJ,
  // and sqrt(2 * 135000 / 1e6) = 0.5196 m.
  EXPECT_NEAR(crushAfter(0.0, 135000.0, 1.0e6, 1.0, 10.0), 0.5196, 1e-4);
  // Two equal hits add energy, not crush: sqrt(2) times as deep.
  const double once = crushAfter(0.0, 50000.0, 1.0e6, 1.0, 10.0);
  EXPECT_NEAR(crushAfter(once, 50000.0, 1.0e6, 1.0, 10.0), std::sqrt(2.0) * once, 1e-9);
  EXPECT_EQ(crushAfter(0.3, 0.0, 1.0e6, 1.0, 10.0), 0.3);
}

TEST(CrashModel, PastTheZoneTheCabinIsTenTimesStiffer) {
  // The zone (k = 1 MN/m, 1 m deep) holds 500 kJ; 100 kJ more go into k*d*x + 10*k*x^2/2:
  // 5e6 x^2 + 1e6 x - 1e5 = 0 -> x = (-1e6 + sqrt(1e12 + 2e12)) / 1e7 = 0.07321 m.
  EXPECT_NEAR(crushAfter(0.0, 600000.0, 1.0e6, 1.0, 10.0), 1.07321, 1e-5);
  // The same 100 kJ without the cabin cell (factor 1) would go 0.0954 m further: more than the cabin allows.
  EXPECT_NEAR(crushAfter(0.0, 600000.0, 1.0e6, 1.0, 1.0), std::sqrt(1.2), 1e-9);
}

CrushPatch fullFront(const ZoneCrush& zone) {
  return {Zone::Front, zone.spanLow, zone.spanHigh, -0.3, 0.3};
}

ZoneCrush frontZone() {
  ZoneCrush z;
  z.spanLow = -0.9;
  z.spanHigh = 0.9;
  return z;
}

TEST(CrashModel, EqualCarsShareTheEnergyEqually) {
  const CrashSettings s;
  const ZoneCrush a = frontZone(), b = frontZone();
  const auto [ea, eb] = splitEnergy(s, a, fullFront(a), s, b, fullFront(b), 270000.0);
  EXPECT_NEAR(ea, 135000.0, 1e-6);
  EXPECT_NEAR(eb, 135000.0, 1e-6);
}

TEST(CrashModel, TheSofterSideTakesMoreAndHandsOverWhenItBottomsOut) {
  const CrashSettings s;  // sides 0.3 MN/m and 0.3 m deep, fronts 1 MN/m
  const ZoneCrush front = frontZone();
  ZoneCrush side;
  side.spanLow = -2.1;
  side.spanHigh = 2.1;
  const CrushPatch door{Zone::Left, -0.9, 0.9, -0.3, 0.3};
  // A small hit: springs in series, the energy splits as the compliances, 1/k_side : 1/k_front.
  const auto [toFront, toSide] = splitEnergy(s, front, fullFront(front), s, side, door, 2000.0);
  const double kSide = 0.3e6 * std::clamp((1.8 + 2 * 0.15) / 4.2, 0.5, 1.0), kFront = 1.0e6;
  EXPECT_NEAR(toSide / toFront, kFront / kSide, 1e-6);
  // A big one: the door bottoms out into the cabin cell, so the striker's front takes a larger share.
  const auto [bigFront, bigSide] = splitEnergy(s, front, fullFront(front), s, side, door, 100000.0);
  EXPECT_GT(bigFront / bigSide, toFront / toSide * 2.0);
}

TEST(CrashModel, AbsorbDeepensThePatchAndTapersBeyondIt) {
  const CrashSettings s;
  ZoneCrush zone = frontZone();
  const CrushPatch leftHalf{Zone::Front, 0.0, 0.9, -0.2, 0.3};
  ASSERT_TRUE(absorb(s, zone, leftHalf, 100000.0));
  // Inside the patch (x > 0) the bins reach the crush the energy gives at the patch's stiffness.
  const double fraction = (0.9 + 2 * s.patchMargin) / 1.8;
  const double expected = std::sqrt(2.0 * 100000.0 / (s.stiffness[0] * fraction));
  EXPECT_NEAR(zone.depth[kCrushBins - 1], expected, 1e-9);
  EXPECT_NEAR(zone.deepest(), expected, 1e-9);
  // Far from it (x = -0.86) nothing, and the taper in between falls monotonically.
  EXPECT_EQ(zone.depth[0], 0.0);
  for (int bin = 1; bin < kCrushBins; ++bin) EXPECT_GE(zone.depth[size_t(bin)], zone.depth[size_t(bin - 1)]);
  EXPECT_DOUBLE_EQ(zone.hitLow, -0.2);
  EXPECT_DOUBLE_EQ(zone.hitHigh, 0.3);
  // Nothing to absorb changes nothing.
  EXPECT_FALSE(absorb(s, zone, leftHalf, 0.0));
  // A hit higher up widens the hits' range, which is drawn: a change even where no bin deepens.
  CrushPatch higher = leftHalf;
  higher.hitHigh = 0.6;
  EXPECT_TRUE(absorb(s, zone, higher, 1.0));
  EXPECT_DOUBLE_EQ(zone.hitHigh, 0.6);
}

TEST(CrashModel, BadSettingsAreRefusedByName) {
  CrashSettings s;
  s.stiffness[2] = -1.0;
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = {};
  s.maxEngineLoss = 2.0;
  EXPECT_THROW(validate(s), std::invalid_argument);
  EXPECT_NO_THROW(validate(CrashSettings{}));
}

// ---- crashes in the world ------------------------------------------------------------------------

TEST(Crashes, WallCrushGrowsWithSpeedAndMatchesTheModel) {
  const VehicleSettings car;
  const double mass = car.mass + 4 * car.wheelMass;
  double previous = 0.0;
  for (double speed : {10.0, 15.0, 20.0}) {
    const WallCrash crash(speed);
    const double front = crash.zone(Zone::Front).deepest();
    // Full width against a wall, below the zone's end: C = sqrt(m (v^2 - v_elastic^2) / k).
    const double model = std::sqrt(mass * (speed * speed - 1.0) / car.crash.stiffness[0]);
    std::printf("[ measured ] wall %.0f m/s: front crush %.3f m, model %.3f m\n", speed, front, model);
    EXPECT_NEAR(front, model, 0.12 * model);
    EXPECT_GT(front, previous);
    EXPECT_LT(crash.zone(Zone::Roof).deepest(), 0.05);
    EXPECT_EQ(crash.zone(Zone::Rear).deepest(), 0.0);
    previous = front;
  }
}

TEST(Crashes, ACrushedFrontIsPhysicallyShorter) {
  // After the crash the car is pushed gently against the wall: its box centre gets as close as the
  // crushed front allows, the crush nearer than the undamaged half length.
  const VehicleSettings car;
  WallCrash crash(20.0);
  const double front = crash.zone(Zone::Front).deepest();
  ASSERT_GT(front, 0.4);
  for (int i = 0; i < 240; ++i) {
    crash.world.setInput(0, {.throttle = 0.3});
    crash.world.step();
  }
  const double gap = 20.0 - crash.world.car(0).chassis.position.z;
  EXPECT_LT(gap, car.chassisHalfExtents.z - 0.5 * front);
  EXPECT_GT(gap, car.chassisHalfExtents.z - front - 0.1);
}

TEST(Crashes, SecondHitAccumulates) {
  WallCrash crash(12.0);
  const double first = crash.zone(Zone::Front).deepest();
  crash.world.resetCar(0, {0.0, 0.0, 20.0 - 2.1 - 5.0}, 0.0);
  run(crash.world, 0.3);
  crash.world.setCarSpeed(0, 12.0);
  run(crash.world, 1.5);
  const double second = crash.zone(Zone::Front).deepest();
  // Energies add: sqrt(2) times as deep, give or take the elastic part and the contact details.
  EXPECT_NEAR(second / first, std::sqrt(2.0), 0.15);
}

TEST(Crashes, PlasticCrashCarsDoNotBounceApart) {
  const WallCrash crash(20.0);
  // Within half a second of a 20 m/s hit the car has come to rest at the wall, not rebounded.
  EXPECT_LT(std::abs(crash.world.car(0).speed), 1.0);
}

TEST(Crashes, RunningGearFollowsTheCrush) {
  const WallCrash crash(30.0);
  const DamageState& d = crash.world.damage(0);
  EXPECT_GT(d.engineLoss, 0.2) << "a 30 m/s wall crash costs the engine";
  // Symmetric full-width hit: the front wheels bend alike and opposite (each towards its side).
  EXPECT_NEAR(d.wheels[0].toe, -d.wheels[1].toe, 1e-9);
  EXPECT_GE(d.wheels[0].toe, 0.0);
  EXPECT_EQ(d.wheels[2].toe, 0.0);
  EXPECT_EQ(d.wheels[3].toe, 0.0);
  const WallCrash gentle(4.0);
  EXPECT_EQ(gentle.world.damage(0).engineLoss, 0.0) << "a parking knock leaves the engine alone";
  EXPECT_FALSE(gentle.world.damage(0).wheels[0].detached);
}

TEST(Crashes, DeepBendTearsTheWheelOffAndRepairPutsItBack) {
  WallCrash crash(45.0);
  const DamageState& d = crash.world.damage(0);
  ASSERT_TRUE(d.wheels[0].detached || d.wheels[1].detached);
  // The loose wheel keeps its body (it rolls away), and the car drops onto that corner.
  const int lost = d.wheels[0].detached ? 0 : 1;
  run(crash.world, 2.0);
  const VehicleState s = crash.world.car(0);
  const glm::dvec3 mounting = s.chassis.position + s.chassis.rotation * glm::dvec3(lost == 0 ? 0.8 : -0.8, -0.4, 1.3);
  EXPECT_GT(glm::distance(s.wheels[size_t(lost)].position, mounting), 0.3) << "the wheel left its mounting";
  crash.world.repairCar(0);
  EXPECT_FALSE(crash.world.damage(0).wheels[size_t(lost)].detached);
  EXPECT_EQ(crash.world.damage(0).zone(Zone::Front).deepest(), 0.0);
  run(crash.world, 1.0);
  const VehicleState repaired = crash.world.car(0);
  const glm::dvec3 back = repaired.chassis.position + repaired.chassis.rotation * glm::dvec3(lost == 0 ? 0.8 : -0.8, 0.0, 1.3);
  EXPECT_LT(std::abs(glm::dot(repaired.wheels[size_t(lost)].position - back, repaired.chassis.rotation * glm::dvec3(0, 0, 1))), 0.05);
}

TEST(Crashes, DamageIsDeterministicAndInTheHash) {
  const WallCrash a(25.0), b(25.0);
  EXPECT_EQ(a.world.stateHash(), b.world.stateHash());
  EXPECT_EQ(a.world.damage(0).zones[0].depth, b.world.damage(0).zones[0].depth);
  WallCrash repaired(25.0);
  const std::string before = repaired.world.stateHash();
  repaired.world.repairCar(0);
  EXPECT_NE(repaired.world.stateHash(), before) << "the crush is part of the hashed state";
}

TEST(Crashes, TBoneCrushesTheStruckSideAndTheStrikersFront) {
  World w;
  const VehicleSettings car;
  w.addCar(car, {0.0, 0.0, -12.0}, 0.0);
  w.addCar(car, {0.0, 0.0, 0.0}, kPi / 2.0);  // its left side faces car 0
  run(w, 0.3);
  w.setCarSpeed(0, 15.0);
  run(w, 1.5);
  EXPECT_GE(w.damage(0).zone(Zone::Front).deepest(), 0.1);
  const double struck = std::max(w.damage(1).zone(Zone::Left).deepest(), w.damage(1).zone(Zone::Right).deepest());
  EXPECT_GE(struck, 0.1);
  EXPECT_EQ(w.damage(1).zone(Zone::Front).deepest(), 0.0);
}

}  // namespace
}  // namespace crumple::physics
