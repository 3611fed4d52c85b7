#pragma once
// Private to app: what both sides of a network race share (the car they agree on, their reports),
// and serving one race step by step (RaceServer: on the loop for crumple --serve, in serveRace for
// crumple-server).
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
#include <vector>

namespace crumple::net {
class Server;
}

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

struct ServeSettings {
  const char* program = "crumple";            // errors: "crumple: --wait: ..."
  std::string eventPrefix = "crumple: server: ";  // the lines per join, leave, start and end
  const std::atomic<bool>* stop = nullptr;    // set (by a signal) to end the race now, or not start it
  bool lateJoinersWatch = false;              // races back to back: a late joiner watches (net::ServerSettings)
};

struct ServedRace {
  int status = 0;         // 0: served; 1: the players did not come within --wait; 2: bad set-up, cannot listen
  bool started = false;   // false: stopped (or failed) while waiting for the players
  long steps = 0;
  RunReport report;       // when started
};

// The server's race as its report reads it: the authoritative session, every car of one model.
class ServedSource : public RaceSource {
 public:
  ServedSource(const Options& options, const PreparedCar& car, const game::Session& session, const CarBodies& bodies,
               const std::vector<bool>& remote, const std::vector<long>& impacts)
      : options_(options), car_(car), session_(session), bodies_(bodies), remote_(remote), impacts_(impacts) {}
  const game::Session& session() const override { return session_; }
  const CarBodies& bodies() const override { return bodies_; }
  const PreparedCar& preparedCar(int) const override { return car_; }
  BodyDrawing drawing() const override { return drawingOf(options_); }
  CarFacts carFacts(int car) const override;

 private:
  const Options& options_;
  const PreparedCar& car_;
  const game::Session& session_;
  const CarBodies& bodies_;
  const std::vector<bool>& remote_;
  const std::vector<long>& impacts_;
};

// One served race a step at a time: serveRace runs it, and so does the window of crumple --serve on
// the loop. Builds the scenario with the car's physics (AI fills the grid, and the players must fit
// in it) and its bodies; status() 2 (said on `log`) for a scenario the session refuses.
class RaceServer {
 public:
  RaceServer(const Options& options, const PreparedCar& car, const ServeSettings& settings, std::ostream& log);
  ~RaceServer();
  RaceServer(const RaceServer&) = delete;
  RaceServer& operator=(const RaceServer&) = delete;

  int status() const { return out_.status; }
  // Listens on --serve; false (status 2, said) when it cannot.
  bool listen();
  void poll(uint32_t ms);
  enum class Wait { Waiting, Started, Ended };
  // Before the race: Started once --clients players are ready; Ended by a stop (status 0) or once
  // --wait has passed (status 1, said).
  Wait waitForPlayers();
  // Nothing more to step: --frames done, every player gone (without --frames, and unless
  // `watched`: a window keeps the session open), a stop, or the derby's winner.
  bool over(bool watched) const;
  // Waits for the next 120 Hz step's time, answering the network, and steps it: the session, the
  // dents, the snapshot to the players. Returns the step's impacts.
  std::vector<physics::ImpactEvent> step();
  // A window is drawn every other step (60 Hz) while on time; a window slower than that (software
  // GL) is drawn when the simulation has caught up again, so the players' race keeps real time.
  bool drawDue() const;
  int players() const;
  // Ends the race, tells the players; the outcome with its report (when started).
  ServedRace finish();
  ServedRace outcome() const { return out_; }
  const game::Session& session() const { return *session_; }
  CarBodies& bodies() { return *bodies_; }
  const RaceSource& source() const { return *source_; }

 private:
  Clock::time_point stepTime(long k) const;

  const Options& options_;
  const PreparedCar& car_;
  const ServeSettings& settings_;
  std::ostream& log_;
  std::unique_ptr<game::Session> session_;
  std::unique_ptr<CarBodies> bodies_;
  std::unique_ptr<net::Server> server_;
  std::vector<bool> remote_;  // taken before the end, when every player leaves
  std::vector<long> impacts_;  // per car
  std::unique_ptr<ServedSource> source_;
  struct Clocks {
    Clock::time_point wait, start;
    double cpuStart = 0.0;
    long step = 0, steps = -1;  // steps done; to do (-1: while anyone plays)
    bool derbyOver = false;
  } clocks_;
  ServedRace out_;
};

// Waits for --clients players, runs the scenario at 120 Hz in real time for --frames frames (or
// until every player has left, or a stop), tells the players it is over. Log lines on `log`.
ServedRace serveRace(const Options& options, const PreparedCar& car, const ServeSettings& settings, std::ostream& log);

}  // namespace crumple::app
