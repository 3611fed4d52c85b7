#include "server_options.hpp"

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cstdlib>

namespace crumple::app {

namespace {

// The options of crumple that a server has, each with its value.
constexpr const char* kServerOptions[] = {"--serve", "--clients", "--wait",  "--scenario", "--opponents", "--laps",
                                          "--speed", "--seed",    "--frames", "--report", "--overlap",   "--difficulty",
                                          "--car",   "--car-forward", "--car-length", "--warp", "--mode"};
// ... and those without a value.
constexpr const char* kServerFlags[] = {"--no-deform"};

bool isServerOption(const std::string& arg) {
  return std::any_of(std::begin(kServerOptions), std::end(kServerOptions), [&](const char* name) { return arg == name; });
}
bool isServerFlag(const std::string& arg) {
  return std::any_of(std::begin(kServerFlags), std::end(kServerFlags), [&](const char* name) { return arg == name; });
}

}  // namespace

std::string serverUsage() {
  return "usage: crumple-server --serve HOST:PORT [options]\n"
         "Serves network races (crumple --join HOST:PORT) back to back, with no window or sound.\n"
         "  --serve HOST:PORT          the address to listen on (required)\n"
         "  --clients N                players each race waits for (1-8, default 1)\n"
         "  --wait S                   give up when they have not come within S s (default: wait for ever)\n"
         "  --races N                  end after N races (default: until SIGINT or SIGTERM)\n"
         "  --scenario NAME            race|headon|pileup|wall|tbone|rear|pull|arena|... (default race)\n"
         "  --opponents N --laps N --speed M/S --overlap F --seed N --difficulty easy|normal|hard\n"
         "  --frames N                 each race lasts N frames of 1/60 s (default: while anyone plays)\n"
         "  --report FILE.json         the last race's report (as crumple --serve --report)\n"
         "  --car FILE.glb --car-forward AXIS --car-length M   the car every player must draw\n"
         "  --warp indexed|naive --no-deform   how every process draws the bodies (as crumple; --mode smooth only)\n";
}

ServerOptions parseServerOptions(const std::vector<std::string>& args) {
  ServerOptions out;
  std::vector<std::string> forwarded{"--headless"};
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      out.help = true;
      return out;
    }
    if (isServerFlag(arg)) {
      forwarded.push_back(arg);
      continue;
    }
    const bool races = arg == "--races";
    if (!races && !isServerOption(arg)) {
      out.error = arg + ": unknown option (see --help)";
      return out;
    }
    if (i + 1 >= args.size()) {
      out.error = arg + ": needs a value";
      return out;
    }
    const std::string& value = args[++i];
    if (races) {
      errno = 0;
      char* end = nullptr;
      const long n = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || !std::isdigit(static_cast<unsigned char>(value[0])) || *end != '\0' || errno == ERANGE || n < 1 ||
          n > 1000000) {
        out.error = "--races: expected a whole number 1-1000000, got '" + value + "'";
        return out;
      }
      out.races = n;
      continue;
    }
    out.waitGiven = out.waitGiven || arg == "--wait";
    forwarded.push_back(arg);
    forwarded.push_back(value);
  }
  ParseResult parsed = parseOptions(forwarded);
  if (!parsed.error.empty()) {
    out.error = parsed.error;
    return out;
  }
  if (parsed.options.serve.empty()) {
    out.error = "--serve: required (HOST:PORT to listen on)";
    return out;
  }
  out.options = parsed.options;
  return out;
}

}  // namespace crumple::app
