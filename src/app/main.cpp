// crumple: the race demo with deformable car bodies. Options: see README.md or --help.
#include "crumple/app/game.hpp"
#include "crumple/app/net_game.hpp"
#include "crumple/app/options.hpp"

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
    if (!parsed.options.serve.empty()) return crumple::app::runServer(parsed.options);
    if (!parsed.options.join.empty()) return crumple::app::runClient(parsed.options);
    return crumple::app::runGame(parsed.options);
  } catch (const std::exception& e) {
    std::cerr << "crumple: " << e.what() << '\n';
    return 1;
  }
}
