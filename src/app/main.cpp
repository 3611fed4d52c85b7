// crumple: the race demo with deformable car bodies. Options: see README.md or --help.
#include "crumple/app/game.hpp"
#include "crumple/app/net_game.hpp"
#include "crumple/app/options.hpp"
#include "crumple/files/atomic_output.hpp"
#include "crumple/files/bounded_read.hpp"

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  crumple::app::keepFreedMemory();
  const crumple::app::ParseResult parsed = crumple::app::parseOptions({argv + 1, argv + argc});
  if (!parsed.error.empty()) {
    std::cerr << "crumple: " << parsed.error << '\n';
    return 2;
  }
  if (parsed.options.help) {
    std::cout << crumple::app::usage();
    return 0;
  }
  try {
    // Every output checked before anything runs: a directory given as the report is found now, not
    // after the whole run was simulated.
    const crumple::app::Options& o = parsed.options;
    crumple::files::checkOutputPath(o.audioOutPath, "the audio file");
    crumple::files::checkOutputPath(o.reportPath, "the report");
    crumple::files::checkOutputPath(o.recordPath, "the replay");
    crumple::files::checkOutputPath(o.frameTimesPath, "the frame times");
    crumple::files::checkOutputPath(o.screenshotPath, "the screenshot");
    if (!parsed.options.serve.empty()) return crumple::app::runServer(parsed.options);
    if (!parsed.options.join.empty()) return crumple::app::runClient(parsed.options);
    return crumple::app::runGame(parsed.options);
  } catch (const std::exception& e) {
    std::cerr << "crumple: " << crumple::files::escapeControl(e.what()) << '\n';
    return 1;
  }
}
