#pragma once
// Keyboard and gamepad through GLFW: held keys for driving, presses for actions (bound to keys by the
// player's settings) and for menu navigation (fixed: arrows, Enter, Esc; the gamepad's d-pad, A, B, Start).
#include "crumple/game/controls.hpp"

#include <map>
#include <string>
#include <vector>

struct GLFWwindow;

namespace crumple::app {

enum class PlayerAction { Pause, ResetCar, Repair, CycleCamera, ToggleDeform, ToggleContacts, InstantReplay, Fullscreen };
enum class MenuKey { Up, Down, Left, Right, Select, Back };

// GLFW's key code for a key name ("A".."Z", "0".."9", "F1".."F12", "Up", "Space", "Escape", ...); -1
// for a name it does not know.
int keyCode(const std::string& name);

class PlayerInput {
 public:
  // bindings: action name -> key names, as in UserSettings::keys (every name known to keyCode).
  PlayerInput(GLFWwindow* window, const std::map<std::string, std::vector<std::string>>& bindings);
  ~PlayerInput();
  PlayerInput(const PlayerInput&) = delete;
  PlayerInput& operator=(const PlayerInput&) = delete;

  // Events since the last poll: key presses and gamepad button edges.
  void poll();
  game::ControlState controls() const;
  bool held(int glfwKey) const;
  std::vector<PlayerAction> takeActions();
  std::vector<MenuKey> takeMenuKeys();

 private:
  static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);
  bool boundHeld(const char* action) const;
  void pollGamepad();

  GLFWwindow* window_;
  std::map<int, std::vector<PlayerAction>> actionKeys_;  // GLFW key -> the actions it triggers
  std::map<std::string, std::vector<int>> heldKeys_;     // driving action -> GLFW keys
  std::vector<PlayerAction> actions_;
  std::vector<MenuKey> menuKeys_;
  unsigned padButtons_ = 0;                              // last poll's buttons, for edges
  int padStickY_ = 0;                                    // -1, 0, +1: the stick as a d-pad
};

}  // namespace crumple::app
