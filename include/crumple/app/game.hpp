#pragma once
#include "crumple/app/options.hpp"

namespace crumple::app {

// The game: reads the saved settings and records (windowed runs) and the replay (--replay), then runs
// the one loop (src/app/loop.hpp) from its first screen: the start menu, or the race the options
// describe. Another kind of run (a networked one, say) is another first screen over the same loop.
// Returns the process exit status: 0, or 2 for bad input (a model, option, settings or replay file;
// one line on stderr).
int runGame(const Options& options);

// Makes freed memory stay in the process's heap (called first by main). Software GL allocates and
// frees buffers of megabytes in every draw; with glibc's sliding thresholds (the mmap threshold
// follows the largest block freed, the heap's top is trimmed beyond twice that) they went back to
// the kernel and were faulted in again in some stretches of a run and not in others, which doubled
// or tripled the drawing time of those stretches (the arena's default body: 170, 340 or 510 ms for
// the same frame, depending on the run, in one build). Fixed thresholds end the sliding: blocks up to 32 MB
// (glibc's most) come from the heap, and it keeps up to 1 GB free at its top. Returns false if
// glibc refused either setting.
bool keepFreedMemory();

}  // namespace crumple::app
