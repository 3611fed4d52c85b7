#include "crumple/app/game.hpp"

#include "crumple/app/car_bodies.hpp"
#include "crumple/app/report.hpp"
#include "crumple/app/visuals.hpp"
#include "crumple/game/controls.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/render/renderer.hpp"
#include "crumple/render/window.hpp"
#include "player_input.hpp"

#include <glm/geometric.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

namespace crumple::app {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFrameSeconds = 1.0 / 60.0;  // simulated time of one --frames frame

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string formatTime(double seconds) {
  if (seconds <= 0.0) return "-:--.--";
  char text[32];
  std::snprintf(text, sizeof text, "%d:%05.2f", int(seconds / 60.0), seconds - 60.0 * int(seconds / 60.0));
  return text;
}

// The scenario with the physics fitted to the car.
game::ScenarioSettings scenarioFor(const Options& options, const model::CarFit& fit) {
  game::ScenarioSettings scenario = options.scenario;
  scenario.vehicle = vehicleSettingsFor(fit, scenario.vehicle);
  return scenario;
}

// What deformation cost in one drawn frame (the --frame-times columns beside its wall time).
struct FrameDeform {
  double warpMs = 0.0;    // finding and moving vertices, normals
  double uploadMs = 0.0;  // writing them to the vertex buffers
  long impacts = 0;       // impacts that moved vertices
};

// An impact drawn for a while when contact display (F3) is on.
struct ShownImpact {
  physics::ImpactEvent event;
  double shownUntil = 0.0;  // sim seconds
};

class GameRun {
 public:
  GameRun(const Options& options, PreparedCar car)
      : options_(options), car_(std::move(car)), session_(scenarioFor(options, car_.fit)),
        bodies_(car_.model.mesh, session_.carCount(), options.warp),
        impactsPerCar_(size_t(session_.carCount()), 0), camera_(startCamera()) {
    session_.setPlayerControl(!options.headless && !options.scenarioGiven);
    deformEnabled_ = options.deform;
    if (options.follow >= session_.carCount())
      throw std::invalid_argument("--follow: there are only " + std::to_string(session_.carCount()) + " cars (0 to " +
                                  std::to_string(session_.carCount() - 1) + ")");
  }

  int run();

 private:
  CameraMode startCamera() const;
  void openWindow();
  void frame(double dt);
  void deform(const std::vector<physics::ImpactEvent>& impacts);
  void handleActions();
  void draw(double dt);
  render::HudContent hudContent() const;
  RunReport report(double wallSeconds) const;

  const Options& options_;
  PreparedCar car_;
  game::Session session_;
  CarBodies bodies_;
  std::vector<long> impactsPerCar_;
  CameraRig camera_;
  std::optional<render::Window> window_;
  std::optional<render::Renderer> renderer_;
  std::optional<PlayerInput> input_;
  game::InputMapper mapper_;
  std::vector<ShownImpact> shownImpacts_;
  std::vector<double> frameMs_;
  std::vector<FrameDeform> frameDeform_;
  long long uploadBytes_ = 0;
  double uploadMs_ = 0.0;
  double fps_ = 0.0;
  bool deformEnabled_ = true;
  bool showContacts_ = false;
  bool paused_ = false;
  bool quit_ = false;
};

CameraMode GameRun::startCamera() const {
  if (options_.camera) return *options_.camera;
  return options_.scenario.kind == game::ScenarioKind::Race ? CameraMode::Chase : CameraMode::Crash;
}

void GameRun::openWindow() {
  window_.emplace(windowSettingsFor(options_));
  renderer_.emplace(*window_, render::RendererSettings{});
  addScene(*renderer_, car_.model, session_, bodies_, options_.warp.maxDepth);
  input_.emplace(window_->handle());
}

int GameRun::run() {
  if (!options_.headless) openWindow();
  // The approach to a scripted crash, simulated and dented like any frame, but neither drawn nor timed.
  for (long frames = 0; frames < options_.fastForward; ++frames) frame(kFrameSeconds);
  Clock::time_point last = Clock::now();
  const Clock::time_point start = last;
  for (long frames = 0; !quit_ && (options_.frames < 0 || frames < options_.frames); ++frames) {
    const Clock::time_point frameStart = Clock::now();
    // Fixed 1/60 s per frame when a frame count is given (reproducible runs); real time otherwise.
    double dt = options_.frames >= 0 ? kFrameSeconds : std::min(0.1, std::chrono::duration<double>(frameStart - last).count());
    last = frameStart;
    if (input_) handleActions();
    if (paused_) dt = 0.0;
    const DeformStats before = bodies_.stats();
    const double uploadMsBefore = uploadMs_;
    frame(dt);
    if (renderer_) draw(dt);
    frameMs_.push_back(millisecondsSince(frameStart));
    frameDeform_.push_back({bodies_.stats().cpuMs - before.cpuMs, uploadMs_ - uploadMsBefore, bodies_.stats().impacts - before.impacts});
    if (window_ && window_->closeRequested()) quit_ = true;
  }
  const double wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (renderer_ && !options_.screenshotPath.empty()) renderer_->saveScreenshot(options_.screenshotPath);
  if (!options_.reportPath.empty()) writeReport(report(wallSeconds), options_.reportPath);
  if (!options_.frameTimesPath.empty()) {
    std::ofstream out(options_.frameTimesPath);
    out << "frame,ms,warp_ms,upload_ms,impacts\n";
    for (size_t i = 0; i < frameMs_.size(); ++i) {
      const FrameDeform& d = frameDeform_[i];
      out << i << ',' << frameMs_[i] << ',' << d.warpMs << ',' << d.uploadMs << ',' << d.impacts << '\n';
    }
    if (!out) throw std::runtime_error(options_.frameTimesPath + ": cannot write frame times");
  }
  return 0;
}

void GameRun::frame(double dt) {
  if (input_ && session_.playerControl()) session_.setPlayerInput(mapper_.update(input_->controls(), dt));
  session_.advance(dt);
  const std::vector<physics::ImpactEvent> impacts = session_.takeImpacts();
  for (const physics::ImpactEvent& event : impacts) {
    ++impactsPerCar_[size_t(event.car)];
    if (showContacts_) shownImpacts_.push_back({event, session_.simSeconds() + 1.5});
  }
  if (deformEnabled_) deform(impacts);
}

void GameRun::deform(const std::vector<physics::ImpactEvent>& impacts) {
  const bool naive = options_.warpPath == WarpPath::Naive;
  if (options_.warp.mode == warp::Mode::Paper) bodies_.apply(impacts, naive);
  else bodies_.drawDamage(session_.world(), naive);
  const Clock::time_point start = Clock::now();
  for (int car = 0; car < bodies_.count(); ++car) {
    warp::DeformableBody& body = bodies_.body(car);
    const std::vector<warp::VertexRange> ranges = body.takeDirtyRanges();
    if (ranges.empty() || !renderer_) continue;
    uploadBytes_ += static_cast<long long>(naive ? renderer_->uploadWholeBody(car, body.positions(), body.normals())
                                                 : renderer_->uploadBodyRanges(car, body.positions(), body.normals(), ranges));
  }
  uploadMs_ += millisecondsSince(start);
}

void GameRun::handleActions() {
  input_->poll();
  for (const PlayerAction action : input_->takeActions()) {
    switch (action) {
      case PlayerAction::Quit: quit_ = true; break;
      case PlayerAction::Pause: paused_ = !paused_; break;
      case PlayerAction::ResetCar: session_.resetCar(0); break;
      case PlayerAction::Repair:
        session_.world().repairCar(0);
        bodies_.repair(0);
        if (renderer_) uploadBytes_ += static_cast<long long>(renderer_->uploadWholeBody(0, bodies_.body(0).positions(), bodies_.body(0).normals()));
        bodies_.body(0).takeDirtyRanges();
        break;
      case PlayerAction::CycleCamera: camera_.cycle(); break;
      case PlayerAction::ToggleDeform: deformEnabled_ = !deformEnabled_; break;
      case PlayerAction::ToggleContacts:
        showContacts_ = !showContacts_;
        shownImpacts_.clear();
        break;
    }
  }
}

void GameRun::draw(double dt) {
  for (int car = 0; car < session_.carCount(); ++car) renderer_->setCarPoses(car, carPoses(session_.world().car(car)));
  renderer_->setCamera(camera_.update(session_, options_.follow, dt));
  std::vector<render::LineSegment> lines;
  const double now = session_.simSeconds();
  std::erase_if(shownImpacts_, [&](const ShownImpact& shown) { return shown.shownUntil < now; });
  for (const ShownImpact& shown : shownImpacts_) {
    // The push direction, scaled by the impulse (1 m per 10 kN·s), from the contact point.
    const glm::vec3 point(shown.event.worldPoint);
    const glm::vec3 push(shown.event.worldNormal * std::min(3.0, shown.event.impulse / 10000.0 + 0.2));
    lines.push_back({point - push, point, {1.0f, 0.15f, 0.1f, 1.0f}});
    lines.push_back({point - glm::vec3(0.1f, 0, 0), point + glm::vec3(0.1f, 0, 0), {1.0f, 1.0f, 0.2f, 1.0f}});
    lines.push_back({point - glm::vec3(0, 0.1f, 0), point + glm::vec3(0, 0.1f, 0), {1.0f, 1.0f, 0.2f, 1.0f}});
  }
  renderer_->setDebugLines(lines);
  renderer_->setHud(hudContent());
  renderer_->renderFrame();
  window_->swapBuffers();
  if (!frameMs_.empty()) fps_ = 0.9 * fps_ + 0.1 * (1000.0 / std::max(0.1, frameMs_.back()));
}

render::HudContent GameRun::hudContent() const {
  render::HudContent hud;
  const int focus = options_.follow;
  const physics::VehicleState car = session_.world().car(focus);
  const warp::DeformableBody& body = bodies_.body(focus);
  const double damage = 100.0 * double(body.movedVertexCount()) / double(std::max<size_t>(1, body.vertexCount()));
  char text[512];
  const char* gear = car.gear < 0 ? "R" : nullptr;
  std::snprintf(text, sizeof text, "%3.0f km/h   gear %s\n", std::abs(car.speed) * 3.6, gear ? gear : std::to_string(car.gear).c_str());
  hud.topLeft = text;
  if (const game::Race* race = session_.race()) {
    const game::RaceCar& me = race->cars()[size_t(focus)];
    std::snprintf(text, sizeof text, "Lap %d/%d   %s\nBest %s\nPosition %d/%d\n", std::min(me.lapsCompleted + 1, race->settings().laps),
                  race->settings().laps, formatTime(race->raceTime() - me.lapStart).c_str(), formatTime(me.bestLap).c_str(),
                  me.position, session_.carCount());
    hud.topLeft += text;
    if (!race->started()) hud.centre = std::to_string(int(std::ceil(race->countdownLeft())));
    else if (race->raceTime() < 1.0) hud.centre = "GO!";
    if (me.finished) {
      hud.centre = "FINISHED - P" + std::to_string(me.position) + "\n";
      for (int i = 0; i < session_.carCount(); ++i) {
        const game::RaceCar& c = race->cars()[size_t(i)];
        hud.centre += std::to_string(c.position) + ". " + session_.carName(i) + "  " +
                      (c.finished ? formatTime(c.finishTime) : std::string("racing")) + "\n";
      }
    }
  }
  std::snprintf(text, sizeof text, "Damage %.1f%%\n%.0f fps   deform %s (%s)%s", damage, fps_, deformEnabled_ ? "ON" : "OFF",
                options_.warp.mode == warp::Mode::Paper ? "paper" : "smooth", paused_ ? "\nPAUSED" : "");
  hud.topLeft += text;
  hud.bottomLeft = "arrows/WASD drive  Space handbrake  R reset  F repair\nC camera  F1 deform  F3 contacts  P pause  Esc quit";
  fillMinimap(session_, hud);
  return hud;
}

RunReport GameRun::report(double wallSeconds) const {
  RunReport r;
  r.frames = long(frameMs_.size());
  r.simSeconds = session_.simSeconds();
  r.fps = wallSeconds > 0.0 ? double(r.frames) / wallSeconds : 0.0;
  r.frameP50 = percentile(frameMs_, 50.0);
  r.frameP99 = percentile(frameMs_, 99.0);
  r.scenario = game::scenarioName(options_.scenario.kind);
  r.seed = options_.scenario.seed;
  r.deformEnabled = options_.deform;
  r.deformMode = options_.warp.mode == warp::Mode::Paper ? "paper" : "smooth";
  r.warpPath = options_.warpPath == WarpPath::Naive ? "naive" : "indexed";
  const DeformStats& stats = bodies_.stats();
  r.deformImpacts = stats.impacts;
  r.verticesMoved = stats.verticesMoved;
  r.rejectedImpacts = stats.rejected;
  for (int car = 0; car < bodies_.count(); ++car) r.maxEdgeStretch = std::max(r.maxEdgeStretch, double(bodies_.body(car).maxEdgeStretch()));
  r.deformCpuMs = stats.cpuMs + uploadMs_;
  r.uploadBytes = uploadBytes_;
  r.nanResets = session_.world().nanResets();
  const game::Race* race = session_.race();
  for (int car = 0; car < session_.carCount(); ++car) {
    CarReport c = bodyReport(bodies_.body(car), car_.fit, session_.world().damage(car));
    c.name = session_.carName(car);
    c.impacts = impactsPerCar_[size_t(car)];
    c.world = session_.world().car(car).chassis.position;
    c.lap = race ? race->cars()[size_t(car)].lapsCompleted : 0;
    c.position = race ? race->cars()[size_t(car)].position : car + 1;
    r.cars.push_back(c);
  }
  r.stateHash = session_.world().stateHash();
  return r;
}

}  // namespace

int runGame(const Options& options) {
  std::optional<PreparedCar> car = prepareCarOrSay(options.carPath, options.car);
  if (!car) return 2;
  std::optional<GameRun> run;
  try {
    run.emplace(options, std::move(*car));
  } catch (const std::invalid_argument& e) {  // settings the session or the warp module refused
    std::cerr << "crumple: " << e.what() << '\n';
    return 2;
  }
  return run->run();
}

}  // namespace crumple::app
