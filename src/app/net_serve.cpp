#include "net_run.hpp"

#include "crumple/net/server.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <iostream>

namespace crumple::app {

double cpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

net::Endpoint endpointOf(const std::string& text) {
  std::string error;
  return *net::parseEndpoint(text, error);
}

net::Hello helloFor(const warp::DeformableBody& restBody, bool unattended) {
  return {bodyHash(restBody), uint32_t(restBody.vertexCount()), unattended};
}

// Paper mode dents from each process's own impact events, which a client does not have: only the
// crush (smooth) is drawn alike.
std::optional<PreparedCar> networkCar(const Options& options, const char* program) {
  if (options.warp.mode == warp::Mode::Paper) {
    std::cerr << program << ": --mode: a network race draws the crush (smooth); paper mode needs every impact event\n";
    return std::nullopt;
  }
  return prepareCarOrSay(options.carPath, options.car);
}

void fillTraffic(NetReport& n, double seconds, uint64_t received, uint64_t sent) {
  n.seconds = seconds;
  n.receivedBytes = (long long)received;
  n.sentBytes = (long long)sent;
  n.kbitPerS = seconds > 0.0 ? double(received) * 8.0 / 1000.0 / seconds : 0.0;
  n.sentKbitPerS = seconds > 0.0 ? double(sent) * 8.0 / 1000.0 / seconds : 0.0;
}

void fillCpu(NetReport& n, double cpu, double wallSeconds, long frames) {
  n.cpuShare = wallSeconds > 0.0 ? cpu / wallSeconds : 0.0;
  n.cpuMsPerFrame = frames > 0 ? 1000.0 * cpu / double(frames) : 0.0;
}

namespace {

bool stopped(const ServeSettings& settings) { return settings.stop && settings.stop->load(); }

// The scenario with the car's physics; AI fills the grid, and the players must fit in it.
std::unique_ptr<game::Session> makeSession(const Options& options, const PreparedCar& car) {
  game::ScenarioSettings scenario = options.scenario;
  scenario.vehicle = vehicleSettingsFor(car, scenario.vehicle);
  auto session = std::make_unique<game::Session>(scenario);
  if (session->carCount() < options.clients) {
    scenario.opponents = options.clients - 1;
    session = std::make_unique<game::Session>(scenario);
  }
  return session;
}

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
  CarFacts carFacts(int car) const override {
    return {session_.world().car(car).chassis.position, &session_.world().damage(car), impacts_[size_t(car)],
            remote_[size_t(car)] ? "remote" : "ai"};
  }

 private:
  const Options& options_;
  const PreparedCar& car_;
  const game::Session& session_;
  const CarBodies& bodies_;
  const std::vector<bool>& remote_;
  const std::vector<long>& impacts_;
};

RunReport serverReport(const Options& options, const PreparedCar& car, const game::Session& session, const CarBodies& bodies,
                       const net::Server& server, const std::vector<bool>& remote, const std::vector<long>& impacts, long step,
                       double wallSeconds, double cpu) {
  const double stepSeconds = session.world().stepSeconds();
  const long frames = long(double(step) * stepSeconds / kFrameSeconds);
  RunReport r = raceReport(ServedSource(options, car, session, bodies, remote, impacts));
  reportFrames(r, frames, wallSeconds);
  const net::ServerStats stats = server.stats();
  NetReport n;
  n.role = "server";
  fillTraffic(n, wallSeconds, stats.receivedBytes, stats.sentBytes);
  fillCpu(n, cpu, wallSeconds, frames);
  n.players = stats.joins;
  n.lateJoins = stats.lateJoins;
  n.disconnects = stats.disconnects;
  n.droppedPackets = stats.droppedPackets;
  n.damageSequence = stats.damageSequence;
  n.refusedConnections = stats.refusedConnections;
  for (const net::PlayerTraffic& p : stats.players)
    n.clients.push_back({p.car == net::kWatching ? std::nullopt : std::optional<int>(p.car), p.address,
                         p.seconds > 0.0 ? double(p.sentBytes) * 8.0 / 1000.0 / p.seconds : 0.0, (long long)p.sentBytes});
  r.net = n;
  return r;
}

}  // namespace

ServedRace serveRace(const Options& options, const PreparedCar& car, const ServeSettings& settings, std::ostream& log) {
  ServedRace out;
  const std::string say = std::string(settings.program) + ": ";
  std::unique_ptr<game::Session> session;
  try {
    session = makeSession(options, car);
  } catch (const std::invalid_argument& e) {
    log << say << e.what() << '\n';
    out.status = 2;
    return out;
  }
  CarBodies bodies(car.model.mesh, session->carCount(), options.warp);
  std::unique_ptr<ServerWatch> watch = settings.openWatch ? settings.openWatch(*session, bodies) : nullptr;
  if (watch) watch->draw("waiting for players");  // the first frame compiles the shaders: seconds on software GL
  std::optional<net::Server> server;
  try {
    net::ServerSettings serverSettings;
    serverSettings.logPrefix = settings.eventPrefix;
    serverSettings.lateJoinersWatch = settings.lateJoinersWatch;
    serverSettings.snapshotSteps = net::snapshotStepsFor(session->carCount());
    serverSettings.deform = options.deform;
    serverSettings.naiveWarp = drawingOf(options).naive;
    server.emplace(*session, endpointOf(options.serve), helloFor(bodies.body(0), false), serverSettings, log);
  } catch (const net::NetError& e) {
    log << say << "--serve: " << e.what() << '\n';
    out.status = 2;
    return out;
  }
  log << settings.eventPrefix << options.serve << ", waiting for " << options.clients << " player(s)\n";
  const Clock::time_point waitStart = Clock::now();
  while (server->readyPlayers() < options.clients) {
    if (stopped(settings)) return out;
    if (secondsSince(waitStart) > options.wait) {
      log << say << "--wait: " << server->readyPlayers() << " of " << options.clients << " players joined within " << options.wait << " s\n";
      out.status = 1;
      return out;
    }
    server->poll(20);
  }
  server->start();
  out.started = true;
  log << settings.eventPrefix << "the race starts (" << game::scenarioName(session->settings().kind) << ", " << session->carCount() << " cars, "
      << server->players() << " player(s))\n";
  const double cpuStart = cpuSeconds();
  const Clock::time_point start = Clock::now();
  const double stepSeconds = session->world().stepSeconds();
  const long steps = options.frames < 0 ? -1 : long(std::lround(double(options.frames) * kFrameSeconds / stepSeconds));
  std::vector<long> impacts(size_t(session->carCount()), 0);
  long step = 0;
  auto stepTime = [&](long k) { return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(double(k) * stepSeconds)); };
  for (; steps < 0 || step < steps; ++step) {
    // Without --frames the session lasts while anyone plays (or the window is open).
    if (steps < 0 && !watch && server->players() == 0) break;
    if ((watch && watch->closeRequested()) || stopped(settings)) break;
    serveUntil(stepTime(step), [&](uint32_t ms) { server->poll(ms); });
    session->step();
    for (const physics::ImpactEvent& event : session->takeImpacts()) ++impacts[size_t(event.car)];
    if (options.deform) bodies.drawDamage(session->world(), drawingOf(options).naive);
    server->publish();
    if (session->derby() && session->derby()->over()) break;  // the derby has its winner: the race ends
    // Every other step (60 Hz) while on time; a window slower than that (software GL) is drawn when
    // the simulation has caught up again, so the players' race keeps real time.
    if (watch && step % 2 == 1 && Clock::now() < stepTime(step + 1)) watch->draw(std::to_string(server->players()) + " player(s)");
  }
  const double wallSeconds = secondsSince(start);
  const double cpu = cpuSeconds() - cpuStart;
  std::vector<bool> remote;  // before the end, when every player leaves
  for (int i = 0; i < session->carCount(); ++i) remote.push_back(server->remote(i));
  server->end();
  log << settings.eventPrefix << "the race ended after " << step << " steps\n";
  if (watch) watch->finish();
  out.steps = step;
  out.report = serverReport(options, car, *session, bodies, *server, remote, impacts, step, wallSeconds, cpu);
  return out;
}

}  // namespace crumple::app
