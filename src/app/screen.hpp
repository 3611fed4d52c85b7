#pragma once
// Private to app: the game is a stack of screens (menu, race, pause, results, instant replay) over one
// loop (loop.hpp). The top screen gets the frame's input; the ones below it wait.
#include "player_input.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace crumple::render {
class Renderer;
}

namespace crumple::app {

class Loop;

// The race a screen shows, as the loop sees it: it times its frames, ends the run when it is over,
// and has it write the run's outputs.
class RaceRun {
 public:
  virtual ~RaceRun() = default;
  // The frame just shown took `ms` of wall time, `swapMs` of it presenting, and `cpuMs` of the main
  // thread's CPU time (the --frame-times columns the loop measures).
  virtual void noteFrameTime(double ms, double swapMs, double cpuMs) = 0;
  // The run has nothing left to show.
  virtual bool runOver() const = 0;
  // Report and frame times, as the options ask.
  virtual void writeOutputs(double wallSeconds) = 0;
};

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
  virtual RaceRun* race() { return nullptr; }
  // A network race keeps real time with its server: the loop starts its frames every kFrameSeconds
  // and, while it waits, lets the screen answer the network for up to `ms` at a time (a local race's
  // frames take the time they take).
  virtual bool paced() const { return false; }
  virtual void serviceNetwork(uint32_t /*ms*/) {}
  // Leaving for good (the loop destroys it next): last words that may fail, such as writing a file.
  virtual void leave() {}
};

using ScreenFactory = std::function<std::unique_ptr<Screen>()>;

}  // namespace crumple::app
