// The AI drives the car it has: with the front-left wheel bent by the pull scenario's post, it
// corrects the toe and holds its line; with the wheel torn off, it plans for the grip left; told
// nothing of the damage (the test switch), it does neither.
#include "crumple/game/session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace crumple::game {
namespace {

// Car 0's damage after it clipped the pull scenario's post at `speed`. At the default 30 m/s the
// post tears the front-left wheel off (its mounting bends past detachBend) and takes a third of the
// engine; at 20 m/s it leaves the wheel on, bent, with little engine loss: the toe alone.
physics::DamageState pullDamage(double speed) {
  ScenarioSettings s;
  s.kind = ScenarioKind::Pull;
  s.speed = speed;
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

// Both damage tests measure against the same undamaged lap.
const Lap& undamagedLap() {
  static const Lap lap = driveOneLap(nullptr, true);
  return lap;
}

void print(const char* what, const Lap& whole, const Lap& corrected, const Lap& uncorrected) {
  std::cout << what << ": mean distance from the line, m: undamaged " << whole.meanOffLine << ", corrected "
            << corrected.meanOffLine << ", uncorrected " << uncorrected.meanOffLine << "; lap s: " << whole.time << ", "
            << corrected.time << ", " << uncorrected.time << "\n";
}

TEST(DamageAwareAi, CorrectsABentFrontLeftWheelAndHoldsItsLine) {
  const physics::DamageState bent = pullDamage(20.0);
  ASSERT_GT(bent.wheels[0].toe, 0.03) << "the post should bend the front-left wheel";
  ASSERT_FALSE(bent.wheels[0].detached);
  ASSERT_LT(bent.engineLoss, 0.1) << "the toe should be what the lap measures, not the engine";
  const Lap& whole = undamagedLap();
  const Lap corrected = driveOneLap(&bent, true);
  const Lap uncorrected = driveOneLap(&bent, false);
  print("bent front-left wheel", whole, corrected, uncorrected);
  std::cout << "toe " << bent.wheels[0].toe * 180.0 / M_PI << " deg, engine loss " << bent.engineLoss << "\n";
  ASSERT_GT(whole.time, 0.0);
  ASSERT_GT(corrected.time, 0.0);
  ASSERT_GT(uncorrected.time, 0.0);
  // Measured (seed 1, toe 2.2 degrees): 0.69 m undamaged, 0.79 m corrected, 1.18 m uncorrected; laps
  // 58.2 s, 58.7 s and 60.8 s. Uncorrected, the steering's own feedback takes up part of the pull.
  // The lap is this seed's: on seeds 3 and 4 the toe costs under a second either way.
  EXPECT_LT(corrected.meanOffLine, 1.5 * whole.meanOffLine);
  EXPECT_GT(uncorrected.meanOffLine, 1.3 * corrected.meanOffLine);
  EXPECT_GT(uncorrected.meanOffLine, 1.5 * whole.meanOffLine);
  EXPECT_LT(corrected.time - whole.time, uncorrected.time - whole.time);
}

TEST(DamageAwareAi, PlansForTheGripOfATornOffWheel) {
  const physics::DamageState torn = pullDamage(30.0);
  ASSERT_TRUE(torn.wheels[0].detached) << "the post should tear the front-left wheel off";
  const Lap& whole = undamagedLap();
  const Lap planned = driveOneLap(&torn, true);
  const Lap unplanned = driveOneLap(&torn, false);
  print("front-left wheel torn off", whole, planned, unplanned);
  ASSERT_GT(planned.time, 0.0);
  // Measured (seed 1): 0.69 m undamaged, 0.88 m planning for three wheels' grip, 1.09 m not. The lap
  // times (87 s and 85 s against 58 s) are mostly the engine's lost third, which no driving wins back,
  // and swing by several seconds from seed to seed.
  EXPECT_LT(planned.meanOffLine, 1.5 * whole.meanOffLine);
  EXPECT_GT(unplanned.meanOffLine, 1.15 * planned.meanOffLine);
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
  EXPECT_DOUBLE_EQ(bent.grip, 0.85);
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
