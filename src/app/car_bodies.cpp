#include "crumple/app/car_bodies.hpp"

#include <chrono>

namespace crumple::app {

CarBodies::CarBodies(const warp::SurfaceMesh& mesh, int cars, const warp::WarpSettings& settings) {
  bodies_.reserve(size_t(cars));
  for (int i = 0; i < cars; ++i) bodies_.emplace_back(mesh, settings);
}

warp::Impact toWarpImpact(const physics::ImpactEvent& event) {
  warp::Impact impact;
  impact.point = glm::vec3(event.localPoint);
  impact.direction = glm::vec3(event.localNormal);
  impact.impulse = float(event.impulse);
  return impact;
}

void CarBodies::apply(const std::vector<physics::ImpactEvent>& impacts, bool bruteForce) {
  const auto start = std::chrono::steady_clock::now();
  for (const physics::ImpactEvent& event : impacts) {
    if (event.car < 0 || event.car >= count()) continue;
    warp::DeformableBody& target = bodies_[size_t(event.car)];
    const warp::Impact impact = toWarpImpact(event);
    const warp::ImpactOutcome outcome = bruteForce ? target.applyImpactBruteForce(impact) : target.applyImpact(impact);
    if (outcome.status == warp::ImpactStatus::Applied) {
      ++stats_.impacts;
      stats_.verticesMoved += outcome.verticesMoved;
    } else if (outcome.status == warp::ImpactStatus::Rejected) {
      ++stats_.rejected;
    }
  }
  stats_.cpuMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void CarBodies::repair(int car) { bodies_[size_t(car)].repair(); }

}  // namespace crumple::app
