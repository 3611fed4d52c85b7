// Body parts that tear off: the defaults, the thresholds in real crashes, the debris bodies (bounded,
// cleared, in the hash) and repair.
#include "crumple/physics/parts.hpp"
#include "crumple/physics/world.hpp"
#include "wall_crash.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>

namespace crumple::physics {
namespace {

constexpr std::array<PartKind, kPartKinds> kEveryPart{PartKind::FrontBumper,   PartKind::RearBumper,     PartKind::Bonnet,
                                                      PartKind::Boot,          PartKind::DoorFrontLeft,  PartKind::DoorFrontRight,
                                                      PartKind::DoorRearLeft,  PartKind::DoorRearRight,  PartKind::MirrorLeft,
                                                      PartKind::MirrorRight};

VehicleSettings carWithEveryPart() {
  VehicleSettings car;
  car.parts = defaultParts(car, kEveryPart);
  return car;
}

TEST(Parts, NamesAreTheModelsNodeNames) {
  EXPECT_STREQ(partName(PartKind::Bonnet), "hood");
  EXPECT_EQ(partNamed("Front_Bumper"), PartKind::FrontBumper);
  EXPECT_EQ(partNamed("door_rl"), PartKind::DoorRearLeft);
  EXPECT_EQ(partNamed("wheel_fl"), std::nullopt);
  EXPECT_EQ(partNamed("front_bumper_1"), std::nullopt);
  for (PartKind kind : kEveryPart) EXPECT_EQ(partNamed(partName(kind)), kind);
}

TEST(Parts, DefaultsFitTheBodyAndScaleWithIt) {
  const VehicleSettings car;
  const std::vector<PartSettings> parts = defaultParts(car, kEveryPart);
  ASSERT_EQ(parts.size(), kEveryPart.size());
  const auto find = [&parts](PartKind kind) { return *std::find_if(parts.begin(), parts.end(), [kind](const PartSettings& p) { return p.kind == kind; }); };
  EXPECT_NEAR(find(PartKind::FrontBumper).detachCrush, 0.35, 1e-12);
  EXPECT_NEAR(find(PartKind::Bonnet).detachCrush, 0.60, 1e-12);
  EXPECT_NEAR(find(PartKind::DoorFrontLeft).detachCrush, 0.25, 1e-12);
  EXPECT_NEAR(find(PartKind::MirrorRight).detachCrush, 0.05, 1e-12);
  EXPECT_EQ(find(PartKind::DoorRearRight).zone, Zone::Right);
  EXPECT_EQ(find(PartKind::Boot).zone, Zone::Rear);
  for (const PartSettings& p : parts) {
    EXPECT_NO_THROW(validate(p)) << partName(p.kind);
    // Every box lies on the body: within the lower box, mirrors on its top.
    const glm::dvec3 far = glm::abs(p.offset) + p.halfExtents;
    EXPECT_LE(far.x, car.chassisHalfExtents.x + 1e-9) << partName(p.kind);
    EXPECT_LE(far.z, car.chassisHalfExtents.z + 1e-9) << partName(p.kind);
  }
  VehicleSettings bigger = car;
  bigger.chassisHalfExtents *= 1.25;
  bigger.cabinHalfExtents *= 1.25;
  bigger.cabinOffset *= 1.25;
  const PartSettings door = defaultParts(car, std::array{PartKind::DoorFrontLeft})[0];
  const PartSettings biggerDoor = defaultParts(bigger, std::array{PartKind::DoorFrontLeft})[0];
  EXPECT_NEAR(biggerDoor.halfExtents.z, 1.25 * door.halfExtents.z, 1e-9);
  EXPECT_NEAR(biggerDoor.offset.x, 1.25 * door.offset.x, 1e-9);
  VehicleSettings twice = car;
  twice.parts = defaultParts(car, std::array{PartKind::Boot, PartKind::Boot});
  EXPECT_THROW(World().addCar(twice, {0.0, 0.0, 0.0}, 0.0), std::invalid_argument) << "a kind at most once";
}

TEST(Parts, TearOffPastTheirThresholdAndNotBelow) {
  const VehicleSettings car = carWithEveryPart();
  // Full width into a wall: C = sqrt(m (v^2 - 1) / k) = 0.28 m at 8 m/s, 0.43 m at 12, 1.06 m at 30.
  const WallCrash knock(8.0, car), hit(12.0, car), smash(30.0, car);
  for (const WallCrash* crash : {&knock, &hit, &smash}) {
    const DamageState& d = crash->world.damage(0);
    for (const PartSettings& part : car.parts)
      EXPECT_EQ(crash->off(part.kind), crushUnder(part, d) > part.detachCrush) << partName(part.kind) << " at its threshold";
  }
  std::printf("[ measured ] wall 8/12/30 m/s: crush under the front bumper %.2f / %.2f / %.2f m, parts off %d / %d / %d\n",
              crushUnder(car.parts[0], knock.world.damage(0)), crushUnder(car.parts[0], hit.world.damage(0)),
              crushUnder(car.parts[0], smash.world.damage(0)), knock.world.damage(0).detachedParts,
              hit.world.damage(0).detachedParts, smash.world.damage(0).detachedParts);
  EXPECT_EQ(knock.world.damage(0).detachedParts, 0);
  for (const PartDebris& piece : knock.world.debris())
    EXPECT_TRUE(knock.world.damage(0).hangingPartMask & partBit(piece.kind)) << partName(piece.kind) << ": none off, loose ones hang";
  EXPECT_TRUE(hit.off(PartKind::FrontBumper));
  EXPECT_FALSE(hit.off(PartKind::Bonnet)) << "0.43 m does not reach the bonnet's 0.6 m";
  EXPECT_TRUE(smash.off(PartKind::FrontBumper));
  EXPECT_TRUE(smash.off(PartKind::Bonnet));
  for (PartKind untouched : {PartKind::RearBumper, PartKind::Boot, PartKind::DoorRearLeft, PartKind::DoorRearRight})
    EXPECT_FALSE(smash.off(untouched)) << partName(untouched);
  const DamageState& d = smash.world.damage(0);
  EXPECT_EQ(d.detachedParts, std::popcount(d.detachedPartMask));
}

TEST(Parts, TornOffPartIsADebrisBodyThatFallsToTheGround) {
  const WallCrash crash(12.0, carWithEveryPart());
  std::vector<PartDebris> debris = crash.world.debris();
  // The bonnet (0.43 m under it, past its 0.3 m) hangs on its hinge; the bumper lies loose.
  std::erase_if(debris, [&](const PartDebris& p) { return (crash.world.damage(0).hangingPartMask & partBit(p.kind)) != 0; });
  EXPECT_TRUE(crash.world.damage(0).hangingPartMask & partBit(PartKind::Bonnet));
  ASSERT_EQ(debris.size(), 1u);
  EXPECT_EQ(debris[0].car, 0);
  EXPECT_EQ(debris[0].kind, PartKind::FrontBumper);
  // It came off at the crushed front (pushed in by the crush under it) and lies between car and wall.
  EXPECT_LT(debris[0].localOffset.z, VehicleSettings().chassisHalfExtents.z);
  EXPECT_GT(debris[0].pose.position.z, crash.world.car(0).chassis.position.z);
  EXPECT_LT(debris[0].pose.position.z, 20.5);
  EXPECT_LT(debris[0].pose.position.y, 0.5) << "on the ground, not floating where the car was";
}

TEST(Parts, DebrisIsBoundedAndCleared) {
  VehicleSettings car = carWithEveryPart();
  WorldSettings one;
  one.maxDebris = 1;
  const WallCrash capped(30.0, car, one);
  EXPECT_GE(capped.world.damage(0).detachedParts, 2) << "bumper and bonnet came off";
  ASSERT_EQ(capped.world.debris().size(), 1u) << "only the newest piece stays";
  EXPECT_NE(capped.world.debris()[0].kind, PartKind::FrontBumper) << "the bumper came off first and was cleared first";
  car.crash.debrisLifetime = 3.0;
  WallCrash aged(30.0, car);
  EXPECT_FALSE(aged.world.debris().empty()) << "at most 1.5 s old";
  run(aged.world, 2.0);
  EXPECT_TRUE(aged.world.debris().empty());
  EXPECT_GE(aged.world.damage(0).detachedParts, 2) << "cleared from the track, still missing from the car";
}

TEST(Parts, DeterministicAndInTheHash) {
  const VehicleSettings car = carWithEveryPart();
  const WallCrash a(30.0, car), b(30.0, car);
  EXPECT_EQ(a.world.stateHash(), b.world.stateHash());
  ASSERT_EQ(a.world.debris().size(), b.world.debris().size());
  for (size_t i = 0; i < a.world.debris().size(); ++i) EXPECT_EQ(a.world.debris()[i].pose.position, b.world.debris()[i].pose.position);
  const WallCrash bare(30.0, VehicleSettings{});
  EXPECT_NE(a.world.stateHash(), bare.world.stateHash()) << "parts torn off and their debris are hashed state";
}

TEST(Parts, RepairPutsThemBack) {
  WallCrash crash(30.0, carWithEveryPart());
  ASSERT_GT(crash.world.damage(0).detachedParts, 0);
  const uint32_t revision = crash.world.damage(0).revision;
  crash.world.repairCar(0);
  EXPECT_EQ(crash.world.damage(0).detachedPartMask, 0u);
  EXPECT_EQ(crash.world.damage(0).detachedParts, 0);
  EXPECT_GT(crash.world.damage(0).revision, revision);
  EXPECT_TRUE(crash.world.debris().empty());
  run(crash.world, 0.5);
  EXPECT_EQ(crash.world.damage(0).detachedParts, 0) << "nothing comes off a repaired car at rest";
}

TEST(Parts, ACarWithoutPartsLosesNone) {
  const WallCrash crash(45.0, VehicleSettings{});
  EXPECT_GT(crash.world.damage(0).zone(Zone::Front).deepest(), 1.0);
  EXPECT_EQ(crash.world.damage(0).detachedParts, 0);
  EXPECT_EQ(crash.world.damage(0).detachedPartMask, 0u);
  EXPECT_TRUE(crash.world.debris().empty());
}

}  // namespace
}  // namespace crumple::physics
