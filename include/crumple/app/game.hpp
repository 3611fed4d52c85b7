#pragma once
#include "crumple/app/options.hpp"

namespace crumple::app {

// Loads the car, builds the scenario, runs the loop (windowed or headless), writes screenshot and
// report. Returns the process exit status: 0, or 2 for a bad model or settings (message on stderr).
int runGame(const Options& options);

}  // namespace crumple::app
