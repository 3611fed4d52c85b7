#include "crumple/game/session.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crumple::game {

namespace {

struct Livery {
  const char* name;
  glm::vec3 paint;
};
constexpr Livery kLiveries[kMaxOpponents + 1] = {
    {"red", {0.80f, 0.08f, 0.06f}},    {"blue", {0.08f, 0.25f, 0.80f}},   {"yellow", {0.90f, 0.72f, 0.08f}},
    {"green", {0.10f, 0.55f, 0.20f}},  {"orange", {0.95f, 0.40f, 0.05f}}, {"purple", {0.45f, 0.15f, 0.65f}},
    {"white", {0.85f, 0.85f, 0.85f}},  {"cyan", {0.10f, 0.65f, 0.75f}},   {"black", {0.12f, 0.12f, 0.13f}},
    {"pink", {0.90f, 0.40f, 0.60f}},   {"lime", {0.55f, 0.80f, 0.10f}},   {"silver", {0.60f, 0.62f, 0.66f}},
    {"maroon", {0.45f, 0.06f, 0.10f}}, {"navy", {0.06f, 0.10f, 0.38f}},   {"teal", {0.05f, 0.42f, 0.40f}},
    {"gold", {0.80f, 0.62f, 0.22f}},
};

int defaultOpponents(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::Race: return 3;
    case ScenarioKind::Headon: return 1;
    case ScenarioKind::Pileup: return 7;
    case ScenarioKind::Wall: return 0;
    case ScenarioKind::Tbone: return 1;
    case ScenarioKind::Rear: return 1;
    case ScenarioKind::Pull: return 0;
    case ScenarioKind::Arena: return 11;
    case ScenarioKind::Swipe: return 0;
    case ScenarioKind::Derby: return 7;
  }
  return 0;
}

// In [-1, 1), deterministic per seed and index on every platform.
double signedRandom(uint32_t seed, int index) { return 2.0 * unitRandom((uint64_t(seed) << 32) + uint64_t(index)) - 1.0; }

}  // namespace

std::vector<std::string> liveryNames() {
  std::vector<std::string> names;
  for (const Livery& livery : kLiveries) names.emplace_back(livery.name);
  return names;
}

std::optional<glm::vec3> liveryPaint(const std::string& name) {
  for (const Livery& livery : kLiveries)
    if (name == livery.name) return livery.paint;
  return std::nullopt;
}

std::optional<ScenarioKind> parseScenarioKind(const std::string& name) { return vocab::kScenarioNames.find(name); }

const char* scenarioName(ScenarioKind kind) {
  return vocab::kScenarioNames.holds(uint64_t(kind)) ? vocab::kScenarioNames[kind] : "?";
}

double defaultSpeed(ScenarioKind kind) { return kind == ScenarioKind::Pull ? 23.0 : 30.0; }

Session::Session(const ScenarioSettings& settings) : settings_(settings) {
  if (settings_.opponents < 0) settings_.opponents = defaultOpponents(settings_.kind);
  checkSettings();
  world_ = std::make_unique<physics::World>(settings_.world);
  switch (settings_.kind) {
    case ScenarioKind::Race: buildRace(); break;
    case ScenarioKind::Headon: buildHeadon(); break;
    case ScenarioKind::Wall: buildWall(); break;
    case ScenarioKind::Tbone:
    case ScenarioKind::Rear: buildStandingTarget(); break;
    case ScenarioKind::Pull: buildPull(); break;
    case ScenarioKind::Pileup: buildPileup(); break;
    case ScenarioKind::Arena: buildSpiralArena(); break;
    case ScenarioKind::Swipe: buildSwipe(); break;
    case ScenarioKind::Derby: buildDerby(); break;
  }
}

void Session::checkSettings() const {
  if (settings_.opponents > kMaxOpponents) throw std::invalid_argument("at most " + std::to_string(kMaxOpponents) + " opponents");
  const bool standingStart = settings_.kind == ScenarioKind::Pull;  // speed 0: drive past the post
  if (!((settings_.speed > 0.0 || (standingStart && settings_.speed == 0.0)) && settings_.speed <= 200.0))
    throw std::invalid_argument(standingStart ? "speed must be in [0, 200] m/s" : "speed must be in (0, 200] m/s");
  if (settings_.laps < 1) throw std::invalid_argument("laps must be at least 1");
  if (!(settings_.overlap >= 0.0 && settings_.overlap <= 1.0)) throw std::invalid_argument("overlap must be in [0, 1]");
  if (!(settings_.angle > 0.0 && settings_.angle <= 90.0)) throw std::invalid_argument("angle must be in (0, 90] degrees");
  if (!(settings_.aiSkill >= 0.5 && settings_.aiSkill <= 1.5)) throw std::invalid_argument("AI skill must be in [0.5, 1.5]");
}

void Session::addWaitingCars(int first, double x, double z) {
  for (int i = first; i < settings_.opponents + 1; ++i)
    addCar({{x - 6.0 * i, 0.0, z}, 0.0}, kLiveries[i].name, std::make_unique<CruiseAutopilot>(0.0, 0.0));
}

void Session::buildHeadon() {
  // Impact about one second in; car 1 faces car 0, further cars (if asked for) wait at the side.
  const double speed = settings_.speed;
  const double gap = speed * 1.0 + 2.0 * settings_.vehicle.chassisHalfExtents.z + 4.0;
  buildArena(std::max(60.0, gap));
  // Each offset sideways so the fronts overlap by `overlap` of the width (half, as in an offset
  // crash test, by default): the cars spin apart afterwards and show their crumpled corners.
  const double offset = (1.0 - settings_.overlap) * settings_.vehicle.chassisHalfExtents.x;
  addCar({{-offset, 0.0, -gap / 2.0}, 0.0}, kLiveries[0].name, std::make_unique<CruiseAutopilot>(0.0, speed / 2.0));
  addCar({{offset, 0.0, gap / 2.0}, M_PI}, kLiveries[1].name, std::make_unique<CruiseAutopilot>(M_PI, speed / 2.0));
  addWaitingCars(2, -20.0, 0.0);
  world_->setCarSpeed(0, speed / 2.0);
  world_->setCarSpeed(1, speed / 2.0);
}

void Session::buildWall() {
  const double speed = settings_.speed;
  const double half = 60.0;
  buildArena(half);
  const double run = std::max(10.0, speed * 1.0);
  const double z = half - settings_.vehicle.chassisHalfExtents.z - run;
  addCar({{0.0, 0.0, z}, 0.0}, kLiveries[0].name, std::make_unique<CruiseAutopilot>(0.0, speed));
  addWaitingCars(1, -10.0, z);
  world_->setCarSpeed(0, speed);
}

void Session::buildStandingTarget() {
  // Car 1 stands still in the middle of the arena, across car 0's path (its side centred on car
  // 0's line) or facing away (its rear ahead); car 0 arrives after about a second.
  const double speed = settings_.speed;
  const glm::dvec3 half = settings_.vehicle.chassisHalfExtents;
  const bool side = settings_.kind == ScenarioKind::Tbone;
  const double run = std::max(10.0, speed * 1.0);
  const double start = -(run + half.z + (side ? half.x : half.z));
  buildArena(std::max(60.0, run + 20.0));
  addCar({{0.0, 0.0, start}, 0.0}, kLiveries[0].name, std::make_unique<CruiseAutopilot>(0.0, speed));
  const double heading = side ? M_PI / 2.0 : 0.0;
  addCar({{0.0, 0.0, 0.0}, heading}, kLiveries[1].name, std::make_unique<CruiseAutopilot>(heading, 0.0));
  addWaitingCars(2, -20.0, start);
  world_->setCarSpeed(0, speed);
}

void Session::buildPull() {
  // A post 0.3 m square whose edge overlaps car 0's front-left corner by 0.3 m, a second ahead;
  // with no speed the car runs 3 m to the right of it. Room for the whole 10 s drive beyond.
  const double speed = settings_.speed;
  const glm::dvec3 half = settings_.vehicle.chassisHalfExtents;
  const PullAutopilot::Timing timing;
  const double lead = std::max(speed, timing.windowSpeed) * 1.0;
  const double start = -100.0;
  buildArena(200.0);
  constexpr double kPostHalf = 0.15, kOverlap = 0.30;
  const physics::StaticBox post{{half.x - kOverlap + kPostHalf, 0.75, start + half.z + lead + kPostHalf}, {kPostHalf, 0.75, kPostHalf}, 0.0};
  walls_.push_back(post);
  world_->addWall(post);
  auto driver = std::make_unique<PullAutopilot>(0.0, speed, timing);
  pullDriver_ = driver.get();
  addCar({{speed > 0.0 ? 0.0 : -3.0, 0.0, start}, 0.0}, kLiveries[0].name, std::move(driver));
  addWaitingCars(1, -20.0, start);
  world_->setCarSpeed(0, speed > 0.0 ? speed : timing.windowSpeed);
}

void Session::buildPileup() {
  // A ring of cars facing the centre of a small arena: they meet, then keep ramming each other
  // and bouncing off the walls.
  const int cars = settings_.opponents + 1;
  const double speed = settings_.speed;
  const double half = 40.0, radius = 26.0;
  buildArena(half);
  for (int i = 0; i < cars; ++i) {
    const double angle = 2.0 * M_PI * i / cars;
    const glm::dvec3 position(radius * std::sin(angle), 0.0, radius * std::cos(angle));
    const double heading = angle + M_PI + 0.15 * signedRandom(settings_.seed, 2 * i);
    const double jitter = 1.5 * signedRandom(settings_.seed, 2 * i + 1);
    addCar({position, heading}, kLiveries[i].name, std::make_unique<RamAutopilot>(speed / 2.0, jitter));
    world_->setCarSpeed(i, speed / 2.0);
  }
}

Session::~Session() = default;

void Session::buildSpiralArena() {
  // Rammers on a spiral: car i starts kSpacing metres further out than car i - 1 (and three places
  // round the ring, so consecutive arrivals come from different sides), all at half the closing
  // speed towards the centre. At the default 12 cars and --speed 40 a fresh car hits the pile every
  // 0.15 s from 0.3 s to 2 s, on top of the pile's own shoving, so some body's crush grows in most
  // frames of that stretch: the worst case for drawing dents.
  constexpr double kInner = 6.0, kSpacing = 3.0;  // m
  const int cars = settings_.opponents + 1;
  buildArena(kInner + kSpacing * cars + 6.0);
  for (int i = 0; i < cars; ++i) {
    const double angle = 2.0 * M_PI * double((i * 5) % cars) / cars;
    const double radius = kInner + kSpacing * i;
    const glm::dvec3 position(radius * std::sin(angle), 0.0, radius * std::cos(angle));
    const double heading = angle + M_PI + 0.05 * signedRandom(settings_.seed, 2 * i);
    const double jitter = 0.5 * signedRandom(settings_.seed, 2 * i + 1);
    addCar({position, heading}, kLiveries[i].name, std::make_unique<RamAutopilot>(settings_.speed / 2.0, jitter));
    world_->setCarSpeed(i, settings_.speed / 2.0);
  }
}

void Session::buildSwipe() {
  // The arena's +x wall is the one swiped; the car heads towards it by `angle` (towards +x is to
  // its left), so its front-left corner reaches the wall after about a second and it slides along
  // it towards +z with room to spare. Only the car's start depends on the angle, not the walls.
  const double half = 100.0;
  buildArena(half);
  const glm::dvec3 h = settings_.vehicle.chassisHalfExtents;
  const double heading = settings_.angle * M_PI / 180.0;
  const double towards = std::max(2.0, settings_.speed * std::sin(heading) * 1.0);  // m to go across
  const double cornerX = h.x * std::cos(heading) + h.z * std::sin(heading);
  const glm::dvec3 start(half - towards - cornerX, 0.0, -half + 20.0);
  addCar({start, heading}, kLiveries[0].name, std::make_unique<CruiseAutopilot>(heading, settings_.speed));
  for (int i = 1; i < settings_.opponents + 1; ++i)
    addCar({{-20.0 - 6.0 * i, 0.0, start.z}, 0.0}, kLiveries[i].name, std::make_unique<CruiseAutopilot>(0.0, 0.0));
  world_->setCarSpeed(0, settings_.speed);
}

void Session::buildDerby() {
  // A ring of cars around the edge of a walled arena, each turned a little off the centre so the
  // first hits are glancing and spread out; the arena grows with the field so a car has room to
  // turn and charge.
  const int cars = settings_.opponents + 1;
  if (cars < 2) throw std::invalid_argument("a derby needs at least 1 opponent");
  const double half = 28.0 + 1.5 * cars, radius = half - 7.0;
  buildArena(half);
  for (int i = 0; i < cars; ++i) {
    const double angle = 2.0 * M_PI * i / cars;
    const glm::dvec3 position(radius * std::sin(angle), 0.0, radius * std::cos(angle));
    const double heading = angle + M_PI + 0.5 * signedRandom(settings_.seed, 2 * i);
    addCar({position, heading}, kLiveries[i].name, std::make_unique<DerbyDriver>(derbyProfile(settings_.seed, i, settings_.aiSkill)));
  }
  derby_ = std::make_unique<Derby>(cars);
}

std::vector<CarView> Session::carViews() const {
  std::vector<CarView> views;
  for (int i = 0; i < carCount(); ++i)
    views.push_back(carViewOf(world_->car(i), world_->damage(i), world_->carSettings(i).crash, !derby_ || !derby_->cars()[size_t(i)].wrecked));
  return views;
}

void Session::updateDerby(const std::vector<physics::VehicleInput>& inputs) {
  std::vector<DerbyCarInput> cars(static_cast<size_t>(carCount()));
  for (int i = 0; i < carCount(); ++i) {
    const glm::dvec3 p = world_->car(i).chassis.position;
    const physics::DamageState& damage = world_->damage(i);
    const physics::VehicleInput& input = inputs[size_t(i)];
    DerbyCarInput& c = cars[size_t(i)];
    c.position = {p.x, p.z};
    c.trying = std::max(input.throttle, input.brake) >= derby_->settings().tryingInput;
    c.engineDead = engineDead(damage, world_->carSettings(i).crash);
    c.axleLost = axleLost(damage);
    c.crushEnergyCaused = world_->crushEnergyCaused(i);
  }
  derby_->update(world_->stepSeconds(), cars);
}

void Session::buildRace() {
  track_ = std::make_unique<Track>();
  walls_ = track_->walls();
  for (const physics::StaticBox& wall : walls_) world_->addWall(wall);
  const int cars = settings_.opponents + 1;
  for (int i = 0; i < cars; ++i) {
    DriverProfile profile = variedProfile(settings_.seed, i);
    profile.cornerGrip *= settings_.aiSkill;
    profile.braking *= settings_.aiSkill;
    profile.topSpeed *= settings_.aiSkill;
    addCar(track_->gridSlot(i), kLiveries[i].name, std::make_unique<AiDriver>(*track_, profile));
  }
  RaceSettings race;
  race.laps = settings_.laps;
  race_ = std::make_unique<Race>(*track_, cars, race);
}

void Session::buildArena(double halfSize) {
  constexpr double kThickness = 1.0, kHeight = 1.5;
  const double reach = halfSize + kThickness;
  walls_ = {
      {{0.0, kHeight / 2, halfSize + kThickness / 2}, {reach, kHeight / 2, kThickness / 2}, 0.0},
      {{0.0, kHeight / 2, -halfSize - kThickness / 2}, {reach, kHeight / 2, kThickness / 2}, 0.0},
      {{halfSize + kThickness / 2, kHeight / 2, 0.0}, {kThickness / 2, kHeight / 2, reach}, 0.0},
      {{-halfSize - kThickness / 2, kHeight / 2, 0.0}, {kThickness / 2, kHeight / 2, reach}, 0.0},
  };
  for (const physics::StaticBox& wall : walls_) world_->addWall(wall);
}

int fieldBodyOf(int car, size_t fieldSize) { return car == 0 || fieldSize == 0 ? -1 : int(size_t(car - 1) % fieldSize); }

void Session::addCar(const Placement& placement, std::string name, std::unique_ptr<Driver> driver) {
  const int body = fieldBodyOf(int(starts_.size()), settings_.fieldVehicles.size());
  world_->addCar(body < 0 ? settings_.vehicle : settings_.fieldVehicles[size_t(body)], placement.position, placement.heading);
  starts_.push_back(placement);
  names_.push_back(std::move(name));
  drivers_.push_back(std::move(driver));
  humanInput_.emplace_back();
  human_.push_back(false);
  unattended_.push_back(false);
}

void Session::setHumanDriven(int car, bool on) {
  if (car < 0 || car >= carCount()) throw std::out_of_range("no car " + std::to_string(car));
  human_[size_t(car)] = on;
}

void Session::setUnattended(int car, bool on) {
  if (car < 0 || car >= carCount()) throw std::out_of_range("no car " + std::to_string(car));
  unattended_[size_t(car)] = on;
}

void Session::setPlayerControl(bool on, int playerCar) {
  if (playerCar != playerCar_) setHumanDriven(playerCar_, false);
  setHumanDriven(playerCar, on);
  playerCar_ = playerCar;
}

glm::vec3 Session::carPaint(int car) const { return kLiveries[size_t(car)].paint; }

std::vector<glm::dvec2> Session::groundPositions() const {
  std::vector<glm::dvec2> positions(static_cast<size_t>(carCount()));
  for (int i = 0; i < carCount(); ++i) {
    const glm::dvec3 p = world_->car(i).chassis.position;
    positions[size_t(i)] = {p.x, p.z};
  }
  return positions;
}

void Session::step() {
  const double dt = world_->stepSeconds();
  const std::vector<glm::dvec2> positions = groundPositions();
  const bool started = !race_ || race_->started();
  const std::vector<CarView> views = derby_ ? carViews() : std::vector<CarView>{};
  std::vector<physics::VehicleInput> inputs(static_cast<size_t>(carCount()));
  for (int i = 0; i < carCount(); ++i) {
    const physics::VehicleState state = world_->car(i);
    physics::VehicleInput& input = inputs[size_t(i)];
    const bool done = (race_ && (race_->cars()[size_t(i)].finished || race_->cars()[size_t(i)].retired)) ||
                      (derby_ && (derby_->over() || derby_->cars()[size_t(i)].wrecked));
    if (!started || done) {
      input = stopping(state.speed);  // on the grid, after the flag, and wrecked
    } else if (human_[size_t(i)]) {
      input = humanInput_[size_t(i)];
    } else {
      const bool knows = settings_.aiKnowsDamage;
      input = drivers_[size_t(i)]->drive(DriverView{state, positions, i, started, dt, knows ? &world_->damage(i) : nullptr, views,
                                                    knows ? &world_->carSettings(i) : nullptr});
    }
    world_->setInput(i, input);
  }
  world_->step();
  for (physics::ImpactEvent& event : world_->takeImpacts()) {
    drivers_[size_t(event.car)]->onImpact();
    pending_.push_back(event);
  }
  if (race_) {
    race_->update(dt, groundPositions());
    retireWrecks(inputs);
  }
  if (derby_) updateDerby(inputs);
  else recoverFlippedCars(dt);  // in a derby a car on its roof is wrecked by the stuck rule
}

// A car with two wheels gone, a dead engine, or one that has tried for 10 s and not got a metre
// (the derby's rules) cannot drive on: it retires (the results say DNF) rather than circling. One
// missing wheel leaves a limping car that still tries, with whatever grip and power it has left.
void Session::retireWrecks(const std::vector<physics::VehicleInput>& inputs) {
  constexpr int kWheelsToRetire = 2;
  const DerbySettings rules;
  stuck_.resize(size_t(carCount()), StuckWatch(rules.stuckDistance, rules.stuckTime));
  for (int i = 0; i < carCount(); ++i) {
    const physics::DamageState& damage = world_->damage(i);
    const auto lost = std::count_if(damage.wheels.begin(), damage.wheels.end(), [](const physics::WheelDamage& w) { return w.detached; });
    const physics::VehicleInput& input = inputs[size_t(i)];
    const glm::dvec3 p = world_->car(i).chassis.position;
    const bool trying = !human_[size_t(i)] && std::max(input.throttle, input.brake) >= rules.tryingInput;
    const bool stuck = stuck_[size_t(i)].update({p.x, p.z}, trying, world_->stepSeconds());
    if (lost >= kWheelsToRetire || engineDead(damage, world_->carSettings(i).crash) || stuck) race_->retire(i);
  }
}

void Session::recoverFlippedCars(double dt) {
  // Nobody can drive a car off its roof: after a moment it is put back, as marshals would.
  constexpr double kPatience = 2.5;  // s on its side or roof before the reset
  flippedFor_.resize(size_t(carCount()), 0.0);
  for (int i = 0; i < carCount(); ++i) {
    if (human_[size_t(i)] && !unattended_[size_t(i)]) continue;  // the player has the reset key
    const physics::VehicleState state = world_->car(i);
    const double upright = (state.chassis.rotation * glm::dvec3(0.0, 1.0, 0.0)).y;
    flippedFor_[size_t(i)] = upright < 0.3 ? flippedFor_[size_t(i)] + dt : 0.0;
    if (flippedFor_[size_t(i)] > kPatience) {
      flippedFor_[size_t(i)] = 0.0;
      ++flipResets_;
      resetCar(i);
    }
  }
}

void Session::advance(double seconds, const std::function<void()>& beforeStep) {
  leftover_ += seconds;
  const double dt = world_->stepSeconds();
  // A hair of tolerance so 1/60 s is exactly two 1/120 s steps despite rounding.
  while (leftover_ >= dt * (1.0 - 1e-9)) {
    if (beforeStep) beforeStep();
    step();
    leftover_ -= dt;
  }
}

double Session::simSeconds() const { return double(world_->stepCount()) * world_->stepSeconds(); }

std::vector<physics::ImpactEvent> Session::takeImpacts() {
  std::vector<physics::ImpactEvent> out;
  out.swap(pending_);
  return out;
}

std::optional<double> Session::driftDegrees(int car) const {
  if (car != 0 || !pullDriver_) return std::nullopt;
  return pullDriver_->driftDegrees();
}

void Session::resetCar(int car) {
  Placement placement = starts_[size_t(car)];
  if (track_) {
    const glm::dvec3 p = world_->car(car).chassis.position;
    placement = track_->placementAt(track_->project({p.x, p.z}).distance);
    race_->carReset(car);
  }
  world_->resetCar(car, placement.position, placement.heading);
}

}  // namespace crumple::game
