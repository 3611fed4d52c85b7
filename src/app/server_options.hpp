#pragma once
// Private to app: crumple-server's command line: the server options of crumple --serve, with the
// same meanings and checks (options.cpp), and --races.
#include "crumple/app/options.hpp"

#include <string>
#include <vector>

namespace crumple::app {

struct ServerOptions {
  Options options;   // headless, serving
  long races = -1;   // --races N; -1: until SIGINT or SIGTERM
  bool waitGiven = false;  // --wait on the command line; without it the server waits for players for ever
  bool help = false;
  std::string error;  // one line naming the option and the reason
};

ServerOptions parseServerOptions(const std::vector<std::string>& args);
std::string serverUsage();

}  // namespace crumple::app
