#include "race_screen.hpp"

#include "crumple/app/report.hpp"
#include "crumple/files/atomic_output.hpp"
#include "loop.hpp"
#include "screens.hpp"

#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace crumple::app {

namespace {

// Car i's body: the player's for car 0, the field's in turn for the others.
std::vector<std::shared_ptr<const PreparedCar>> carsOf(std::shared_ptr<const PreparedCar> car,
                                                       const std::vector<std::shared_ptr<const PreparedCar>>& field, int count) {
  std::vector<std::shared_ptr<const PreparedCar>> cars{car};
  for (int i = 1; i < count; ++i) {
    const int body = game::fieldBodyOf(i, field.size());
    cars.push_back(body < 0 ? car : field[size_t(body)]);
  }
  return cars;
}

// The scenario with the physics fitted to the cars.
game::ScenarioSettings scenarioFor(const Options& options, const PreparedCar& car,
                                   const std::vector<std::shared_ptr<const PreparedCar>>& field) {
  game::ScenarioSettings scenario = options.scenario;
  for (const auto& other : field) scenario.fieldVehicles.push_back(vehicleSettingsFor(*other, scenario.vehicle));
  scenario.vehicle = vehicleSettingsFor(car, scenario.vehicle);
  return scenario;
}

std::vector<const warp::SurfaceMesh*> meshesOf(const std::vector<std::shared_ptr<const PreparedCar>>& cars) {
  std::vector<const warp::SurfaceMesh*> meshes;
  for (const auto& car : cars) meshes.push_back(&car->model.mesh);
  return meshes;
}

// The set-up a replay needs to reproduce the run (the other half, inputs and actions, is added as it runs).
Replay replaySetUp(const Options& o, bool playerControl, int playerCar) {
  Replay r;
  r.scenario = game::scenarioName(o.scenario.kind);
  r.speed = o.scenario.speed;
  r.overlap = o.scenario.overlap;
  r.angle = o.scenario.angle;
  r.opponents = o.scenario.opponents;
  r.laps = o.scenario.laps;
  r.seed = o.scenario.seed;
  r.difficulty = difficultyName(o.scenario.aiSkill);
  r.carPath = o.carPath;
  r.carHash = carContentHash(o.carPath);
  r.carForward = o.car.forward ? model::axisName(*o.car.forward) : "";
  r.carLength = o.car.length.value_or(0.0);
  r.deform = o.deform;
  r.mode = warpModeName(o.warp.mode);
  r.tolerance = {o.warp.tolerance.x, o.warp.tolerance.y, o.warp.tolerance.z};
  r.k = o.warp.k;
  r.playerControl = playerControl;
  r.playerCar = playerCar;
  return r;
}

}  // namespace

RaceScreen::RaceScreen(Loop& loop, const Options& options, std::shared_ptr<const PreparedCar> car,
                       std::vector<std::shared_ptr<const PreparedCar>> field, std::shared_ptr<const Replay> playback)
    : loop_(loop), options_(options), session_(scenarioFor(options, *car, field)),
      cars_(carsOf(car, field, session_.carCount())), bodies_(meshesOf(cars_), options.warp),
      impactsPerCar_(size_t(session_.carCount()), 0),
      camera_(startCamera()), playback_(std::move(playback)) {
  if (options_.follow >= session_.carCount())
    throw std::invalid_argument("--follow: there are only " + std::to_string(session_.carCount()) + " cars (0 to " +
                                std::to_string(session_.carCount() - 1) + ")");
  if (playback_) {
    const auto beyond = [&](int car) { return car >= session_.carCount(); };
    bool bad = beyond(playback_->playerCar);
    for (const ReplayAction& action : playback_->actions) bad = bad || beyond(action.car);
    if (bad) throw std::invalid_argument(options_.replayPath + ": names a car beyond the scenario's " + std::to_string(session_.carCount()));
  }
  const bool playerControl = playback_ ? playback_->playerControl : !options_.headless && !options_.scenarioGiven;
  session_.setPlayerControl(playerControl, playback_ ? playback_->playerCar : 0);
  deformEnabled_ = options_.deform;
  if (!options_.recordPath.empty()) recording_ = replaySetUp(options_, playerControl, playerCar());
  if (render::Window* window = loop.window()) {
    renderer_.emplace(*window, rendererSettings());
    addCarsToScene();
  }
  // The approach to a scripted crash, simulated and dented like any frame, but neither drawn nor timed.
  for (long frames = 0; frames < options_.fastForward; ++frames) simulate(kFrameSeconds, nullptr);
}

RaceScreen::~RaceScreen() { silence(); }

void RaceScreen::silence() {
  if (audio::Mixer* mixer = loop_.mixer()) mixer->silence();
}

CameraMode RaceScreen::startCamera() const {
  if (options_.camera) return *options_.camera;
  // The player's own drive is seen from behind; a scripted crash or a derby of autopilots from outside.
  const bool playerDerby = options_.scenario.kind == game::ScenarioKind::Derby && !options_.scenarioGiven;
  return options_.scenario.kind == game::ScenarioKind::Race || playerDerby ? CameraMode::Chase : CameraMode::Crash;
}

void RaceScreen::rebuildScene() {
  if (!renderer_) return;
  renderer_.reset();  // one Ogre root at a time
  renderer_.emplace(*loop_.window(), rendererSettings());
  addCarsToScene();  // the bodies as they are now, dents included
}

render::RendererSettings RaceScreen::rendererSettings() const {
  render::RendererSettings settings;
  settings.shadowMaps = options_.shadowMaps;
  return settings;
}

void RaceScreen::addCarsToScene() {
  // The player's colour; the car whose livery it was takes the player's usual one instead.
  const std::optional<glm::vec3> chosen = game::liveryPaint(options_.colour);
  std::vector<glm::vec3> paints;
  for (int car = 0; car < session_.carCount(); ++car) {
    paints.push_back(session_.carPaint(car));
    if (chosen && car == playerCar()) paints.back() = *chosen;
    else if (chosen && session_.carName(car) == options_.colour) paints.back() = session_.carPaint(playerCar());
  }
  std::vector<const model::CarModel*> models;
  for (const auto& prepared : cars_) models.push_back(&prepared->model);
  addScene(*renderer_, models, session_, bodies_, paints, warp::kDrawnBoundsPadding);
}

void RaceScreen::frame(Loop& loop, const FrameInput& input, double dt) {
  for (const PlayerAction action : input.actions) handle(loop, action);
  const game::ControlState controls = input.device ? input.device->controls() : game::ControlState{};
  current_ = FrameTimes{};
  statsBefore_ = bodies_.stats();
  uploadMsBefore_ = uploadMs_;
  simulate(dt, input.device ? &controls : nullptr);
  const game::Race* race = session_.race();
  const game::Derby* derby = session_.derby();
  const bool raceDone = race && session_.playerControl() && race->cars()[size_t(playerCar())].finished;
  if (!resultsShown_ && (raceDone || (derby && derby->over() && renderer_))) {
    resultsShown_ = true;
    loop.push(resultsScreen(*this));
  }
}

void RaceScreen::handle(Loop& loop, PlayerAction action) {
  switch (action) {
    case PlayerAction::Pause: loop.push(pauseScreen(*this)); break;
    case PlayerAction::InstantReplay:
      if (!history_.moments.empty()) loop.push(instantReplayScreen(*this));
      break;
    case PlayerAction::ResetCar: apply({ReplayAction::ResetCar, playerCar()}); break;
    case PlayerAction::Repair: apply({ReplayAction::Repair, playerCar()}); break;
    case PlayerAction::CycleCamera: camera_.cycle(); break;
    case PlayerAction::ToggleDeform: deformEnabled_ = !deformEnabled_; break;
    case PlayerAction::ToggleContacts:
      showContacts_ = !showContacts_;
      shownImpacts_.clear();
      break;
    case PlayerAction::Fullscreen: break;  // the loop's
  }
}

void RaceScreen::apply(const CarAction& action) {
  if (playback_) return;  // a replay's actions come from the file
  if (recording_) recording_->actions.push_back({session_.world().stepCount(), action.kind, uint8_t(action.car)});
  perform(action.kind, action.car);
}

// A reset puts the car back on the track; a repair returns its physics and its body to rest, and the
// whole body is uploaded (and counted) at once.
void RaceScreen::perform(ReplayAction::Kind kind, int car) {
  if (kind == ReplayAction::ResetCar) {
    session_.resetCar(car);
    return;
  }
  session_.world().repairCar(car);
  bodies_.repair(car);
  warp::DeformableBody& body = bodies_.body(car);
  if (renderer_) uploadBytes_ += static_cast<long long>(renderer_->uploadWholeBody(car, body.positions(), body.normals()));
  body.takeDirtyRanges();
}

void RaceScreen::beforeStep() {
  const uint64_t step = session_.world().stepCount();
  if (!playback_) {
    session_.setPlayerInput(playerInput_);
    if (recording_) recording_->inputs.push_back(playerInput_);
    return;
  }
  const std::vector<ReplayAction>& actions = playback_->actions;
  for (; playbackAction_ < actions.size() && actions[playbackAction_].step == step; ++playbackAction_) {
    const ReplayAction& a = actions[playbackAction_];
    perform(a.kind, a.car);  // the car was checked against the car count when the replay was opened
  }
  session_.setPlayerInput(step < playback_->inputs.size() ? playback_->inputs[size_t(step)] : physics::VehicleInput{});
}

void RaceScreen::simulate(double dt, const game::ControlState* controls) {
  if (controls && session_.playerControl() && !playback_) playerInput_ = mapper_.update(*controls, dt);
  if (playback_) {
    // Never past the last recorded step: the replay ends where the recording did.
    const double left = double(playback_->inputs.size() - std::min<uint64_t>(playback_->inputs.size(), session_.world().stepCount()));
    dt = std::min(dt, left * session_.world().stepSeconds());
  }
  const Clock::time_point start = Clock::now();
  session_.advance(dt, [this] { beforeStep(); });
  current_.physicsMs += millisecondsSince(start);
  const std::vector<physics::ImpactEvent> impacts = session_.takeImpacts();
  current_.events += long(impacts.size());
  for (const physics::ImpactEvent& event : impacts) {
    ++impactsPerCar_[size_t(event.car)];
    if (showContacts_) shownImpacts_.push_back({event, session_.simSeconds() + 1.5});
  }
  if (deformEnabled_) deform(impacts);
  if (options_.effects) feedEffects(impacts, dt);
  view_ = camera_.update(session_, options_.follow, dt);
  if (audio::Mixer* mixer = loop_.mixer()) sound_.update(*mixer, session_, impacts, view_, dt);
  if (renderer_ && dt > 0.0) history_.record(session_);
  if (const game::Race* race = session_.race(); race && session_.playerControl() && !playback_)
    loop_.records().offerLap(kTrackName, race->cars()[size_t(playerCar())].bestLap);
  if (const game::Derby* derby = session_.derby(); derby && derby->over() && session_.playerControl() && !playback_)
    loop_.records().offerDerbyScore(derby->cars()[size_t(playerCar())].score);
}

void RaceScreen::deform(const std::vector<physics::ImpactEvent>& impacts) {
  const bool naive = options_.warpPath == WarpPath::Naive;
  if (options_.warp.mode == warp::Mode::Paper) {
    bodies_.apply(impacts, naive);
  } else if (!naive) {
    // A frame that is drawn redraws the crush while the loop presents the frame before it; the
    // draw waits for the bodies and uploads them (settleBodies). Headless, the redraws run while
    // the next frame steps physics. The naive peer draws in the frame.
    bodies_.beginDrawDamage(session_.world(), false);
    return;
  } else {
    bodies_.drawDamage(session_.world(), naive);
  }
  uploadDirty();
}

void RaceScreen::settleBodies() {
  bodies_.finishDrawDamage();
  uploadDirty();
}

void RaceScreen::feedEffects(const std::vector<physics::ImpactEvent>& impacts, double dt) {
  const render::EffectsFrame effects = effects_.update(feedCars(session_.world()), impacts, dt);
  for (const render::SparkBurst& burst : effects.sparks) effectsEmitted_.sparks += burst.count;
  for (const render::SmokePuffs& puffs : effects.smoke) effectsEmitted_.smokePuffs += puffs.count;
  effectsEmitted_.skidPoints += long(effects.skids.size());
  if (renderer_) renderer_->setEffects(effects, dt);
}

void RaceScreen::uploadDirty() {
  const bool naive = options_.warpPath == WarpPath::Naive;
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

void RaceScreen::drawMoment(const RaceMoment& moment, const render::CameraView& view, const std::string& banner) {
  settleBodies();
  for (int car = 0; car < session_.carCount(); ++car) {
    renderer_->setCarPoses(car, moment.poses[size_t(car)]);
    // Paper mode dents from events, not from the damage state: its bodies stay as they are now.
    if (options_.warp.mode != warp::Mode::Paper && deformEnabled_)
      if (const physics::DamageState* damage = history_.find(moment.damage[size_t(car)])) bodies_.drawDamage(car, *damage, false);
  }
  uploadDirty();
  renderer_->setCamera(view);
  renderer_->setDebugLines({});
  render::HudContent hud;
  hud.centre = banner;
  hud.bottomLeft = "arrows look  W/S/A/D move  Backspace/Esc back";
  renderer_->setHud(hud);
  renderer_->renderFrame();
}

void RaceScreen::restore() {
  settleBodies();
  if (options_.warp.mode != warp::Mode::Paper && deformEnabled_) {
    for (int car = 0; car < session_.carCount(); ++car) bodies_.drawDamage(car, session_.world().damage(car), false);
    uploadDirty();
  }
}

void RaceScreen::draw(double) { drawWith({}); }

void RaceScreen::drawWith(const render::HudContent::Menu& menu) {
  settleBodies();
  Clock::time_point start = Clock::now();
  const std::vector<physics::PartDebris> debris = session_.world().debris();
  for (int car = 0; car < session_.carCount(); ++car) renderer_->setCarPoses(car, carPoses(session_.world(), car, debris));
  renderer_->setCamera(view_);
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
  render::HudContent hud = hudContent();
  hud.menu = menu;
  if (!menu.items.empty()) hud.centre.clear();  // the menu speaks instead
  renderer_->setHud(hud);
  current_.sceneMs = millisecondsSince(start);
  start = Clock::now();
  renderer_->renderFrame();
  current_.renderMs = millisecondsSince(start);
  for (int car = 0; car < session_.carCount(); ++car) {
    const size_t level = size_t(renderer_->drawnLevel(car));
    if (framesAtLevel_.size() <= level) framesAtLevel_.resize(level + 1, 0);
    ++framesAtLevel_[level];
  }
}

render::HudContent RaceScreen::hudContent() const {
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
    const std::optional<double> record = loop_.records().bestLap(kTrackName);
    std::snprintf(text, sizeof text, "Lap %d/%d   %s\nBest %s   Record %s\nPosition %d/%d\n",
                  std::min(me.lapsCompleted + 1, race->settings().laps), race->settings().laps,
                  formatLapTime(race->raceTime() - me.lapStart).c_str(), formatLapTime(me.bestLap).c_str(),
                  formatLapTime(record.value_or(0.0)).c_str(), me.position, session_.carCount());
    hud.topLeft += text;
    if (!race->started()) hud.centre = std::to_string(int(std::ceil(race->countdownLeft())));
    else if (race->raceTime() < 1.0) hud.centre = "GO!";
    if (me.finished) hud.centre = "FINISHED - P" + std::to_string(me.position) + "\n" + resultsText();
  }
  if (const game::Derby* derby = session_.derby()) {
    const game::DerbyCar& me = derby->cars()[size_t(focus)];
    std::snprintf(text, sizeof text, "Derby %s   cars left %d/%d\nScore %.0f   dealt %.0f kJ%s\n", formatLapTime(derby->time()).c_str(),
                  derby->carsLeft(), session_.carCount(), me.score, me.damageDealt / 1000.0, me.wrecked ? "   WRECKED" : "");
    hud.topLeft += text;
    if (derby->over()) hud.centre = resultsTitle() + "\n" + resultsText();
    else if (derby->time() < 1.5) hud.centre = "WRECK THEM!";
  }
  std::snprintf(text, sizeof text, "Crush %.2f m %s   engine %.0f%%\n%.0f fps   deform %s (%s)%s", damage.zones[size_t(worst)].deepest(),
                physics::zoneName(physics::Zone(worst)), 100.0 * (1.0 - damage.engineLoss), fps_, deformEnabled_ ? "ON" : "OFF",
                warpModeName(options_.warp.mode), playback_ ? "\nREPLAY" : "");
  hud.topLeft += text;
  hud.bottomLeft = "arrows/WASD drive  Space handbrake  R reset  F repair\nC camera  F1 deform  F3 contacts  Backspace replay  Esc/P pause";
  fillMinimap(session_, hud);
  if (options_.effects) hud.damage = damageDiagram(damage, session_.world().carSettings(focus).crash);
  return hud;
}

std::string RaceScreen::resultsTitle() const {
  if (const game::Derby* derby = session_.derby()) {
    const int winner = derby->winner();
    if (winner < 0) return "DERBY";
    return winner == playerCar() && session_.playerControl() ? "YOU WIN THE DERBY" : "WINNER: " + session_.carName(winner);
  }
  const game::Race* race = session_.race();
  return "FINISHED - P" + std::to_string(race ? race->cars()[size_t(playerCar())].position : 1);
}

std::string RaceScreen::derbyResultsText(const game::Derby& derby) const {
  // The winner, then the cars from the last wrecked back to the first: places in the derby.
  std::vector<int> places;
  if (derby.winner() >= 0) places.push_back(derby.winner());
  for (int i = 0; i < session_.carCount(); ++i)
    if (!derby.cars()[size_t(i)].wrecked && i != derby.winner()) places.push_back(i);
  places.insert(places.end(), derby.order().rbegin(), derby.order().rend());
  std::string out;
  char line[160];
  for (size_t place = 0; place < places.size(); ++place) {
    const int i = places[place];
    const game::DerbyCar& c = derby.cars()[size_t(i)];
    const std::string status = c.wrecked ? "wrecked at " + formatLapTime(c.wreckedAt) : i == derby.winner() ? "WINNER" : "driving";
    std::snprintf(line, sizeof line, "%zu. %-8s%s  score %4.0f  dealt %4.0f kJ  %s\n", place + 1, session_.carName(i).c_str(),
                  i == playerCar() && session_.playerControl() ? " (you)" : "", c.score, c.damageDealt / 1000.0, status.c_str());
    out += line;
  }
  return out;
}

std::string RaceScreen::resultsText() const {
  if (const game::Derby* derby = session_.derby()) return derbyResultsText(*derby);
  const game::Race* race = session_.race();
  if (!race) return "";
  std::vector<int> order(size_t(session_.carCount()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return race->cars()[size_t(a)].position < race->cars()[size_t(b)].position; });
  std::string out;
  for (const int i : order) {
    const game::RaceCar& c = race->cars()[size_t(i)];
    out += std::to_string(c.position) + ". " + session_.carName(i) + (i == playerCar() ? " (you)" : "") + "  " +
           (c.finished ? formatLapTime(c.finishTime) : c.retired ? std::string("DNF") : std::string("racing")) + "\n";
  }
  return out;
}

void RaceScreen::noteFrameTime(double ms, double swapMs, double cpuMs) {
  frameMs_.push_back(ms);
  current_.warpMs = bodies_.stats().wallMs - statsBefore_.wallMs;
  current_.redrawMs = bodies_.stats().spanMs - statsBefore_.spanMs;
  current_.uploadMs = uploadMs_ - uploadMsBefore_;
  current_.impacts = bodies_.stats().impacts - statsBefore_.impacts;
  current_.swapMs = swapMs;
  current_.cpuMs = cpuMs + bodies_.stats().helperCpuMs - statsBefore_.helperCpuMs;
  current_.deformCpuMs = bodies_.stats().redrawCpuMs - statsBefore_.redrawCpuMs + current_.uploadMs;
  frameTimes_.push_back(current_);
  if (renderer_) fps_ = 0.9 * fps_ + 0.1 * (1000.0 / std::max(0.1, ms));
}

bool RaceScreen::runOver() const {
  const game::Derby* derby = session_.derby();
  return playbackDone() || (derby && derby->over() && !renderer_);
}

bool RaceScreen::playbackDone() const { return playback_ && session_.world().stepCount() >= playback_->inputs.size(); }

void RaceScreen::leave() {
  if (!recording_) return;
  recording_->frames = long(frameMs_.size()) + options_.fastForward;
  recording_->stateHash = session_.world().stateHash();
  writeReplay(*recording_, options_.recordPath);
  recording_.reset();
}

void RaceScreen::writeOutputs(double wallSeconds) {
  // The bodies as physics left them: the last frames' crush is still due or in flight.
  settleBodies();
  if (deformEnabled_ && options_.warp.mode != warp::Mode::Paper) {
    bodies_.drawDamage(session_.world(), false);
    uploadDirty();
  }
  if (!options_.reportPath.empty()) writeReport(report(wallSeconds), options_.reportPath);
  if (options_.frameTimesPath.empty()) return;
  std::ostringstream out;
  out << "frame,ms,warp_ms,upload_ms,impacts,physics_ms,scene_ms,render_ms,swap_ms,cpu_ms,events,redraw_ms\n";
  for (size_t i = 0; i < frameMs_.size(); ++i) {
    const FrameTimes& t = frameTimes_[i];
    out << i << ',' << frameMs_[i] << ',' << t.warpMs << ',' << t.uploadMs << ',' << t.impacts << ',' << t.physicsMs << ','
        << t.sceneMs << ',' << t.renderMs << ',' << t.swapMs << ',' << t.cpuMs << ',' << t.events << ','
        << t.redrawMs << '\n';
  }
  files::writeFileAtomically(options_.frameTimesPath, out.str(), "the frame times");
}

RunReport RaceScreen::report(double wallSeconds) const {
  RunReport r;
  r.frames = long(frameMs_.size());
  r.simSeconds = session_.simSeconds();
  r.fps = wallSeconds > 0.0 ? double(r.frames) / wallSeconds : 0.0;
  r.frameP50 = percentile(frameMs_, 50.0);
  r.frameP99 = percentile(frameMs_, 99.0);
  r.scenario = game::scenarioName(options_.scenario.kind);
  r.seed = options_.scenario.seed;
  r.deformEnabled = options_.deform;
  r.deformMode = warpModeName(options_.warp.mode);
  r.warpPath = warpPathName(options_.warpPath);
  const DeformStats& stats = bodies_.stats();
  r.deformImpacts = stats.impacts;
  r.verticesMoved = stats.verticesMoved;
  r.rejectedImpacts = stats.rejected;
  for (int car = 0; car < bodies_.count(); ++car) r.maxEdgeStretch = std::max(r.maxEdgeStretch, double(bodies_.body(car).maxEdgeStretch()));
  for (int car = 0; car < bodies_.count(); ++car) r.maxAreaStretch = std::max(r.maxAreaStretch, double(bodies_.body(car).maxAreaStretch()));
  r.deformCpuMs = stats.cpuMs + uploadMs_;
  std::vector<double> deformMs, deformCpuMs;
  for (const FrameTimes& t : frameTimes_) {
    deformMs.push_back(t.warpMs + t.uploadMs);
    deformCpuMs.push_back(t.deformCpuMs);
  }
  r.deformFrameMs = spreadOf(deformMs);
  r.deformFrameCpuMs = spreadOf(deformCpuMs);
  r.lagFramesMax = stats.lagFramesMax;
  r.lod.vertices = {long(bodies_.body(0).vertexCount())};
  for (const model::LodLevel& level : cars_[0]->model.levels) r.lod.vertices.push_back(level.vertices);
  r.lod.frames = framesAtLevel_;
  r.lod.frames.resize(r.lod.vertices.size(), 0);
  r.uploadBytes = uploadBytes_;
  r.nanResets = session_.world().nanResets();
  r.effects = effectsEmitted_;
  r.effects.enabled = options_.effects;
  const game::Race* race = session_.race();
  for (int car = 0; car < session_.carCount(); ++car) {
    CarReport c = bodyReport(bodies_.body(car), cars_[size_t(car)]->fit, session_.world().damage(car));
    c.name = session_.carName(car);
    c.impacts = impactsPerCar_[size_t(car)];
    c.world = session_.world().car(car).chassis.position;
    c.lap = race ? race->cars()[size_t(car)].lapsCompleted : 0;
    c.position = race ? race->cars()[size_t(car)].position : car + 1;
    c.retired = race && race->cars()[size_t(car)].retired;
    c.driftDeg = session_.driftDegrees(car);
    r.cars.push_back(c);
  }
  if (const game::Derby* derby = session_.derby()) addDerby(r, derby->result());
  r.stateHash = session_.world().stateHash();
  return r;
}

ScreenFactory raceScreen(Loop& loop, const Options& options, std::shared_ptr<const Replay> playback) {
  std::shared_ptr<const PreparedCar> car = loop.car(options.carPath, options.car);
  // A race's field shows every body style; the crash tests and the benchmark crash one body into itself.
  std::vector<std::shared_ptr<const PreparedCar>> field;
  if (options.scenario.kind == game::ScenarioKind::Race)
    for (const std::string& path : fieldCarPaths()) field.push_back(loop.car(path, {}));
  return [&loop, options, car, field, playback] { return std::make_unique<RaceScreen>(loop, options, car, field, playback); };
}

}  // namespace crumple::app
