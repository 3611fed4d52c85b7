#include "crumple/app/effects_feed.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::app {

namespace {

const glm::dvec3 kUp{0.0, 1.0, 0.0};

// Whole puffs due after `rate` puffs/s for dt s, the fraction kept in `carry` for the next frame.
int puffsDue(double rate, double dt, double& carry) {
  carry += std::max(0.0, rate) * dt;
  const double whole = std::floor(carry);
  carry -= whole;
  return int(whole);
}

void requirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("EffectsFeedSettings::") + field + " must be positive and finite");
}

}  // namespace

void validate(const EffectsFeedSettings& s) {
  requirePositive(s.scrapeSpeed, "scrapeSpeed");
  requirePositive(s.sparksPerScrapeSpeed, "sparksPerScrapeSpeed");
  requirePositive(s.hitSpeed, "hitSpeed");
  requirePositive(s.sparksPerHitSpeed, "sparksPerHitSpeed");
  requirePositive(s.maxSparksPerContact, "maxSparksPerContact");
  requirePositive(s.engineSmokeRate, "engineSmokeRate");
  requirePositive(s.engineSmokeSize, "engineSmokeSize");
  requirePositive(s.skidSlip, "skidSlip");
  requirePositive(s.tyreSmokePerSlip, "tyreSmokePerSlip");
  requirePositive(s.maxTyreSmokeRate, "maxTyreSmokeRate");
  requirePositive(s.markSpacing, "markSpacing");
  requirePositive(s.shardsPerSquareMetre, "shardsPerSquareMetre");
  requirePositive(s.minShardsPerPane, "minShardsPerPane");
  if (!(s.maxShardsPerPane >= s.minShardsPerPane)) throw std::invalid_argument("EffectsFeedSettings::maxShardsPerPane must be at least minShardsPerPane");
  if (!(s.shardThrowSpeed >= 0.0 && std::isfinite(s.shardThrowSpeed)))
    throw std::invalid_argument("EffectsFeedSettings::shardThrowSpeed must be finite and not negative");
  if (!(s.fullMarkSlip > s.skidSlip)) throw std::invalid_argument("EffectsFeedSettings::fullMarkSlip must exceed skidSlip");
  if (!(s.engineSmokeMinLoss >= 0.0 && s.engineSmokeMinLoss < 1.0))
    throw std::invalid_argument("EffectsFeedSettings::engineSmokeMinLoss must be in [0, 1)");
}

std::array<PaneSpot, physics::kPanes> paneSpots(const physics::VehicleSettings& settings, const physics::DamageState& damage) {
  using physics::Pane;
  const glm::dvec3 h = settings.chassisHalfExtents, cabin = settings.cabinHalfExtents, at = settings.cabinOffset;
  std::array<PaneSpot, physics::kPanes> spots;
  for (int i = 0; i < physics::kPanes; ++i) {
    const Pane pane = Pane(i);
    const physics::PaneSettings where = physics::paneSettings(settings, pane);
    PaneSpot& spot = spots[size_t(i)];
    const double mid = 0.5 * (where.spanLow + where.spanHigh), half = 0.5 * (where.spanHigh - where.spanLow);
    if (where.lamp) {
      const double end = where.zone == physics::Zone::Front ? 1.0 : -1.0;
      const double crush = physics::meanCrush(damage.zone(where.zone), where.spanLow, where.spanHigh);
      spot = {{mid, 0.45 * h.y, end * std::max(0.0, h.z - crush)}, {0.8 * half, 0.0, 0.0}, {0.0, 0.15 * h.y, 0.0}, {0.0, 0.0, end}};
    } else if (pane == Pane::Windscreen || pane == Pane::RearWindow) {
      const double end = pane == Pane::Windscreen ? 1.0 : -1.0;
      spot = {{0.0, at.y, at.z + end * cabin.z}, {0.85 * cabin.x, 0.0, 0.0}, {0.0, 0.8 * cabin.y, -end * 0.4 * cabin.y},
              glm::normalize(glm::dvec3(0.0, 0.6, end))};
    } else {
      const double side = pane == Pane::WindowLeft ? 1.0 : -1.0;
      spot = {{side * cabin.x, at.y, mid}, {0.0, 0.0, 0.9 * half}, {0.0, 0.8 * cabin.y, 0.0}, {side, 0.0, 0.0}};
    }
  }
  return spots;
}

namespace {

FeedCar feedCar(const physics::VehicleSettings& settings, const physics::VehicleState& state, const physics::DamageState& damage) {
  FeedCar car;
  car.state = state;
  car.damage = damage;
  // Smoke leaves the engine bay through the bonnet: on top of the lower body, in the middle of the
  // front crumple zone.
  const glm::dvec3& half = settings.chassisHalfExtents;
  car.engine = {0.0, half.y + 0.05, half.z - 0.5 * settings.crash.zoneDepth[size_t(physics::Zone::Front)]};
  car.wheelRadius = settings.wheelRadius;
  car.wheelWidth = settings.wheelWidth;
  car.panes = paneSpots(settings, damage);
  return car;
}

}  // namespace

std::vector<FeedCar> feedCars(const physics::World& world) {
  std::vector<FeedCar> cars;
  for (int i = 0; i < world.carCount(); ++i) cars.push_back(feedCar(world.carSettings(i), world.car(i), world.damage(i)));
  return cars;
}

std::vector<FeedCar> feedCars(const physics::World& scene, std::span<const physics::VehicleState> states,
                              std::span<const physics::DamageState> damage) {
  if (states.size() != damage.size() || states.size() != size_t(scene.carCount()))
    throw std::invalid_argument("feedCars: one state and one damage state per car of the scene");
  std::vector<FeedCar> cars;
  for (int i = 0; i < scene.carCount(); ++i) cars.push_back(feedCar(scene.carSettings(i), states[size_t(i)], damage[size_t(i)]));
  return cars;
}

EffectsFeed::EffectsFeed(const EffectsFeedSettings& settings) : settings_(settings) { validate(settings_); }

render::EffectsFrame EffectsFeed::update(std::span<const FeedCar> cars, std::span<const physics::ImpactEvent> impacts,
                                         double dt) {
  tyres_.resize(cars.size() * 4);
  engineCarry_.resize(cars.size(), 0.0);
  brokenSeen_.resize(cars.size(), -1);
  render::EffectsFrame out;
  for (const physics::ImpactEvent& event : impacts) sparks(cars, event, out);
  for (size_t c = 0; c < cars.size(); ++c) {
    const FeedCar& car = cars[c];
    // Shards only from a pane seen whole and then broken: a car first seen with broken glass, or
    // whose glass broke where this process could not see it (a client joining a race), throws none.
    if (brokenSeen_[c] >= 0) shards(car, car.damage.brokenPanes & ~uint32_t(brokenSeen_[c]) & ~car.brokenUnseen, out);
    brokenSeen_[c] = car.damage.brokenPanes;
    const double loss = std::clamp(car.damage.engineLoss, 0.0, 1.0);
    if (loss >= settings_.engineSmokeMinLoss) {
      render::SmokePuffs puffs;
      puffs.count = puffsDue(settings_.engineSmokeRate * loss, dt, engineCarry_[c]);
      puffs.position = glm::vec3(car.state.chassis.position + car.state.chassis.rotation * car.engine);
      // Left behind the moving car, rising from the hot bay; darker and thicker the worse the engine.
      puffs.velocity = glm::vec3(0.1 * car.state.velocity + 1.2 * kUp);
      puffs.size = float(settings_.engineSmokeSize * (1.0 + loss));
      puffs.shade = float(0.75 - 0.6 * loss);
      puffs.opacity = float(0.35 + 0.45 * loss);
      if (puffs.count > 0) out.smoke.push_back(puffs);
    } else {
      engineCarry_[c] = 0.0;
    }
    for (int w = 0; w < 4; ++w) tyre(car, w, tyres_[c * 4 + size_t(w)], dt, out);
  }
  return out;
}

void EffectsFeed::sparks(std::span<const FeedCar> cars, const physics::ImpactEvent& event, render::EffectsFrame& out) const {
  // A car-car contact is reported once for each car at the same point: spark it once.
  if (event.other >= 0 && event.other < event.car) return;
  if (event.car < 0 || size_t(event.car) >= cars.size() || size_t(event.other + 1) > cars.size()) return;
  const glm::dvec3 mine = cars[size_t(event.car)].state.velocity;
  const glm::dvec3 theirs = event.other >= 0 ? cars[size_t(event.other)].state.velocity : glm::dvec3(0.0);
  const glm::dvec3 relative = mine - theirs;
  const glm::dvec3 normal = event.worldNormal;
  const glm::dvec3 slide = relative - glm::dot(relative, normal) * normal;
  const double slideSpeed = glm::length(slide);
  double count = 0.0;
  if (slideSpeed > settings_.scrapeSpeed) count += settings_.sparksPerScrapeSpeed * slideSpeed;
  if (event.relativeSpeed > settings_.hitSpeed) count += settings_.sparksPerHitSpeed * event.relativeSpeed;
  if (count < 1.0 || !std::isfinite(count)) return;
  render::SparkBurst burst;
  burst.position = glm::vec3(event.worldPoint);
  // Ground-off metal leaves along the contact with the mean of the two surfaces, thrown up, off a
  // wall back to the car's side (the normal points into this car's body), and scattered by how
  // hard the surfaces meet. Between two cars there is no free side: the scatter does it.
  const glm::dvec3 mean = 0.5 * (mine + theirs);
  const glm::dvec3 away = event.other < 0 ? 1.5 * normal : glm::dvec3(0.0);
  burst.velocity = glm::vec3(mean - glm::dot(mean, normal) * normal + away + 2.0 * kUp);
  burst.spread = float(2.0 + 0.25 * slideSpeed + 0.15 * std::max(0.0, event.relativeSpeed));
  burst.count = std::min(settings_.maxSparksPerContact, int(count));
  out.sparks.push_back(burst);
}

void EffectsFeed::shards(const FeedCar& car, uint32_t shattered, render::EffectsFrame& out) const {
  const glm::dmat3 turn = glm::mat3_cast(car.state.chassis.rotation);
  for (int i = 0; i < physics::kPanes; ++i) {
    if (!(shattered & physics::paneBit(physics::Pane(i)))) continue;
    const PaneSpot& spot = car.panes[size_t(i)];
    const double area = 4.0 * glm::length(glm::cross(spot.across, spot.up));
    render::ShardBurst burst;
    burst.count = std::clamp(int(std::ceil(settings_.shardsPerSquareMetre * area)), settings_.minShardsPerPane, settings_.maxShardsPerPane);
    burst.centre = glm::vec3(car.state.chassis.position + turn * spot.centre);
    burst.across = glm::vec3(turn * spot.across);
    burst.up = glm::vec3(turn * spot.up);
    // Out of the pane and up with the car, scattered as glass bursting.
    burst.velocity = glm::vec3(car.state.velocity + settings_.shardThrowSpeed * (turn * spot.outward) + kUp);
    burst.spread = 2.0f;
    // Lamps: a headlight's clear lens, a tail-light's red one; windows: tinted glass.
    const bool tail = i == int(physics::Pane::TaillightLeft) || i == int(physics::Pane::TaillightRight);
    const bool head = i == int(physics::Pane::HeadlightLeft) || i == int(physics::Pane::HeadlightRight);
    burst.colour = tail ? glm::vec3(0.9f, 0.15f, 0.12f) : head ? glm::vec3(0.95f, 0.95f, 0.92f) : glm::vec3(0.75f, 0.85f, 0.9f);
    out.shards.push_back(burst);
  }
}

void EffectsFeed::tyre(const FeedCar& car, int wheel, Tyre& tyre, double dt, render::EffectsFrame& out) {
  const double slip = car.state.wheelSlip[size_t(wheel)];
  const bool sliding = !car.damage.wheels[size_t(wheel)].detached && car.state.wheelOnGround[size_t(wheel)] &&
                       slip > settings_.skidSlip && std::isfinite(slip);
  if (!sliding) {
    tyre.mark = -1;
    tyre.smokeCarry = 0.0;
    return;
  }
  glm::dvec3 contact = car.state.wheels[size_t(wheel)].position;
  contact.y = 0.0;  // the ground
  const double excess = slip - settings_.skidSlip;
  const double strength = std::min(1.0, excess / (settings_.fullMarkSlip - settings_.skidSlip));

  render::SmokePuffs puffs;
  puffs.count = puffsDue(std::min(settings_.maxTyreSmokeRate, settings_.tyreSmokePerSlip * excess), dt, tyre.smokeCarry);
  puffs.position = glm::vec3(contact + 0.15 * kUp);
  puffs.velocity = glm::vec3(0.1 * car.state.velocity + 0.6 * kUp);
  puffs.size = float(1.6 * car.wheelRadius);
  puffs.shade = 0.88f;
  puffs.opacity = float(0.25 + 0.35 * strength);
  if (puffs.count > 0) out.smoke.push_back(puffs);

  // A new mark starts where the tyre began to slide; then a point every markSpacing metres.
  const bool start = tyre.mark < 0;
  if (!start && glm::length(contact - tyre.lastPoint) < settings_.markSpacing) return;
  if (start) tyre.mark = nextMark_++;
  tyre.lastPoint = contact;
  out.skids.push_back({tyre.mark, glm::vec3(contact), float(car.wheelWidth), float(0.25 + 0.55 * strength)});
}

render::DamageDiagram damageDiagram(const physics::DamageState& damage, const physics::CrashSettings& crash) {
  render::DamageDiagram diagram;
  for (size_t z = 0; z < size_t(physics::kZones); ++z)
    diagram.crush[z] = float(std::clamp(damage.zones[z].deepest() / crash.zoneDepth[z], 0.0, 1.0));
  for (size_t w = 0; w < 4; ++w) diagram.wheelMissing[w] = damage.wheels[w].detached;
  return diagram;
}

}  // namespace crumple::app
