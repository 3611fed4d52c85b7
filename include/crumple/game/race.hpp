#pragma once
// Race rules: countdown, checkpoints in order, laps, times, live positions.
#include "crumple/game/track.hpp"

#include <glm/vec2.hpp>

#include <vector>

namespace crumple::game {

struct RaceSettings {
  int laps = 3;
  double countdown = 3.0;         // s before the start ("3-2-1")
  double maxCheckpointJump = 30.0; // m; a larger jump along the track in one update is not driving
};

struct RaceCar {
  int nextCheckpoint = 1;     // the checkpoint this car must pass next (0 = the finish line)
  int lapsCompleted = 0;
  double distance = 0.0;      // m along the track, last update
  double lateral = 0.0;       // m from the centreline, last update
  int sample = -1;            // track sample found last update (search hint)
  double lapStart = 0.0;      // s, race time the current lap began
  double lastLap = 0.0;       // s, 0 until a lap is done
  double bestLap = 0.0;       // s, 0 until a lap is done
  bool finished = false;
  bool retired = false;       // could not go on (lost its wheels): DNF, ranked behind every runner
  double finishTime = 0.0;    // s of race time
  int position = 1;           // 1 = leading
};

class Race {
 public:
  Race(const Track& track, int cars, const RaceSettings& settings = {});

  // Advances race time by dt seconds with the cars' current ground positions (x, z).
  void update(double dt, const std::vector<glm::dvec2>& carPositions);
  // The car was put back on the track by hand: its next update must not count as driving.
  void carReset(int car);
  // The car is out of the race (DNF); the race ends when every car has finished or retired.
  void retire(int car);

  bool started() const { return time_ >= settings_.countdown; }
  // Seconds left before the start (0 once started).
  double countdownLeft() const;
  double raceTime() const;  // s since the start, 0 before
  bool finished() const;    // every car has finished or retired
  const RaceSettings& settings() const { return settings_; }
  const std::vector<RaceCar>& cars() const { return cars_; }
  // Progress in metres: laps and checkpoints driven (for positions).
  double progress(int car) const;

 private:
  void passCheckpoints(int car, double previousDistance, double newDistance, double lateral);
  void rankPositions();

  const Track& track_;
  RaceSettings settings_;
  std::vector<RaceCar> cars_;
  std::vector<bool> justReset_;
  double time_ = 0.0;
  int finishedCount_ = 0;
};

}  // namespace crumple::game
