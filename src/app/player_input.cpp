#include "player_input.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>

namespace crumple::app {

namespace {

const std::map<std::string, int>& keyNames() {
  static const std::map<std::string, int> names = [] {
    std::map<std::string, int> n = {
        {"Up", GLFW_KEY_UP},         {"Down", GLFW_KEY_DOWN},         {"Left", GLFW_KEY_LEFT},
        {"Right", GLFW_KEY_RIGHT},   {"Space", GLFW_KEY_SPACE},       {"Enter", GLFW_KEY_ENTER},
        {"Escape", GLFW_KEY_ESCAPE}, {"Tab", GLFW_KEY_TAB},           {"Backspace", GLFW_KEY_BACKSPACE},
        {"Insert", GLFW_KEY_INSERT}, {"Delete", GLFW_KEY_DELETE},     {"Home", GLFW_KEY_HOME},
        {"End", GLFW_KEY_END},       {"PageUp", GLFW_KEY_PAGE_UP},    {"PageDown", GLFW_KEY_PAGE_DOWN},
        {"LeftShift", GLFW_KEY_LEFT_SHIFT},     {"RightShift", GLFW_KEY_RIGHT_SHIFT},
        {"LeftControl", GLFW_KEY_LEFT_CONTROL}, {"RightControl", GLFW_KEY_RIGHT_CONTROL},
        {"LeftAlt", GLFW_KEY_LEFT_ALT},         {"RightAlt", GLFW_KEY_RIGHT_ALT},
    };
    for (char c = 'A'; c <= 'Z'; ++c) n[std::string(1, c)] = GLFW_KEY_A + (c - 'A');
    for (char c = '0'; c <= '9'; ++c) n[std::string(1, c)] = GLFW_KEY_0 + (c - '0');
    for (int f = 1; f <= 12; ++f) n["F" + std::to_string(f)] = GLFW_KEY_F1 + f - 1;
    return n;
  }();
  return names;
}

// The bindable presses; driving actions (accelerate, brake, left, right, handbrake) are held instead.
const std::map<std::string, PlayerAction>& pressActions() {
  static const std::map<std::string, PlayerAction> actions = {
      {"pause", PlayerAction::Pause},           {"reset", PlayerAction::ResetCar},
      {"repair", PlayerAction::Repair},         {"camera", PlayerAction::CycleCamera},
      {"deform", PlayerAction::ToggleDeform},   {"contacts", PlayerAction::ToggleContacts},
      {"replay", PlayerAction::InstantReplay},
  };
  return actions;
}

}  // namespace

int keyCode(const std::string& name) {
  const auto it = keyNames().find(name);
  return it == keyNames().end() ? -1 : it->second;
}

PlayerInput::PlayerInput(GLFWwindow* window, const std::map<std::string, std::vector<std::string>>& bindings)
    : window_(window) {
  for (const auto& [action, keys] : bindings) {
    const auto press = pressActions().find(action);
    for (const std::string& name : keys) {
      const int code = keyCode(name);
      if (code < 0) continue;  // settings validated the names
      if (press != pressActions().end()) actionKeys_[code].push_back(press->second);
      else heldKeys_[action].push_back(code);
    }
  }
  actionKeys_[GLFW_KEY_F11].push_back(PlayerAction::Fullscreen);  // not rebindable: it is the window's
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, &PlayerInput::onKey);
}

PlayerInput::~PlayerInput() {
  glfwSetKeyCallback(window_, nullptr);
  glfwSetWindowUserPointer(window_, nullptr);
}

void PlayerInput::onKey(GLFWwindow* window, int key, int, int action, int) {
  auto* self = static_cast<PlayerInput*>(glfwGetWindowUserPointer(window));
  if (!self || action == GLFW_RELEASE) return;
  // Menus repeat while a key is held; game actions happen once per press.
  switch (key) {
    case GLFW_KEY_UP: self->menuKeys_.push_back(MenuKey::Up); break;
    case GLFW_KEY_DOWN: self->menuKeys_.push_back(MenuKey::Down); break;
    case GLFW_KEY_LEFT: self->menuKeys_.push_back(MenuKey::Left); break;
    case GLFW_KEY_RIGHT: self->menuKeys_.push_back(MenuKey::Right); break;
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER: self->menuKeys_.push_back(MenuKey::Select); break;
    case GLFW_KEY_ESCAPE: self->menuKeys_.push_back(MenuKey::Back); break;
    default: break;
  }
  if (action != GLFW_PRESS) return;
  if (const auto it = self->actionKeys_.find(key); it != self->actionKeys_.end())
    self->actions_.insert(self->actions_.end(), it->second.begin(), it->second.end());
}

void PlayerInput::poll() {
  glfwPollEvents();
  pollGamepad();
}

void PlayerInput::pollGamepad() {
  GLFWgamepadstate pad;
  if (!glfwJoystickIsGamepad(GLFW_JOYSTICK_1) || !glfwGetGamepadState(GLFW_JOYSTICK_1, &pad)) return;
  unsigned buttons = 0;
  for (int b = 0; b <= GLFW_GAMEPAD_BUTTON_LAST; ++b)
    if (pad.buttons[b] == GLFW_PRESS) buttons |= 1u << b;
  const unsigned pressed = buttons & ~padButtons_;
  padButtons_ = buttons;
  auto edge = [&](int button) { return (pressed & (1u << button)) != 0; };
  if (edge(GLFW_GAMEPAD_BUTTON_DPAD_UP)) menuKeys_.push_back(MenuKey::Up);
  if (edge(GLFW_GAMEPAD_BUTTON_DPAD_DOWN)) menuKeys_.push_back(MenuKey::Down);
  if (edge(GLFW_GAMEPAD_BUTTON_DPAD_LEFT)) menuKeys_.push_back(MenuKey::Left);
  if (edge(GLFW_GAMEPAD_BUTTON_DPAD_RIGHT)) menuKeys_.push_back(MenuKey::Right);
  if (edge(GLFW_GAMEPAD_BUTTON_A)) menuKeys_.push_back(MenuKey::Select);
  if (edge(GLFW_GAMEPAD_BUTTON_B)) menuKeys_.push_back(MenuKey::Back);
  if (edge(GLFW_GAMEPAD_BUTTON_START)) actions_.push_back(PlayerAction::Pause);
  if (edge(GLFW_GAMEPAD_BUTTON_Y)) actions_.push_back(PlayerAction::ResetCar);
  if (edge(GLFW_GAMEPAD_BUTTON_X)) actions_.push_back(PlayerAction::CycleCamera);
  if (edge(GLFW_GAMEPAD_BUTTON_BACK)) actions_.push_back(PlayerAction::InstantReplay);
  // The stick pushed past half way counts as one d-pad press until it comes back.
  const float y = pad.axes[GLFW_GAMEPAD_AXIS_LEFT_Y];
  const int stick = y < -0.6f ? -1 : y > 0.6f ? 1 : 0;
  if (stick != padStickY_ && stick != 0) menuKeys_.push_back(stick < 0 ? MenuKey::Up : MenuKey::Down);
  padStickY_ = stick;
}

std::vector<PlayerAction> PlayerInput::takeActions() {
  std::vector<PlayerAction> out;
  out.swap(actions_);
  return out;
}

std::vector<MenuKey> PlayerInput::takeMenuKeys() {
  std::vector<MenuKey> out;
  out.swap(menuKeys_);
  return out;
}

bool PlayerInput::held(int glfwKey) const { return glfwGetKey(window_, glfwKey) == GLFW_PRESS; }

bool PlayerInput::boundHeld(const char* action) const {
  const auto it = heldKeys_.find(action);
  if (it == heldKeys_.end()) return false;
  return std::any_of(it->second.begin(), it->second.end(), [&](int key) { return held(key); });
}

game::ControlState PlayerInput::controls() const {
  game::ControlState state;
  state.accelerate = boundHeld("accelerate");
  state.brake = boundHeld("brake");
  state.left = boundHeld("left");
  state.right = boundHeld("right");
  state.handbrake = boundHeld("handbrake");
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
