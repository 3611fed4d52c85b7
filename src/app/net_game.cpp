#include "crumple/app/net_game.hpp"

#include "crumple/app/car_bodies.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/effects_feed.hpp"
#include "crumple/app/report.hpp"
#include "crumple/app/user_settings.hpp"
#include "crumple/app/visuals.hpp"
#include "crumple/net/client.hpp"
#include "crumple/net/prediction.hpp"
#include "crumple/net/server.hpp"
#include "crumple/render/renderer.hpp"
#include "crumple/render/window.hpp"
#include "frame_clock.hpp"
#include "net_run.hpp"
#include "player_input.hpp"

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
  // `naive`: whole bodies uploaded (--warp naive), not their changed ranges.
  NetView(const Options& options, const PreparedCar& car, const game::Session& scene, const CarBodies& bodies, std::string help,
          bool naive)
      : scene_(scene), camera_(options.camera.value_or(CameraMode::Chase)), help_(std::move(help)), effects_(options.effects),
        naive_(naive) {
    window_.emplace(windowSettingsFor(options));
    render::RendererSettings rendererSettings;
    rendererSettings.shadowMaps = options.shadowMaps;
    renderer_.emplace(*window_, rendererSettings);
    // Every car of a network race has the one model the server and its players agreed on (Hello).
    const std::vector<const model::CarModel*> models(size_t(scene.carCount()), &car.model);
    addScene(*renderer_, models, scene, bodies, carPaints(scene), warp::kDrawnBoundsPadding);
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
      if (!ranges.empty() && naive_) renderer_->uploadWholeBody(i, body.positions(), body.normals());
      else if (!ranges.empty()) renderer_->uploadBodyRanges(i, body.positions(), body.normals(), ranges);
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
  bool naive_ = false;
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

// The same command to the car: inputs beyond their range (a driver may ask for more than full lock)
// are the range's end.
bool sameInput(const physics::VehicleInput& a, const physics::VehicleInput& b) {
  auto same = [](double x, double y, double low) { return std::clamp(x, low, 1.0) == std::clamp(y, low, 1.0); };
  return same(a.throttle, b.throttle, 0.0) && same(a.brake, b.brake, 0.0) && same(a.steer, b.steer, -1.0) && a.handbrake == b.handbrake;
}

// The client's own car: its input (the keys, or with no one at the wheel its driver run here on the
// predicted car), drawn predicted from the newest snapshot, with how late it answers and how far the
// server corrects it.
class OwnCar {
 public:
  OwnCar(game::Session& scene, int car, double stepHz)
      : scene_(scene), car_(car), stepSeconds_(1.0 / stepHz), prediction_(scene.settings().vehicle, stepSeconds_) {}

  bool started(double serverStep) const {
    return !scene_.race() || serverStep * stepSeconds_ >= scene_.race()->settings().countdown;
  }

  // The input of this frame when no one is at the wheel: the car's driver sees the predicted car
  // and the others where they are drawn, with the damage the server sent. To a derby driver here a
  // car is out when its damage wrecks it (a car wrecked for standing still looks in: only the server
  // knows the drivers' inputs).
  physics::VehicleInput driverInput(const std::vector<net::CarSnapshot>& drawn, const std::vector<physics::DamageState>& damage,
                                    double serverStep) {
    if (drawn.empty()) return {};
    std::vector<glm::dvec2> positions;
    std::vector<game::CarView> views;
    for (size_t i = 0; i < drawn.size(); ++i) {
      const physics::VehicleState state = net::vehicleStateOf(int(i) == car_ && havePrediction_ ? predicted_ : drawn[i]);
      positions.push_back({state.chassis.position.x, state.chassis.position.z});
      const physics::CrashSettings& crash = scene_.world().carSettings(int(i)).crash;
      const bool out = game::engineDead(damage[i], crash) || game::axleLost(damage[i]);
      if (scene_.derby()) views.push_back(game::carViewOf(state, damage[i], crash, !out));
    }
    const physics::VehicleState self = net::vehicleStateOf(havePrediction_ ? predicted_ : drawn[size_t(car_)]);
    return scene_.driver(car_).drive(game::DriverView{self, positions, car_, started(serverStep), kFrameSeconds, &damage[size_t(car_)],
                                                      views, &scene_.world().carSettings(car_)});
  }

  // This frame's input, applied from server step `serverStep` (when it reaches the server); returns the car as drawn now (the
  // pose after the step this input drives), from `newest`.
  net::CarSnapshot update(const net::Snapshot& newest, double serverStep, physics::VehicleInput input, long frame) {
    if (!started(serverStep)) input = game::stopping(net::vehicleStateOf(newest.cars[size_t(car_)]).speed);  // the server holds it so
    const net::CarSnapshot& from = newest.cars[size_t(car_)];
    if (newest.step != newestStep_) {
      newestStep_ = newest.step;
      corrections_.authoritative(double(newest.step), from.chassis.position);
      prediction_.forgetBefore(double(newest.step));
    }
    prediction_.record(serverStep, input);
    const double at = serverStep + 1.0;
    predicted_ = prediction_.predict(from, double(newest.step), at);
    havePrediction_ = true;
    corrections_.predicted(at, predicted_.chassis.position);
    // A change of input is timed until the drawn car differs from the car the old input would give.
    if (started(serverStep) && !change_ && haveLast_ && !sameInput(input, last_)) change_ = Change{frame, serverStep, last_};
    if (change_) {
      const net::CarSnapshot unchanged = prediction_.predictWith(from, double(newest.step), at, change_->step, change_->before);
      const bool responded = unchanged.chassis.position != predicted_.chassis.position || unchanged.chassis.rotation != predicted_.chassis.rotation;
      if (responded || frame - change_->frame >= kGiveUpFrames) {
        delays_.push_back(int(frame - change_->frame));
        change_.reset();
      }
    }
    last_ = input;
    haveLast_ = true;
    return predicted_;
  }

  void fill(NetReport& n) const {
    std::vector<int> d = delays_;
    std::sort(d.begin(), d.end());
    n.inputDelayFrames = d.empty() ? 0 : d[d.size() / 2];
    n.inputDelayFramesMax = d.empty() ? 0 : d.back();
    n.inputChanges = long(d.size());
    const std::vector<double> p = corrections_.percentiles();
    n.correctionP50 = p[0];
    n.correctionP99 = p[1];
  }

 private:
  static constexpr long kGiveUpFrames = 120;  // a change not answered in 2 s counts as that late
  struct Change {
    long frame;
    double step;
    physics::VehicleInput before;
  };
  game::Session& scene_;
  int car_;
  double stepSeconds_;
  net::OwnCarPrediction prediction_;
  net::CorrectionLog corrections_;
  net::CarSnapshot predicted_;
  bool havePrediction_ = false;
  uint32_t newestStep_ = UINT32_MAX;
  physics::VehicleInput last_;
  bool haveLast_ = false;
  std::optional<Change> change_;
  std::vector<int> delays_;  // frames, per change timed
};

// The window of crumple --serve: watches the race, following --follow.
class ServerWindow : public ServerWatch {
 public:
  ServerWindow(const Options& options, const PreparedCar& car, const game::Session& session, CarBodies& bodies)
      : view_(options, car, session, bodies, "C camera  Esc end the session", drawingOf(options).naive), session_(session), bodies_(bodies),
        follow_(std::min(options.follow, session.carCount() - 1)), screenshotPath_(options.screenshotPath) {}
  bool closeRequested() override {
    view_.handleActions();
    return view_.closeRequested();
  }
  void draw(const std::string& status) override {
    const physics::VehicleState followed = session_.world().car(follow_);
    view_.draw(sessionPoses(session_), bodies_, followed, speedText(followed) + status, &session_.world().damage(follow_), kFrameSeconds);
  }
  void finish() override {
    if (!screenshotPath_.empty()) view_.screenshot(screenshotPath_);
  }

 private:
  NetView view_;
  const game::Session& session_;
  CarBodies& bodies_;
  int follow_;
  std::string screenshotPath_;
};

}  // namespace

int runServer(const Options& options) {
  std::optional<PreparedCar> car = networkCar(options, "crumple");
  if (!car) return 2;
  ServeSettings settings;
  if (!options.headless)
    settings.openWatch = [&](const game::Session& session, CarBodies& bodies) {
      return std::make_unique<ServerWindow>(options, *car, session, bodies);
    };
  ServedRace race = serveRace(options, *car, settings, std::cerr);
  if (race.status != 0) return race.status;
  if (!options.reportPath.empty()) writeReport(race.report, options.reportPath);
  return 0;
}

namespace {

// Seconds a watcher keeps knocking for the next race: the server builds its session and bodies
// before it listens again, which can take a while on a loaded machine.
constexpr double kNextRaceSeconds = 30.0;

// The dents a client drew in play (not a join's full state), and how late after the crush.
struct DentLog {
  long dents = 0;
  double latencySum = 0.0, latencyMax = 0.0;  // server steps
};

// The server's damage as a client draws it: each change when the interpolated poses reach the
// step it happened in, so the crash and the crumple are seen together, and as the server draws
// its bodies (Welcome).
class DamageFeed {
 public:
  DamageFeed(net::Client& client, CarBodies& bodies) : client_(client), bodies_(bodies), damage_(size_t(client.welcome().cars)) {}

  // What has arrived and is due at server step `drawStep`; `all`: everything that has arrived (the
  // end: the reliable channel keeps order, so nothing is missing).
  void drawDue(double drawStep, bool all = false) {
    for (net::ReceivedDamage& d : client_.takeDamage()) pending_.push_back(d);
    auto due = std::stable_partition(pending_.begin(), pending_.end(),
                                     [&](const net::ReceivedDamage& d) { return all || d.full || double(d.step) <= drawStep; });
    std::for_each(pending_.begin(), due, [&](const net::ReceivedDamage& d) { draw(d); });
    pending_.erase(pending_.begin(), due);
  }
  const std::vector<physics::DamageState>& damage() const { return damage_; }
  const DentLog& dents() const { return dents_; }

 private:
  void draw(const net::ReceivedDamage& d) {
    const net::Welcome& welcome = client_.welcome();
    damage_[size_t(d.entry.car)] = d.entry.state;
    if (welcome.deform) bodies_.drawDamage(d.entry.car, d.entry.state, welcome.naiveWarp);
    if (d.full) return;  // a join's full state is no dent of the race
    const double latency = client_.serverStep() - double(d.step);
    ++dents_.dents;
    dents_.latencySum += latency;
    dents_.latencyMax = std::max(dents_.latencyMax, latency);
  }

  net::Client& client_;
  CarBodies& bodies_;
  std::vector<physics::DamageState> damage_;  // per car, as drawn
  std::vector<net::ReceivedDamage> pending_;
  DentLog dents_;
};

// The same scenario as the server's, never stepped: the scenery, the names and the paint.
game::ScenarioSettings scenarioOf(const net::Welcome& welcome, const PreparedCar& car) {
  game::ScenarioSettings scenario;
  scenario.kind = welcome.scenario;
  scenario.speed = welcome.speed;
  scenario.overlap = welcome.overlap;
  scenario.laps = welcome.laps;
  scenario.seed = welcome.seed;
  scenario.opponents = welcome.cars - 1;
  scenario.vehicle = vehicleSettingsFor(car, scenario.vehicle);
  return scenario;
}

// A frame of the client's window: the cars as drawn, following car `follow`.
void drawFrame(NetView& view, CarBodies& bodies, const game::Session& scene, const net::Welcome& welcome,
               const std::vector<net::CarSnapshot>& drawn, const std::vector<physics::DamageState>& damage, int follow) {
  std::vector<physics::VehicleState> cars;
  std::vector<render::CarPoses> poses;
  for (size_t i = 0; i < drawn.size(); ++i) {
    cars.push_back(net::vehicleStateOf(drawn[i]));
    // Parts that are off or hanging are hidden; where their pieces lie or swing is the server's
    // alone (not sent).
    poses.push_back(carPoses(cars.back()));
    poses.back().piecesOff = damage[i].detachedPartMask | damage[i].hangingPartMask;
    poses.back().brokenPanes = damage[i].brokenPanes;
  }
  std::string hud = speedText(cars[size_t(follow)]) + "car " + std::to_string(follow) + " (" + scene.carName(follow) + ")";
  if (welcome.car == net::kWatching) hud += ", watching";
  else if (follow != welcome.car) hud += ", you drive car " + std::to_string(welcome.car) + " (" + scene.carName(welcome.car) + ")";
  view.draw(poses, bodies, cars[size_t(follow)], hud, &damage[size_t(follow)], kFrameSeconds);
}

struct ClientRace {
  int status = 0;
  bool watched = false;  // it watched a race to its end: the next race has a car for it
};

// A player's race as its report reads it: the server's scenario never stepped, every car as drawn
// from the snapshots and the damage messages.
class PlayerSource : public RaceSource {
 public:
  PlayerSource(const PreparedCar& car, const net::Client& client, const game::Session& scene, const CarBodies& bodies, const DamageFeed& feed,
               const std::vector<net::CarSnapshot>& drawn)
      : car_(car), client_(client), scene_(scene), bodies_(bodies), feed_(feed), drawn_(drawn) {}
  const game::Session& session() const override { return scene_; }
  const CarBodies& bodies() const override { return bodies_; }
  const PreparedCar& preparedCar(int) const override { return car_; }
  BodyDrawing drawing() const override { return {client_.welcome().deform, client_.welcome().naiveWarp}; }
  CarFacts carFacts(int car) const override {
    const physics::VehicleState state = drawn_.empty() ? physics::VehicleState{} : net::vehicleStateOf(drawn_[size_t(car)]);
    const char* driver = car == client_.welcome().car ? "me" : (client_.remoteCars() >> car & 1u) ? "remote" : "ai";
    return {state.chassis.position, &feed_.damage()[size_t(car)], 0, driver};
  }
  bool hasPhysics() const override { return false; }
  double simSeconds() const override { return std::max(0.0, client_.drawStep()) / client_.welcome().stepHz; }
  std::optional<game::DerbyResult> derbyResult() const override { return client_.derby(); }

 private:
  const PreparedCar& car_;
  const net::Client& client_;
  const game::Session& scene_;
  const CarBodies& bodies_;
  const DamageFeed& feed_;
  const std::vector<net::CarSnapshot>& drawn_;
};

void writeClientReport(const Options& options, const PreparedCar& car, net::Client& client, const game::Session& scene,
                       const CarBodies& bodies, const DamageFeed& feed, const std::vector<net::CarSnapshot>& drawn, long frames,
                       double wallSeconds, double cpu, const OwnCar& own) {
  const DentLog& dentLog = feed.dents();
  const net::Welcome& welcome = client.welcome();
  const net::ClientStats stats = client.stats();
  RunReport r = raceReport(PlayerSource(car, client, scene, bodies, feed, drawn));
  reportFrames(r, frames, wallSeconds);
  NetReport n;
  n.role = "client";
  if (welcome.car != net::kWatching) n.car = welcome.car;
  fillTraffic(n, stats.seconds, stats.receivedBytes, stats.sentBytes);
  fillCpu(n, cpu, wallSeconds, frames);
  n.damageSequence = stats.damageSequence;
  n.droppedPackets = stats.droppedPackets;
  n.snapshots = stats.snapshots;
  n.staleSnapshots = stats.staleSnapshots;
  n.damageMessages = stats.damageMessages;
  n.sequenceGaps = stats.sequenceGaps;
  n.dents = dentLog.dents;
  n.dentLatencyMean = dentLog.dents > 0 ? dentLog.latencySum / double(dentLog.dents) : 0.0;
  n.dentLatencyMax = dentLog.latencyMax;
  own.fill(n);
  r.net = n;
  writeReport(r, options.reportPath);
}

// Connects to the --join server and says which car this client drives; false (said on stderr) when
// no server lets it in.
bool connect(std::optional<net::Client>& client, const Options& options, const net::Hello& hello, const net::ClientSettings& settings) {
  try {
    client.emplace(endpointOf(options.join), hello, settings, std::cerr);
  } catch (const net::NetError& e) {
    std::cerr << "crumple: --join " << options.join << ": " << e.what() << '\n';
    return false;
  }
  const net::Welcome& welcome = client->welcome();
  if (welcome.car == net::kWatching) std::cerr << "crumple: client: the race has started: watching it (the next race gives a car)\n";
  else std::cerr << "crumple: client: driving car " << welcome.car << " of " << welcome.cars << '\n';
  return true;
}

// What a client draws the race with: the server's scenario, its bodies, and its window unless headless.
struct ClientScene {
  std::optional<game::Session> session;
  std::optional<CarBodies> bodies;
  std::optional<NetView> view;
};

// Builds the scene while the server is kept answered (the bodies and the window can take seconds); the
// window's first frame follows car `follow`.
void buildScene(ClientScene& built, net::Client& client, const Options& options, const PreparedCar& car, int follow) {
  const net::Welcome& welcome = client.welcome();
  const game::ScenarioSettings scenario = scenarioOf(welcome, car);
  keepingAlive([&](uint32_t ms) { client.poll(ms); },
               [&] {
                 built.session.emplace(scenario);
                 built.bodies.emplace(car.model.mesh, welcome.cars, options.warp);
                 if (options.headless) return;
                 built.view.emplace(options, car, *built.session, *built.bodies,
                                    "arrows/WASD drive  Space handbrake  R reset  C camera  Esc quit", welcome.naiveWarp);
                 // The first frame compiles the shaders (seconds on software GL): the cars where they start.
                 built.view->draw(sessionPoses(*built.session), *built.bodies, built.session->world().car(follow), "connected", nullptr,
                                  kFrameSeconds);
               });
}

// One race as a player (or a watcher), from connecting to the report.
ClientRace playRace(const Options& options, const PreparedCar& car, const net::Hello& hello, const net::ClientSettings& settings) {
  std::optional<net::Client> client;
  if (!connect(client, options, hello, settings)) return {2};
  const net::Welcome& welcome = client->welcome();
  const bool watching = welcome.car == net::kWatching;
  const int mine = watching ? -1 : welcome.car;
  // The camera's car: --follow, else one's own (a watcher: car 0).
  const int follow = options.follow != 0 || watching ? std::min(options.follow, welcome.cars - 1) : welcome.car;
  ClientScene built;
  buildScene(built, *client, options, car, follow);
  std::optional<NetView>& view = built.view;
  game::Session& scene = *built.session;
  OwnCar own(scene, std::max(mine, 0), welcome.stepHz);
  CarBodies& bodies = *built.bodies;
  DamageFeed feed(*client, bodies);
  game::InputMapper mapper;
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
      return {1};
    }
    // Every frame, so the server knows we are ready and alive. With no one at the wheel (headless)
    // the car's driver runs here and its input is sent, so this client knows it as a player's own.
    const double arrival = client->arrivalStep();
    physics::VehicleInput input;
    bool reset = false;
    if (view) {
      reset = view->handleActions();
      if (view->closeRequested()) break;
      input = mapper.update(view->input().controls(), kFrameSeconds);
    } else if (!watching) {
      input = own.driverInput(drawn, feed.damage(), arrival);
    }
    client->sendInput({0, input, reset});
    const double drawStep = client->drawStep();
    feed.drawDue(drawStep);
    drawn = client->carsAt(drawStep);
    if (const net::Snapshot* newest = client->newest(); newest && !watching) drawn[size_t(welcome.car)] = own.update(*newest, arrival, input, frame);
    if (view && !drawn.empty()) drawFrame(*view, bodies, scene, welcome, drawn, feed.damage(), follow);
  }
  const bool ended = client->ended();
  feed.drawDue(client->drawStep(), true);
  const double wallSeconds = secondsSince(start);
  const double cpu = cpuSeconds() - cpuStart;
  if (!ended) client->leave(1.0);
  std::cerr << "crumple: client: " << (ended ? "the server ended the session" : "left the session") << '\n';
  if (view && !options.screenshotPath.empty()) view->screenshot(options.screenshotPath);
  if (!options.reportPath.empty())
    writeClientReport(options, car, *client, scene, bodies, feed, drawn, frame, wallSeconds, cpu, own);
  return {0, watching && ended};
}

}  // namespace

// A watcher stays for the next race: once the server has ended the race it watched, it joins again
// and takes a car (its report is each race's in turn).
int runClient(const Options& options) {
  std::optional<PreparedCar> loaded = networkCar(options, "crumple");
  if (!loaded) return 2;
  const net::Hello hello = helloFor(CarBodies(loaded->model.mesh, 1, options.warp).body(0), options.headless);
  net::ClientSettings settings;
  for (;;) {
    const ClientRace race = playRace(options, *loaded, hello, settings);
    if (race.status != 0 || !race.watched) return race.status;
    std::cerr << "crumple: client: joining the next race\n";
    settings.connectSeconds = kNextRaceSeconds;
  }
}

}  // namespace crumple::app
