#include "race_history.hpp"

#include "crumple/app/visuals.hpp"

#include <algorithm>

namespace crumple::app {

const physics::DamageState* RaceHistory::find(int id) const {
  for (const auto& [key, state] : damage)
    if (key == id) return &state;
  return nullptr;
}

void RaceHistory::record(const game::Session& session) {
  RaceMoment moment;
  moment.simSeconds = session.simSeconds();
  const std::vector<physics::PartDebris> debris = session.world().debris();
  for (int car = 0; car < session.carCount(); ++car) {
    moment.poses.push_back(carPoses(session.world(), car, debris));
    const physics::DamageState& state = session.world().damage(car);
    const bool same = !moments.empty() && find(moments.back().damage[size_t(car)])->revision == state.revision;
    if (same) {
      moment.damage.push_back(moments.back().damage[size_t(car)]);
    } else {
      damage.emplace_back(nextDamageId, state);
      moment.damage.push_back(nextDamageId++);
    }
  }
  moments.push_back(std::move(moment));
  while (moments.front().simSeconds < session.simSeconds() - kSeconds) moments.pop_front();
  // Damage states no moment refers to any more (ids grow with time, so the oldest go first).
  int oldest = nextDamageId;
  for (const int id : moments.front().damage) oldest = std::min(oldest, id);
  while (!damage.empty() && damage.front().first < oldest) damage.pop_front();
}

}  // namespace crumple::app
