// The AI drives the car it has: with the front-left wheel bent as the pull scenario leaves it, it
// corrects the toe and holds its line; told nothing of the damage (the test switch), it does not.
#include "crumple/game/session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace crumple::game {
namespace {

// Car 0's damage after it clipped the pull scenario's post at the default 30 m/s.
physics::DamageState pullDamage() {
  ScenarioSettings s;
  s.kind = ScenarioKind::Pull;
  Session pull(s);
  while (pull.simSeconds() < 3.0) pull.step();
  return pull.world().damage(0);
}

struct Lap {
  double meanOffLine = 0.0;  // m, mean distance from the driver's racing line
  double time = 0.0;         // s; 0 when the lap was not completed
};

// One AI car alone on the circuit for one lap, damaged as given (or not).
Lap driveOneLap(const physics::DamageState* damage, bool knowsDamage) {
  ScenarioSettings s;
  s.opponents = 0;
  s.laps = 1;
  s.aiKnowsDamage = knowsDamage;
  Session session(s);
  if (damage) session.world().setDamage(0, *damage);
  const double line = variedProfile(s.seed, 0).lineOffset;
  double sum = 0.0;
  long samples = 0;
  const Race& race = *session.race();
  while (!race.cars()[0].finished && !race.cars()[0].retired && session.simSeconds() < 150.0) {
    session.step();
    if (!race.started()) continue;
    sum += std::abs(race.cars()[0].lateral - line);
    ++samples;
  }
  return {samples ? sum / double(samples) : 0.0, race.cars()[0].finished ? race.cars()[0].finishTime : 0.0};
}

TEST(DamageAwareAi, CorrectsABentFrontLeftWheelAndHoldsItsLine) {
  const physics::DamageState bent = pullDamage();
  ASSERT_GT(bent.wheels[0].toe, 0.005) << "the post should bend the front-left wheel";
  const Lap whole = driveOneLap(nullptr, true);
  const Lap corrected = driveOneLap(&bent, true);
  const Lap uncorrected = driveOneLap(&bent, false);
  std::cout << "mean distance from the line, m: undamaged " << whole.meanOffLine << ", bent and corrected "
            << corrected.meanOffLine << ", bent uncorrected " << uncorrected.meanOffLine << "; lap s: " << whole.time << ", "
            << corrected.time << ", " << uncorrected.time << " (toe " << bent.wheels[0].toe * 180.0 / M_PI << " deg)\n";
  ASSERT_GT(whole.time, 0.0);
  ASSERT_GT(corrected.time, 0.0);
  EXPECT_LT(corrected.meanOffLine, 1.5 * whole.meanOffLine);
  // Uncorrected, the steering's own feedback takes up part of the pull, not all: measured 1.5x the
  // undamaged figure (seed 1), against 1.25x corrected.
  EXPECT_GT(uncorrected.meanOffLine, 1.15 * corrected.meanOffLine);
  EXPECT_GT(uncorrected.meanOffLine, 1.3 * whole.meanOffLine);
}

TEST(DamageAwareAi, SenseOfDamageIsNothingForAWholeCar) {
  const DamageSense sense = senseDamage(physics::DamageState{});
  EXPECT_FALSE(sense.damaged);
  EXPECT_EQ(sense.toe, 0.0);
  EXPECT_EQ(sense.grip, 1.0);
  physics::DamageState d;
  d.wheels[0].toe = 0.02;
  d.wheels[3].detached = true;
  const DamageSense bent = senseDamage(d);
  EXPECT_TRUE(bent.damaged);
  EXPECT_NEAR(bent.toe, 0.01, 1e-12);  // the front pair's mean; the rear's attached wheel is straight
  EXPECT_DOUBLE_EQ(bent.grip, 0.75);
}

TEST(DamageAwareAi, AWreckedRaceCarRetires) {
  ScenarioSettings s;
  s.opponents = 0;
  Session session(s);
  // The radiator and engine crushed in, between the front wheels: the wheels roll on.
  physics::DamageState dead = session.world().damage(0);
  physics::ZoneCrush& front = dead.zone(physics::Zone::Front);
  for (int bin = 0; bin < physics::kCrushBins; ++bin)
    if (std::abs(front.samplePosition(bin)) < 0.45) front.depth[size_t(bin)] = 1.3;
  session.world().setDamage(0, dead);
  ASSERT_DOUBLE_EQ(session.world().damage(0).engineLoss, s.vehicle.crash.maxEngineLoss);
  ASSERT_FALSE(session.world().damage(0).wheels[0].detached);
  for (int i = 0; i < 240; ++i) session.step();
  EXPECT_TRUE(session.race()->cars()[0].retired);
}

}  // namespace
}  // namespace crumple::game
