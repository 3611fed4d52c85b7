#include "crumple/app/game.hpp"

#include "crumple/app/car_bodies.hpp"
#include "crumple/app/effects_feed.hpp"
#include "crumple/app/report.hpp"
#include "crumple/app/visuals.hpp"
#include "crumple/game/controls.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/render/renderer.hpp"
#include "crumple/render/window.hpp"
#include "player_input.hpp"

#include <glm/geometric.hpp>

#include <time.h>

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

// CPU time this thread has used, ms: unlike wall time it does not grow while other processes have
// the core, so it separates what a frame costs from what the machine's load adds.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

std::string formatTime(double seconds) {
  if (seconds <= 0.0) return "-:--.--";
  char text[32];
  std::snprintf(text, sizeof text, "%d:%05.2f", int(seconds / 60.0), seconds - 60.0 * int(seconds / 60.0));
  return text;
}

// The scenario with the physics fitted to the car, its named parts among them.
game::ScenarioSettings scenarioFor(const Options& options, const PreparedCar& car) {
  game::ScenarioSettings scenario = options.scenario;
  scenario.vehicle = vehicleSettingsFor(car.fit, scenario.vehicle);
  scenario.vehicle.parts = partSettingsFor(car.model, scenario.vehicle);
  return scenario;
}

// Where one drawn frame's time went: the --frame-times columns beside its wall time.
struct FrameTimes {
  double physicsMs = 0.0;  // drivers, world steps, race rules
  double warpMs = 0.0;     // finding and moving vertices, normals
  double uploadMs = 0.0;   // writing them to the vertex buffers
  double sceneMs = 0.0;    // car poses, camera, debug lines and HUD handed to Ogre
  double renderMs = 0.0;   // Ogre's renderFrame: culling, state, draw calls
  double swapMs = 0.0;     // presenting: software GL finishes rasterising here, a GPU driver may wait
  double cpuMs = 0.0;      // CPU time of the main thread over the whole frame
  long impacts = 0;        // body redraws (smooth) or impacts (paper) that moved vertices
  long events = 0;         // impact events physics reported
};

// An impact drawn for a while when contact display (F3) is on.
struct ShownImpact {
  physics::ImpactEvent event;
  double shownUntil = 0.0;  // sim seconds
};

class GameRun {
 public:
  GameRun(const Options& options, PreparedCar car)
      : options_(options), car_(std::move(car)), session_(scenarioFor(options, car_)),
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
  void feedEffects(const std::vector<physics::ImpactEvent>& impacts, double dt);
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
  EffectsFeed effects_;
  RunReport::Effects effectsEmitted_;
  std::optional<render::Window> window_;
  std::optional<render::Renderer> renderer_;
  std::optional<PlayerInput> input_;
  game::InputMapper mapper_;
  std::vector<ShownImpact> shownImpacts_;
  std::vector<double> frameMs_;
  std::vector<FrameTimes> frameTimes_;
  FrameTimes current_;  // the frame being timed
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
  render::WindowSettings windowSettings;
  windowSettings.width = options_.width;
  windowSettings.height = options_.height;
  windowSettings.vsync = options_.vsync;
  window_.emplace(windowSettings);
  render::RendererSettings rendererSettings;
  rendererSettings.shadowMaps = options_.shadowMaps;
  renderer_.emplace(*window_, rendererSettings);
  const auto& vehicle = session_.settings().vehicle;
  std::vector<int> pieceOfPart;
  for (const auto& kind : detachableKinds(car_.model)) pieceOfPart.push_back(kind ? int(*kind) : -1);
  for (int car = 0; car < session_.carCount(); ++car) {
    const warp::DeformableBody& body = bodies_.body(car);
    renderer_->addCar(car_.model, body.positions(), body.normals(), session_.carPaint(car),
                      {float(vehicle.wheelRadius), float(vehicle.wheelWidth)}, options_.warp.maxDepth, pieceOfPart);
  }
  for (const render::StaticMesh& mesh : sceneryFor(session_)) renderer_->addStaticMesh(mesh);
  renderer_->addTrees(treesFor(session_));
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
    const double uploadMsBefore = uploadMs_, cpuStart = threadCpuMs();
    current_ = FrameTimes{};
    frame(dt);
    if (renderer_) draw(dt);
    frameMs_.push_back(millisecondsSince(frameStart));
    current_.warpMs = bodies_.stats().cpuMs - before.cpuMs;
    current_.uploadMs = uploadMs_ - uploadMsBefore;
    current_.impacts = bodies_.stats().impacts - before.impacts;
    current_.cpuMs = threadCpuMs() - cpuStart;
    frameTimes_.push_back(current_);
    if (window_ && window_->closeRequested()) quit_ = true;
  }
  const double wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (renderer_ && !options_.screenshotPath.empty()) renderer_->saveScreenshot(options_.screenshotPath);
  if (!options_.reportPath.empty()) writeReport(report(wallSeconds), options_.reportPath);
  if (!options_.frameTimesPath.empty()) {
    std::ofstream out(options_.frameTimesPath);
    out << "frame,ms,warp_ms,upload_ms,impacts,physics_ms,scene_ms,render_ms,swap_ms,cpu_ms,events\n";
    for (size_t i = 0; i < frameMs_.size(); ++i) {
      const FrameTimes& t = frameTimes_[i];
      out << i << ',' << frameMs_[i] << ',' << t.warpMs << ',' << t.uploadMs << ',' << t.impacts << ',' << t.physicsMs << ','
          << t.sceneMs << ',' << t.renderMs << ',' << t.swapMs << ',' << t.cpuMs << ',' << t.events << '\n';
    }
    if (!out) throw std::runtime_error(options_.frameTimesPath + ": cannot write frame times");
  }
  return 0;
}

void GameRun::frame(double dt) {
  if (input_ && session_.playerControl()) session_.setPlayerInput(mapper_.update(input_->controls(), dt));
  const Clock::time_point start = Clock::now();
  session_.advance(dt);
  current_.physicsMs += millisecondsSince(start);
  const std::vector<physics::ImpactEvent> impacts = session_.takeImpacts();
  current_.events += long(impacts.size());
  for (const physics::ImpactEvent& event : impacts) {
    ++impactsPerCar_[size_t(event.car)];
    if (showContacts_) shownImpacts_.push_back({event, session_.simSeconds() + 1.5});
  }
  if (deformEnabled_) deform(impacts);
  if (options_.effects) feedEffects(impacts, dt);
}

void GameRun::feedEffects(const std::vector<physics::ImpactEvent>& impacts, double dt) {
  const render::EffectsFrame effects = effects_.update(feedCars(session_.world()), impacts, dt);
  for (const render::SparkBurst& burst : effects.sparks) effectsEmitted_.sparks += burst.count;
  for (const render::SmokePuffs& puffs : effects.smoke) effectsEmitted_.smokePuffs += puffs.count;
  effectsEmitted_.skidPoints += long(effects.skids.size());
  if (renderer_) renderer_->setEffects(effects, dt);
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
  Clock::time_point start = Clock::now();
  const std::vector<physics::PartDebris> debris = session_.world().debris();
  for (int car = 0; car < session_.carCount(); ++car) renderer_->setCarPoses(car, carPoses(session_.world(), car, debris));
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
  current_.sceneMs = millisecondsSince(start);
  start = Clock::now();
  renderer_->renderFrame();
  current_.renderMs = millisecondsSince(start);
  start = Clock::now();
  window_->swapBuffers();
  current_.swapMs = millisecondsSince(start);
  if (!frameMs_.empty()) fps_ = 0.9 * fps_ + 0.1 * (1000.0 / std::max(0.1, frameMs_.back()));
}

render::HudContent GameRun::hudContent() const {
  render::HudContent hud;
  const int focus = options_.follow;
  const physics::VehicleState car = session_.world().car(focus);
  // The deepest crush and where it is: physics state, so the HUD reads the same with --no-deform.
  const physics::DamageState& damage = session_.world().damage(focus);
  int worst = 0;
  for (int z = 1; z < physics::kZones; ++z)
    if (damage.zones[size_t(z)].deepest() > damage.zones[size_t(worst)].deepest()) worst = z;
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
                      (c.finished ? formatTime(c.finishTime) : c.retired ? std::string("DNF") : std::string("racing")) + "\n";
      }
    }
  }
  std::snprintf(text, sizeof text, "Crush %.2f m %s   engine %.0f%%\n%.0f fps   deform %s (%s)%s", damage.zones[size_t(worst)].deepest(),
                physics::zoneName(physics::Zone(worst)), 100.0 * (1.0 - damage.engineLoss), fps_, deformEnabled_ ? "ON" : "OFF",
                options_.warp.mode == warp::Mode::Paper ? "paper" : "smooth", paused_ ? "\nPAUSED" : "");
  hud.topLeft += text;
  hud.bottomLeft = "arrows/WASD drive  Space handbrake  R reset  F repair\nC camera  F1 deform  F3 contacts  P pause  Esc quit";
  fillMinimap(session_, hud);
  if (options_.effects) hud.damage = damageDiagram(session_.world().damage(focus), session_.world().carSettings(focus).crash);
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
  r.effects = effectsEmitted_;
  r.effects.enabled = options_.effects;
  const game::Race* race = session_.race();
  for (int car = 0; car < session_.carCount(); ++car) {
    const warp::DeformableBody& body = bodies_.body(car);
    CarReport c;
    c.name = session_.carName(car);
    c.vertices = long(body.vertexCount());
    c.verticesLoaded = long(car_.fit.verticesLoaded);
    c.modelWheels = car_.fit.modelWheels;
    c.bodySize = car_.fit.bodySize;
    c.impacts = impactsPerCar_[size_t(car)];
    c.maxDisplacement = body.maxDisplacement();
    c.dentCentroid = glm::dvec3(body.dentCentroid());
    c.world = session_.world().car(car).chassis.position;
    c.lap = race ? race->cars()[size_t(car)].lapsCompleted : 0;
    c.position = race ? race->cars()[size_t(car)].position : car + 1;
    c.retired = race && race->cars()[size_t(car)].retired;
    const physics::DamageState& damage = session_.world().damage(car);
    for (int zone = 0; zone < physics::kZones; ++zone) c.crush[size_t(zone)] = damage.zones[size_t(zone)].deepest();
    c.engineLoss = damage.engineLoss;
    for (size_t w = 0; w < c.wheels.size(); ++w)
      c.wheels[w] = {glm::degrees(damage.wheels[w].toe), glm::degrees(damage.wheels[w].camber), damage.wheels[w].detached};
    c.detachedParts = damage.detachedParts;
    for (int kind = 0; kind < physics::kPartKinds; ++kind)
      if (damage.detachedPartMask & physics::partBit(physics::PartKind(kind))) c.partsOff.push_back(physics::partName(physics::PartKind(kind)));
    c.driftDeg = session_.driftDegrees(car);
    r.cars.push_back(c);
  }
  r.stateHash = session_.world().stateHash();
  return r;
}

}  // namespace

int runGame(const Options& options) {
  PreparedCar car;
  try {
    car = prepareCar(options.carPath, options.car);
  } catch (const model::ModelError& e) {
    std::cerr << "crumple: " << e.what() << '\n';
    return 2;
  }
  std::optional<GameRun> run;
  try {
    run.emplace(options, std::move(car));
  } catch (const std::invalid_argument& e) {  // settings the session or the warp module refused
    std::cerr << "crumple: " << e.what() << '\n';
    return 2;
  }
  return run->run();
}

}  // namespace crumple::app
