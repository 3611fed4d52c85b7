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
#include "frame_profile.hpp"
#include "loop.hpp"
#include "net_run.hpp"
#include "player_input.hpp"
#include "race_view.hpp"
#include "screen.hpp"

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
  DamageFeed(net::Client& client, CarBodies& bodies)
      : client_(client), bodies_(bodies), damage_(size_t(client.welcome().cars)), brokenUnseen_(damage_.size(), 0u) {}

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
  // The panes of `car` broken now that broke before this client joined (a full state brought them).
  uint32_t brokenUnseen(int car) const { return brokenUnseen_[size_t(car)]; }
  const DentLog& dents() const { return dents_; }

 private:
  void draw(const net::ReceivedDamage& d) {
    const net::Welcome& welcome = client_.welcome();
    damage_[size_t(d.entry.car)] = d.entry.state;
    uint32_t& unseen = brokenUnseen_[size_t(d.entry.car)];
    // A repaired pane that breaks again is seen breaking.
    unseen = (d.full ? unseen | d.entry.state.brokenPanes : unseen) & d.entry.state.brokenPanes;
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
  std::vector<uint32_t> brokenUnseen_;        // per car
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

struct ClientRace {
  int status = 0;
  bool watched = false;  // it watched a race to its end: the next race has a car for it
};

// A player's race as the race view and the report read it: the server's scenario never stepped,
// every car as drawn from the snapshots and the damage messages.
class PlayerSource : public DrawnRace {
 public:
  // follow: the car the camera follows.
  PlayerSource(const PreparedCar& car, const net::Client& client, const game::Session& scene, const CarBodies& bodies, const DamageFeed& feed,
               const std::vector<net::CarSnapshot>& drawn, int follow)
      : car_(car), client_(client), scene_(scene), bodies_(bodies), feed_(feed), drawn_(drawn), follow_(follow) {}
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

  // Before the first snapshot, the cars where the scenario starts them.
  physics::VehicleState carState(int car) const override {
    return drawn_.empty() ? scene_.world().car(car) : net::vehicleStateOf(drawn_[size_t(car)]);
  }
  const physics::DamageState& carDamage(int car) const override { return feed_.damage()[size_t(car)]; }
  uint32_t panesBrokenUnseen(int car) const override { return feed_.brokenUnseen(car); }
  std::vector<render::CarPoses> poses() const override {
    if (drawn_.empty()) return DrawnRace::poses();
    std::vector<render::CarPoses> poses;
    for (size_t i = 0; i < drawn_.size(); ++i) {
      // Where the pieces that are off lie or swing is the server's alone (not sent).
      poses.push_back(carPoses(net::vehicleStateOf(drawn_[i]), feed_.damage()[i]));
    }
    return poses;
  }
  std::string hudNote() const override {
    const int mine = client_.welcome().car;
    std::string note = "\ncar " + std::to_string(follow_) + " (" + scene_.carName(follow_) + ")";
    if (mine == net::kWatching) note += ", watching";
    else if (follow_ != mine) note += ", you drive car " + std::to_string(mine) + " (" + scene_.carName(mine) + ")";
    return note;
  }

 private:
  const PreparedCar& car_;
  const net::Client& client_;
  const game::Session& scene_;
  const CarBodies& bodies_;
  const DamageFeed& feed_;
  const std::vector<net::CarSnapshot>& drawn_;
  int follow_;
};

// `frames` frames over `wallSeconds`, `cpu` s of CPU time.
void writeClientReport(const std::string& path, const PlayerSource& source, const RaceView& view, const net::Client& client,
                       const DamageFeed& feed, const OwnCar& own, long frames, double wallSeconds, double cpu) {
  const DentLog& dentLog = feed.dents();
  const net::Welcome& welcome = client.welcome();
  const net::ClientStats stats = client.stats();
  RunReport r = raceReport(source);
  reportFrames(r, frames, wallSeconds);
  view.fill(r);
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
  writeReport(r, path);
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

// What a client draws the race with: the server's scenario and its bodies.
struct PlayerScene {
  PlayerScene(const net::Welcome& welcome, const PreparedCar& car, const warp::WarpSettings& warp)
      : session(scenarioOf(welcome, car)), bodies(car.model.mesh, welcome.cars, warp) {}
  game::Session session;
  CarBodies bodies;
};

// The view's options: the camera follows --follow, else one's own car (a watcher: car 0); every car
// has the livery the server's scenario gives it.
Options viewOptions(const Options& options, const net::Welcome& welcome) {
  Options view = options;
  const bool watching = welcome.car == net::kWatching;
  view.follow = options.follow != 0 || watching ? std::min(options.follow, welcome.cars - 1) : welcome.car;
  view.colour.clear();
  return view;
}

// The loop a network run goes through: its --frames are the screen's to count, a network race has
// no sound of its own (a player's world is never stepped; a server's window only watches), and the
// settings are the defaults, saved nowhere.
void emplaceNetworkLoop(std::optional<Loop>& loop, const Options& options) {
  Options loopOptions = options;
  loopOptions.frames = -1;
  loopOptions.mute = true;
  loopOptions.audioOutPath.clear();
  UserSettings defaults;
  defaults.keys = defaultKeyBindings();
  loop.emplace(loopOptions, std::move(defaults), Records{}, false);
}

// One race as a network player (or a watcher) on the loop: real-time frames at 60 Hz, the network
// answered while waiting for the next. Each frame sends the player's input (the keys, or with no
// one at the wheel the car's driver run here on the predicted car, so the server knows this
// client as ready and alive), draws the damage that is due, and draws the cars from the snapshots,
// its own predicted. --frames counts the frames from the first snapshot.
class PlayerScreen : public Screen, public RaceRun {
 public:
  PlayerScreen(Loop& loop, const Options& options, const PreparedCar& car, net::Client& client, ClientRace& outcome)
      : options_(viewOptions(options, client.welcome())), client_(client), outcome_(outcome),
        scene_(client.welcome(), car, options.warp), feed_(client, scene_.bodies),
        own_(scene_.session, std::max(client.welcome().car, 0), client.welcome().stepHz),
        source_(car, client, scene_.session, scene_.bodies, feed_, drawn_, options_.follow),
        view_(loop, source_, options_, profile_, "arrows/WASD drive  Space handbrake  R reset  C camera  Esc quit") {
    progress_.cpuStart = cpuSeconds();
  }

  // The first frame compiles the shaders (seconds on software GL): the cars where they start.
  void drawFirstFrame() {
    if (!view_.renderer()) return;
    view_.follow({kFrameSeconds, {}});
    view_.draw({});
  }

  void frame(Loop& loop, const FrameInput& input, double dt) override;
  void draw(double) override {
    if (progress_.over) return;
    view_.uploadChanged(scene_.bodies);
    view_.draw({});
  }
  render::Renderer* renderer() override { return view_.renderer(); }
  RaceRun* race() override { return this; }
  bool paced() const override { return true; }
  void serviceNetwork(uint32_t ms) override { client_.poll(ms); }

  void noteFrameTime(double ms, double swapMs, double cpuMs) override {
    profile_.endFrame(ms, swapMs, cpuMs, scene_.bodies.stats(), view_.windowed());
  }
  bool runOver() const override { return progress_.over; }
  void writeOutputs(double wallSeconds) override;

 private:
  bool watching() const { return client_.welcome().car == net::kWatching; }
  // This frame's input; Esc leaves the race (a network race cannot pause), R asks for a reset.
  physics::VehicleInput takeInput(const FrameInput& input, double arrival, bool& reset);

  struct Progress {
    long frames = 0;      // frames since the loop began
    long raceFrames = 0;  // since the first snapshot (--frames)
    double cpuStart = 0.0;
    bool over = false;
  };
  Options options_;
  net::Client& client_;
  ClientRace& outcome_;
  PlayerScene scene_;
  DamageFeed feed_;
  OwnCar own_;
  std::vector<net::CarSnapshot> drawn_;
  PlayerSource source_;
  FrameProfile profile_;
  RaceView view_;
  game::InputMapper mapper_;
  Progress progress_;
};

void PlayerScreen::frame(Loop&, const FrameInput& input, double) {
  profile_.beginFrame(scene_.bodies.stats());
  if (client_.drawStep() >= 0.0) ++progress_.raceFrames;
  if (client_.ended()) {
    progress_.over = true;
    return;
  }
  if (client_.lost()) {
    std::cerr << "crumple: --join " << options_.join << ": the server stopped answering\n";
    outcome_.status = 1;
    progress_.over = true;
    return;
  }
  const double arrival = client_.arrivalStep();
  bool reset = false;
  const physics::VehicleInput in = takeInput(input, arrival, reset);
  if (progress_.over) return;
  client_.sendInput({0, in, reset});
  const double drawStep = client_.drawStep();
  feed_.drawDue(drawStep);
  drawn_ = client_.carsAt(drawStep);
  if (const net::Snapshot* newest = client_.newest(); newest && !watching())
    drawn_[size_t(client_.welcome().car)] = own_.update(*newest, arrival, in, progress_.frames);
  view_.follow({kFrameSeconds, {}});
  ++progress_.frames;
  if (options_.frames >= 0 && progress_.raceFrames >= options_.frames) progress_.over = true;
}

physics::VehicleInput PlayerScreen::takeInput(const FrameInput& input, double arrival, bool& reset) {
  for (const PlayerAction action : input.actions) {
    if (action == PlayerAction::Pause) progress_.over = true;
    else if (action == PlayerAction::CycleCamera) view_.cycleCamera();
    else if (action == PlayerAction::ResetCar) reset = true;
  }
  if (input.device) return mapper_.update(input.device->controls(), kFrameSeconds);
  if (watching()) return {};
  return own_.driverInput(drawn_, feed_.damage(), arrival);
}

void PlayerScreen::writeOutputs(double wallSeconds) {
  if (outcome_.status != 0) return;  // the server stopped answering: nothing to report
  const bool ended = client_.ended();
  feed_.drawDue(client_.drawStep(), true);
  const double cpu = cpuSeconds() - progress_.cpuStart;
  if (!ended) client_.leave(1.0);
  std::cerr << "crumple: client: " << (ended ? "the server ended the session" : "left the session") << '\n';
  if (!options_.reportPath.empty()) writeClientReport(options_.reportPath, source_, view_, client_, feed_, own_, progress_.frames, wallSeconds, cpu);
  outcome_.watched = watching() && ended;
}

// One race as a player (or a watcher), from connecting to the report: the loop's window (unless
// headless) and the race are built while the server is kept answered, which can take seconds.
ClientRace playRace(const Options& options, const PreparedCar& car, const net::Hello& hello, const net::ClientSettings& settings) {
  std::optional<net::Client> client;
  if (!connect(client, options, hello, settings)) return {2};
  ClientRace outcome;
  std::optional<Loop> loop;
  std::unique_ptr<PlayerScreen> screen;
  keepingAlive([&](uint32_t ms) { client->poll(ms); },
               [&] {
                 emplaceNetworkLoop(loop, options);
                 screen = std::make_unique<PlayerScreen>(*loop, options, car, *client, outcome);
                 screen->drawFirstFrame();
               });
  loop->run([&]() -> std::unique_ptr<Screen> { return std::move(screen); });
  return outcome;
}

// A served race on the loop, windowed (crumple --serve watches it, following --follow) or headless:
// the frames poll the network at 60 Hz until the players are ready, then step the race at 120 Hz in
// real time, drawing every other step while on time (RaceServer::drawDue).
class ServerScreen : public Screen, public RaceRun {
 public:
  ServerScreen(Loop& loop, const Options& options, RaceServer& server, ServedRace& outcome)
      : options_(watchOptions(options, server.session())), server_(server), outcome_(outcome), source_(server.source()),
        view_(loop, source_, options_, profile_, "C camera  Esc end the session") {}

  // The first frame compiles the shaders (seconds on software GL): drawn before the server listens.
  void drawFirstFrame() {
    if (!view_.renderer()) return;
    source_.setNote("\nwaiting for players");
    view_.follow({kFrameSeconds, {}});
    view_.draw({});
  }

  void frame(Loop& loop, const FrameInput& input, double dt) override;
  void draw(double) override {
    view_.uploadChanged(server_.bodies());
    view_.draw({});
  }
  render::Renderer* renderer() override { return view_.renderer(); }
  RaceRun* race() override { return this; }
  bool paced() const override { return !started_; }  // racing, the steps keep the time
  void serviceNetwork(uint32_t ms) override { server_.poll(ms); }
  void noteFrameTime(double ms, double swapMs, double cpuMs) override {
    profile_.endFrame(ms, swapMs, cpuMs, server_.bodies().stats(), view_.windowed());
  }
  bool runOver() const override { return over_; }
  void writeOutputs(double) override { outcome_ = started_ ? server_.finish() : server_.outcome(); }

 private:
  // The window follows --follow (within the grid); every car has its scenario's livery.
  static Options watchOptions(const Options& options, const game::Session& session) {
    Options watch = options;
    watch.follow = std::min(options.follow, session.carCount() - 1);
    watch.colour.clear();
    return watch;
  }

  Options options_;
  RaceServer& server_;
  ServedRace& outcome_;
  DrawnSource source_;
  FrameProfile profile_;
  RaceView view_;
  bool started_ = false;
  bool over_ = false;
};

void ServerScreen::frame(Loop&, const FrameInput& input, double) {
  for (const PlayerAction action : input.actions) {
    if (action == PlayerAction::Pause) over_ = true;
    else if (action == PlayerAction::CycleCamera) view_.cycleCamera();
  }
  if (over_) return;
  if (!started_) {
    const RaceServer::Wait wait = server_.waitForPlayers();
    over_ = wait == RaceServer::Wait::Ended;
    started_ = wait == RaceServer::Wait::Started;
    if (!started_) return;
  }
  profile_.beginFrame(server_.bodies().stats());
  std::vector<physics::ImpactEvent> impacts;
  do {
    if (server_.over(view_.windowed())) {
      over_ = true;
      break;
    }
    for (const physics::ImpactEvent& event : server_.step()) impacts.push_back(event);
  } while (!server_.drawDue());
  source_.setNote("\n" + std::to_string(server_.players()) + " player(s)");
  view_.follow({kFrameSeconds, std::move(impacts)});
}

}  // namespace

int runServer(const Options& options) {
  std::optional<PreparedCar> car = networkCar(options, "crumple");
  if (!car) return 2;
  const ServeSettings settings;
  RaceServer race(options, *car, settings, std::cerr);
  if (race.status() != 0) return race.status();
  ServedRace outcome;
  std::optional<Loop> loop;
  emplaceNetworkLoop(loop, options);
  auto screen = std::make_unique<ServerScreen>(*loop, options, race, outcome);
  screen->drawFirstFrame();
  if (!race.listen()) return race.status();
  loop->run([&]() -> std::unique_ptr<Screen> { return std::move(screen); });
  if (outcome.status != 0) return outcome.status;
  if (outcome.started && !options.reportPath.empty()) writeReport(outcome.report, options.reportPath);
  return 0;
}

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
