#pragma once
// Private to app: what both sides of a network race share (the car they agree on, their reports),
// and serving one race, with a window on it (crumple --serve) or without (crumple-server).
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/options.hpp"
#include "crumple/app/report.hpp"
#include "crumple/game/session.hpp"
#include "crumple/net/host.hpp"
#include "crumple/net/protocol.hpp"
#include "frame_clock.hpp"
#include "race_source.hpp"

#include <algorithm>
#include <atomic>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

namespace crumple::app {

// User + system CPU time of this process, s.
double cpuSeconds();
// --serve or --join's HOST:PORT, which options.cpp has checked.
net::Endpoint endpointOf(const std::string& text);
net::Hello helloFor(const warp::DeformableBody& restBody, bool unattended);
// The car of a network race, or nullopt after one line on stderr (`program`: "crumple", ...).
std::optional<PreparedCar> networkCar(const Options& options, const char* program);

// The fields of a network run's report beyond raceReport()'s (race_source.hpp).
void fillTraffic(NetReport& n, double seconds, uint64_t received, uint64_t sent);
// `cpu` s of CPU time over `wallSeconds` of `frames` frames.
void fillCpu(NetReport& n, double cpu, double wallSeconds, long frames);

// A window on a served race; the dedicated server has none.
class ServerWatch {
 public:
  virtual ~ServerWatch() = default;
  // Handles the window's events; true once it asks to end the session.
  virtual bool closeRequested() = 0;
  virtual void draw(const std::string& status) = 0;
  // After the race (the --screenshot).
  virtual void finish() = 0;
};
// Opens the window on a session and its bodies before the server listens: opening it can take
// longer than a player keeps knocking (10 s) on a loaded machine.
using OpenWatch = std::function<std::unique_ptr<ServerWatch>(const game::Session&, CarBodies&)>;

struct ServeSettings {
  const char* program = "crumple";            // errors: "crumple: --wait: ..."
  std::string eventPrefix = "crumple: server: ";  // the lines per join, leave, start and end
  OpenWatch openWatch;                        // empty: no window
  const std::atomic<bool>* stop = nullptr;    // set (by a signal) to end the race now, or not start it
  bool lateJoinersWatch = false;              // races back to back: a late joiner watches (net::ServerSettings)
};

struct ServedRace {
  int status = 0;         // 0: served; 1: the players did not come within --wait; 2: bad set-up, cannot listen
  bool started = false;   // false: stopped (or failed) while waiting for the players
  long steps = 0;
  RunReport report;       // when started
};

// Waits for --clients players, runs the scenario at 120 Hz in real time for --frames frames (or
// until every player has left, or a stop), tells the players it is over. Log lines on `log`.
ServedRace serveRace(const Options& options, const PreparedCar& car, const ServeSettings& settings, std::ostream& log);

}  // namespace crumple::app
