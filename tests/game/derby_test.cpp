// Derby rules on hand-made inputs, and short derbies with physics (few cars, so they end in seconds).
#include "crumple/game/derby.hpp"
#include "crumple/game/session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace crumple::game {
namespace {

constexpr double kDerbyStep = 1.0 / 120.0;

std::vector<DerbyCarInput> standing(int cars) {
  std::vector<DerbyCarInput> in(static_cast<size_t>(cars));
  for (int i = 0; i < cars; ++i) in[size_t(i)].position = {10.0 * i, 0.0};
  return in;
}

TEST(DerbyRules, DamageRulesNeedADeadEngineOrAWholeAxle) {
  physics::DamageState damage;
  const physics::CrashSettings crash;
  damage.engineLoss = crash.maxEngineLoss * 0.99;
  EXPECT_FALSE(engineDead(damage, crash));
  damage.engineLoss = crash.maxEngineLoss;
  EXPECT_TRUE(engineDead(damage, crash));
  damage.wheels[0].detached = damage.wheels[3].detached = true;  // one per axle: it limps on
  EXPECT_FALSE(axleLost(damage));
  damage.wheels[1].detached = true;
  EXPECT_TRUE(axleLost(damage));
  damage.wheels[1].detached = false;
  damage.wheels[2].detached = true;
  EXPECT_TRUE(axleLost(damage));
}

TEST(DerbyRules, StuckOnlyAfterTenSecondsOfTryingWithinAMetre) {
  StuckWatch watch(1.0, 10.0);
  double t = 0.0;
  // Trying, creeping 0.5 m in the first 9.9 s: not yet.
  for (; t < 9.9; t += kDerbyStep) EXPECT_FALSE(watch.update({0.05 * t, 0.0}, true, kDerbyStep));
  // Idle for a while: idling is not trying, the clock does not run.
  for (int i = 0; i < 2000; ++i) EXPECT_FALSE(watch.update({0.5, 0.0}, false, kDerbyStep));
  bool stuck = false;
  for (int i = 0; i < 24 && !stuck; ++i) stuck = watch.update({0.5, 0.0}, true, kDerbyStep);
  EXPECT_TRUE(stuck);
  // A car that keeps getting a metre further each few seconds is never stuck.
  StuckWatch moving(1.0, 10.0);
  for (int i = 0; i < 120 * 60; ++i) EXPECT_FALSE(moving.update({0.5 * i * kDerbyStep, 0.0}, true, kDerbyStep));
}

TEST(DerbyRules, OrderScoresAndTheLastCarStandingWins) {
  Derby derby(3);
  std::vector<DerbyCarInput> in = standing(3);
  in[0].crushEnergyCaused = 40000.0;
  derby.update(1.0, in);
  EXPECT_EQ(derby.carsLeft(), 3);
  EXPECT_DOUBLE_EQ(derby.cars()[0].score, 40.0 + 1.0);  // 40 kJ dealt, 1 s survived
  in[2].axleLost = true;
  derby.update(1.0, in);
  in[1].engineDead = true;
  derby.update(1.0, in);
  ASSERT_TRUE(derby.over());
  EXPECT_EQ(derby.winner(), 0);
  EXPECT_EQ(derby.order(), (std::vector<int>{2, 1}));
  EXPECT_DOUBLE_EQ(derby.time(), 3.0);
  EXPECT_DOUBLE_EQ(derby.cars()[2].wreckedAt, 2.0);
  EXPECT_DOUBLE_EQ(derby.cars()[1].score, 3.0);
  // Over is over: later updates change nothing.
  in[0].engineDead = true;
  derby.update(1.0, in);
  EXPECT_EQ(derby.winner(), 0);
  EXPECT_DOUBLE_EQ(derby.time(), 3.0);
}

TEST(DerbyRules, CarsWreckedTogetherLastLeaveTheBestScoreTheWinner) {
  Derby derby(3);
  std::vector<DerbyCarInput> in = standing(3);
  in[0].axleLost = true;
  derby.update(1.0, in);
  in = standing(3);
  in[1].engineDead = in[2].engineDead = true;
  in[2].crushEnergyCaused = 5000.0;
  derby.update(1.0, in);
  ASSERT_TRUE(derby.over());
  EXPECT_EQ(derby.winner(), 2);
  EXPECT_FALSE(derby.cars()[2].wrecked);
  EXPECT_EQ(derby.order(), (std::vector<int>{0, 1}));
  EXPECT_THROW(Derby(1), std::invalid_argument);
}

// Car 0 at the origin facing +Z (its left is +X) at 5 m/s; the others as given.
physics::VehicleInput derbyDecision(DerbyDriver& driver, const std::vector<CarView>& others) {
  physics::VehicleState self;
  self.speed = 5.0;
  self.velocity = {0.0, 0.0, 5.0};
  std::vector<CarView> cars{{{0.0, 0.0}, {0.0, 5.0}, 0.0, 1.0, true}};
  cars.insert(cars.end(), others.begin(), others.end());
  std::vector<glm::dvec2> positions;
  for (const CarView& c : cars) positions.push_back(c.position);
  return driver.drive(DriverView{self, positions, 0, true, 1.0 / 120.0, nullptr, cars, nullptr});
}

TEST(DerbyDriving, TurnsItsFrontToACarChargingItsSide) {
  DerbyProfile profile;
  const CarView ahead{{0.0, 30.0}, {0.0, 0.0}, M_PI, 1.0, true};  // the target, straight ahead
  const CarView charging{{10.0, 0.0}, {-14.0, 0.0}, -M_PI / 2.0, 1.0, true};  // from the left, nose on
  const CarView parked{{10.0, 0.0}, {0.0, 0.0}, -M_PI / 2.0, 1.0, true};
  DerbyDriver calm(profile), threatened(profile);
  derbyDecision(calm, {ahead, parked});
  EXPECT_EQ(calm.target(), 2) << "the parked car is the nearer";
  DerbyDriver hunter(profile);
  EXPECT_LT(std::abs(derbyDecision(hunter, {ahead}).steer), 0.05) << "a target dead ahead needs no steering";
  EXPECT_GT(derbyDecision(threatened, {ahead, charging}).steer, 0.5) << "it should turn left, into the charge";
}

TEST(DerbyDriving, AHunterOfTheWeakPicksTheWreckToBeOverTheNearest) {
  DerbyProfile profile;
  profile.huntsWeakest = true;
  DerbyDriver driver(profile);
  const CarView nearWhole{{0.0, 12.0}, {0.0, 0.0}, 0.0, 1.0, true};
  const CarView farWeak{{0.0, -16.0}, {0.0, 0.0}, 0.0, 0.1, true};
  derbyDecision(driver, {nearWhole, farWeak});
  EXPECT_EQ(driver.target(), 2);
  DerbyDriver nearest{DerbyProfile{}};
  derbyDecision(nearest, {nearWhole, farWeak});
  EXPECT_EQ(nearest.target(), 1);
}

ScenarioSettings derbySettings(int opponents, uint32_t seed) {
  ScenarioSettings s;
  s.kind = ScenarioKind::Derby;
  s.opponents = opponents;
  s.seed = seed;
  return s;
}

// Steps until the derby is over or `seconds` have passed.
void runDerby(Session& session, double seconds) {
  while (!session.derby()->over() && session.simSeconds() < seconds) session.step();
}

TEST(DerbySession, ThreeCarsHuntEachOtherUntilOneIsLeft) {
  Session session(derbySettings(2, 1));
  ASSERT_EQ(session.carCount(), 3);
  ASSERT_NE(session.derby(), nullptr);
  runDerby(session, 240.0);
  const Derby& derby = *session.derby();
  ASSERT_TRUE(derby.over()) << "after " << session.simSeconds() << " s, " << derby.carsLeft() << " cars left";
  EXPECT_GE(derby.winner(), 0);
  EXPECT_EQ(derby.order().size(), 2u);
  int dealt = 0;
  for (const DerbyCar& car : derby.cars()) dealt += car.damageDealt > 0.0;
  EXPECT_GE(dealt, 2);
  // The derby ended its own run: time stopped with the winner.
  EXPECT_NEAR(derby.time(), session.simSeconds(), 1e-6);
}

TEST(DerbySession, SameSeedGivesTheSameDerby) {
  Session a(derbySettings(2, 3)), b(derbySettings(2, 3));
  for (int i = 0; i < 120 * 20; ++i) a.step(), b.step();
  EXPECT_EQ(a.world().stateHash(), b.world().stateHash());
  EXPECT_EQ(a.derby()->order(), b.derby()->order());
  for (int i = 0; i < a.carCount(); ++i) EXPECT_EQ(a.derby()->cars()[size_t(i)].score, b.derby()->cars()[size_t(i)].score);
}

TEST(DerbySession, NeedsAnOpponent) { EXPECT_THROW(Session(derbySettings(0, 1)), std::invalid_argument); }

}  // namespace
}  // namespace crumple::game
