#include "crumple/app/net_game.hpp"

#include "crumple/app/car_bodies.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/effects_feed.hpp"
#include "crumple/app/report.hpp"
#include "crumple/app/user_settings.hpp"
#include "crumple/app/visuals.hpp"
#include "crumple/net/client.hpp"
#include "crumple/net/server.hpp"
#include "crumple/render/renderer.hpp"
#include "crumple/render/window.hpp"
#include "frame_clock.hpp"
#include "player_input.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

namespace crumple::app {

namespace {

// User + system CPU time of this process, s.
double cpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

net::Endpoint endpointOf(const std::string& text) {
  std::string error;
  return *net::parseEndpoint(text, error);  // options.cpp has checked it
}

net::Hello helloFor(const warp::DeformableBody& restBody, bool autopilot) {
  return {bodyHash(restBody), uint32_t(restBody.vertexCount()), autopilot};
}

// Calls `serve(ms)` until `until` (at least once), so the network is handled while waiting for the
// next step or frame instead of sleeping through it.
template <typename Serve>
void serveUntil(Clock::time_point until, Serve&& serve) {
  do {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    serve(uint32_t(std::max<long long>(0, left)));
  } while (Clock::now() < until);
}

// Runs `work` while another thread keeps answering the network with `poll` (and nothing else touches
// the host meanwhile): ENet drops a peer that acknowledges nothing for a few seconds, and building
// eight bodies or a window on a loaded machine can take that long.
template <typename Poll, typename Work>
void keepingAlive(Poll&& poll, Work&& work) {
  std::atomic<bool> done{false};
  std::thread pump([&] {
    while (!done) poll(10);
  });
  struct Join {
    std::atomic<bool>& done;
    std::thread& pump;
    ~Join() {
      done = true;
      pump.join();
    }
  } join{done, pump};
  work();
}

// The window of a network race: the scenario's scenery, every car at the pose it is given, each
// body's changed vertex ranges uploaded.
class NetView {
 public:
  // `help`: the key line at the bottom (a server's window only watches).
  NetView(const Options& options, const PreparedCar& car, const game::Session& scene, const CarBodies& bodies, std::string help)
      : scene_(scene), camera_(options.camera.value_or(CameraMode::Chase)), help_(std::move(help)), effects_(options.effects) {
    window_.emplace(windowSettingsFor(options));
    render::RendererSettings rendererSettings;
    rendererSettings.shadowMaps = options.shadowMaps;
    renderer_.emplace(*window_, rendererSettings);
    // Every car of a network race has the one model the server and its players agreed on (Hello).
    const std::vector<const model::CarModel*> models(size_t(scene.carCount()), &car.model);
    addScene(*renderer_, models, scene, bodies, carPaints(scene), options.warp.maxDepth);
    input_.emplace(window_->handle(), defaultKeyBindings());
  }

  PlayerInput& input() { return *input_; }
  bool closeRequested() const { return quit_ || window_->closeRequested(); }

  // Polls the window: Esc quits, C changes the camera; true when R asked for a reset.
  bool handleActions() {
    input_->poll();
    bool reset = false;
    for (const PlayerAction action : input_->takeActions()) {
      if (action == PlayerAction::Pause) quit_ = true;  // a network race cannot pause: Esc leaves it
      else if (action == PlayerAction::CycleCamera) camera_.cycle();
      else if (action == PlayerAction::ResetCar) reset = true;
    }
    return reset;
  }

  // `followed`: the car the camera follows; `damage`: its damage, for the damage diagram (none
  // while nothing has arrived).
  void draw(const std::vector<render::CarPoses>& poses, CarBodies& bodies, const physics::VehicleState& followed,
            const std::string& hudText, const physics::DamageState* damage, double dt) {
    for (int i = 0; i < bodies.count() && i < int(poses.size()); ++i) {
      warp::DeformableBody& body = bodies.body(i);
      const std::vector<warp::VertexRange> ranges = body.takeDirtyRanges();
      if (!ranges.empty()) renderer_->uploadBodyRanges(i, body.positions(), body.normals(), ranges);
      renderer_->setCarPoses(i, poses[size_t(i)]);
    }
    renderer_->setCamera(camera_.update(scene_, followed, dt));
    render::HudContent hud;
    hud.topLeft = hudText;
    hud.bottomLeft = help_;
    if (damage && effects_) hud.damage = damageDiagram(*damage, scene_.settings().vehicle.crash);
    renderer_->setHud(hud);
    renderer_->renderFrame();
    window_->swapBuffers();
  }

  void screenshot(const std::string& path) { renderer_->saveScreenshot(path); }

 private:
  const game::Session& scene_;
  CameraRig camera_;
  std::string help_;
  bool effects_ = true;  // the damage diagram (the rest of the effects need the world's contacts)
  std::optional<render::Window> window_;
  std::optional<render::Renderer> renderer_;
  std::optional<PlayerInput> input_;
  bool quit_ = false;
};

// Every car of a session as drawn: its parts that are off hidden, and lying where they lie.
std::vector<render::CarPoses> sessionPoses(const game::Session& session) {
  const std::vector<physics::PartDebris> debris = session.world().debris();
  std::vector<render::CarPoses> poses;
  for (int i = 0; i < session.carCount(); ++i) poses.push_back(carPoses(session.world(), i, debris));
  return poses;
}

std::string speedText(const physics::VehicleState& car) {
  char text[64];
  std::snprintf(text, sizeof text, "%3.0f km/h   gear %s\n", std::abs(car.speed) * 3.6, car.gear < 0 ? "R" : std::to_string(car.gear).c_str());
  return text;
}

// One car's line of the report, from what this process has: its state and its drawn body.
CarReport carReport(const game::Session& scene, const PreparedCar& car, const CarBodies& bodies, int index,
                    const physics::VehicleState& state, const physics::DamageState& damage, std::string driver) {
  CarReport c = bodyReport(bodies.body(index), car.fit, damage);
  c.name = scene.carName(index);
  c.world = state.chassis.position;
  c.position = index + 1;
  c.driver = std::move(driver);
  return c;
}

// The fields every network run's report has.
RunReport baseReport(const Options& options, game::ScenarioKind kind, uint32_t seed, long frames, double wallSeconds,
                     const CarBodies& bodies) {
  RunReport r;
  r.frames = frames;
  r.fps = wallSeconds > 0.0 ? double(frames) / wallSeconds : 0.0;
  r.scenario = game::scenarioName(kind);
  r.seed = seed;
  r.deformEnabled = options.deform;
  r.deformMode = "smooth";
  r.warpPath = "indexed";
  r.deformImpacts = bodies.stats().impacts;
  r.verticesMoved = bodies.stats().verticesMoved;
  r.rejectedImpacts = bodies.stats().rejected;
  r.deformCpuMs = bodies.stats().cpuMs;
  for (int i = 0; i < bodies.count(); ++i) r.maxEdgeStretch = std::max(r.maxEdgeStretch, double(bodies.body(i).maxEdgeStretch()));
  return r;
}

void fillTraffic(NetReport& n, double seconds, uint64_t received, uint64_t sent) {
  n.seconds = seconds;
  n.receivedBytes = (long long)received;
  n.sentBytes = (long long)sent;
  n.kbitPerS = seconds > 0.0 ? double(received) * 8.0 / 1000.0 / seconds : 0.0;
  n.sentKbitPerS = seconds > 0.0 ? double(sent) * 8.0 / 1000.0 / seconds : 0.0;
}

// `cpu` s of CPU time over `wallSeconds` of `frames` frames.
void fillCpu(NetReport& n, double cpu, double wallSeconds, long frames) {
  n.cpuShare = wallSeconds > 0.0 ? cpu / wallSeconds : 0.0;
  n.cpuMsPerFrame = frames > 0 ? 1000.0 * cpu / double(frames) : 0.0;
}

// The car of a network race, or nullopt after one line on stderr. Paper mode dents from each
// process's own impact events, which a client does not have: only the crush (smooth) is drawn alike.
std::optional<PreparedCar> networkCar(const Options& options) {
  if (options.warp.mode == warp::Mode::Paper) {
    std::cerr << "crumple: --mode: a network race draws the crush (smooth); paper mode needs every impact event\n";
    return std::nullopt;
  }
  return prepareCarOrSay(options.carPath, options.car);
}

}  // namespace

int runServer(const Options& options) {
  std::optional<PreparedCar> loaded = networkCar(options);
  if (!loaded) return 2;
  const PreparedCar& car = *loaded;
  std::unique_ptr<game::Session> session;
  try {
    game::ScenarioSettings scenario = options.scenario;
    scenario.vehicle = vehicleSettingsFor(car, scenario.vehicle);
    session = std::make_unique<game::Session>(scenario);
    if (session->carCount() < options.clients) {  // AI fills the grid; the players must fit in it
      scenario.opponents = options.clients - 1;
      session = std::make_unique<game::Session>(scenario);
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "crumple: " << e.what() << '\n';
    return 2;
  }
  CarBodies bodies(car.model.mesh, session->carCount(), options.warp);
  // The window first: opening it can take longer than a player keeps knocking (10 s) on a loaded
  // machine, and nobody answers a player while it opens.
  std::optional<NetView> view;
  const int follow = std::min(options.follow, session->carCount() - 1);
  auto draw = [&](const std::string& status) {
    const physics::VehicleState followed = session->world().car(follow);
    view->draw(sessionPoses(*session), bodies, followed, speedText(followed) + status, &session->world().damage(follow), kFrameSeconds);
  };
  if (!options.headless) {
    view.emplace(options, car, *session, bodies, "C camera  Esc end the session");
    draw("waiting for players");  // the first frame compiles the shaders: seconds on software GL
  }
  std::optional<net::Server> server;
  try {
    server.emplace(*session, endpointOf(options.serve), helloFor(bodies.body(0), false), net::ServerSettings{}, std::cerr);
  } catch (const net::NetError& e) {
    std::cerr << "crumple: --serve: " << e.what() << '\n';
    return 2;
  }
  std::cerr << "crumple: server: " << options.serve << ", waiting for " << options.clients << " player(s)\n";
  const Clock::time_point waitStart = Clock::now();
  while (server->readyPlayers() < options.clients) {
    if (secondsSince(waitStart) > options.wait) {
      std::cerr << "crumple: --wait: " << server->readyPlayers() << " of " << options.clients << " players joined within " << options.wait << " s\n";
      return 1;
    }
    server->poll(20);
  }
  server->start();
  std::cerr << "crumple: server: the race starts\n";
  const double cpuStart = cpuSeconds();
  const Clock::time_point start = Clock::now();
  const double stepSeconds = session->world().stepSeconds();
  const long steps = options.frames < 0 ? -1 : long(std::lround(double(options.frames) * kFrameSeconds / stepSeconds));
  std::vector<long> impacts(size_t(session->carCount()), 0);
  long step = 0;
  auto stepTime = [&](long k) { return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(double(k) * stepSeconds)); };
  for (; steps < 0 || step < steps; ++step) {
    // Without --frames the session lasts while anyone plays (or the window is open).
    if (steps < 0 && !view && server->players() == 0) break;
    if (view && (view->handleActions(), view->closeRequested())) break;
    serveUntil(stepTime(step), [&](uint32_t ms) { server->poll(ms); });
    session->step();
    for (const physics::ImpactEvent& event : session->takeImpacts()) ++impacts[size_t(event.car)];
    if (options.deform) bodies.drawDamage(session->world(), false);
    server->publish();
    if (session->derby() && session->derby()->over()) break;  // the derby has its winner: the session ends
    // Every other step (60 Hz) while on time; a window slower than that (software GL) is drawn when
    // the simulation has caught up again, so the players' race keeps real time.
    if (view && step % 2 == 1 && Clock::now() < stepTime(step + 1)) draw(std::to_string(server->players()) + " player(s)");
  }
  const double wallSeconds = secondsSince(start);
  const double cpu = cpuSeconds() - cpuStart;
  std::vector<bool> remote;  // before the end, when every player leaves
  for (int i = 0; i < session->carCount(); ++i) remote.push_back(server->remote(i));
  server->end();
  std::cerr << "crumple: server: the session ended after " << step << " steps\n";
  if (view && !options.screenshotPath.empty()) view->screenshot(options.screenshotPath);
  if (options.reportPath.empty()) return 0;
  const long frames = long(double(step) * stepSeconds / kFrameSeconds);
  RunReport r = baseReport(options, session->settings().kind, session->settings().seed, frames, wallSeconds, bodies);
  r.simSeconds = session->simSeconds();
  r.nanResets = session->world().nanResets();
  for (int i = 0; i < session->carCount(); ++i) {
    r.cars.push_back(carReport(*session, car, bodies, i, session->world().car(i), session->world().damage(i), remote[size_t(i)] ? "remote" : "ai"));
    r.cars.back().impacts = impacts[size_t(i)];
    if (const game::Race* race = session->race()) {
      r.cars.back().lap = race->cars()[size_t(i)].lapsCompleted;
      r.cars.back().position = race->cars()[size_t(i)].position;
    }
  }
  if (const game::Derby* derby = session->derby()) addDerby(r, derby->result());
  r.stateHash = session->world().stateHash();
  const net::ServerStats stats = server->stats();
  NetReport n;
  n.role = "server";
  fillTraffic(n, wallSeconds, stats.receivedBytes, stats.sentBytes);
  fillCpu(n, cpu, wallSeconds, frames);
  n.players = stats.joins;
  n.lateJoins = stats.lateJoins;
  n.disconnects = stats.disconnects;
  n.droppedPackets = stats.droppedPackets;
  n.damageSequence = stats.damageSequence;
  r.net = n;
  writeReport(r, options.reportPath);
  return 0;
}

int runClient(const Options& options) {
  std::optional<PreparedCar> loaded = networkCar(options);
  if (!loaded) return 2;
  const PreparedCar& car = *loaded;
  const net::Hello hello = helloFor(CarBodies(car.model.mesh, 1, options.warp).body(0), options.headless);
  std::optional<net::Client> client;
  try {
    client.emplace(endpointOf(options.join), hello, net::ClientSettings{}, std::cerr);
  } catch (const net::NetError& e) {
    std::cerr << "crumple: --join " << options.join << ": " << e.what() << '\n';
    return 2;
  }
  const net::Welcome& welcome = client->welcome();
  std::cerr << "crumple: client: driving car " << welcome.car << " of " << welcome.cars << '\n';
  // The same scenario as the server's, never stepped: the scenery, the names and the paint.
  game::ScenarioSettings scenario;
  scenario.kind = welcome.scenario;
  scenario.speed = welcome.speed;
  scenario.overlap = welcome.overlap;
  scenario.laps = welcome.laps;
  scenario.seed = welcome.seed;
  scenario.opponents = welcome.cars - 1;
  scenario.vehicle = vehicleSettingsFor(car, scenario.vehicle);
  std::optional<game::Session> sceneSlot;
  std::optional<CarBodies> bodySlot;
  std::optional<NetView> view;
  keepingAlive([&](uint32_t ms) { client->poll(ms); },
               [&] {
                 sceneSlot.emplace(scenario);
                 bodySlot.emplace(car.model.mesh, welcome.cars, options.warp);
                 if (!options.headless) {
                   view.emplace(options, car, *sceneSlot, *bodySlot, "arrows/WASD drive  Space handbrake  R reset  C camera  Esc quit");
                   // The first frame compiles the shaders (seconds on software GL): the cars where they start.
                   view->draw(sessionPoses(*sceneSlot), *bodySlot, sceneSlot->world().car(welcome.car), "connected", nullptr,
                              kFrameSeconds);
                 }
               });
  const game::Session& scene = *sceneSlot;
  CarBodies& bodies = *bodySlot;
  std::vector<physics::DamageState> damage(size_t(welcome.cars));
  game::InputMapper mapper;

  std::vector<net::ReceivedDamage> pending;
  long dents = 0;
  double latencySum = 0.0, latencyMax = 0.0;
  // Draws a damage update now; dents reached in play (not the join's full state) count for latency.
  auto drawDamage = [&](const net::ReceivedDamage& d) {
    damage[size_t(d.entry.car)] = d.entry.state;
    if (options.deform) bodies.drawDamage(d.entry.car, d.entry.state, false);
    if (d.full) return;
    const double latency = client->serverStep() - double(d.step);
    ++dents;
    latencySum += latency;
    latencyMax = std::max(latencyMax, latency);
  };
  const double cpuStart = cpuSeconds();
  const Clock::time_point start = Clock::now();
  long frame = 0, raceFrames = 0;  // frames since the loop began, and since the first snapshot (--frames)
  std::vector<net::CarSnapshot> drawn;
  for (; options.frames < 0 || raceFrames < options.frames; ++frame) {
    if (client->drawStep() >= 0.0) ++raceFrames;
    serveUntil(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(double(frame) * kFrameSeconds)),
               [&](uint32_t ms) { client->poll(ms); });
    if (client->ended()) break;
    if (client->lost()) {
      std::cerr << "crumple: --join " << options.join << ": the server stopped answering\n";
      return 1;
    }
    // Every frame, so the server knows we are ready and alive; with no one at the wheel (headless)
    // the server's AI drives and the input is ignored.
    if (view) {
      const bool reset = view->handleActions();
      if (view->closeRequested()) break;
      client->sendInput({0, mapper.update(view->input().controls(), kFrameSeconds), reset});
    } else {
      client->sendInput({});
    }
    // A dent is drawn when the interpolated poses reach the step it happened in, so the crash and
    // the crumple are seen together.
    for (net::ReceivedDamage& d : client->takeDamage()) pending.push_back(d);
    const double drawStep = client->drawStep();
    auto due = std::stable_partition(pending.begin(), pending.end(), [&](const net::ReceivedDamage& d) { return d.full || double(d.step) <= drawStep; });
    std::for_each(pending.begin(), due, drawDamage);
    pending.erase(pending.begin(), due);
    drawn = client->carsAt(drawStep);
    if (view && !drawn.empty()) {
      std::vector<physics::VehicleState> cars;
      std::vector<render::CarPoses> poses;
      for (const net::CarSnapshot& c : drawn) {
        cars.push_back(net::vehicleStateOf(c));
        // Parts that are off are hidden; where their debris lies is the server's alone (not sent).
        poses.push_back(carPoses(cars.back()));
        poses.back().piecesOff = damage[poses.size() - 1].detachedPartMask;
      }
      const int follow = options.follow != 0 ? std::min(options.follow, welcome.cars - 1) : welcome.car;
      std::string hud = speedText(cars[size_t(follow)]) + "car " + std::to_string(follow) + " (" + scene.carName(follow) + ")";
      if (follow != welcome.car) hud += ", you drive car " + std::to_string(welcome.car) + " (" + scene.carName(welcome.car) + ")";
      view->draw(poses, bodies, cars[size_t(follow)], hud, &damage[size_t(follow)], kFrameSeconds);
    }
  }
  const bool ended = client->ended();
  // The end: every damage change has arrived (the reliable channel keeps order), so draw what is left.
  for (net::ReceivedDamage& d : client->takeDamage()) pending.push_back(d);
  std::for_each(pending.begin(), pending.end(), drawDamage);
  const double wallSeconds = secondsSince(start);
  const double cpu = cpuSeconds() - cpuStart;
  const net::ClientStats stats = client->stats();
  if (!ended) client->leave(1.0);
  std::cerr << "crumple: client: " << (ended ? "the server ended the session" : "left the session") << '\n';
  if (view && !options.screenshotPath.empty()) view->screenshot(options.screenshotPath);
  if (options.reportPath.empty()) return 0;
  RunReport r = baseReport(options, welcome.scenario, welcome.seed, frame, wallSeconds, bodies);
  r.simSeconds = std::max(0.0, client->drawStep()) / welcome.stepHz;
  for (int i = 0; i < welcome.cars; ++i) {
    const physics::VehicleState state = drawn.empty() ? physics::VehicleState{} : net::vehicleStateOf(drawn[size_t(i)]);
    r.cars.push_back(carReport(scene, car, bodies, i, state, damage[size_t(i)], i == welcome.car ? "me" : ""));
  }
  if (client->derby()) addDerby(r, *client->derby());
  NetReport n;
  n.role = "client";
  n.car = welcome.car;
  fillTraffic(n, stats.seconds, stats.receivedBytes, stats.sentBytes);
  fillCpu(n, cpu, wallSeconds, frame);
  n.damageSequence = stats.damageSequence;
  n.droppedPackets = stats.droppedPackets;
  n.snapshots = stats.snapshots;
  n.staleSnapshots = stats.staleSnapshots;
  n.damageMessages = stats.damageMessages;
  n.sequenceGaps = stats.sequenceGaps;
  n.dents = dents;
  n.dentLatencyMean = dents > 0 ? latencySum / double(dents) : 0.0;
  n.dentLatencyMax = latencyMax;
  r.net = n;
  writeReport(r, options.reportPath);
  return 0;
}

}  // namespace crumple::app
