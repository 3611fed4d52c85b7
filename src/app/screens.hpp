#pragma once
// Private to app: the screens other than the race, made by factories so the loop builds each only once
// the screen it replaces is gone.
#include "crumple/app/options.hpp"
#include "crumple/app/replay.hpp"
#include "screen.hpp"

#include <memory>

namespace crumple::app {

class Loop;
class RaceScreen;

// The one circuit's name, under which best laps are kept.
inline constexpr const char* kTrackName = "circuit";

// The race the options describe (the car loaded through the loop's cache). Throws model::ModelError for
// a bad model, std::invalid_argument for settings the session refuses.
ScreenFactory raceScreen(Loop& loop, const Options& options, std::shared_ptr<const Replay> playback = nullptr);
// The start menu: mode, car, colour, opponents, laps, AI, volume; start or quit.
ScreenFactory menuScreen(Loop& loop);
// Over a race: resume, restart, repair, camera, quit to menu.
ScreenFactory pauseScreen(RaceScreen& race);
// After the player's race: the table, restart or menu.
ScreenFactory resultsScreen(RaceScreen& race);
// The last seconds of the race again, at a quarter speed, from a free camera.
ScreenFactory instantReplayScreen(RaceScreen& race);

// A vertical list of items moved through with up and down (wrapping).
struct MenuCursor {
  int selected = 0;
  void move(MenuKey key, int count) {
    if (key == MenuKey::Up) selected = (selected + count - 1) % count;
    if (key == MenuKey::Down) selected = (selected + 1) % count;
  }
};

}  // namespace crumple::app
