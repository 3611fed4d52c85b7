#include "race_simulation.hpp"

#include "frame_clock.hpp"

#include <algorithm>
#include <stdexcept>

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

physics::VehicleInput ReplayTrack::inputAt(uint64_t step, const physics::VehicleInput& live,
                                           const std::function<void(const ReplayAction&)>& perform) {
  if (!playback_) {
    if (recording_) recording_->inputs.push_back(live);
    return live;
  }
  const std::vector<ReplayAction>& actions = playback_->actions;
  for (; nextAction_ < actions.size() && actions[nextAction_].step == step; ++nextAction_) perform(actions[nextAction_]);
  return step < playback_->inputs.size() ? playback_->inputs[size_t(step)] : physics::VehicleInput{};
}

void ReplayTrack::record(uint64_t step, const CarAction& action) {
  if (recording_) recording_->actions.push_back({step, action.kind, uint8_t(action.car)});
}

double ReplayTrack::limit(double dt, uint64_t steps, double stepSeconds) const {
  if (!playback_) return dt;
  const double left = double(playback_->inputs.size() - std::min<uint64_t>(playback_->inputs.size(), steps));
  return std::min(dt, left * stepSeconds);
}

void ReplayTrack::finish(long frames, const std::string& stateHash, const std::string& path) {
  if (!recording_) return;
  recording_->frames = frames;
  recording_->stateHash = stateHash;
  writeReplay(*recording_, path);
  recording_.reset();
}

RaceSimulation::RaceSimulation(const Options& options, std::shared_ptr<const PreparedCar> car,
                               const std::vector<std::shared_ptr<const PreparedCar>>& field, std::shared_ptr<const Replay> playback)
    : options_(options), session_(scenarioFor(options, *car, field)), cars_(carsOf(car, field, session_.carCount())),
      bodies_(meshesOf(cars_), options.warp), impactsPerCar_(size_t(session_.carCount()), 0), replay_(playback),
      deformEnabled_(options.deform) {
  if (options_.follow >= session_.carCount())
    throw std::invalid_argument("--follow: there are only " + std::to_string(session_.carCount()) + " cars (0 to " +
                                std::to_string(session_.carCount() - 1) + ")");
  if (playback) {
    const auto beyond = [&](int car) { return car >= session_.carCount(); };
    bool bad = beyond(playback->playerCar);
    for (const ReplayAction& action : playback->actions) bad = bad || beyond(action.car);
    if (bad) throw std::invalid_argument(options_.replayPath + ": names a car beyond the scenario's " + std::to_string(session_.carCount()));
  }
  const bool playerControl = playback ? playback->playerControl : !options_.headless && !options_.scenarioGiven;
  session_.setPlayerControl(playerControl, playback ? playback->playerCar : 0);
  if (!options_.recordPath.empty()) replay_.startRecording(replaySetUp(options_, playerControl, playerCar()));
}

void RaceSimulation::apply(const CarAction& action) {
  if (playing()) return;  // a replay's actions come from the file
  replay_.record(session_.world().stepCount(), action);
  perform(action.kind, action.car);
}

// A reset puts the car back on the track; a repair returns its physics and its body to rest, and the
// whole body is written out (and counted) at once.
void RaceSimulation::perform(ReplayAction::Kind kind, int car) {
  if (kind == ReplayAction::ResetCar) {
    session_.resetCar(car);
    return;
  }
  session_.world().repairCar(car);
  bodies_.repair(car);
  warp::DeformableBody& body = bodies_.body(car);
  if (outlet_) outlet_->uploadWhole(car, body);
  else body.takeDirtyRanges();
}

void RaceSimulation::beforeStep() {
  // The played-back actions name cars checked against the car count when the replay was opened.
  const auto perform = [this](const ReplayAction& a) { this->perform(a.kind, a.car); };
  session_.setPlayerInput(replay_.inputAt(session_.world().stepCount(), playerInput_, perform));
}

SimulatedFrame RaceSimulation::advance(double dt, FrameProfile& profile) {
  SimulatedFrame frame;
  frame.dt = replay_.limit(dt, session_.world().stepCount(), session_.world().stepSeconds());
  const Clock::time_point start = Clock::now();
  session_.advance(frame.dt, [this] { beforeStep(); });
  const double physicsMs = millisecondsSince(start);
  frame.impacts = session_.takeImpacts();
  profile.addPhysics(physicsMs, long(frame.impacts.size()));
  for (const physics::ImpactEvent& event : frame.impacts) ++impactsPerCar_[size_t(event.car)];
  if (deformEnabled_) deform(frame.impacts);
  // The instant replay is a window's.
  if (!options_.headless && frame.dt > 0.0) history_.record(session_);
  return frame;
}

void RaceSimulation::deform(const std::vector<physics::ImpactEvent>& impacts) {
  const bool naive = options_.warpPath == WarpPath::Naive;
  if (options_.warp.mode == warp::Mode::Paper) {
    bodies_.apply(impacts, naive);
  } else if (!naive) {
    // A frame that is drawn redraws the crush while the loop presents the frame before it; the
    // draw waits for the bodies and writes them out (settleBodies). Headless, the redraws run while
    // the next frame steps physics. The naive peer draws in the frame.
    bodies_.beginDrawDamage(session_.world(), false);
    return;
  } else {
    bodies_.drawDamage(session_.world(), naive);
  }
  uploadChanged();
}

void RaceSimulation::uploadChanged() {
  if (outlet_) {
    outlet_->uploadChanged(bodies_);
    return;
  }
  for (int car = 0; car < bodies_.count(); ++car) bodies_.body(car).takeDirtyRanges();
}

void RaceSimulation::settleBodies() {
  bodies_.finishDrawDamage();
  uploadChanged();
}

void RaceSimulation::showMoment(const RaceMoment& moment) {
  settleBodies();
  // Paper mode dents from events, not from the damage state: its bodies stay as they are now.
  if (options_.warp.mode != warp::Mode::Paper && deformEnabled_)
    for (int car = 0; car < session_.carCount(); ++car)
      if (const physics::DamageState* damage = history_.find(moment.damage[size_t(car)])) bodies_.drawDamage(car, *damage, false);
  uploadChanged();
}

void RaceSimulation::restore() {
  settleBodies();
  if (options_.warp.mode != warp::Mode::Paper && deformEnabled_) {
    for (int car = 0; car < session_.carCount(); ++car) bodies_.drawDamage(car, session_.world().damage(car), false);
    uploadChanged();
  }
}

void RaceSimulation::drawFinalDamage() {
  settleBodies();
  if (deformEnabled_ && options_.warp.mode != warp::Mode::Paper) {
    bodies_.drawDamage(session_.world(), false);
    uploadChanged();
  }
}

void RaceSimulation::leave(long frames) { replay_.finish(frames + options_.fastForward, session_.world().stateHash(), options_.recordPath); }

CarFacts RaceSimulation::carFacts(int car) const {
  return {session_.world().car(car).chassis.position, &session_.world().damage(car), impactsPerCar_[size_t(car)], {}};
}

}  // namespace crumple::app
