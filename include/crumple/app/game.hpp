#pragma once
#include "crumple/app/options.hpp"

namespace crumple::app {

// The game: reads the saved settings and records (windowed runs) and the replay (--replay), then runs
// the one loop (src/app/loop.hpp) from its first screen: the start menu, or the race the options
// describe. Another kind of run (a networked one, say) is another first screen over the same loop.
// Returns the process exit status: 0, or 2 for bad input (a model, option, settings or replay file;
// one line on stderr).
int runGame(const Options& options);

}  // namespace crumple::app
