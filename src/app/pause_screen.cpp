// The screens over a race: pause (resume, restart, repair, camera, quit to menu) and results
// (restart, menu). The race stays underneath: pausing freezes it, the results let it run on.
#include "loop.hpp"
#include "race_screen.hpp"
#include "screens.hpp"

namespace crumple::app {

namespace {

const char* cameraName(CameraMode mode) {
  switch (mode) {
    case CameraMode::Chase: return "chase";
    case CameraMode::Hood: return "hood";
    case CameraMode::Orbit: return "orbit";
    case CameraMode::Crash: return "crash";
  }
  return "?";
}

void restart(Loop& loop, const RaceScreen& race) { loop.replaceAll(raceScreen(loop, race.options())); }

class PauseScreen : public Screen {
 public:
  explicit PauseScreen(RaceScreen& race) : race_(race) { race_.silence(); }

  void frame(Loop& loop, const FrameInput& input, double) override {
    for (const PlayerAction action : input.actions)
      if (action == PlayerAction::Pause) loop.pop();
    for (const MenuKey key : input.menuKeys) {
      cursor_.move(key, kItems);
      if (key == MenuKey::Back) loop.pop();
      if (key != MenuKey::Select) continue;
      switch (cursor_.selected) {
        case kResume: loop.pop(); break;
        case kRestart: restart(loop, race_); break;
        case kRepair:
          race_.apply({ReplayAction::Repair, race_.playerCar()});
          notice_ = "repaired";
          break;
        case kCamera: race_.cycleCamera(); break;
        case kMenu: loop.replaceAll(menuScreen(loop)); break;
        default: break;
      }
    }
  }

  void draw(double) override {
    render::HudContent::Menu menu;
    menu.title = "PAUSED";
    menu.items = {"Resume", "Restart", "Repair", std::string("Camera   < ") + cameraName(race_.cameraMode()) + " >", "Quit to menu"};
    menu.selected = cursor_.selected;
    menu.footer = (notice_.empty() ? "" : notice_ + "\n") + "Up/Down choose   Enter select   Esc resume";
    race_.drawWith(menu);
  }

  render::Renderer* renderer() override { return race_.renderer(); }
  RaceScreen* race() override { return &race_; }

 private:
  enum Item { kResume, kRestart, kRepair, kCamera, kMenu, kItems };

  RaceScreen& race_;
  MenuCursor cursor_;
  std::string notice_;
};

class ResultsScreen : public Screen {
 public:
  explicit ResultsScreen(RaceScreen& race) : race_(race) {}

  void frame(Loop& loop, const FrameInput& input, double dt) override {
    race_.simulate(dt, nullptr);  // the others finish their race
    for (const MenuKey key : input.menuKeys) {
      cursor_.move(key, kItems);
      if (key == MenuKey::Back) loop.replaceAll(menuScreen(loop));
      if (key != MenuKey::Select) continue;
      if (cursor_.selected == kRestart) restart(loop, race_);
      else loop.replaceAll(menuScreen(loop));
    }
  }

  void draw(double) override {
    render::HudContent::Menu menu;
    menu.title = race_.resultsTitle();
    menu.items = {"Restart", "Menu"};
    menu.selected = cursor_.selected;
    menu.footer = race_.resultsText();
    race_.drawWith(menu);
  }

  render::Renderer* renderer() override { return race_.renderer(); }
  RaceScreen* race() override { return &race_; }

 private:
  enum Item { kRestart, kMenu, kItems };
  RaceScreen& race_;
  MenuCursor cursor_;
};

}  // namespace

ScreenFactory pauseScreen(RaceScreen& race) {
  return [&race] { return std::make_unique<PauseScreen>(race); };
}

ScreenFactory resultsScreen(RaceScreen& race) {
  return [&race] { return std::make_unique<ResultsScreen>(race); };
}

}  // namespace crumple::app
