#include "crumple/game/drivers.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace crumple::game {

namespace {

// An angle as a turn in [-pi, pi].
double remainderAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

glm::dvec2 groundOf(const glm::dvec3& p) { return {p.x, p.z}; }

// Steering input that turns a car at `heading` towards `direction`, and the angle between them.
double steerTowards(double heading, const glm::dvec2& direction, double gain, double* angleOut = nullptr) {
  const double angle = remainderAngle(headingOf(direction) - heading);
  if (angleOut) *angleOut = angle;
  return std::clamp(gain * angle, -1.0, 1.0);
}

// Proportional speed keeping: throttle below the target, brake well above it.
void holdSpeed(physics::VehicleInput& input, double speed, double target) {
  input.throttle = std::clamp((target - speed) * 0.4, 0.0, 1.0);
  input.brake = speed > target + 1.5 ? std::clamp((speed - target) * 0.25, 0.0, 1.0) : 0.0;
}

}  // namespace

double unitRandom(uint64_t key) {
  uint64_t x = key + 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return double(x >> 11) / double(1ull << 53);
}

double carHeading(const physics::VehicleState& state) {
  const glm::dvec3 forward = state.chassis.rotation * glm::dvec3(0.0, 0.0, 1.0);
  return std::atan2(forward.x, forward.z);
}

physics::VehicleInput stopping(double speed) {
  // Whichever pedal opposes the motion: the brake going forward, the throttle rolling backwards
  // (in reverse gear the pedals swap roles, and the throttle brakes there too).
  physics::VehicleInput input;
  input.brake = speed > 1.0 ? 1.0 : 0.0;
  input.throttle = speed < -1.0 ? 1.0 : 0.0;
  input.handbrake = true;
  return input;
}

bool StuckRecovery::update(double speed, bool wantsToMove, bool turnedAround, double dt) {
  constexpr double kPatience = 1.5;   // s held up before backing out
  constexpr double kReverseFor = 1.4; // s of reversing
  if (reverseTime_ > 0.0) {
    reverseTime_ -= dt;
    return true;
  }
  const bool heldUp = wantsToMove && std::abs(speed) < 1.5;
  stuckTime_ = (heldUp || (turnedAround && std::abs(speed) < 4.0)) ? stuckTime_ + dt : 0.0;
  if (stuckTime_ > kPatience) {
    stuckTime_ = 0.0;
    reverseTime_ = kReverseFor;
    return true;
  }
  return false;
}

CarView carViewOf(const physics::VehicleState& state, const physics::DamageState& damage, const physics::CrashSettings& crash,
                  bool active) {
  const auto lost = std::count_if(damage.wheels.begin(), damage.wheels.end(), [](const physics::WheelDamage& w) { return w.detached; });
  CarView v;
  v.position = {state.chassis.position.x, state.chassis.position.z};
  v.velocity = {state.velocity.x, state.velocity.z};
  v.heading = carHeading(state);
  v.health = std::clamp(1.0 - 0.6 * damage.engineLoss / crash.maxEngineLoss - 0.2 * double(lost), 0.0, 1.0);
  v.active = active;
  return v;
}

DamageSense senseDamage(const physics::DamageState& damage) {
  DamageSense sense;
  double front = 0.0, rear = 0.0;
  int fronts = 0, rears = 0, lost = 0;
  for (size_t i = 0; i < damage.wheels.size(); ++i) {
    const physics::WheelDamage& w = damage.wheels[i];
    if (w.detached) {
      ++lost;
      continue;
    }
    if (i < 2) front += w.toe, ++fronts;
    else rear += w.toe, ++rears;
  }
  // Rear toe steers the tail the way it points, so the car turns the other way.
  sense.toe = (fronts ? front / fronts : 0.0) - (rears ? rear / rears : 0.0);
  // Tyre friction follows the load, and a torn-off wheel's share of the weight moves onto the other
  // three (and the dragging corner): the car loses balance more than grip. Planning for a quarter
  // less per wheel cost a three-wheeled car more lap time than not planning at all.
  constexpr double kGripPerLostWheel = 0.15;
  sense.grip = 1.0 - kGripPerLostWheel * lost;
  // A toe below a few tenths of a degree pulls less than the steering's own slack: left alone.
  constexpr double kToeFelt = 0.005;  // rad
  if (std::abs(sense.toe) < kToeFelt) sense.toe = 0.0;
  sense.damaged = sense.toe != 0.0 || lost > 0;
  return sense;
}

double correctedSteer(double steer, const DriverView& view, const DamageSense& sense) {
  if (!sense.damaged || !view.vehicle) return steer;
  const double limit = physics::steerLimit(*view.vehicle, view.self.speed);
  return limit > 0.0 ? std::clamp(steer - sense.toe / limit, -1.0, 1.0) : steer;
}

DriverProfile variedProfile(uint32_t seed, int driverIndex) {
  const uint64_t base = (uint64_t(seed) << 32) ^ uint64_t(driverIndex) * 0x51ED27ull;
  auto vary = [&](int field, double amount) { return 1.0 + amount * (2.0 * unitRandom(base + uint64_t(field)) - 1.0); };
  DriverProfile p;
  p.lookahead *= vary(1, 0.15);
  p.lookaheadPerSpeed *= vary(2, 0.15);
  p.cornerGrip *= vary(3, 0.10);
  p.braking *= vary(4, 0.10);
  p.steerGain *= vary(5, 0.10);
  p.lineOffset = 2.0 * (2.0 * unitRandom(base + 6) - 1.0);
  p.topSpeed *= vary(7, 0.08);
  return p;
}

AiDriver::AiDriver(const Track& track, const DriverProfile& profile) : track_(track), profile_(profile) {}

double AiDriver::targetSpeed(double distance, double speed, double grip) const {
  // The fastest speed from which every bend ahead can still be taken after braking for it; with
  // grip lost it plans to corner slower and brake earlier.
  const double braking = profile_.braking * grip, cornerGrip = profile_.cornerGrip * grip;
  double target = profile_.topSpeed;
  const double horizon = speed * speed / (2.0 * braking) + 20.0;
  for (double d = 0.0; d <= horizon; d += 4.0) {
    const double curvature = std::abs(track_.sampleAt(distance + d).curvature);
    const double cornerSpeed = std::sqrt(cornerGrip / std::max(curvature, 1e-4));
    target = std::min(target, std::sqrt(cornerSpeed * cornerSpeed + 2.0 * braking * d));
  }
  return target;
}

physics::VehicleInput AiDriver::drive(const DriverView& view) {
  physics::VehicleInput input;
  const glm::dvec2 position = groundOf(view.self.chassis.position);
  const TrackProjection here = track_.project(position, sample_);
  sample_ = here.sample;
  if (!view.raceStarted) return stopping(view.self.speed);
  const double speed = view.self.speed;
  const double aimDistance = profile_.lookahead + profile_.lookaheadPerSpeed * std::max(0.0, speed);
  const TrackSample aim = track_.sampleAt(here.distance + aimDistance);
  const glm::dvec2 left = leftOf(aim.tangent);
  const double heading = carHeading(view.self);

  // Traffic: a car in our lane ahead is passed on the side with more road, and we ease off while
  // it is close. Without this the AI drives into the back of slower cars, climbs them and flips.
  const glm::dvec2 forward(std::sin(heading), std::cos(heading));
  const glm::dvec2 carLeft = leftOf(forward);
  constexpr double kLaneHalf = 2.6;  // m, sideways gap below which a car ahead is in our way
  double closestAhead = 1e300, closestSide = 0.0;
  for (size_t i = 0; i < view.carPositions.size(); ++i) {
    if (int(i) == view.selfIndex) continue;
    const glm::dvec2 d = view.carPositions[i] - position;
    const double ahead = glm::dot(d, forward), side = glm::dot(d, carLeft);
    if (ahead > 0.0 && ahead < 12.0 + 0.8 * std::max(0.0, speed) && std::abs(side) < kLaneHalf && ahead < closestAhead) {
      closestAhead = ahead;
      closestSide = side;
    }
  }
  double lineOffset = profile_.lineOffset;
  double traffic = 1e300;  // m/s, speed cap for the car ahead
  if (closestAhead < 1e299) {
    // Pass on the side the car ahead leaves open, unless that side is the wall.
    const double halfRoad = track_.settings().width / 2.0 - 2.0;
    double pass = closestSide > 0.0 ? -1.0 : 1.0;
    if (std::abs(here.lateral + pass * 4.0) > halfRoad) pass = -pass;
    lineOffset = std::clamp(here.lateral + pass * 4.0, -halfRoad, halfRoad);
    if (closestAhead < 6.0 + 0.25 * std::max(0.0, speed)) traffic = std::max(5.0, speed - 3.0);
  }
  const glm::dvec2 aimPoint = aim.point + left * lineOffset;
  double aimAngle = 0.0;
  const double steer = steerTowards(heading, aimPoint - position, profile_.steerGain, &aimAngle);
  const bool turnedAround = std::abs(remainderAngle(headingOf(track_.sampleAt(here.distance).tangent) - heading)) > 2.0;

  if (recovery_.update(speed, true, turnedAround, view.dt)) {
    input.brake = 1.0;  // held brake at standstill selects reverse
    input.steer = -steer;
    return input;
  }
  const DamageSense sense = view.damage ? senseDamage(*view.damage) : DamageSense{};
  input.steer = correctedSteer(steer, view, sense);
  holdSpeed(input, speed, std::min(traffic, targetSpeed(here.distance, speed, sense.grip)));
  return input;
}

CruiseAutopilot::CruiseAutopilot(double heading, double speed) : heading_(heading), speed_(speed) {}

physics::VehicleInput CruiseAutopilot::drive(const DriverView& view) {
  physics::VehicleInput input;
  if (impacted_) {
    constexpr double kSettle = 0.6, kBackOff = 0.8;  // s
    sinceImpact_ += view.dt;
    if (sinceImpact_ < kSettle || sinceImpact_ > kSettle + kBackOff) return stopping(view.self.speed);
    input.brake = 0.4;  // held at a standstill it selects reverse, then drives backwards
    return input;
  }
  input.steer = steerTowards(carHeading(view.self), glm::dvec2(std::sin(heading_), std::cos(heading_)), 2.0);
  holdSpeed(input, view.self.speed, speed_);
  return input;
}

PullAutopilot::PullAutopilot(double heading, double approachSpeed, const Timing& timing)
    : heading_(heading), approachSpeed_(approachSpeed), timing_(timing) {}

physics::VehicleInput PullAutopilot::drive(const DriverView& view) {
  time_ += view.dt;
  const glm::dvec2 here = view.carPositions[size_t(view.selfIndex)];
  if (!start_) start_ = here;
  const double heading = carHeading(view.self);
  const glm::dvec2 forward(std::sin(heading_), std::cos(heading_));
  const double windowStart = timing_.approach + timing_.backOff + timing_.straighten;
  physics::VehicleInput input;
  if (time_ < timing_.approach && !hit_) {
    input.steer = steerTowards(heading, forward, 2.0);
    holdSpeed(input, view.self.speed, approachSpeed_ > 0.0 ? approachSpeed_ : timing_.windowSpeed);
    return input;
  }
  if (time_ < std::min(timing_.approach, windowStart) + timing_.backOff && hit_) {
    input.brake = 1.0;  // held at a standstill it selects reverse, then drives backwards
    return input;
  }
  if (time_ < windowStart) {
    // Towards a point 15 m ahead on the lane: beside the post after a hit, the approach line without.
    const glm::dvec2 right(-forward.y, forward.x);  // +x is the car's left, so right is -left
    const glm::dvec2 laneOrigin = *start_ + (hit_ ? right * timing_.laneShift : glm::dvec2(0.0));
    const double along = glm::dot(here - laneOrigin, forward);
    const glm::dvec2 aim = laneOrigin + forward * (along + 15.0);
    input.steer = steerTowards(heading, aim - here, 2.0);
    holdSpeed(input, view.self.speed, timing_.windowSpeed);
    lastHeading_ = heading;
    return input;
  }
  if (time_ < windowStart + timing_.window) {
    turned_ += remainderAngle(heading - lastHeading_);  // unwrapped, so a full spin still counts
    lastHeading_ = heading;
    holdSpeed(input, view.self.speed, timing_.windowSpeed);
    return input;  // steering centred
  }
  if (!windowOver_) turned_ += remainderAngle(heading - lastHeading_);
  windowOver_ = true;
  return stopping(view.self.speed);
}

std::optional<double> PullAutopilot::driftDegrees() const {
  if (!windowOver_) return std::nullopt;
  return turned_ * 180.0 / M_PI;
}

RamAutopilot::RamAutopilot(double speed, double aimJitter) : speed_(speed), aimJitter_(aimJitter) {}

physics::VehicleInput RamAutopilot::drive(const DriverView& view) {
  physics::VehicleInput input;
  const glm::dvec2 self = view.carPositions[size_t(view.selfIndex)];
  glm::dvec2 target(0.0);
  double nearest = 1e300;
  for (size_t i = 0; i < view.carPositions.size(); ++i) {
    if (int(i) == view.selfIndex) continue;
    const double d = glm::distance(self, view.carPositions[i]);
    if (d < nearest) {
      nearest = d;
      target = view.carPositions[i];
    }
  }
  const glm::dvec2 toTarget = target - self;
  const double length = glm::length(toTarget);
  if (length > 1e-6) target += leftOf(toTarget) / length * aimJitter_;
  const double steer = steerTowards(carHeading(view.self), target - self, 2.0);
  if (recovery_.update(view.self.speed, true, false, view.dt)) {
    input.brake = 1.0;
    input.steer = -steer;
    return input;
  }
  input.steer = steer;
  holdSpeed(input, view.self.speed, speed_);
  return input;
}

DerbyProfile derbyProfile(uint32_t seed, int driverIndex, double skill) {
  const uint64_t base = (uint64_t(seed) << 32) ^ (uint64_t(driverIndex) * 0xD3B7ull + 0x5A17ull);
  auto vary = [&](int field, double amount) { return 1.0 + amount * (2.0 * unitRandom(base + uint64_t(field)) - 1.0); };
  DerbyProfile p;
  p.ramSpeed *= vary(1, 0.10) * skill;
  p.reaction *= vary(2, 0.20) / skill;
  p.threatHorizon *= vary(3, 0.15) * skill;
  p.steerGain *= vary(4, 0.10);
  p.huntsWeakest = unitRandom(base + 5) < 0.5;
  return p;
}

namespace {
constexpr double kAxleReach = 1.3;  // m from a car's centre to its axles
}  // namespace

DerbyDriver::DerbyDriver(const DerbyProfile& profile) : profile_(profile) {}

void DerbyDriver::lookAround(const DriverView& view) {
  const CarView& self = view.cars[size_t(view.selfIndex)];
  const glm::dvec2 forward(std::sin(self.heading), std::cos(self.heading));
  constexpr double kContact = 4.5;  // m between centres where two cars meet
  double soonest = profile_.threatHorizon, cheapest = 1e300;
  threat_ = -1;
  int best = -1;
  for (size_t j = 0; j < view.cars.size(); ++j) {
    const CarView& other = view.cars[j];
    if (int(j) == view.selfIndex || !other.active) continue;
    const glm::dvec2 d = other.position - self.position;
    const double distance = glm::length(d);
    if (distance < 1e-6) continue;
    const glm::dvec2 u = d / distance;
    // A car whose nose points at us and closes fast, off our own nose: it would hit a flank or the
    // tail, where the wheels are.
    const double closing = glm::dot(other.velocity - self.velocity, -u);
    const bool aimedAtUs = glm::dot(glm::dvec2(std::sin(other.heading), std::cos(other.heading)), -u) > 0.85;
    const double when = (distance - kContact) / std::max(closing, 1e-6);
    if (closing > 3.0 && aimedAtUs && glm::dot(forward, u) < 0.7 && when < soonest) {
      soonest = when;
      threat_ = int(j);
    }
    const double cost = distance * (profile_.huntsWeakest ? 0.4 + other.health : 1.0);
    if (cost < cheapest) cheapest = cost, best = int(j);
  }
  // Keep the target unless it is out or a clearly better one turned up: no dithering between two.
  if (target_ >= 0 && view.cars[size_t(target_)].active) {
    const CarView& kept = view.cars[size_t(target_)];
    const double cost = glm::distance(kept.position, self.position) * (profile_.huntsWeakest ? 0.4 + kept.health : 1.0);
    if (cost < 1.4 * cheapest) return;
  }
  target_ = best;
}

physics::VehicleInput DerbyDriver::drive(const DriverView& view) {
  const double speed = view.self.speed;
  if (!view.raceStarted || view.cars.empty()) return stopping(speed);
  sinceLook_ += view.dt;
  if (sinceLook_ >= profile_.reaction) {
    lookAround(view);
    sinceLook_ = 0.0;
  }
  const bool threatened = threat_ >= 0 && view.cars[size_t(threat_)].active;
  if (!threatened && (target_ < 0 || !view.cars[size_t(target_)].active)) return stopping(speed);
  const CarView& self = view.cars[size_t(view.selfIndex)];
  const double heading = carHeading(view.self);
  const glm::dvec2 forward(std::sin(heading), std::cos(heading));
  glm::dvec2 aim;
  double cruise = profile_.ramSpeed;
  bool pinning = false;  // the target is against our nose: keep shoving, it cannot get away
  if (regroup_ > 0.0 && !threatened) {
    // Just backed out of a jam: drive out into the open for a run-up before hunting again.
    regroup_ -= view.dt;
    aim = profile_.arenaCentre - self.position;
    cruise = 12.0;
  } else if (threatened) {
    // Front towards the charging car; one coming from behind is outrun instead.
    const glm::dvec2 toThreat = view.cars[size_t(threat_)].position - self.position;
    const bool behind = glm::dot(forward, toThreat) < -0.5 * glm::length(toThreat);
    aim = behind ? -toThreat : toThreat;
    cruise = behind ? profile_.ramSpeed : 8.0;
  } else {
    // At the target's nearer axle: a wheel knocked off its mounting is what wrecks a car, and the
    // crumple zones between the axles only soak the hit up.
    const CarView& target = view.cars[size_t(target_)];
    const glm::dvec2 along = glm::dvec2(std::sin(target.heading), std::cos(target.heading)) * kAxleReach;
    const glm::dvec2 front = target.position + along, rear = target.position - along;
    const glm::dvec2 axle = glm::distance(front, self.position) <= glm::distance(rear, self.position) ? front : rear;
    const double distance = glm::distance(axle, self.position);
    const double lead = std::min(1.2, distance / std::max(speed, 6.0));  // s: where it will be
    aim = axle + target.velocity * lead - self.position;
    const glm::dvec2 toTarget = target.position - self.position;
    pinning = glm::length(toTarget) < 6.0 && glm::dot(forward, toTarget) > 0.7 * glm::length(toTarget);
  }
  double angle = 0.0;
  const double steer = steerTowards(heading, aim, profile_.steerGain, &angle);
  const double distance = glm::length(aim);
  // Turn first, charge once lined up: a hit taken far off the nose lands on a front wheel.
  if (std::abs(angle) > 0.8) cruise = std::min(cruise, 8.0);
  else if (distance < 9.0 && std::abs(angle) > 0.5) cruise = std::min(cruise, 8.0);
  physics::VehicleInput input;
  // A pin against a wall or a wreck holds the target until it is wrecked; one that only shoves the
  // pair about the arena is broken off for another charge.
  constexpr double kPinFor = 3.0, kBackOffFor = 1.2;  // s
  constexpr double kShoving = 0.5;                    // m/s
  pinTime_ = pinning ? pinTime_ + (std::abs(speed) > kShoving ? view.dt : 0.0) : 0.0;
  if (pinTime_ > kPinFor) pinTime_ = 0.0, backOff_ = kBackOffFor;
  if (backOff_ > 0.0) {
    backOff_ -= view.dt;
    input.brake = 1.0;  // held brake at standstill selects reverse
    return input;
  }
  if (recovery_.update(speed, !pinning, false, view.dt)) {
    constexpr double kRegroupFor = 2.5;  // s
    regroup_ = kRegroupFor;
    input.brake = 1.0;  // held brake at standstill selects reverse
    input.steer = -steer;
    return input;
  }
  input.steer = correctedSteer(steer, view, view.damage ? senseDamage(*view.damage) : DamageSense{});
  holdSpeed(input, speed, cruise);
  return input;
}

}  // namespace crumple::game
