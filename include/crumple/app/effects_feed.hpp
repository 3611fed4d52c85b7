#pragma once
// Turns physics state and impact events into what the effects draw each frame: sparks where metal
// scrapes or hits hard, smoke from damaged engines and sliding tyres, skid marks, and the damage
// diagram, glass shards where a pane shatters. It only reads physics, so effects can never change the
// simulation.
//
// Known limits: the sliding speed at a contact is taken from the two chassis' linear velocities
// (VehicleState has no spin), so a car spinning against a wall scrapes a little slower here than
// it does; skid marks lie flat at ground level (the track is the plane y = 0).
#include "crumple/physics/glass.hpp"
#include "crumple/physics/world.hpp"
#include "crumple/render/effects.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace crumple::app {

struct EffectsFeedSettings {
  // Sparks, per impact event (physics reports a pair's contact at most every pairCooldown, 0.1 s).
  double scrapeSpeed = 2.0;          // m/s of sliding along the contact where metal starts to spark
  double sparksPerScrapeSpeed = 2.0; // sparks per m/s of sliding
  double hitSpeed = 6.0;             // m/s of closing speed from which a hit throws a burst
  double sparksPerHitSpeed = 4.0;    // sparks per m/s of closing speed in such a hit
  int maxSparksPerContact = 80;
  // Glass shards, when a pane's broken bit turns on (DamageState::brokenPanes).
  double shardsPerSquareMetre = 200.0;  // of the pane
  int minShardsPerPane = 12;            // a lamp's lens is small, but breaks into many pieces
  int maxShardsPerPane = 70;
  double shardThrowSpeed = 1.5;         // m/s out of the pane, on top of the car's velocity
  // Engine smoke, from DamageState::engineLoss.
  double engineSmokeMinLoss = 0.05;  // share of power lost below which an engine does not smoke
  double engineSmokeRate = 30.0;     // puffs/s at full loss (in proportion below it)
  double engineSmokeSize = 0.35;     // m, puff diameter at no loss, growing to 2x at full loss
  // Tyres, from VehicleState::wheelSlip.
  double skidSlip = 3.0;             // m/s of contact-patch sliding where tyres smoke and mark
  double tyreSmokePerSlip = 4.0;     // puffs/s per m/s of sliding above skidSlip
  double maxTyreSmokeRate = 40.0;    // puffs/s per tyre
  double fullMarkSlip = 12.0;        // m/s of sliding at which a skid mark is darkest
  double markSpacing = 0.3;          // m between the points of a skid mark
};

// Throws std::invalid_argument naming the first field that makes no sense.
void validate(const EffectsFeedSettings& settings);

// Where a pane sits on its car, car-local (m): the parallelogram centre ± across ± up, and the way
// its outside faces.
struct PaneSpot {
  glm::dvec3 centre{0.0};
  glm::dvec3 across{0.0};
  glm::dvec3 up{0.0};
  glm::dvec3 outward{0.0, 0.0, 1.0};
};

// The panes of a car of these settings (physics::Pane order), on its collision boxes: lamps at the
// corners of the lower box's ends where crush has pushed them, windows on the cabin's faces.
std::array<PaneSpot, physics::kPanes> paneSpots(const physics::VehicleSettings& settings, const physics::DamageState& damage);

// What the feed needs to know about one car.
struct FeedCar {
  physics::VehicleState state;
  physics::DamageState damage;
  glm::dvec3 engine{0.0, 0.45, 1.4};  // m, car-local: where engine smoke comes out (the bonnet)
  double wheelRadius = 0.34;          // m
  double wheelWidth = 0.24;           // m
  std::array<PaneSpot, physics::kPanes> panes{};  // where shards come from
  // Panes (physics::paneBit) that broke where this process could not see them break (a network
  // player's join brings the race's damage so far): broken already, they throw no shards.
  uint32_t brokenUnseen = 0;
};

// Every car of the world, as the feed sees it.
std::vector<FeedCar> feedCars(const physics::World& world);
// Every car of a race drawn from received state (a network player's): each car as drawn and its
// damage as received, one per car of `scene`, whose world (never stepped) gives the cars' settings.
// Throws std::invalid_argument when the counts differ.
std::vector<FeedCar> feedCars(const physics::World& scene, std::span<const physics::VehicleState> states,
                              std::span<const physics::DamageState> damage);

class EffectsFeed {
 public:
  explicit EffectsFeed(const EffectsFeedSettings& settings = {});

  // One frame of dt seconds of simulated time: the impacts found in it and the cars at its end.
  // Smoke puffs are emitted at their rates over simulated time (fractions carry to the next frame).
  render::EffectsFrame update(std::span<const FeedCar> cars, std::span<const physics::ImpactEvent> impacts, double dt);

 private:
  // Per tyre (car * 4 + wheel): the skid mark it is laying, and its smoke carried over.
  struct Tyre {
    int mark = -1;              // -1: not laying a mark
    glm::dvec3 lastPoint{0.0};  // m, the mark's last point
    double smokeCarry = 0.0;    // puffs
  };
  void sparks(std::span<const FeedCar> cars, const physics::ImpactEvent& event, render::EffectsFrame& out) const;
  void tyre(const FeedCar& car, int wheel, Tyre& tyre, double dt, render::EffectsFrame& out);
  void shards(const FeedCar& car, uint32_t shattered, render::EffectsFrame& out) const;

  EffectsFeedSettings settings_;
  std::vector<Tyre> tyres_;
  std::vector<double> engineCarry_;  // puffs, per car
  std::vector<int64_t> brokenSeen_;  // per car: its broken panes last frame; -1 before its first
  int nextMark_ = 0;
};

// The HUD's damage diagram of one car: each zone's crush as a share of its crumple depth.
render::DamageDiagram damageDiagram(const physics::DamageState& damage, const physics::CrashSettings& crash);

}  // namespace crumple::app
