#pragma once
// Private to app: the game is a stack of screens (menu, race, pause, results, instant replay) over one
// loop (loop.hpp). The top screen gets the frame's input; the ones below it wait.
#include "player_input.hpp"

#include <functional>
#include <memory>
#include <vector>

namespace crumple::render {
class Renderer;
}

namespace crumple::app {

class Loop;
class RaceScreen;

// One frame's input for the top screen. Empty in headless runs (no window, nobody at the keys).
struct FrameInput {
  const PlayerInput* device = nullptr;  // held keys and the gamepad; null headless
  std::vector<PlayerAction> actions;    // presses, in order
  std::vector<MenuKey> menuKeys;
};

class Screen {
 public:
  virtual ~Screen() = default;
  // One frame of dt seconds: input, simulation (race screens), the next screen (through the loop).
  virtual void frame(Loop& loop, const FrameInput& input, double dt) = 0;
  // Draws into its renderer (the caller swaps).
  virtual void draw(double dt) = 0;
  // The renderer this screen draws with (its own, or the race's underneath); null headless.
  virtual render::Renderer* renderer() = 0;
  // The window changed size: a screen that owns a renderer makes it anew, with its scene as it stands.
  virtual void rebuildScene() {}
  // The race this screen shows, if any: it reports at the end of the run.
  virtual RaceScreen* race() { return nullptr; }
  // Leaving for good (the loop destroys it next): last words that may fail, such as writing a file.
  virtual void leave() {}
};

using ScreenFactory = std::function<std::unique_ptr<Screen>()>;

}  // namespace crumple::app
