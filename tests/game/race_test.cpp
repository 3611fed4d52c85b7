// Race rules, fed with positions computed from the centreline (no physics): checkpoints in order,
// laps, lap times in simulated seconds, positions, finish, countdown.
#include "crumple/game/race.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace crumple::game {
namespace {

constexpr double kRaceFrame = 1.0 / 60.0;

class RaceOnDefaultTrack : public ::testing::Test {
 protected:
  // A car's position as a function of race time: distance along the track and lateral offset.
  struct Path {
    std::function<double(double)> distance;
    std::function<double(double)> lateral = [](double) { return 0.0; };
  };

  glm::dvec2 pointAt(double distance, double lateral) const {
    const TrackSample s = track.sampleAt(distance);
    return s.point + glm::dvec2(s.tangent.y, -s.tangent.x) * lateral;  // + lateral = left
  }

  // Steps the race with every car on its path until `seconds` of simulated time have passed.
  void run(Race& race, const std::vector<Path>& paths, double seconds) {
    std::vector<glm::dvec2> positions(paths.size());
    for (; clock + kRaceFrame <= seconds + 1e-9; clock += kRaceFrame) {
      for (size_t i = 0; i < paths.size(); ++i) positions[i] = pointAt(paths[i].distance(clock + kRaceFrame), paths[i].lateral(clock + kRaceFrame));
      race.update(kRaceFrame, positions);
    }
  }

  // Standing start from `grid` m behind the line once the countdown is over, at constant speed.
  Path driving(double speed, double grid, double countdown) const {
    return {[=](double t) { return -grid + speed * std::max(0.0, t - countdown); }};
  }

  Track track;
  double clock = 0.0;  // s of simulated time fed to the race so far
};

TEST_F(RaceOnDefaultTrack, ALapIsCreditedAfterTheWholeLoopWithItsSimulatedTime) {
  RaceSettings settings;
  Race race(track, 1, settings);
  const double speed = 40.0, grid = 10.0;
  const double L = track.length();
  const Path path = driving(speed, grid, settings.countdown);

  // Just short of the line after the whole loop: no lap yet.
  const double almost = settings.countdown + (L + grid - 5.0) / speed;
  run(race, {path}, almost);
  EXPECT_EQ(race.cars()[0].lapsCompleted, 0);
  EXPECT_EQ(race.cars()[0].nextCheckpoint, 0) << "every intermediate checkpoint should have been passed";

  run(race, {path}, almost + 10.0 / speed);
  ASSERT_EQ(race.cars()[0].lapsCompleted, 1);
  // From the start signal to crossing the line, standing start behind it: (L + grid) / speed.
  const double expected = (L + grid) / speed;
  EXPECT_NEAR(race.cars()[0].lastLap, expected, 2.0 * kRaceFrame);
  EXPECT_NEAR(race.cars()[0].bestLap, expected, 2.0 * kRaceFrame);
  RecordProperty("lap_time_s", std::to_string(race.cars()[0].lastLap));
}

TEST_F(RaceOnDefaultTrack, SkippingACheckpointOffTheTrackIsNotALap) {
  RaceSettings settings;
  Race race(track, 2, settings);
  const double speed = 40.0;
  const double gate = track.checkpointDistance(1);  // on the main straight
  Path honest = driving(speed, 10.0, settings.countdown);
  Path cutter = driving(speed, 10.0, settings.countdown);
  // Around checkpoint 1 outside the walls, more than a track width to the right, then back.
  cutter.lateral = [&, d = cutter.distance](double t) {
    return std::abs(d(t) - gate) < 25.0 ? -1.3 * track.settings().width : 0.0;
  };
  run(race, {honest, cutter}, settings.countdown + (track.length() + 40.0) / speed);
  EXPECT_EQ(race.cars()[0].lapsCompleted, 1);
  EXPECT_EQ(race.cars()[1].lapsCompleted, 0);
  EXPECT_EQ(race.cars()[1].nextCheckpoint, 1) << "the skipped checkpoint is still the one to pass";
  EXPECT_EQ(race.cars()[0].position, 1);
  EXPECT_EQ(race.cars()[1].position, 2);
}

TEST_F(RaceOnDefaultTrack, DrivingBackwardsIsNeverALap) {
  RaceSettings settings;
  Race race(track, 1, settings);
  const double speed = 40.0;
  // The whole loop the wrong way round, through the line twice.
  run(race, {{[&](double t) { return -10.0 - speed * std::max(0.0, t - settings.countdown); }}},
      settings.countdown + 1.2 * track.length() / speed);
  EXPECT_EQ(race.cars()[0].lapsCompleted, 0);
  EXPECT_EQ(race.cars()[0].nextCheckpoint, 1);
}

TEST_F(RaceOnDefaultTrack, RockingBackAndForthOverTheLineCountsOneLap) {
  RaceSettings settings;
  Race race(track, 1, settings);
  const double speed = 40.0, L = track.length();
  const double lapDone = settings.countdown + (L + 10.0 + 5.0) / speed;  // 5 m past the line
  Path path{[&](double t) {
    if (t < lapDone) return -10.0 + speed * std::max(0.0, t - settings.countdown);
    // Then back over the line and forward over it again, three times.
    const double phase = std::fmod(t - lapDone, 2.0);  // 10 m/s, 10 m each way
    return L + 5.0 - 10.0 * (phase < 1.0 ? phase : 2.0 - phase);
  }};
  run(race, {path}, lapDone);
  ASSERT_EQ(race.cars()[0].lapsCompleted, 1);
  run(race, {path}, lapDone + 6.0);
  EXPECT_EQ(race.cars()[0].lapsCompleted, 1);
}

TEST_F(RaceOnDefaultTrack, PositionsRankByProgressAndLapsCount) {
  RaceSettings settings;
  settings.countdown = 0.0;
  Race race(track, 3, settings);
  const double L = track.length();
  // Car 0 is a lap up but only 100 m into its second lap; car 2 is 900 m into its first; car 1 600 m.
  std::vector<Path> paths = {
      {[&](double t) { return std::min(t, 1.0) / 1.0 * (L + 100.0); }},
      {[&](double t) { return std::min(t, 1.0) / 1.0 * 600.0; }},
      {[&](double t) { return std::min(t, 1.0) / 1.0 * 900.0; }},
  };
  // 1 s at 60 updates moves ~36 m per update for car 0: over maxCheckpointJump. Take 3 s instead.
  for (Path& p : paths) p.distance = [d = p.distance](double t) { return d(t / 3.0); };
  run(race, paths, 3.5);
  ASSERT_EQ(race.cars()[0].lapsCompleted, 1);
  EXPECT_EQ(race.cars()[0].position, 1);
  EXPECT_EQ(race.cars()[2].position, 2);
  EXPECT_EQ(race.cars()[1].position, 3);
  EXPECT_GT(race.progress(0), race.progress(2));
  EXPECT_GT(race.progress(2), race.progress(1));
}

TEST_F(RaceOnDefaultTrack, FinishesAfterTheSetNumberOfLaps) {
  RaceSettings settings;
  settings.laps = 2;
  Race race(track, 2, settings);
  const double L = track.length();
  const Path fast = driving(50.0, 10.0, settings.countdown);
  const Path slow = driving(40.0, 19.0, settings.countdown);
  const double fastDone = settings.countdown + (2.0 * L + 10.0 + 1.0) / 50.0;
  run(race, {fast, slow}, fastDone);
  EXPECT_TRUE(race.cars()[0].finished);
  EXPECT_EQ(race.cars()[0].lapsCompleted, 2);
  EXPECT_NEAR(race.cars()[0].finishTime, (2.0 * L + 10.0) / 50.0, 2.0 * kRaceFrame);
  EXPECT_FALSE(race.cars()[1].finished);
  EXPECT_FALSE(race.finished());

  const double slowDone = settings.countdown + (2.0 * L + 19.0 + 1.0) / 40.0;
  run(race, {fast, slow}, slowDone);
  EXPECT_TRUE(race.cars()[1].finished);
  EXPECT_TRUE(race.finished());
  // A finished car keeps driving, but its laps and result no longer change.
  EXPECT_EQ(race.cars()[0].lapsCompleted, 2);
  EXPECT_EQ(race.cars()[0].position, 1);
  EXPECT_EQ(race.cars()[1].position, 2);
}

TEST_F(RaceOnDefaultTrack, ARetiredCarIsRankedLastAndTheRaceStillEnds) {
  RaceSettings settings;
  settings.laps = 1;
  Race race(track, 2, settings);
  const double L = track.length();
  // Car 1 leads at first, then is wrecked (retires) half a lap in; car 0 carries on to the flag.
  const Path leader = driving(50.0, 10.0, settings.countdown);
  const Path chaser = driving(40.0, 19.0, settings.countdown);
  run(race, {chaser, leader}, settings.countdown + 0.5 * L / 50.0);
  EXPECT_EQ(race.cars()[1].position, 1);
  race.retire(1);
  EXPECT_TRUE(race.cars()[1].retired);
  EXPECT_EQ(race.cars()[1].position, 2) << "a DNF ranks behind every runner";
  EXPECT_FALSE(race.finished());
  const Path parked = {[&](double) { return race.cars()[1].distance; }};
  run(race, {chaser, parked}, settings.countdown + (L + 19.0 + 1.0) / 40.0);
  EXPECT_TRUE(race.cars()[0].finished);
  EXPECT_FALSE(race.cars()[1].finished);
  EXPECT_EQ(race.cars()[1].lapsCompleted, 0);
  EXPECT_TRUE(race.finished()) << "finished or retired, every car is done";
}

TEST_F(RaceOnDefaultTrack, NoCheckpointCountsBeforeTheStart) {
  RaceSettings settings;
  settings.countdown = 10.0;
  Race race(track, 1, settings);
  // A jumped start: through checkpoints 1 and 2 while the lights are still on.
  const double beyond = track.checkpointDistance(2) + 20.0;
  const Path jumper{[&](double t) { return -10.0 + std::min(beyond + 10.0, 80.0 * t); }};
  run(race, {jumper}, 9.0);
  EXPECT_FALSE(race.started());
  EXPECT_NEAR(race.countdownLeft(), 1.0, 1e-6);
  EXPECT_EQ(race.raceTime(), 0.0);
  EXPECT_EQ(race.cars()[0].nextCheckpoint, 1);
  run(race, {jumper}, 11.0);
  EXPECT_TRUE(race.started());
  EXPECT_NEAR(race.raceTime(), 1.0, 1e-6);
  EXPECT_EQ(race.cars()[0].nextCheckpoint, 1) << "standing still after the start passes nothing";
}

TEST_F(RaceOnDefaultTrack, AResetCarIsNotCreditedForTheJump) {
  RaceSettings settings;
  settings.countdown = 0.0;
  const double gate = track.checkpointDistance(1);
  for (bool reset : {false, true}) {
    Race race(track, 1, settings);
    clock = 0.0;
    run(race, {{[&](double t) { return (gate - 10.0) * std::min(1.0, t); }}}, 1.5);  // stops 10 m short
    ASSERT_EQ(race.cars()[0].nextCheckpoint, 1);
    // 20 m further in one update: short enough to count as driving, unless the car was put there.
    if (reset) race.carReset(0);
    race.update(kRaceFrame, {pointAt(gate + 10.0, 0.0)});
    EXPECT_EQ(race.cars()[0].nextCheckpoint, reset ? 1 : 2) << (reset ? "after a reset" : "driven");
  }
}

}  // namespace
}  // namespace crumple::game
