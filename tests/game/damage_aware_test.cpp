// The AI drives the car it has: with the front-left wheel bent by the pull scenario's post, it
// corrects the toe and holds its line; with the wheel torn off, it plans for the grip left; told
// nothing of the damage (the test switch), it does neither.
#include "crumple/game/session.hpp"

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace crumple::game {
namespace {

// Car 0's damage after it clipped the pull scenario's post at `speed`. At the scenario's own speed
// (defaultSpeed) the post bends the front-left wheel; from about 26 m/s it tears it off (its
// mounting bends past detachBend) and takes a third of the engine.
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
  const physics::DamageState bent = pullDamage(defaultSpeed(ScenarioKind::Pull));
  ASSERT_GT(bent.wheels[0].toe, 0.03) << "the post should bend the front-left wheel";
  ASSERT_FALSE(bent.wheels[0].detached);
  const Lap& whole = undamagedLap();
  const Lap corrected = driveOneLap(&bent, true);
  const Lap uncorrected = driveOneLap(&bent, false);
  print("bent front-left wheel", whole, corrected, uncorrected);
  std::cout << "toe " << bent.wheels[0].toe * 180.0 / M_PI << " deg, engine loss " << bent.engineLoss << "\n";
  ASSERT_GT(whole.time, 0.0);
  ASSERT_GT(corrected.time, 0.0);
  ASSERT_GT(uncorrected.time, 0.0);
  // Measured (toe 2.9 degrees, engine loss 15 %), mean distance from the line undamaged, corrected,
  // uncorrected: seed 1 0.69, 0.80, 1.20 m (1.17x and 1.75x); seeds 2-4 1.00-1.18x and 1.40-1.86x.
  // Uncorrected, the steering's own feedback takes up part of the pull. The laps (58.2, 59.9,
  // 59.8 s) are the engine's: corrected and uncorrected within 0.3 s of each other on seeds 1-4.
  EXPECT_LT(corrected.meanOffLine, 1.5 * whole.meanOffLine);
  EXPECT_GT(uncorrected.meanOffLine, 1.3 * corrected.meanOffLine);
  EXPECT_GT(uncorrected.meanOffLine, 1.5 * whole.meanOffLine);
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

// The car in the middle of the road at `speed`, pointing along it, `distance` m round the lap.
physics::VehicleState onTrack(const Track& track, double distance, double speed) {
  const TrackSample at = track.sampleAt(distance);
  physics::VehicleState state;
  state.chassis.position = {at.point.x, 0.5, at.point.y};
  state.chassis.rotation = glm::angleAxis(headingOf(at.tangent), glm::dvec3(0.0, 1.0, 0.0));
  state.speed = speed;
  return state;
}

TEST(DamageAwareAi, BrakesEarlierWithAWheelsGripLost) {
  const Track track;
  physics::DamageState torn;
  torn.wheels[0].detached = true;
  const physics::VehicleSettings vehicle;
  const std::vector<glm::dvec2> alone{glm::dvec2(0.0)};
  int wholeBrakes = 0, tornBrakes = 0, tornOnly = 0;
  for (double d = 0.0; d < track.length(); d += 2.0) {
    const physics::VehicleState self = onTrack(track, d, 40.0);
    // A fresh driver at each point: the one before would find the car far from where it left it.
    AiDriver whole(track, variedProfile(1, 0)), damaged(track, variedProfile(1, 0));
    const bool wholeBrake = whole.drive(DriverView{self, alone, 0, true, 1.0 / 120.0}).brake > 0.0;
    const bool tornBrake = damaged.drive(DriverView{self, alone, 0, true, 1.0 / 120.0, &torn, {}, &vehicle}).brake > 0.0;
    wholeBrakes += wholeBrake;
    tornBrakes += tornBrake;
    tornOnly += tornBrake && !wholeBrake;
    EXPECT_TRUE(tornBrake || !wholeBrake) << "at " << d << " m the whole car brakes and the three-wheeled one does not";
  }
  std::cout << "at 40 m/s, braking on " << wholeBrakes << " of " << int(track.length() / 2.0) << " points whole, " << tornBrakes
            << " with a wheel gone\n";
  // Every bend's braking starts earlier: more of the lap is braking zone, not the same zones.
  EXPECT_GT(wholeBrakes, 0);
  EXPECT_GT(tornOnly, 4);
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

// Two wheels gone: it cannot drive on, so it retires and stops where it is rather than dragging
// itself round.
TEST(DamageAwareAi, ARaceCarWithBothFrontWheelsGoneRetiresAndStops) {
  ScenarioSettings s;
  s.opponents = 0;
  Session session(s);
  physics::DamageState d = session.world().damage(0);
  d.wheels[0].detached = d.wheels[1].detached = true;
  session.world().setDamage(0, d);
  while (session.simSeconds() < 4.0) session.step();  // past the countdown
  EXPECT_TRUE(session.race()->cars()[0].retired);
  const glm::dvec3 at = session.world().car(0).chassis.position;
  while (session.simSeconds() < 10.0) session.step();
  EXPECT_LT(glm::distance(session.world().car(0).chassis.position, at), 0.5);
}

// Boxed in on the grid (a wall a hand's breadth from each end, and at each side), the AI tries:
// forward, backing out, forward again. Ten seconds without a metre and it retires, and then it
// keeps still instead of shuffling between the walls.
TEST(DamageAwareAi, ARaceCarThatCannotGetAMetreInTenSecondsRetiresAndKeepsStill) {
  ScenarioSettings s;
  s.opponents = 0;
  Session session(s);
  const physics::VehicleState car = session.world().car(0);
  const glm::dvec3 half = s.vehicle.chassisHalfExtents;
  const double heading = carHeading(car);
  const glm::dvec3 forward(std::sin(heading), 0.0, std::cos(heading)), left(forward.z, 0.0, -forward.x);
  const glm::dvec3 base(car.chassis.position.x, 0.75, car.chassis.position.z);
  constexpr double kGap = 0.15, kWall = 0.25;  // m
  for (double end : {-1.0, 1.0}) {
    session.world().addWall({base + forward * end * (half.z + kGap + kWall), {half.x + 1.0, 0.75, kWall}, heading});
    session.world().addWall({base + left * end * (half.x + kGap + kWall), {kWall, 0.75, half.z + 1.0}, heading});
  }
  while (!session.race()->cars()[0].retired && session.simSeconds() < 20.0) session.step();
  ASSERT_TRUE(session.race()->cars()[0].retired);
  // The countdown (3 s), then ten seconds of trying.
  EXPECT_GT(session.simSeconds(), 12.5);
  EXPECT_LT(session.simSeconds(), 15.0);
  for (int i = 0; i < 120; ++i) session.step();  // it comes to rest
  const glm::dvec3 at = session.world().car(0).chassis.position;
  while (session.simSeconds() < 20.0) session.step();
  EXPECT_LT(glm::distance(session.world().car(0).chassis.position, at), 0.05);
}

}  // namespace
}  // namespace crumple::game
