#pragma once
// Private to app: the race's last seconds, kept for the instant replay.
#include "crumple/game/session.hpp"
#include "crumple/render/renderer.hpp"

#include <deque>
#include <utility>
#include <vector>

namespace crumple::app {

// What the instant replay shows: poses of every car each frame, and the damage drawn when it changed.
struct RaceMoment {
  double simSeconds = 0.0;
  std::vector<render::CarPoses> poses;
  std::vector<int> damage;  // per car, index into RaceHistory::damage
};
struct RaceHistory {
  static constexpr double kSeconds = 10.0;  // how far back the instant replay reaches
  std::deque<RaceMoment> moments;
  std::deque<std::pair<int, physics::DamageState>> damage;  // (id, state), oldest first
  int nextDamageId = 0;

  // This frame's moment; moments older than kSeconds, and damage no moment refers to, are dropped.
  void record(const game::Session& session);
  const physics::DamageState* find(int id) const;
};

}  // namespace crumple::app
