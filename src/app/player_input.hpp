#pragma once
// Keyboard and gamepad through GLFW: held keys for driving, presses for actions.
#include "crumple/game/controls.hpp"

#include <vector>

struct GLFWwindow;

namespace crumple::app {

enum class PlayerAction { Quit, Pause, ResetCar, Repair, CycleCamera, ToggleDeform, ToggleContacts };

class PlayerInput {
 public:
  explicit PlayerInput(GLFWwindow* window);
  ~PlayerInput();
  PlayerInput(const PlayerInput&) = delete;
  PlayerInput& operator=(const PlayerInput&) = delete;

  void poll();
  game::ControlState controls() const;
  std::vector<PlayerAction> takeActions();

 private:
  static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);

  GLFWwindow* window_;
  std::vector<PlayerAction> actions_;
};

}  // namespace crumple::app
