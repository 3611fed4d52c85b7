// The instant replay: the race's last seconds (RaceHistory) again at a quarter of their speed, seen from
// a free camera the player flies. The race stands still underneath and is restored on the way out.
#include "loop.hpp"
#include "race_screen.hpp"
#include "screens.hpp"

#include <GLFW/glfw3.h>
#include <glm/geometric.hpp>

#include <cmath>

namespace crumple::app {

namespace {

class InstantReplayScreen : public Screen {
 public:
  static constexpr double kSpeed = 0.25;     // replay seconds per real second
  static constexpr double kFlySpeed = 12.0;  // m/s of the free camera
  static constexpr double kTurnRate = 1.2;   // rad/s

  explicit InstantReplayScreen(RaceScreen& race) : race_(race), time_(race.history().moments.front().simSeconds) {
    race_.silence();
    const render::CameraView& view = race.view();
    eye_ = glm::dvec3(view.eye);
    const glm::dvec3 look = glm::normalize(glm::dvec3(view.target - view.eye) + glm::dvec3(0.0, 0.0, 1e-9));
    yaw_ = std::atan2(look.x, look.z);
    pitch_ = std::asin(std::clamp(look.y, -1.0, 1.0));
  }

  void frame(Loop& loop, const FrameInput& input, double dt) override {
    for (const PlayerAction action : input.actions)
      if (action == PlayerAction::InstantReplay || action == PlayerAction::Pause) done_ = true;
    for (const MenuKey key : input.menuKeys)
      if (key == MenuKey::Back) done_ = true;
    if (const PlayerInput* keys = input.device) fly(*keys, dt);
    time_ += dt * kSpeed;
    if (time_ > race_.history().moments.back().simSeconds) done_ = true;
    if (done_) loop.pop();
  }

  void draw(double) override {
    const auto& moments = race_.history().moments;
    // The last moment at or before the replay's time.
    size_t i = 0;
    while (i + 1 < moments.size() && moments[i + 1].simSeconds <= time_) ++i;
    const glm::dvec3 look(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), std::cos(pitch_) * std::cos(yaw_));
    render::CameraView view{glm::vec3(eye_), glm::vec3(eye_ + look), 0.9f};
    race_.drawMoment(moments[i], view, "REPLAY  x0.25");
  }

  void leave() override { race_.restore(); }
  render::Renderer* renderer() override { return race_.renderer(); }
  RaceScreen* race() override { return &race_; }

 private:
  void fly(const PlayerInput& keys, double dt) {
    // Real seconds, not replay seconds: the camera flies at its own pace in slow motion.
    yaw_ += kTurnRate * dt * ((keys.held(GLFW_KEY_LEFT) ? 1.0 : 0.0) - (keys.held(GLFW_KEY_RIGHT) ? 1.0 : 0.0));
    pitch_ = std::clamp(pitch_ + kTurnRate * dt * ((keys.held(GLFW_KEY_UP) ? 1.0 : 0.0) - (keys.held(GLFW_KEY_DOWN) ? 1.0 : 0.0)), -1.4, 1.4);
    const glm::dvec3 forward(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), std::cos(pitch_) * std::cos(yaw_));
    const glm::dvec3 left(std::cos(yaw_), 0.0, -std::sin(yaw_));
    const double along = (keys.held(GLFW_KEY_W) ? 1.0 : 0.0) - (keys.held(GLFW_KEY_S) ? 1.0 : 0.0);
    const double across = (keys.held(GLFW_KEY_A) ? 1.0 : 0.0) - (keys.held(GLFW_KEY_D) ? 1.0 : 0.0);
    eye_ += (forward * along + left * across) * kFlySpeed * dt;
    eye_.y = std::max(eye_.y, 0.3);  // not under the ground
  }

  RaceScreen& race_;
  double time_;  // sim seconds of the race being shown
  glm::dvec3 eye_;
  double yaw_ = 0.0, pitch_ = 0.0;
  bool done_ = false;
};

}  // namespace

ScreenFactory instantReplayScreen(RaceScreen& race) {
  return [&race] { return std::make_unique<InstantReplayScreen>(race); };
}

}  // namespace crumple::app
