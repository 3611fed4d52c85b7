// crumple-server: the dedicated server of a network race (README "LAN race"). Built from physics,
// game, model, warp and net alone: no window, no GPU, no sound. Serves races back to back until
// --races are done or SIGINT/SIGTERM, then prints a table of the races.
#include "crumple/app/report.hpp"
#include "crumple/files/atomic_output.hpp"
#include "net_run.hpp"
#include "server_options.hpp"

#include <csignal>

#include <atomic>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <vector>

namespace {

using namespace crumple::app;

std::atomic<bool> stopRequested{false};

extern "C" void onStopSignal(int) { stopRequested = true; }

void catchStopSignals() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}


// The leader of a circuit race; the scripted scenarios have none.
std::string leaderOf(const RunReport& r) {
  if (r.scenario != "race") return "-";
  for (const CarReport& car : r.cars)
    if (car.position == 1) return car.name + " (" + car.driver + ")";
  return "-";
}

void printResults(const std::vector<RunReport>& races) {
  std::printf("%-5s %-8s %4s %7s %7s %8s %9s  %-22s %s\n", "race", "scenario", "cars", "players", "frames", "seconds", "kbit/s", "leader",
              "state_hash");
  long number = 0;
  for (const RunReport& r : races) {
    const NetReport& n = *r.net;
    double kbit = 0.0;  // the mean of what each player was sent
    for (const NetReport::Client& c : n.clients) kbit += c.kbitPerS / double(n.clients.size());
    std::printf("%-5ld %-8s %4zu %7d %7ld %8.1f %9.1f  %-22s %s\n", ++number, r.scenario.c_str(), r.cars.size(), n.players, r.frames,
                n.seconds, kbit, leaderOf(r).c_str(), r.stateHash.c_str());
  }
  std::fflush(stdout);
}

int serve(const ServerOptions& parsed) {
  Options options = parsed.options;
  if (!parsed.waitGiven) options.wait = std::numeric_limits<double>::infinity();
  std::optional<PreparedCar> car = networkCar(options, "crumple-server");
  if (!car) return 2;
  ServeSettings settings;
  settings.program = "crumple-server";
  settings.eventPrefix = "crumple-server: ";
  settings.stop = &stopRequested;
  std::vector<RunReport> done;
  int status = 0;
  for (long race = 1; (parsed.races < 0 || race <= parsed.races) && !stopRequested; ++race) {
    std::cerr << "crumple-server: race " << race << (parsed.races > 0 ? " of " + std::to_string(parsed.races) : std::string()) << '\n';
    settings.lateJoinersWatch = parsed.races < 0 || race < parsed.races;  // a next race to drive in
    ServedRace served = serveRace(options, *car, settings, std::cerr);
    if (served.status == 2) return 2;
    if (served.status == 1) {  // nobody came: the end of the server (a failure if it never raced)
      status = done.empty() ? 1 : 0;
      break;
    }
    if (!served.started) break;  // stopped while waiting
    if (!options.reportPath.empty()) writeReport(served.report, options.reportPath);
    done.push_back(std::move(served.report));
  }
  if (stopRequested) std::cerr << "crumple-server: stopped\n";
  printResults(done);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  const ServerOptions parsed = parseServerOptions({argv + 1, argv + argc});
  if (!parsed.error.empty()) {
    std::cerr << "crumple-server: " << parsed.error << '\n';
    return 2;
  }
  if (parsed.help) {
    std::cout << serverUsage();
    return 0;
  }
  catchStopSignals();
  try {
    crumple::files::checkOutputPath(parsed.options.reportPath, "the report");  // before any race, not after one
    return serve(parsed);
  } catch (const std::exception& e) {
    std::cerr << "crumple-server: " << e.what() << '\n';
    return 1;
  }
}
