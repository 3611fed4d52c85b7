#include "loop.hpp"

#include "crumple/render/renderer.hpp"
#include "frame_turns.hpp"
#include "race_screen.hpp"

#include <sched.h>

#include <cerrno>
#include <cstring>
#include <iostream>

namespace crumple::app {

namespace {

audio::AudioSettings audioSettings(const Options& options, const UserSettings& settings) {
  audio::AudioSettings a;
  a.volume = settings.volume;
  a.mute = options.mute;
  a.wavPath = options.audioOutPath;
  a.wavChannels = options.audioChannels;
  return a;
}

// This thread only (the loop's): the sound and the drivers' own threads stay where the system puts them.
void runOnCpu(int cpu) {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  if (sched_setaffinity(0, sizeof one, &one) != 0)
    std::cerr << "crumple: warning: --cpu " << cpu << ": " << std::strerror(errno) << '\n';
}

}  // namespace

Loop::Loop(const Options& options, UserSettings settings, Records records, bool persistent)
    : options_(options), settings_(std::move(settings)), records_(std::move(records)), persistent_(persistent) {
  if (!options_.headless) {
    render::WindowSettings w;
    w.width = options_.width.value_or(settings_.width);
    w.height = options_.height.value_or(settings_.height);
    w.fullscreen = settings_.fullscreen;
    w.vsync = options_.vsync;
    window_.emplace(w);
    input_.emplace(window_->handle(), settings_.keys);
    framebufferWidth_ = window_->width();
    framebufferHeight_ = window_->height();
  }
  // Headless runs are physics only: sound only when it is to be written.
  if (!options_.audioOutPath.empty() || (!options_.headless && !options_.mute)) {
    mixer_.emplace(audioSettings(options_, settings_));
    if (!mixer_->warning().empty()) std::cerr << "crumple: warning: " << mixer_->warning() << '\n';
  }
}

Loop::~Loop() {
  // Screens hold renderers that need the window's context: they go first.
  while (!screens_.empty()) screens_.pop_back();
}

std::shared_ptr<const PreparedCar> Loop::car(const std::string& path, const CarOverrides& overrides) {
  const std::string key = path + '\n' + (overrides.forward ? model::axisName(*overrides.forward) : "") + '\n' +
                          (overrides.length ? std::to_string(*overrides.length) : "");
  auto& cached = cars_[key];
  if (!cached) cached = std::make_shared<const PreparedCar>(prepareCar(path, overrides));
  return cached;
}

void Loop::push(ScreenFactory next) {
  change_ = Change::Push;
  next_ = std::move(next);
}

void Loop::pop() { change_ = Change::Pop; }

void Loop::replaceAll(ScreenFactory next) {
  change_ = Change::ReplaceAll;
  next_ = std::move(next);
}

void Loop::leaveAll() {
  while (!screens_.empty()) {
    screens_.back()->leave();
    screens_.pop_back();
  }
}

void Loop::applyChange() {
  const Change change = change_;
  change_ = Change::None;
  if (change != Change::None) presentLastFrame();  // the old screen's frame, before it goes
  switch (change) {
    case Change::None: return;
    case Change::Push: screens_.push_back(next_()); break;
    case Change::Pop:
      screens_.back()->leave();
      screens_.pop_back();
      if (screens_.empty()) quit_ = true;
      break;
    case Change::ReplaceAll:
      // The old screens (and their Ogre scenes) are gone before the new one builds its own.
      leaveAll();
      screens_.push_back(next_());
      break;
  }
  next_ = nullptr;
}

void Loop::followWindowSize() {
  const int w = window_->width(), h = window_->height();
  if (w <= 0 || h <= 0) return;  // minimised: 0 x 0
  if (w != framebufferWidth_ || h != framebufferHeight_) {
    framebufferWidth_ = w;
    framebufferHeight_ = h;
    resizedAt_ = Clock::now();
    return;
  }
  // A new renderer takes a moment: made once the size has settled, not for every step of a drag.
  if (!resizedAt_ || Clock::now() - *resizedAt_ < std::chrono::milliseconds(250)) return;
  resizedAt_.reset();
  for (const auto& screen : screens_) screen->rebuildScene();
}

double Loop::startFrame(Screen& top, long frames, Clock::time_point start, Clock::time_point& last, bool fixedStep) {
  if (top.paced()) {
    serveUntil(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(double(frames) * kFrameSeconds)),
               [&](uint32_t ms) { top.serviceNetwork(ms); });
    last = Clock::now();
    return kFrameSeconds;
  }
  const Clock::time_point now = Clock::now();
  const double dt = fixedStep ? kFrameSeconds : std::min(0.1, std::chrono::duration<double>(now - last).count());
  last = now;
  return dt;
}

FrameInput Loop::takeInput() {
  FrameInput input;
  if (!input_) return input;
  input_->poll();
  input.device = &*input_;
  input.menuKeys = input_->takeMenuKeys();
  for (const PlayerAction action : input_->takeActions()) {
    if (action == PlayerAction::Fullscreen) window_->setFullscreen(!window_->fullscreen());
    else input.actions.push_back(action);
  }
  followWindowSize();
  return input;
}

int Loop::run(const ScreenFactory& first) {
  screens_.push_back(first());
  // Fixed 1/60 s per frame when a frame count is given (reproducible runs) and in headless replays;
  // real time otherwise.
  const bool fixedStep = options_.frames >= 0 || (options_.headless && !options_.replayPath.empty());
  std::optional<FrameTurns> turns;
  if (options_.turns) turns.emplace(options_.turns->first, options_.turns->second);
  if (options_.cpu) runOnCpu(*options_.cpu);
  Clock::time_point last = Clock::now();
  const Clock::time_point start = last;
  for (long frames = 0; !quit_ && !screens_.empty() && (options_.frames < 0 || frames < options_.frames); ++frames) {
    if (turns) turns->wait();  // before the frame's clock starts: waiting is not the frame's time
    Screen& top = *screens_.back();
    const double dt = startFrame(top, frames, start, last, fixedStep);
    const Clock::time_point frameStart = last;
    const double cpuStart = threadCpuMs();
    const FrameInput input = takeInput();
    top.frame(*this, input, dt);
    double swapMs = 0.0;
    if (window_ && top.renderer()) {
      // The last frame is presented after this one's simulation: what the simulation handed to
      // another thread (the crush redraws) runs while this one waits on the present.
      swapMs = presentLastFrame();
      top.draw(dt);
      framePending_ = true;
    }
    if (mixer_) mixer_->advance(dt);
    if (RaceRun* race = top.race()) {
      race->noteFrameTime(millisecondsSince(frameStart), swapMs, threadCpuMs() - cpuStart);
      if (race->runOver()) quit_ = true;
    }
    applyChange();
    if (window_ && window_->closeRequested()) quit_ = true;
    // After the last frame the token waits for the outputs below: writing them is no peer's frame.
    const bool lastFrame = quit_ || screens_.empty() || (options_.frames >= 0 && frames + 1 >= options_.frames);
    if (turns && !lastFrame) turns->pass();
  }
  finish(std::chrono::duration<double>(Clock::now() - start).count());
  if (turns) turns->pass();
  return 0;
}

double Loop::presentLastFrame() {
  if (!framePending_) return 0.0;
  framePending_ = false;
  const Clock::time_point start = Clock::now();
  window_->swapBuffers();
  return millisecondsSince(start);
}

void Loop::finish(double wallSeconds) {
  if (!screens_.empty()) {
    Screen& top = *screens_.back();
    if (render::Renderer* renderer = top.renderer(); renderer && !options_.screenshotPath.empty())
      renderer->saveScreenshot(options_.screenshotPath);
    presentLastFrame();
    if (RaceRun* race = top.race()) race->writeOutputs(wallSeconds);
  }
  leaveAll();
  if (mixer_) mixer_->finish();
  if (window_ && persistent_) {
    if (!options_.width && !options_.height) {
      settings_.width = window_->windowedWidth();
      settings_.height = window_->windowedHeight();
    }
    settings_.fullscreen = window_->fullscreen();
    // The run itself went well: a folder that cannot be written is worth a warning, not a failure.
    try {
      saveSettings(settings_, settingsPath());
      saveRecords(records_, recordsPath());
    } catch (const std::runtime_error& e) {
      std::cerr << "crumple: warning: " << e.what() << '\n';
    }
  }
}

}  // namespace crumple::app
