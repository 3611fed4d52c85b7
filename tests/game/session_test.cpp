// Whole sessions with physics: AI races that finish, resets, determinism, the scripted crashes.
// Everything runs on simulated time (Session::step, 1/120 s each); nothing depends on the wall clock.
#include "crumple/game/session.hpp"

#include "crumple/physics/glass.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

namespace crumple::game {
namespace {

ScenarioSettings scenario(ScenarioKind kind, int opponents = -1) {
  ScenarioSettings s;
  s.kind = kind;
  s.opponents = opponents;
  return s;
}

double uprightness(const physics::VehicleState& state) { return (state.chassis.rotation * glm::dvec3(0, 1, 0)).y; }

// Heading of the chassis' forward axis, computed here from the pose (0 = +Z, rad about +Y).
double headingOfCar(const physics::VehicleState& state) {
  const glm::dvec3 forward = state.chassis.rotation * glm::dvec3(0, 0, 1);
  return std::atan2(forward.x, forward.z);
}

double angleBetween(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }

// Steps until done() or `seconds` of simulated time have passed; returns whether done() held.
bool stepUntil(Session& session, double seconds, const std::function<bool()>& done) {
  const double end = session.simSeconds() + seconds;
  while (session.simSeconds() < end - 1e-9) {
    if (done()) return true;
    session.step();
  }
  return done();
}

void stepFor(Session& session, double seconds) {
  stepUntil(session, seconds, [] { return false; });
}

// ---- AI races -------------------------------------------------------------------------------------

class AiRace : public ::testing::TestWithParam<int> {};

TEST_P(AiRace, EveryCarCompletesOneLapWithinAGenerousTime) {
  ScenarioSettings settings = scenario(ScenarioKind::Race, GetParam());
  settings.laps = 1;
  settings.seed = 1;
  Session session(settings);
  const Race& race = *session.race();
  ASSERT_EQ(session.carCount(), GetParam() + 1);
  // 180 s of racing for a lap a clean AI drives in well under a minute: only a car that is stuck,
  // lost or driving the wrong way fails this.
  constexpr double kLimit = 180.0;
  const bool finished = stepUntil(session, race.settings().countdown + kLimit, [&] { return race.finished(); });

  std::ostringstream times;
  for (int i = 0; i < session.carCount(); ++i) {
    const RaceCar& car = race.cars()[size_t(i)];
    times << session.carName(i) << " P" << car.position << " "
          << (car.finished ? std::to_string(car.finishTime) + " s" : std::string("not finished")) << "; ";
    EXPECT_EQ(car.lapsCompleted, 1) << session.carName(i) << " at (" << session.world().car(i).chassis.position.x
                                    << ", " << session.world().car(i).chassis.position.z << ")";
  }
  std::cout << "[ race " << session.carCount() << " cars ] " << times.str() << "flip resets " << session.flipResets()
            << ", physics NaN resets " << session.world().nanResets() << "\n";
  RecordProperty("finishing_times", times.str());
  EXPECT_TRUE(finished);
  EXPECT_EQ(session.world().nanResets(), 0);
  // Racing in a pack, the AI passes slower cars rather than climbing over them: at most one car
  // ends up on its roof in a lap (it was five of eight before the AI looked at the traffic).
  EXPECT_LE(session.flipResets(), 1);
}

INSTANTIATE_TEST_SUITE_P(Opponents, AiRace, ::testing::Values(3, 7),
                         [](const auto& info) { return std::to_string(info.param + 1) + "Cars"; });

// ---- Resets ---------------------------------------------------------------------------------------

class RaceSession : public ::testing::Test {
 protected:
  RaceSession() : session(scenario(ScenarioKind::Race)) {}

  // The car is back on the road, on its wheels, not moving, facing the way the race goes.
  void expectPutBackOnTrack(int car) {
    const physics::VehicleState state = session.world().car(car);
    const Track& track = *session.track();
    const TrackProjection p = track.project({state.chassis.position.x, state.chassis.position.z});
    EXPECT_LT(std::abs(p.lateral), 1.0) << "car " << car;
    EXPECT_GT(uprightness(state), 0.99) << "car " << car;
    EXPECT_LT(glm::length(state.velocity), 0.5) << "car " << car;
    EXPECT_LT(angleBetween(headingOfCar(state), track.headingAt(p.distance)), 0.1) << "car " << car;
    EXPECT_GT(state.chassis.position.y, 0.3) << "car " << car << " is below the ground";
    EXPECT_LT(state.chassis.position.y, 1.5) << "car " << car << " is in the air";
  }

  Session session;
};

TEST_F(RaceSession, ResetPutsACarFarOffTheTrackBackOnItFacingForward) {
  const Track& track = *session.track();
  // 40 m off to the right of a bend (the hairpin region), turned backwards and tilted, in the air.
  const double where = 0.3 * track.length();
  const TrackSample s = track.sampleAt(where);
  const glm::dvec2 right(-s.tangent.y, s.tangent.x);
  const glm::dvec2 ground = s.point + 40.0 * right;
  physics::Pose pose;
  pose.position = {ground.x, 2.0, ground.y};
  pose.rotation = glm::angleAxis(track.headingAt(where) + M_PI, glm::dvec3(0, 1, 0)) *
                  glm::angleAxis(0.4, glm::dvec3(0, 0, 1));
  session.world().setCarPose(2, pose);
  session.resetCar(2);
  expectPutBackOnTrack(2);
  const TrackProjection p = track.project({session.world().car(2).chassis.position.x, session.world().car(2).chassis.position.z});
  EXPECT_LT(std::abs(track.deltaDistance(where, p.distance)), 30.0) << "put back near where it left the track";
  // And it stays put on its wheels (the grid is still counting down: every car holds its brakes).
  stepFor(session, 1.0);
  expectPutBackOnTrack(2);
}

TEST_F(RaceSession, ResetRightsAnUpsideDownCar) {
  stepFor(session, 0.5);
  physics::VehicleState state = session.world().car(0);
  physics::Pose upsideDown = state.chassis;
  upsideDown.position.y = 1.0;
  upsideDown.rotation = glm::angleAxis(M_PI, glm::dvec3(0, 0, 1)) * state.chassis.rotation;
  session.world().setCarPose(0, upsideDown);
  stepFor(session, 1.0);
  ASSERT_LT(uprightness(session.world().car(0)), 0.0) << "the car should be lying on its roof";
  session.resetCar(0);
  expectPutBackOnTrack(0);
}

TEST_F(RaceSession, FlippedAiCarIsPutBackBySessionAfterAFewSeconds) {
  stepFor(session, 6.0);  // the race is on
  const int car = 1;
  physics::Pose upsideDown = session.world().car(car).chassis;
  upsideDown.position.y = 1.0;
  upsideDown.rotation = glm::angleAxis(M_PI, glm::dvec3(1, 0, 0)) * upsideDown.rotation;
  session.world().setCarPose(car, upsideDown);
  stepFor(session, 1.0);
  EXPECT_EQ(session.flipResets(), 0) << "a car gets a moment before the marshals step in";
  ASSERT_LT(uprightness(session.world().car(car)), 0.3);
  const bool reset = stepUntil(session, 5.0, [&] { return session.flipResets() > 0; });
  ASSERT_TRUE(reset) << "still on its roof after 6 s";
  EXPECT_EQ(session.flipResets(), 1);
  expectPutBackOnTrack(car);
}

TEST_F(RaceSession, FlippedPlayerCarIsLeftToThePlayer) {
  session.setPlayerControl(true);
  physics::Pose upsideDown = session.world().car(0).chassis;
  upsideDown.position.y = 1.0;
  upsideDown.rotation = glm::angleAxis(M_PI, glm::dvec3(0, 0, 1)) * upsideDown.rotation;
  session.world().setCarPose(0, upsideDown);
  stepFor(session, 6.0);
  EXPECT_EQ(session.flipResets(), 0) << "the player has the reset key";
  EXPECT_LT(uprightness(session.world().car(0)), 0.3);
}

TEST_F(RaceSession, FlippedUnattendedPlayerCarIsPutBackLikeAnAiCar) {
  // A headless network player: its input comes from outside, but no one is there to press reset.
  session.setHumanDriven(0, true);
  session.setUnattended(0, true);
  physics::Pose upsideDown = session.world().car(0).chassis;
  upsideDown.position.y = 1.0;
  upsideDown.rotation = glm::angleAxis(M_PI, glm::dvec3(0, 0, 1)) * upsideDown.rotation;
  session.world().setCarPose(0, upsideDown);
  const bool reset = stepUntil(session, 6.0, [&] { return session.flipResets() > 0; });
  ASSERT_TRUE(reset) << "still on its roof after 6 s";
  EXPECT_TRUE(session.humanDriven(0)) << "it still takes its player's input";
  expectPutBackOnTrack(0);
}

TEST(HumanDriven, AnyCarTakesItsOwnInputAndOnlyWhileHumanDriven) {
  // Head-on with three opponents: cars 2 and 3 wait at the side, their autopilots holding 0 m/s,
  // both facing +Z.
  Session session(scenario(ScenarioKind::Headon, 3));
  ASSERT_EQ(session.carCount(), 4);
  session.setHumanDriven(3, true);
  EXPECT_TRUE(session.humanDriven(3));
  EXPECT_FALSE(session.humanDriven(0));
  physics::VehicleInput flatOut;
  flatOut.throttle = 1.0;
  session.setCarInput(3, flatOut);
  session.setCarInput(2, flatOut);  // not human-driven: its autopilot keeps it standing
  const glm::dvec3 start3 = session.world().car(3).chassis.position, start2 = session.world().car(2).chassis.position;
  stepFor(session, 2.0);
  // Full throttle from rest for 2 s: at least 1.5 m/s² even in a high gear, so over 3 m along +Z.
  EXPECT_GT(session.world().car(3).chassis.position.z - start3.z, 3.0);
  EXPECT_LT(glm::distance(session.world().car(2).chassis.position, start2), 0.5);
  // Handed back to its autopilot (0 m/s), the same throttle no longer counts: it slows down.
  session.setHumanDriven(3, false);
  const double before = session.world().car(3).speed;
  stepFor(session, 1.5);
  EXPECT_LT(session.world().car(3).speed, before - 1.0);
  EXPECT_THROW(session.setHumanDriven(4, true), std::out_of_range);
}

// ---- Determinism ----------------------------------------------------------------------------------

TEST(Determinism, SameSettingsGiveTheSameStateAtEverySecond) {
  ScenarioSettings settings = scenario(ScenarioKind::Race);
  Session a(settings), b(settings);
  constexpr int kSteps = 1440;  // 12 s: countdown, start and the first bends, with the cars in a pack
  int compared = 0;
  // Stepped interleaved: one world must not leak into the other through ODE's global state.
  for (int i = 1; i <= kSteps; ++i) {
    a.step();
    b.step();
    if (i % 60 == 0) {
      ASSERT_EQ(a.world().stateHash(), b.world().stateHash()) << "after step " << i;
      ++compared;
    }
  }
  EXPECT_EQ(compared, kSteps / 60);
}

TEST(Determinism, ScriptedCrashesRepeatExactly) {
  for (ScenarioKind kind : {ScenarioKind::Headon, ScenarioKind::Pileup}) {
    Session a(scenario(kind)), b(scenario(kind));
    stepFor(a, 4.0);
    stepFor(b, 4.0);
    EXPECT_EQ(a.world().stateHash(), b.world().stateHash()) << scenarioName(kind);
    EXPECT_EQ(a.takeImpacts().size(), b.takeImpacts().size()) << scenarioName(kind);
  }
}

TEST(Determinism, ADifferentSeedGivesADifferentRace) {
  ScenarioSettings one = scenario(ScenarioKind::Race), two = one;
  two.seed = 2;
  Session a(one), b(two);
  stepFor(a, 8.0);
  stepFor(b, 8.0);
  EXPECT_NE(a.world().stateHash(), b.world().stateHash());
}

// ---- Scripted crashes -----------------------------------------------------------------------------

// Impacts of a scenario collected over a run, with the simulated time each was taken at.
struct Recorded {
  physics::ImpactEvent event;
  double time;
};

std::vector<Recorded> record(Session& session, double seconds) {
  std::vector<Recorded> out;
  const double end = session.simSeconds() + seconds;
  while (session.simSeconds() < end - 1e-9) {
    session.step();
    for (const physics::ImpactEvent& e : session.takeImpacts()) out.push_back({e, session.simSeconds()});
  }
  return out;
}

TEST(Headon, BothCarsAreHitFromOppositeSidesWithinTwoSeconds) {
  ScenarioSettings settings = scenario(ScenarioKind::Headon);
  settings.speed = 30.0;
  Session session(settings);
  ASSERT_EQ(session.carCount(), 2);
  const std::vector<Recorded> impacts = record(session, 3.0);
  ASSERT_FALSE(impacts.empty());
  EXPECT_LT(impacts.front().time, 2.0);
  RecordProperty("first_impact_s", std::to_string(impacts.front().time));

  glm::dvec3 normal[2]{glm::dvec3(0.0), glm::dvec3(0.0)};
  int count[2] = {0, 0};
  for (const Recorded& r : impacts) {
    ASSERT_TRUE(r.event.car == 0 || r.event.car == 1);
    if (r.event.other < 0) continue;  // a later scrape along an arena wall is not the crash
    EXPECT_EQ(r.event.other, 1 - r.event.car);
    normal[r.event.car] += r.event.worldNormal;
    ++count[r.event.car];
  }
  ASSERT_GT(count[0], 0);
  ASSERT_GT(count[1], 0);
  const glm::dvec3 n0 = glm::normalize(normal[0]), n1 = glm::normalize(normal[1]);
  EXPECT_LT(glm::dot(n0, n1), -0.7) << "the two cars are pushed in opposite directions";
  // Car 0 drives along +Z into car 1: its front is pushed back (-Z), car 1's towards +Z.
  EXPECT_LT(n0.z, -0.5);
  EXPECT_GT(n1.z, 0.5);
}

TEST(Wall, OnlyCarZeroHitsAndOnlyTheWall) {
  ScenarioSettings settings = scenario(ScenarioKind::Wall, 2);  // two parked cars beside it
  settings.speed = 30.0;
  Session session(settings);
  ASSERT_EQ(session.carCount(), 3);
  const std::vector<Recorded> impacts = record(session, 3.0);
  ASSERT_FALSE(impacts.empty());
  EXPECT_LT(impacts.front().time, 2.0);
  for (const Recorded& r : impacts) {
    EXPECT_EQ(r.event.car, 0);
    EXPECT_EQ(r.event.other, -1);
  }
  // Head first into the wall ahead (+Z): the front (+Z local) is pushed back.
  EXPECT_GT(impacts.front().event.localPoint.z, 1.0);
  EXPECT_LT(impacts.front().event.worldNormal.z, -0.7);
}

TEST(Pileup, EightCarsKeepCrashingThroughTheSecondHalf) {
  Session session(scenario(ScenarioKind::Pileup));
  ASSERT_EQ(session.carCount(), 8);
  const std::vector<Recorded> impacts = record(session, 20.0);
  std::set<int> carsHitLate;
  int late = 0, carCar = 0;
  for (const Recorded& r : impacts) {
    if (r.time < 10.0) continue;
    ++late;
    carsHitLate.insert(r.event.car);
    if (r.event.other >= 0) ++carCar;
  }
  RecordProperty("impacts_total", int(impacts.size()));
  RecordProperty("impacts_second_half", late);
  std::cout << "[ pileup ] " << impacts.size() << " impacts in 20 s, " << late << " in the second half (" << carCar
            << " car-car), " << carsHitLate.size() << " cars hit\n";
  EXPECT_GE(late, 10) << "the pile-up should keep going, not end with the first crash";
  EXPECT_GE(carCar, 5);
  EXPECT_GE(carsHitLate.size(), 4u);
  EXPECT_EQ(session.world().nanResets(), 0);
}

// The benchmark's worst case: 12 cars on a spiral, car i at 6 + 3 i m from the centre, all driving
// in at half of --speed 40; from 0.67 s to 2.67 s (the full benchmark's timed frames) some car is
// hit, or its crush grows, in at least half of the 1/60 s frames.
TEST(Arena, TwelveCarsOnASpiralKeepTheBodiesDentingInMostFrames) {
  ScenarioSettings settings = scenario(ScenarioKind::Arena);
  settings.speed = 40.0;
  Session session(settings);
  ASSERT_EQ(session.carCount(), 12);
  for (int i = 0; i < session.carCount(); ++i) {
    const glm::dvec3 p = session.world().car(i).chassis.position;
    EXPECT_NEAR(std::hypot(p.x, p.z), 6.0 + 3.0 * i, 0.01) << "car " << i;
    EXPECT_NEAR(session.world().car(i).speed, 20.0, 0.01) << "car " << i;
  }
  std::vector<uint32_t> revisions(size_t(session.carCount()), 0);
  int framesWithImpacts = 0, framesWithCrush = 0;
  const int first = 40, last = 160;
  for (int frame = 0; frame < last; ++frame) {
    session.advance(1.0 / 60.0);
    const bool events = !session.takeImpacts().empty();
    bool crushed = false;
    for (int car = 0; car < session.carCount(); ++car) {
      crushed |= session.world().damage(car).revision != revisions[size_t(car)];
      revisions[size_t(car)] = session.world().damage(car).revision;
    }
    if (frame < first) continue;
    framesWithImpacts += events || crushed;
    framesWithCrush += crushed;
  }
  std::cout << "[ arena ] " << framesWithImpacts << " of " << last - first << " frames with an impact, " << framesWithCrush
            << " with crush growing\n";
  EXPECT_GE(2 * framesWithImpacts, last - first);
  EXPECT_GE(3 * framesWithCrush, last - first) << "a third of the frames, at least, redraw a body";
  EXPECT_EQ(session.world().nanResets(), 0);
}

// ---- Settings -------------------------------------------------------------------------------------

TEST(SessionSettings, DefaultCarCountsPerScenario) {
  EXPECT_EQ(Session(scenario(ScenarioKind::Race)).carCount(), 4);
  EXPECT_EQ(Session(scenario(ScenarioKind::Headon)).carCount(), 2);
  EXPECT_EQ(Session(scenario(ScenarioKind::Pileup)).carCount(), 8);
  EXPECT_EQ(Session(scenario(ScenarioKind::Wall)).carCount(), 1);
  EXPECT_EQ(Session(scenario(ScenarioKind::Arena)).carCount(), 12);
  EXPECT_EQ(Session(scenario(ScenarioKind::Derby)).carCount(), 8);
  EXPECT_EQ(Session(scenario(ScenarioKind::Race, kMaxOpponents)).carCount(), kMaxOpponents + 1);
}

TEST(SessionSettings, OutOfRangeSettingsThrow) {
  EXPECT_THROW(Session(scenario(ScenarioKind::Race, kMaxOpponents + 1)), std::invalid_argument);
  ScenarioSettings s = scenario(ScenarioKind::Headon);
  s.speed = 0.0;
  EXPECT_THROW(Session{s}, std::invalid_argument);
  s.speed = std::nan("");
  EXPECT_THROW(Session{s}, std::invalid_argument);
  s = scenario(ScenarioKind::Race);
  s.laps = 0;
  EXPECT_THROW(Session{s}, std::invalid_argument);
  s = scenario(ScenarioKind::Swipe);
  for (double angle : {0.0, -10.0, 91.0, std::nan("")}) {
    s.angle = angle;
    EXPECT_THROW(Session{s}, std::invalid_argument) << angle;
  }
}

TEST(SessionSettings, ScenarioNamesRoundTrip) {
  for (ScenarioKind kind : {ScenarioKind::Race, ScenarioKind::Headon, ScenarioKind::Pileup, ScenarioKind::Wall,
                            ScenarioKind::Tbone, ScenarioKind::Rear, ScenarioKind::Arena, ScenarioKind::Swipe,
                            ScenarioKind::Derby})
    EXPECT_EQ(parseScenarioKind(scenarioName(kind)), kind);
  EXPECT_STREQ(scenarioName(ScenarioKind::Arena), "arena");
  EXPECT_FALSE(parseScenarioKind("Race").has_value());
  EXPECT_FALSE(parseScenarioKind("").has_value());
}

// ---- Side-swipes and glass -----------------------------------------------------------------------

// The scripted crash as `--headless --seed 4 --frames 240` runs it: 4 s of simulated time.
std::unique_ptr<Session> crashed(ScenarioKind kind, double speed, double angle = 15.0) {
  ScenarioSettings s = scenario(kind);
  s.speed = speed;
  s.angle = angle;
  s.seed = 4;
  auto session = std::make_unique<Session>(s);
  stepFor(*session, 4.0);
  return session;
}

double sideCrush(const Session& session) {
  const physics::DamageState& d = session.world().damage(0);
  return std::max(d.zone(physics::Zone::Left).deepest(), d.zone(physics::Zone::Right).deepest());
}

TEST(Swipe, AGlanceCrushesByItsNormalSpeedOnly) {
  // The normal speed at 15 degrees is 0.37 of that at 45: the crush of the linear model with it.
  const double glance = sideCrush(*crashed(ScenarioKind::Swipe, 30.0, 15.0));
  const double square = sideCrush(*crashed(ScenarioKind::Swipe, 30.0, 45.0));
  std::printf("[ measured ] swipe 30 m/s: side crush %.3f m at 15 deg, %.3f m at 45 deg (ratio %.2f)\n", glance, square,
              glance / square);
  EXPECT_GT(square, 0.1);
  EXPECT_LE(glance, 0.5 * square);
  EXPECT_GT(glance, 0.0) << "a glance at 30 m/s still dents the corner";
}

TEST(Glass, AWallCrashBreaksBothHeadlightsAndAHeadOnBothWindscreens) {
  using physics::Pane, physics::paneBit;
  const auto wall = crashed(ScenarioKind::Wall, 30.0);
  const uint32_t lamps = paneBit(Pane::HeadlightLeft) | paneBit(Pane::HeadlightRight);
  EXPECT_EQ(wall->world().damage(0).brokenPanes & lamps, lamps);
  EXPECT_EQ(wall->world().damage(0).brokenPanes & paneBit(Pane::TaillightLeft), 0u) << "the rear took nothing";
  const auto headon = crashed(ScenarioKind::Headon, 30.0);
  for (int car = 0; car < 2; ++car) EXPECT_TRUE(headon->world().damage(car).brokenPanes & paneBit(Pane::Windscreen)) << car;
  // A knock that crushes the front 5 cm cracks the lamps' lenses and breaks nothing; 20 cm breaks them.
  const physics::VehicleSettings car;
  for (const double depth : {0.05, 0.2}) {
    physics::DamageState d = wall->world().damage(0);
    d.zone(physics::Zone::Front).depth.fill(depth);
    d.zone(physics::Zone::Roof).depth.fill(0.0);
    physics::deriveGlassDamage(car, d);
    EXPECT_EQ(d.crackedPanes & lamps, lamps) << depth;
    EXPECT_EQ(d.brokenPanes & lamps, depth > 0.1 ? lamps : 0u) << depth;
    EXPECT_EQ(d.brokenPanes & paneBit(Pane::Windscreen), 0u) << depth << " m leaves the pillars alone";
  }
}

TEST(HangingParts, AFiftyHeadOnLeavesAPartHangingOrOffOnEachCarAndACrushPastAThirdPopsTheBonnet) {
  using physics::PartKind;
  const PartKind kinds[] = {PartKind::FrontBumper, PartKind::RearBumper, PartKind::Bonnet, PartKind::Boot};
  ScenarioSettings s = scenario(ScenarioKind::Headon);
  s.speed = 50.0;
  s.seed = 4;
  s.vehicle.parts = physics::defaultParts(s.vehicle, kinds);
  Session session(s);
  for (int step = 0; step < 480; ++step) {
    session.step();
    for (int car = 0; car < 2; ++car) {
      const physics::DamageState& d = session.world().damage(car);
      ASSERT_EQ(d.hangingPartMask & d.detachedPartMask, 0u) << "a part hangs or is off, not both";
    }
  }
  for (int car = 0; car < 2; ++car) {
    const physics::DamageState& d = session.world().damage(car);
    EXPECT_TRUE(d.hangingPartMask != 0 || d.detachedParts >= 1) << car;
  }
  // A milder crush pops the bonnet (front crush past 0.3 m) and leaves it hanging on its hinge,
  // where the debris list shows its body.
  ScenarioSettings wall = scenario(ScenarioKind::Wall);
  wall.speed = 12.0;
  wall.vehicle.parts = physics::defaultParts(wall.vehicle, kinds);
  Session popped(wall);
  stepFor(popped, 4.0);
  const physics::DamageState& d = popped.world().damage(0);
  ASSERT_GT(d.zone(physics::Zone::Front).deepest(), 0.3);
  EXPECT_TRUE(d.hangingPartMask & physics::partBit(PartKind::Bonnet));
  const std::vector<physics::PartDebris> pieces = popped.world().debris();
  EXPECT_TRUE(std::any_of(pieces.begin(), pieces.end(), [](const physics::PartDebris& p) { return p.kind == PartKind::Bonnet; }));
}

TEST(SessionClock, AdvanceStepsWholeStepsAndKeepsTheRest) {
  Session session(scenario(ScenarioKind::Wall));
  for (int frame = 0; frame < 60; ++frame) session.advance(1.0 / 60.0);
  EXPECT_EQ(session.world().stepCount(), 120u) << "60 frames of 1/60 s are exactly 120 steps of 1/120 s";
  session.advance(0.004);  // less than a step: kept for later
  EXPECT_EQ(session.world().stepCount(), 120u);
  session.advance(0.005);
  EXPECT_EQ(session.world().stepCount(), 121u);
}

}  // namespace
}  // namespace crumple::game
