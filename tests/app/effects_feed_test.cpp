// Physics state and impact events -> sparks, smoke, skid marks and the damage diagram. The expected
// numbers follow from EffectsFeedSettings' defaults by hand: sparks = 2 per m/s of sliding above
// 2 m/s, plus 4 per m/s of closing speed above 6 m/s, at most 80 per contact; engine smoke 30 puffs/s
// times the loss (from 5 % loss); tyres smoke and mark above 3 m/s of slip, a point every 0.3 m.
#include "crumple/app/effects_feed.hpp"

#include "crumple/game/session.hpp"
#include "crumple/net/protocol.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <vector>

namespace crumple::app {
namespace {

constexpr double kDt = 1.0 / 60.0;

FeedCar carMoving(glm::dvec3 velocity) {
  FeedCar car;
  car.state.chassis.position = {0.0, 0.75, 0.0};
  car.state.velocity = velocity;
  for (int w = 0; w < 4; ++w) {
    car.state.wheels[size_t(w)].position = {w % 2 ? -0.8 : 0.8, 0.34, w < 2 ? 1.3 : -1.25};
    car.state.wheelOnGround[size_t(w)] = true;
  }
  return car;
}

physics::ImpactEvent contact(int car, int other, glm::dvec3 point, glm::dvec3 normal, double closingSpeed) {
  physics::ImpactEvent e;
  e.car = car;
  e.other = other;
  e.worldPoint = point;
  e.worldNormal = normal;
  e.relativeSpeed = closingSpeed;
  e.impulse = 1200.0 * closingSpeed;
  return e;
}

TEST(EffectsFeed, ScrapeAlongAWallSparksAtTheContact) {
  EffectsFeed feed;
  const std::vector<FeedCar> cars{carMoving({0.0, 0.0, 20.0})};
  // Pressed lightly (0.5 m/s) against a wall on its right while doing 20 m/s along it.
  const std::vector<physics::ImpactEvent> events{contact(0, -1, {-0.95, 0.5, 1.0}, {1.0, 0.0, 0.0}, 0.5)};
  const render::EffectsFrame frame = feed.update(cars, events, kDt);
  ASSERT_EQ(frame.sparks.size(), 1u);
  const render::SparkBurst& burst = frame.sparks[0];
  EXPECT_EQ(burst.position, glm::vec3(-0.95f, 0.5f, 1.0f));
  EXPECT_EQ(burst.count, 40) << "2 sparks per m/s of the 20 m/s slide, no hit";
  // Half the car's speed along the wall (the wall stands still), off the wall and up.
  EXPECT_FLOAT_EQ(burst.velocity.z, 10.0f);
  EXPECT_FLOAT_EQ(burst.velocity.x, 1.5f);
  EXPECT_FLOAT_EQ(burst.velocity.y, 2.0f);
}

TEST(EffectsFeed, SparksOfAWallHitFlyAlongTheWallNotThroughIt) {
  EffectsFeed feed;
  const std::vector<FeedCar> cars{carMoving({0.0, 0.0, 25.0})};
  const std::vector<physics::ImpactEvent> events{contact(0, -1, {0.0, 0.6, 2.1}, {0.0, 0.0, -1.0}, 25.0)};
  const render::EffectsFrame frame = feed.update(cars, events, kDt);
  ASSERT_EQ(frame.sparks.size(), 1u);
  EXPECT_EQ(frame.sparks[0].count, 80) << "100 for the 25 m/s hit, capped";
  EXPECT_FLOAT_EQ(frame.sparks[0].velocity.z, -1.5f) << "the car's speed into the wall is not the sparks'";
}

TEST(EffectsFeed, GentleTouchThrowsNoSparks) {
  EffectsFeed feed;
  const std::vector<FeedCar> cars{carMoving({0.0, 0.0, 1.5})};
  const std::vector<physics::ImpactEvent> events{contact(0, -1, {-0.95, 0.5, 1.0}, {1.0, 0.0, 0.0}, 2.0)};
  EXPECT_TRUE(feed.update(cars, events, kDt).sparks.empty()) << "1.5 m/s of sliding and 2 m/s closing";
}

TEST(EffectsFeed, HardFrontalHitMakesOneBurstPerContact) {
  EffectsFeed feed;
  const std::vector<FeedCar> cars{carMoving({0.0, 0.0, 7.5}), carMoving({0.0, 0.0, -7.5})};
  // Physics reports the contact once for each car, with opposite normals: no sliding, 15 m/s closing.
  const std::vector<physics::ImpactEvent> events{contact(0, 1, {0.3, 0.6, 2.1}, {0.0, 0.0, -1.0}, 15.0),
                                                 contact(1, 0, {0.3, 0.6, 2.1}, {0.0, 0.0, 1.0}, 15.0)};
  const render::EffectsFrame frame = feed.update(cars, events, kDt);
  ASSERT_EQ(frame.sparks.size(), 1u);
  EXPECT_EQ(frame.sparks[0].count, 60) << "4 sparks per m/s of the 15 m/s hit";
  EXPECT_EQ(frame.sparks[0].position, glm::vec3(0.3f, 0.6f, 2.1f));
  EXPECT_FLOAT_EQ(frame.sparks[0].velocity.z, 0.0f) << "the mean of +-7.5 m/s";
  EXPECT_FLOAT_EQ(frame.sparks[0].velocity.y, 2.0f);

  const std::vector<physics::ImpactEvent> harder{contact(0, 1, {0.3, 0.6, 2.1}, {0.0, 0.0, -1.0}, 40.0)};
  EXPECT_EQ(feed.update(cars, harder, kDt).sparks.at(0).count, 80) << "capped per contact";
  const std::vector<physics::ImpactEvent> nudge{contact(0, 1, {0.3, 0.6, 2.1}, {0.0, 0.0, -1.0}, 4.0)};
  EXPECT_TRUE(feed.update(cars, nudge, kDt).sparks.empty()) << "4 m/s closing: no burst";
}

// Puffs an engine with this loss emits over `frames` frames of a car standing still.
int enginePuffs(double loss, int frames, render::SmokePuffs* last = nullptr) {
  EffectsFeed feed;
  std::vector<FeedCar> cars{carMoving({0.0, 0.0, 0.0})};
  cars[0].damage.engineLoss = loss;
  int puffs = 0;
  for (int i = 0; i < frames; ++i)
    for (const render::SmokePuffs& p : feed.update(cars, {}, kDt).smoke) {
      puffs += p.count;
      if (last) *last = p;
    }
  return puffs;
}

TEST(EffectsFeed, EngineSmokeGrowsWithTheDamage) {
  EXPECT_EQ(enginePuffs(0.0, 120), 0) << "an undamaged engine does not smoke";
  EXPECT_EQ(enginePuffs(0.03, 120), 0) << "below 5 % loss";
  // 2 s at 30 puffs/s x loss: 12 and 36 (one less when the carried fractions round down).
  render::SmokePuffs light, heavy;
  const int at02 = enginePuffs(0.2, 120, &light), at06 = enginePuffs(0.6, 120, &heavy);
  EXPECT_GE(at02, 11);
  EXPECT_LE(at02, 12);
  EXPECT_GE(at06, 35);
  EXPECT_LE(at06, 36);
  EXPECT_LT(heavy.shade, light.shade) << "darker";
  EXPECT_GT(heavy.size, light.size) << "thicker";
}

TEST(EffectsFeed, EngineSmokeRisesFromTheBonnetWhereverTheCarPoints) {
  EffectsFeed feed;
  std::vector<FeedCar> cars{carMoving({0.0, 0.0, 0.0})};
  cars[0].damage.engineLoss = 1.0;
  cars[0].state.chassis.position = {3.0, 0.75, 7.0};
  // Heading +90 degrees about +Y: the car's front (+Z local) points along world +X.
  cars[0].state.chassis.rotation = glm::angleAxis(M_PI / 2.0, glm::dvec3(0.0, 1.0, 0.0));
  render::EffectsFrame frame;
  for (int i = 0; i < 3 && frame.smoke.empty(); ++i) frame = feed.update(cars, {}, kDt);
  ASSERT_EQ(frame.smoke.size(), 1u);
  // Engine at (0, 0.45, 1.4) in the car: world (3 + 1.4, 0.75 + 0.45, 7).
  EXPECT_NEAR(frame.smoke[0].position.x, 4.4f, 1e-5f);
  EXPECT_NEAR(frame.smoke[0].position.y, 1.2f, 1e-5f);
  EXPECT_NEAR(frame.smoke[0].position.z, 7.0f, 1e-5f);
  EXPECT_GT(frame.smoke[0].velocity.y, 0.0f);
}

TEST(EffectsFeed, SlidingTyreOnTheGroundLaysAMarkAndSmokes) {
  EffectsFeed feed;
  std::vector<FeedCar> cars{carMoving({0.0, 0.0, 6.0})};
  cars[0].state.wheelSlip = {0.3, 0.3, 8.0, 0.0};  // the rear left slides at 8 m/s, the rest roll
  std::vector<render::SkidPoint> points;
  int puffs = 0;
  for (int i = 0; i < 30; ++i) {  // 0.11 m per frame for 3.3 m
    for (int w = 0; w < 4; ++w) cars[0].state.wheels[size_t(w)].position.z += 0.11;
    const render::EffectsFrame frame = feed.update(cars, {}, kDt);
    points.insert(points.end(), frame.skids.begin(), frame.skids.end());
    for (const render::SmokePuffs& p : frame.smoke) {
      EXPECT_NEAR(p.position.x, 0.8f, 1e-5f) << "only the sliding tyre smokes";
      puffs += p.count;
    }
  }
  // A point where the slide began, then one every 0.3 m or more: every third frame (0.33 m), 10 in all.
  ASSERT_EQ(points.size(), 10u);
  for (const render::SkidPoint& p : points) {
    EXPECT_EQ(p.mark, points[0].mark) << "one continuous mark";
    EXPECT_FLOAT_EQ(p.position.x, 0.8f);
    EXPECT_FLOAT_EQ(p.position.y, 0.0f) << "on the ground";
    EXPECT_FLOAT_EQ(p.width, 0.24f);
  }
  // 5 m/s over the 3 m/s threshold: 20 puffs/s, for half a second.
  EXPECT_GE(puffs, 9);
  EXPECT_LE(puffs, 10);

  // It grips for a frame, then slides again: a new mark.
  cars[0].state.wheelSlip[2] = 1.0;
  EXPECT_TRUE(feed.update(cars, {}, kDt).skids.empty());
  cars[0].state.wheelSlip[2] = 8.0;
  const render::EffectsFrame again = feed.update(cars, {}, kDt);
  ASSERT_EQ(again.skids.size(), 1u);
  EXPECT_NE(again.skids[0].mark, points[0].mark);
}

TEST(EffectsFeed, RollingAirborneOrMissingTyresLeaveNoMarks) {
  EffectsFeed feed;
  std::vector<FeedCar> cars{carMoving({0.0, 0.0, 20.0})};
  cars[0].state.wheelSlip = {0.5, 2.9, 8.0, 8.0};  // rolling, just under the threshold, two sliding
  cars[0].state.wheelOnGround[2] = false;           // ...but one is in the air
  cars[0].damage.wheels[3].detached = true;         // ...and the other is gone
  for (int i = 0; i < 30; ++i) {
    for (int w = 0; w < 4; ++w) cars[0].state.wheels[size_t(w)].position.z += 0.33;
    const render::EffectsFrame frame = feed.update(cars, {}, kDt);
    EXPECT_TRUE(frame.skids.empty());
    EXPECT_TRUE(frame.smoke.empty());
  }
}

TEST(DamageDiagram, ZonesAreShareOfTheirDepthAndMissingWheelsShow) {
  physics::DamageState damage;
  damage.zone(physics::Zone::Front).depth[7] = 0.5;   // of 1.0 m
  damage.zone(physics::Zone::Left).depth[3] = 0.15;   // of 0.3 m
  damage.zone(physics::Zone::Roof).depth[0] = 0.45;   // past the 0.3 m roof zone, into the cabin
  damage.wheels[1].detached = true;                   // front right
  const render::DamageDiagram d = damageDiagram(damage, physics::CrashSettings{});
  EXPECT_FLOAT_EQ(d.crush[0], 0.5f);
  EXPECT_FLOAT_EQ(d.crush[1], 0.0f);
  EXPECT_FLOAT_EQ(d.crush[2], 0.5f);
  EXPECT_FLOAT_EQ(d.crush[3], 0.0f);
  EXPECT_FLOAT_EQ(d.crush[4], 1.0f) << "clamped";
  EXPECT_EQ(d.wheelMissing, (std::array<bool, 4>{false, true, false, false}));
}

// A pane throws shards once, in the frame its broken bit turns on, from where it sits on the car;
// nothing while it stays broken, again after a repair breaks it anew, and nothing from glass that
// was already broken when the feed first saw the car.
TEST(EffectsFeed, APaneThatShattersThrowsShardsOnceFromItsPlace) {
  using physics::Pane;
  using physics::paneBit;
  EffectsFeed feed;
  FeedCar car = carMoving({0.0, 0.0, 12.0});
  car.panes = paneSpots(physics::VehicleSettings{}, car.damage);
  std::vector<FeedCar> cars{car};
  EXPECT_TRUE(feed.update(cars, {}, kDt).shards.empty()) << "all glass whole";
  cars[0].damage.crackedPanes = cars[0].damage.brokenPanes = paneBit(Pane::HeadlightLeft) | paneBit(Pane::Windscreen);
  const render::EffectsFrame frame = feed.update(cars, {}, kDt);
  ASSERT_EQ(frame.shards.size(), 2u);
  const render::ShardBurst &lamp = frame.shards[0], &windscreen = frame.shards[1];
  const physics::VehicleSettings defaults;
  EXPECT_GT(lamp.centre.x, 0.3f) << "the left headlight is on the car's left (+x)";
  EXPECT_NEAR(lamp.centre.z, float(defaults.chassisHalfExtents.z), 1e-4f) << "at the front, uncrushed";
  EXPECT_GT(windscreen.centre.y, lamp.centre.y + 0.3f) << "the windscreen is up on the cabin";
  EXPECT_LT(windscreen.centre.z, lamp.centre.z - 0.5f);
  EXPECT_GE(lamp.count, 12);
  EXPECT_LE(windscreen.count, 70);
  EXPECT_GT(windscreen.count, lamp.count) << "a bigger pane, more shards";
  EXPECT_GT(windscreen.velocity.z, 12.0f) << "thrown out of the pane on top of the car's speed";
  EXPECT_TRUE(feed.update(cars, {}, kDt).shards.empty()) << "still broken: nothing new";
  cars[0].damage = {};  // repaired
  EXPECT_TRUE(feed.update(cars, {}, kDt).shards.empty());
  cars[0].damage.crackedPanes = cars[0].damage.brokenPanes = paneBit(Pane::TaillightRight);
  const render::EffectsFrame again = feed.update(cars, {}, kDt);
  ASSERT_EQ(again.shards.size(), 1u);
  EXPECT_LT(again.shards[0].centre.z, 0.0f) << "a tail-light, at the back";
  EXPECT_GT(again.shards[0].colour.r, 2.0f * again.shards[0].colour.g) << "red lens";
  EffectsFeed late;
  EXPECT_TRUE(late.update(cars, {}, kDt).shards.empty()) << "broken before the feed first saw it";
}

// Where the crush has pushed the front in, the headlights' shards come from the crushed face.
TEST(EffectsFeed, LampShardsComeFromTheCrushedFace) {
  const physics::VehicleSettings defaults;
  physics::DamageState damage;
  physics::ZoneCrush& front = damage.zones[size_t(physics::Zone::Front)];
  front.spanLow = -defaults.chassisHalfExtents.x, front.spanHigh = defaults.chassisHalfExtents.x;
  front.depth.fill(0.4);
  const auto spots = paneSpots(defaults, damage);
  EXPECT_NEAR(spots[size_t(physics::Pane::HeadlightRight)].centre.z, defaults.chassisHalfExtents.z - 0.4, 1e-9);
  EXPECT_NEAR(spots[size_t(physics::Pane::TaillightRight)].centre.z, -defaults.chassisHalfExtents.z, 1e-9) << "the rear is whole";
}

// A network player has no physics: what it knows of a car is the snapshot's pose and the damage the
// server's messages bring. Fed that, a 30 m/s head-on (which breaks both windscreens and headlights)
// throws the same shards as the feed of the simulating process, in the same frames, from the same
// places; a player that joins with the glass already broken (a full state) throws none for it.
TEST(EffectsFeed, ANetworkPlayerThrowsTheShardsOfTheGlassItsDamageMessagesBreak) {
  game::ScenarioSettings settings;
  settings.kind = game::ScenarioKind::Headon;
  settings.seed = 4;
  game::Session race(settings), scene(settings);  // the scene is the player's: never stepped
  const int cars = race.world().carCount();
  EffectsFeed local, player, joiner;
  std::vector<physics::DamageState> received(static_cast<size_t>(cars));
  uint32_t everBroken = 0;
  size_t bursts = 0;
  auto shardsOf = [](const render::EffectsFrame& frame) {
    long n = 0;
    for (const render::ShardBurst& burst : frame.shards) n += burst.count;
    return n;
  };
  for (int frame = 0; frame < 240; ++frame) {
    race.advance(kDt);
    net::Damage message;
    message.sequence = uint32_t(frame + 1);
    for (int c = 0; c < cars; ++c) message.cars.push_back({c, net::roundedForWire(race.world().damage(c))});
    const net::Decoded decoded = net::decode(net::encode(message));
    ASSERT_TRUE(decoded.ok()) << decoded.error;
    std::vector<physics::VehicleState> states;
    for (const net::DamageEntry& entry : std::get<net::Damage>(std::get<net::Message>(decoded.message)).cars) {
      received[size_t(entry.car)] = entry.state;
      states.push_back(net::vehicleStateOf(net::snapshotOf(race.world().car(entry.car))));
    }
    const render::EffectsFrame mine = local.update(feedCars(race.world()), {}, kDt);
    const render::EffectsFrame theirs = player.update(feedCars(scene.world(), states, received), {}, kDt);
    ASSERT_EQ(theirs.shards.size(), mine.shards.size()) << "frame " << frame;
    EXPECT_EQ(shardsOf(theirs), shardsOf(mine)) << "frame " << frame;
    for (size_t b = 0; b < mine.shards.size(); ++b) {
      EXPECT_LT(glm::length(theirs.shards[b].centre - mine.shards[b].centre), 1e-3f) << "frame " << frame;
      EXPECT_EQ(theirs.shards[b].colour, mine.shards[b].colour);
    }
    bursts += mine.shards.size();
    for (int c = 0; c < cars; ++c) everBroken |= received[size_t(c)].brokenPanes;
  }
  EXPECT_TRUE(everBroken & physics::paneBit(physics::Pane::Windscreen));
  EXPECT_GE(bursts, 4u) << "both windscreens and at least a headlight each";
  // Joined after the crash: its first damage is the full state, the glass already broken.
  std::vector<physics::VehicleState> states;
  for (int c = 0; c < cars; ++c) states.push_back(race.world().car(c));
  std::vector<FeedCar> whole = feedCars(scene.world(), states, std::vector<physics::DamageState>(size_t(cars)));
  EXPECT_TRUE(joiner.update(whole, {}, kDt).shards.empty()) << "nothing broken yet";
  whole = feedCars(scene.world(), states, received);
  for (int c = 0; c < cars; ++c) whole[size_t(c)].brokenUnseen = received[size_t(c)].brokenPanes;
  EXPECT_TRUE(joiner.update(whole, {}, kDt).shards.empty()) << "broken before it joined";
  int whole0 = 0;
  while (whole0 < physics::kPanes && (whole[0].damage.brokenPanes & physics::paneBit(physics::Pane(whole0)))) ++whole0;
  ASSERT_LT(whole0, physics::kPanes) << "a head-on leaves some glass whole";
  whole[0].damage.brokenPanes |= physics::paneBit(physics::Pane(whole0));
  ASSERT_EQ(joiner.update(whole, {}, kDt).shards.size(), 1u) << "breaking in its sight";
  EXPECT_THROW(feedCars(scene.world(), states, std::vector<physics::DamageState>(1)), std::invalid_argument);
}

TEST(EffectsFeed, NonsenseSettingsAreRefused) {
  EffectsFeedSettings s;
  s.markSpacing = 0.0;
  EXPECT_THROW(EffectsFeed{s}, std::invalid_argument);
  s = {};
  s.fullMarkSlip = s.skidSlip;
  EXPECT_THROW(EffectsFeed{s}, std::invalid_argument);
  s = {};
  s.maxShardsPerPane = s.minShardsPerPane - 1;
  EXPECT_THROW(EffectsFeed{s}, std::invalid_argument);
}

}  // namespace
}  // namespace crumple::app
