#include "player_input.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>

namespace crumple::app {

PlayerInput::PlayerInput(GLFWwindow* window) : window_(window) {
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, &PlayerInput::onKey);
}

PlayerInput::~PlayerInput() {
  glfwSetKeyCallback(window_, nullptr);
  glfwSetWindowUserPointer(window_, nullptr);
}

void PlayerInput::onKey(GLFWwindow* window, int key, int, int action, int) {
  if (action != GLFW_PRESS) return;
  auto* self = static_cast<PlayerInput*>(glfwGetWindowUserPointer(window));
  if (!self) return;
  switch (key) {
    case GLFW_KEY_ESCAPE: self->actions_.push_back(PlayerAction::Quit); break;
    case GLFW_KEY_P: self->actions_.push_back(PlayerAction::Pause); break;
    case GLFW_KEY_R: self->actions_.push_back(PlayerAction::ResetCar); break;
    case GLFW_KEY_F: self->actions_.push_back(PlayerAction::Repair); break;
    case GLFW_KEY_C: self->actions_.push_back(PlayerAction::CycleCamera); break;
    case GLFW_KEY_F1: self->actions_.push_back(PlayerAction::ToggleDeform); break;
    case GLFW_KEY_F3: self->actions_.push_back(PlayerAction::ToggleContacts); break;
    default: break;
  }
}

void PlayerInput::poll() { glfwPollEvents(); }

std::vector<PlayerAction> PlayerInput::takeActions() {
  std::vector<PlayerAction> out;
  out.swap(actions_);
  return out;
}

game::ControlState PlayerInput::controls() const {
  auto held = [&](int a, int b) { return glfwGetKey(window_, a) == GLFW_PRESS || glfwGetKey(window_, b) == GLFW_PRESS; };
  game::ControlState state;
  state.accelerate = held(GLFW_KEY_UP, GLFW_KEY_W);
  state.brake = held(GLFW_KEY_DOWN, GLFW_KEY_S);
  state.left = held(GLFW_KEY_LEFT, GLFW_KEY_A);
  state.right = held(GLFW_KEY_RIGHT, GLFW_KEY_D);
  state.handbrake = glfwGetKey(window_, GLFW_KEY_SPACE) == GLFW_PRESS;
  GLFWgamepadstate pad;
  if (glfwJoystickIsGamepad(GLFW_JOYSTICK_1) && glfwGetGamepadState(GLFW_JOYSTICK_1, &pad)) {
    constexpr float kDeadZone = 0.12f;
    const float x = pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X];
    state.padSteer = std::abs(x) < kDeadZone ? 0.0 : -double(x);  // stick right = steer right = negative
    state.padThrottle = (pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER] + 1.0) / 2.0;  // triggers rest at -1
    state.padBrake = (pad.axes[GLFW_GAMEPAD_AXIS_LEFT_TRIGGER] + 1.0) / 2.0;
    state.handbrake = state.handbrake || pad.buttons[GLFW_GAMEPAD_BUTTON_A] == GLFW_PRESS;
  }
  return state;
}

}  // namespace crumple::app
