#include "sound_feed.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace crumple::app {

void SoundFeed::update(audio::Mixer& mixer, const game::Session& session, const std::vector<physics::ImpactEvent>& impacts,
                       const render::CameraView& view, double dt) {
  const physics::World& world = session.world();
  const double now = session.simSeconds();
  lastSpeed_.resize(size_t(world.carCount()), 0.0);
  scrapeUntil_.resize(size_t(world.carCount()), -1.0);
  // One crash per pair of bodies per frame: a car-car contact is reported once for each car, so only
  // the lower-numbered car's events count; a wall hit has other = -1.
  std::map<std::pair<int, int>, audio::CrashSound> crashes;
  for (const physics::ImpactEvent& e : impacts) {
    scrapeUntil_[size_t(e.car)] = now + 0.25;  // contact keeps the scrape going a moment
    if (e.other >= 0 && e.other < e.car) continue;
    audio::CrashSound& crash = crashes[{e.car, e.other}];
    const float weight = float(e.impulse);
    crash.position = (crash.position * crash.impulse + glm::vec3(e.worldPoint) * weight) / std::max(1e-6f, crash.impulse + weight);
    crash.impulse += weight;
  }
  std::vector<audio::CrashSound> crashList;
  for (const auto& [pair, crash] : crashes) crashList.push_back(crash);
  std::vector<audio::CarSound> cars(size_t(world.carCount()));
  for (int i = 0; i < world.carCount(); ++i) {
    const physics::VehicleState state = world.car(i);
    audio::CarSound& car = cars[size_t(i)];
    car.position = glm::vec3(state.chassis.position);
    car.velocity = glm::vec3(state.velocity);
    car.rpm = float(state.rpm);
    // Load from the acceleration along the car (the drivers' throttle is theirs): 4 m/s^2 is full.
    const double accel = dt > 0.0 ? (state.speed - lastSpeed_[size_t(i)]) / dt : 0.0;
    lastSpeed_[size_t(i)] = state.speed;
    car.load = float(std::clamp(accel / 4.0, 0.0, 1.0));
    const glm::dvec3 across = state.chassis.rotation * glm::dvec3(1.0, 0.0, 0.0);
    car.slipSpeed = float(std::abs(glm::dot(state.velocity, across)));
    if (now < scrapeUntil_[size_t(i)]) car.scrapeSpeed = float(glm::length(glm::dvec3(state.velocity.x, 0.0, state.velocity.z)));
  }
  audio::Listener listener;
  listener.position = view.eye;
  listener.forward = glm::normalize(view.target - view.eye + glm::vec3(0.0f, 0.0f, 1e-6f));
  listener.velocity = dt > 0.0 ? (view.eye - lastEye_) / float(dt) : glm::vec3(0.0f);
  if (glm::length(listener.velocity) > 200.0f) listener.velocity = glm::vec3(0.0f);  // a camera cut, not a flight
  lastEye_ = view.eye;
  mixer.update(listener, cars, crashList);
}

}  // namespace crumple::app
