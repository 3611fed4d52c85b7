#include "race_view.hpp"

#include "frame_clock.hpp"
#include "loop.hpp"
#include "screens.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace crumple::app {

namespace {

CameraMode startCamera(const Options& options) {
  if (options.camera) return *options.camera;
  // The player's own drive is seen from behind; a scripted crash or a derby of autopilots from outside.
  const bool playerDerby = options.scenario.kind == game::ScenarioKind::Derby && !options.scenarioGiven;
  return options.scenario.kind == game::ScenarioKind::Race || playerDerby ? CameraMode::Chase : CameraMode::Crash;
}

std::string derbyResultsText(const game::Session& session, const game::Derby& derby) {
  // The winner, then the cars from the last wrecked back to the first: places in the derby.
  std::vector<int> places;
  if (derby.winner() >= 0) places.push_back(derby.winner());
  for (int i = 0; i < session.carCount(); ++i)
    if (!derby.cars()[size_t(i)].wrecked && i != derby.winner()) places.push_back(i);
  places.insert(places.end(), derby.order().rbegin(), derby.order().rend());
  std::string out;
  char line[160];
  for (size_t place = 0; place < places.size(); ++place) {
    const int i = places[place];
    const game::DerbyCar& c = derby.cars()[size_t(i)];
    const std::string status = c.wrecked ? "wrecked at " + formatLapTime(c.wreckedAt) : i == derby.winner() ? "WINNER" : "driving";
    std::snprintf(line, sizeof line, "%zu. %-8s%s  score %4.0f  dealt %4.0f kJ  %s\n", place + 1, session.carName(i).c_str(),
                  i == session.playerCar() && session.playerControl() ? " (you)" : "", c.score, c.damageDealt / 1000.0, status.c_str());
    out += line;
  }
  return out;
}

}  // namespace

void ContactMarks::toggle() {
  on_ = !on_;
  marks_.clear();
}

void ContactMarks::add(const std::vector<physics::ImpactEvent>& impacts, double now) {
  if (!on_) return;
  for (const physics::ImpactEvent& event : impacts) marks_.push_back({event, now + 1.5});
}

std::vector<render::LineSegment> ContactMarks::lines(double now) {
  std::erase_if(marks_, [&](const Mark& mark) { return mark.shownUntil < now; });
  std::vector<render::LineSegment> lines;
  for (const Mark& mark : marks_) {
    // The push direction, scaled by the impulse (1 m per 10 kN·s), from the contact point.
    const glm::vec3 point(mark.event.worldPoint);
    const glm::vec3 push(mark.event.worldNormal * std::min(3.0, mark.event.impulse / 10000.0 + 0.2));
    lines.push_back({point - push, point, {1.0f, 0.15f, 0.1f, 1.0f}});
    lines.push_back({point - glm::vec3(0.1f, 0, 0), point + glm::vec3(0.1f, 0, 0), {1.0f, 1.0f, 0.2f, 1.0f}});
    lines.push_back({point - glm::vec3(0, 0.1f, 0), point + glm::vec3(0, 0.1f, 0), {1.0f, 1.0f, 0.2f, 1.0f}});
  }
  return lines;
}

std::string resultsTitle(const game::Session& session) {
  if (const game::Derby* derby = session.derby()) {
    const int winner = derby->winner();
    if (winner < 0) return "DERBY";
    return winner == session.playerCar() && session.playerControl() ? "YOU WIN THE DERBY" : "WINNER: " + session.carName(winner);
  }
  const game::Race* race = session.race();
  return "FINISHED - P" + std::to_string(race ? race->cars()[size_t(session.playerCar())].position : 1);
}

std::string resultsText(const game::Session& session) {
  if (const game::Derby* derby = session.derby()) return derbyResultsText(session, *derby);
  const game::Race* race = session.race();
  if (!race) return "";
  std::vector<int> order(size_t(session.carCount()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return race->cars()[size_t(a)].position < race->cars()[size_t(b)].position; });
  std::string out;
  for (const int i : order) {
    const game::RaceCar& c = race->cars()[size_t(i)];
    out += std::to_string(c.position) + ". " + session.carName(i) + (i == session.playerCar() ? " (you)" : "") + "  " +
           (c.finished ? formatLapTime(c.finishTime) : c.retired ? std::string("DNF") : std::string("racing")) + "\n";
  }
  return out;
}

std::vector<render::CarPoses> DrawnRace::poses() const {
  const physics::World& world = session().world();
  const std::vector<physics::PartDebris> debris = world.debris();
  std::vector<render::CarPoses> poses;
  for (int car = 0; car < session().carCount(); ++car) poses.push_back(carPoses(world, car, debris));
  return poses;
}

RaceView::RaceView(Loop& loop, const DrawnRace& source, const Options& options, FrameProfile& profile, const char* help)
    : loop_(loop), source_(source), options_(options), profile_(profile), help_(help), camera_(startCamera(options)) {
  if (render::Window* window = loop.window()) {
    renderer_.emplace(*window, rendererSettings());
    addCarsToScene();
  }
}

RaceView::~RaceView() { silence(); }

void RaceView::silence() {
  if (audio::Mixer* mixer = loop_.mixer()) mixer->silence();
}

void RaceView::rebuildScene() {
  if (!renderer_) return;
  renderer_.reset();  // one Ogre root at a time
  renderer_.emplace(*loop_.window(), rendererSettings());
  addCarsToScene();  // the bodies as they are now, dents included
}

render::RendererSettings RaceView::rendererSettings() const {
  render::RendererSettings settings;
  settings.shadowMaps = options_.shadowMaps;
  return settings;
}

void RaceView::addCarsToScene() {
  const game::Session& session = source_.session();
  const std::string& colour = options_.colour;
  const int player = session.playerCar();
  // The player's colour; the car whose livery it was takes the player's usual one instead.
  const std::optional<glm::vec3> chosen = game::liveryPaint(colour);
  std::vector<glm::vec3> paints;
  for (int car = 0; car < session.carCount(); ++car) {
    paints.push_back(session.carPaint(car));
    if (chosen && car == player) paints.back() = *chosen;
    else if (chosen && session.carName(car) == colour) paints.back() = session.carPaint(player);
  }
  std::vector<const model::CarModel*> models;
  for (int car = 0; car < session.carCount(); ++car) models.push_back(&source_.preparedCar(car).model);
  addScene(*renderer_, models, session, source_.bodies(), paints, warp::kDrawnBoundsPadding);
}

void RaceView::uploadChanged(CarBodies& bodies) {
  const bool naive = source_.drawing().naive;
  const Clock::time_point start = Clock::now();
  long long bytes = 0;
  for (int car = 0; car < bodies.count(); ++car) {
    warp::DeformableBody& body = bodies.body(car);
    const std::vector<warp::VertexRange> ranges = body.takeDirtyRanges();
    if (ranges.empty() || !renderer_) continue;
    bytes += static_cast<long long>(naive ? renderer_->uploadWholeBody(car, body.positions(), body.normals())
                                          : renderer_->uploadBodyRanges(car, body.positions(), body.normals(), ranges));
  }
  profile_.addUpload(bytes, millisecondsSince(start));
}

void RaceView::uploadWhole(int car, warp::DeformableBody& body) {
  if (renderer_) profile_.addUpload(static_cast<long long>(renderer_->uploadWholeBody(car, body.positions(), body.normals())), 0.0);
  body.takeDirtyRanges();
}

void RaceView::follow(const SimulatedFrame& frame) {
  const game::Session& session = source_.session();
  if (!source_.hasPhysics()) {
    // No contacts without physics: the received damage's broken glass and engines still show.
    if (options_.effects) feedEffects({}, frame.dt);
    cameraView_ = camera_.update(session, source_.carState(options_.follow), frame.dt);
    return;
  }
  contacts_.add(frame.impacts, session.simSeconds());
  if (options_.effects) feedEffects(frame.impacts, frame.dt);
  cameraView_ = camera_.update(session, options_.follow, frame.dt);
  if (audio::Mixer* mixer = loop_.mixer()) sound_.update(*mixer, session, frame.impacts, cameraView_, frame.dt);
}

void RaceView::feedEffects(const std::vector<physics::ImpactEvent>& impacts, double dt) {
  const render::EffectsFrame effects = effects_.update(feedCarsNow(), impacts, dt);
  for (const render::SparkBurst& burst : effects.sparks) effectsEmitted_.sparks += burst.count;
  for (const render::ShardBurst& burst : effects.shards) effectsEmitted_.shards += burst.count;
  for (const render::SmokePuffs& puffs : effects.smoke) effectsEmitted_.smokePuffs += puffs.count;
  effectsEmitted_.skidPoints += long(effects.skids.size());
  if (renderer_) renderer_->setEffects(effects, dt);
}

std::vector<FeedCar> RaceView::feedCarsNow() const {
  const physics::World& world = source_.session().world();
  if (source_.hasPhysics()) return feedCars(world);
  std::vector<physics::VehicleState> states;
  std::vector<physics::DamageState> damage;
  for (int car = 0; car < world.carCount(); ++car) {
    states.push_back(source_.carState(car));
    damage.push_back(source_.carDamage(car));
  }
  std::vector<FeedCar> cars = feedCars(world, states, damage);
  for (int car = 0; car < world.carCount(); ++car) cars[size_t(car)].brokenUnseen = source_.panesBrokenUnseen(car);
  return cars;
}

void RaceView::drawMoment(const RaceMoment& moment, const render::CameraView& view, const std::string& banner) {
  for (int car = 0; car < source_.session().carCount(); ++car) renderer_->setCarPoses(car, moment.poses[size_t(car)]);
  renderer_->setCamera(view);
  renderer_->setDebugLines({});
  render::HudContent hud;
  hud.centre = banner;
  hud.bottomLeft = "arrows look  W/S/A/D move  Backspace/Esc back";
  renderer_->setHud(hud);
  renderer_->renderFrame();
}

void RaceView::draw(const render::HudContent::Menu& menu) {
  const game::Session& session = source_.session();
  Clock::time_point start = Clock::now();
  const std::vector<render::CarPoses> poses = source_.poses();
  for (int car = 0; car < session.carCount() && car < int(poses.size()); ++car) renderer_->setCarPoses(car, poses[size_t(car)]);
  renderer_->setCamera(cameraView_);
  renderer_->setDebugLines(contacts_.lines(session.simSeconds()));
  render::HudContent hud = hudContent();
  hud.menu = menu;
  if (!menu.items.empty()) hud.centre.clear();  // the menu speaks instead
  renderer_->setHud(hud);
  profile_.setScene(millisecondsSince(start));
  start = Clock::now();
  renderer_->renderFrame();
  profile_.setRender(millisecondsSince(start));
  for (int car = 0; car < session.carCount(); ++car) profile_.countDrawnLevel(size_t(renderer_->drawnLevel(car)));
}

render::HudContent RaceView::hudContent() const {
  const game::Session& session = source_.session();
  render::HudContent hud;
  const int focus = options_.follow;
  // The deepest crush and where it is: physics state, so the HUD reads the same with --no-deform.
  const physics::DamageState& damage = source_.carDamage(focus);
  int worst = 0;
  for (int z = 1; z < physics::kZones; ++z)
    if (damage.zones[size_t(z)].deepest() > damage.zones[size_t(worst)].deepest()) worst = z;
  hud.topLeft = speedText(source_.carState(focus));
  // The laps, places and derby scores of a race whose rules run here; a network player's are the server's.
  if (source_.hasPhysics()) addRaceLines(hud, focus);
  char text[512];
  std::snprintf(text, sizeof text, "Crush %.2f m %s   engine %.0f%%\n%.0f fps   deform %s (%s)%s", damage.zones[size_t(worst)].deepest(),
                physics::zoneName(physics::Zone(worst)), 100.0 * (1.0 - damage.engineLoss), profile_.fps(), source_.deforming() ? "ON" : "OFF",
                warpModeName(source_.drawing().mode), source_.hudNote().c_str());
  hud.topLeft += text;
  hud.bottomLeft = help_;
  if (source_.hasPhysics()) fillMinimap(session, hud);
  if (options_.effects) hud.damage = damageDiagram(damage, session.world().carSettings(focus).crash);
  return hud;
}

void RaceView::addRaceLines(render::HudContent& hud, int focus) const {
  const game::Session& session = source_.session();
  char text[512];
  if (const game::Race* race = session.race()) {
    const game::RaceCar& me = race->cars()[size_t(focus)];
    const std::optional<double> record = loop_.records().bestLap(kTrackName);
    std::snprintf(text, sizeof text, "Lap %d/%d   %s\nBest %s   Record %s\nPosition %d/%d\n",
                  std::min(me.lapsCompleted + 1, race->settings().laps), race->settings().laps,
                  formatLapTime(race->raceTime() - me.lapStart).c_str(), formatLapTime(me.bestLap).c_str(),
                  formatLapTime(record.value_or(0.0)).c_str(), me.position, session.carCount());
    hud.topLeft += text;
    if (!race->started()) hud.centre = std::to_string(int(std::ceil(race->countdownLeft())));
    else if (race->raceTime() < 1.0) hud.centre = "GO!";
    if (me.finished) hud.centre = "FINISHED - P" + std::to_string(me.position) + "\n" + resultsText(session);
  }
  if (const game::Derby* derby = session.derby()) {
    const game::DerbyCar& me = derby->cars()[size_t(focus)];
    std::snprintf(text, sizeof text, "Derby %s   cars left %d/%d\nScore %.0f   dealt %.0f kJ%s\n", formatLapTime(derby->time()).c_str(),
                  derby->carsLeft(), session.carCount(), me.score, me.damageDealt / 1000.0, me.wrecked ? "   WRECKED" : "");
    hud.topLeft += text;
    if (derby->over()) hud.centre = resultsTitle(session) + "\n" + resultsText(session);
    else if (derby->time() < 1.5) hud.centre = "WRECK THEM!";
  }
}

void RaceView::fill(RunReport& r) const {
  r.effects = effectsEmitted_;
  r.effects.enabled = options_.effects;
}

}  // namespace crumple::app
