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

RunReport serverReport(const RaceSource& source, const net::Server& server, long step, double wallSeconds, double cpu) {
  const double stepSeconds = source.session().world().stepSeconds();
  const long frames = long(double(step) * stepSeconds / kFrameSeconds);
  RunReport r = raceReport(source);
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

CarFacts ServedSource::carFacts(int car) const {
  return {session_.world().car(car).chassis.position, &session_.world().damage(car), impacts_[size_t(car)], remote_[size_t(car)] ? "remote" : "ai"};
}

RaceServer::RaceServer(const Options& options, const PreparedCar& car, const ServeSettings& settings, std::ostream& log)
    : options_(options), car_(car), settings_(settings), log_(log) {
  try {
    session_ = makeSession(options, car);
  } catch (const std::invalid_argument& e) {
    log << settings.program << ": " << e.what() << '\n';
    out_.status = 2;
    return;
  }
  bodies_ = std::make_unique<CarBodies>(car.model.mesh, session_->carCount(), options.warp);
  remote_.assign(size_t(session_->carCount()), false);
  impacts_.assign(size_t(session_->carCount()), 0);
  source_ = std::make_unique<ServedSource>(options, car, *session_, *bodies_, remote_, impacts_);
}

RaceServer::~RaceServer() = default;

bool RaceServer::listen() {
  try {
    net::ServerSettings serverSettings;
    serverSettings.logPrefix = settings_.eventPrefix;
    serverSettings.lateJoinersWatch = settings_.lateJoinersWatch;
    serverSettings.snapshotSteps = net::snapshotStepsFor(session_->carCount());
    serverSettings.deform = options_.deform;
    serverSettings.naiveWarp = drawingOf(options_).naive;
    server_ = std::make_unique<net::Server>(*session_, endpointOf(options_.serve), helloFor(bodies_->body(0), false), serverSettings, log_);
  } catch (const net::NetError& e) {
    log_ << settings_.program << ": --serve: " << e.what() << '\n';
    out_.status = 2;
    return false;
  }
  log_ << settings_.eventPrefix << options_.serve << ", waiting for " << options_.clients << " player(s)\n";
  clocks_.wait = Clock::now();
  return true;
}

void RaceServer::poll(uint32_t ms) { server_->poll(ms); }

int RaceServer::players() const { return server_->players(); }

RaceServer::Wait RaceServer::waitForPlayers() {
  if (server_->readyPlayers() < options_.clients) {
    if (stopped(settings_)) return Wait::Ended;
    if (secondsSince(clocks_.wait) <= options_.wait) return Wait::Waiting;
    log_ << settings_.program << ": --wait: " << server_->readyPlayers() << " of " << options_.clients << " players joined within "
         << options_.wait << " s\n";
    out_.status = 1;
    return Wait::Ended;
  }
  server_->start();
  out_.started = true;
  log_ << settings_.eventPrefix << "the race starts (" << game::scenarioName(session_->settings().kind) << ", " << session_->carCount()
       << " cars, " << server_->players() << " player(s))\n";
  clocks_.cpuStart = cpuSeconds();
  clocks_.start = Clock::now();
  const double stepSeconds = session_->world().stepSeconds();
  clocks_.steps = options_.frames < 0 ? -1 : long(std::lround(double(options_.frames) * kFrameSeconds / stepSeconds));
  return Wait::Started;
}

Clock::time_point RaceServer::stepTime(long k) const {
  return clocks_.start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(double(k) * session_->world().stepSeconds()));
}

bool RaceServer::over(bool watched) const {
  if (clocks_.derbyOver || (clocks_.steps >= 0 && clocks_.step >= clocks_.steps)) return true;
  // Without --frames the session lasts while anyone plays (or the window is open).
  return (clocks_.steps < 0 && !watched && server_->players() == 0) || stopped(settings_);
}

std::vector<physics::ImpactEvent> RaceServer::step() {
  serveUntil(stepTime(clocks_.step), [&](uint32_t ms) { server_->poll(ms); });
  session_->step();
  std::vector<physics::ImpactEvent> impacts = session_->takeImpacts();
  for (const physics::ImpactEvent& event : impacts) ++impacts_[size_t(event.car)];
  if (options_.deform) bodies_->drawDamage(session_->world(), drawingOf(options_).naive);
  server_->publish();
  // The derby has its winner: the race ends, at the step count it had before this step.
  if (session_->derby() && session_->derby()->over()) clocks_.derbyOver = true;
  else ++clocks_.step;
  return impacts;
}

bool RaceServer::drawDue() const { return clocks_.step % 2 == 0 && Clock::now() < stepTime(clocks_.step); }

ServedRace RaceServer::finish() {
  const double wallSeconds = secondsSince(clocks_.start);
  const double cpu = cpuSeconds() - clocks_.cpuStart;
  for (int i = 0; i < session_->carCount(); ++i) remote_[size_t(i)] = server_->remote(i);
  server_->end();
  log_ << settings_.eventPrefix << "the race ended after " << clocks_.step << " steps\n";
  out_.steps = clocks_.step;
  out_.report = serverReport(*source_, *server_, clocks_.step, wallSeconds, cpu);
  return out_;
}

ServedRace serveRace(const Options& options, const PreparedCar& car, const ServeSettings& settings, std::ostream& log) {
  RaceServer race(options, car, settings, log);
  if (race.status() != 0 || !race.listen()) return race.outcome();
  for (RaceServer::Wait wait; (wait = race.waitForPlayers()) != RaceServer::Wait::Started; race.poll(20))
    if (wait == RaceServer::Wait::Ended) return race.outcome();
  while (!race.over(false)) race.step();
  return race.finish();
}

}  // namespace crumple::app
