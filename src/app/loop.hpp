#pragma once
// Private to app: the loop every run of crumple goes through, windowed or headless: local races,
// crashes, replays, network players and servers (crumple-server, which has no window, steps its races
// in serveRace, net_serve.cpp). It owns what lives as long as the run (window,
// input, mixer, the player's settings and records, prepared cars) and the stack of screens; screens
// ask it for the next screen, which takes over after the frame.
#include "crumple/app/car_setup.hpp"
#include "crumple/app/options.hpp"
#include "crumple/app/user_settings.hpp"
#include "crumple/audio/audio.hpp"
#include "crumple/render/window.hpp"
#include "frame_clock.hpp"
#include "screen.hpp"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace crumple::app {

class Loop {
 public:
  // headless: no window, no input. Opens the mixer when there is something to hear or to write.
  // Throws std::runtime_error for a window or WAV that cannot be opened.
  // persistent: the settings and records are the player's (loaded from and saved to their files);
  // a network player's are the defaults, and nothing is saved.
  Loop(const Options& options, UserSettings settings, Records records, bool persistent = true);
  ~Loop();
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  // Runs until quit, the window closes, --frames is reached or a replay ends; then writes the
  // screenshot and the race's outputs and saves settings and records. Returns the exit status.
  int run(const ScreenFactory& first);

  // The next screen, after this frame: on top, instead of the top, or instead of all of them.
  void push(ScreenFactory next);
  void pop();
  void replaceAll(ScreenFactory next);
  void quit() { quit_ = true; }

  const Options& options() const { return options_; }
  render::Window* window() { return window_ ? &*window_ : nullptr; }
  audio::Mixer* mixer() { return mixer_ ? &*mixer_ : nullptr; }
  UserSettings& settings() { return settings_; }
  Records& records() { return records_; }
  // Loaded and fitted once per run and model. Throws model::ModelError.
  std::shared_ptr<const PreparedCar> car(const std::string& path, const CarOverrides& overrides);

 private:
  enum class Change { None, Push, Pop, ReplaceAll };
  void applyChange();
  void leaveAll();
  void followWindowSize();
  void finish(double wallSeconds);
  // Before frame `frames` of the run started at `start`: its time step; a paced screen's frame waits
  // for its time, answering the network meanwhile.
  double startFrame(Screen& top, long frames, Clock::time_point start, Clock::time_point& last, bool fixedStep);
  FrameInput takeInput();
  // Swaps the frame drawn last, if it is not shown yet; returns the time the swap took, ms.
  double presentLastFrame();

  Options options_;
  UserSettings settings_;
  Records records_;
  std::optional<render::Window> window_;
  std::optional<PlayerInput> input_;
  std::optional<audio::Mixer> mixer_;
  std::vector<std::unique_ptr<Screen>> screens_;
  std::map<std::string, std::shared_ptr<const PreparedCar>> cars_;
  Change change_ = Change::None;
  ScreenFactory next_;
  bool quit_ = false;
  bool persistent_ = true;
  bool framePending_ = false;  // a frame is drawn and not yet presented
  int framebufferWidth_ = 0, framebufferHeight_ = 0;  // the size the renderers were made for
  std::optional<std::chrono::steady_clock::time_point> resizedAt_;  // the size last changed; null: settled
};

}  // namespace crumple::app
