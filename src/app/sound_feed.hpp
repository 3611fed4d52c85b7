#pragma once
// Private to app: what the mixer hears of a race each frame. Car states become voices (engine from
// RPM and load, squeal from sideways slip, scrape while touching), impacts become one crash per pair
// of bodies, the camera becomes the listener; the audio module sees only these plain structs.
#include "crumple/audio/audio.hpp"
#include "crumple/game/session.hpp"
#include "crumple/render/renderer.hpp"

#include <vector>

namespace crumple::app {

class SoundFeed {
 public:
  void update(audio::Mixer& mixer, const game::Session& session, const std::vector<physics::ImpactEvent>& impacts,
              const render::CameraView& view, double dt);

 private:
  std::vector<double> lastSpeed_;    // m/s per car last frame: load from the acceleration
  std::vector<double> scrapeUntil_;  // sim s per car: a contact keeps the scrape going a moment
  glm::vec3 lastEye_{0.0f};          // the camera last frame: the listener's velocity (doppler)
};

}  // namespace crumple::app
