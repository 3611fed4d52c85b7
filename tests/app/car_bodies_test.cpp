// Physics impact events -> warp impacts -> dented bodies, one body per car.
#include "crumple/app/car_bodies.hpp"
#include "crumple/game/session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace crumple::app {
namespace {

// A car's front face: a flat sheet at z = +2.1 (the chassis front) facing +Z, 1.8 m x 0.8 m.
warp::SurfaceMesh frontFace() {
  warp::SurfaceMesh mesh;
  constexpr int kColumns = 36, kRows = 16;
  for (int j = 0; j <= kRows; ++j)
    for (int i = 0; i <= kColumns; ++i) {
      mesh.positions.push_back({-0.9f + 1.8f * float(i) / kColumns, -0.4f + 0.8f * float(j) / kRows, 2.1f});
      mesh.normals.push_back({0.0f, 0.0f, 1.0f});
    }
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns; ++i) {
      const uint32_t a = uint32_t(j * (kColumns + 1) + i), b = a + 1, c = a + kColumns + 2, d = a + kColumns + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  return mesh;
}

// A frontal hit on car `car`: the front pushed back (-Z local), well above the dent threshold.
physics::ImpactEvent frontalHit(int car) {
  physics::ImpactEvent e;
  e.car = car;
  e.other = 1 - car;
  e.worldPoint = {10.0, 0.7, 20.0};     // deliberately unlike the local values:
  e.worldNormal = {1.0, 0.0, 0.0};      // the warp must use the car-local ones
  e.localPoint = {0.2, 0.05, 2.1};
  e.localNormal = {0.0, 0.0, -1.0};
  e.impulse = 9000.0;
  e.relativeSpeed = 15.0;
  return e;
}

bool atRest(const warp::DeformableBody& body) {
  for (size_t i = 0; i < body.vertexCount(); ++i)
    if (body.positions()[i] != body.restPositions()[i]) return false;
  return true;
}

class TwoCarBodies : public ::testing::Test {
 protected:
  TwoCarBodies() : bodies(frontFace(), 2, warp::WarpSettings{}) {}
  CarBodies bodies;
};

TEST(ToWarpImpact, UsesTheCarLocalPointAndNormalAndTheImpulse) {
  const physics::ImpactEvent e = frontalHit(0);
  const warp::Impact impact = toWarpImpact(e);
  EXPECT_EQ(impact.point, glm::vec3(0.2f, 0.05f, 2.1f));
  EXPECT_EQ(impact.direction, glm::vec3(0.0f, 0.0f, -1.0f));
  EXPECT_FLOAT_EQ(impact.impulse, 9000.0f);
}

TEST_F(TwoCarBodies, AnImpactDentsOnlyTheHitCarWhereItWasHit) {
  bodies.apply({frontalHit(1)}, false);
  EXPECT_TRUE(atRest(bodies.body(0)));
  const warp::DeformableBody& hit = bodies.body(1);
  EXPECT_GT(hit.maxDisplacement(), 0.0f);
  EXPECT_EQ(bodies.stats().impacts, 1);
  EXPECT_EQ(bodies.stats().verticesMoved, long(hit.movedVertexCount()));
  EXPECT_EQ(bodies.stats().rejected, 0);
  // Dented around the contact point, pushed back along -Z.
  EXPECT_NEAR(hit.dentCentroid().x, 0.2f, 0.05f);
  EXPECT_NEAR(hit.dentCentroid().z, 2.1f, 1e-4f);
  for (size_t i = 0; i < hit.vertexCount(); ++i) EXPECT_LE(hit.positions()[i].z, 2.1f + 1e-6f);
}

TEST_F(TwoCarBodies, BruteForceDentsTheSame) {
  CarBodies reference(frontFace(), 2, warp::WarpSettings{});
  bodies.apply({frontalHit(0)}, false);
  reference.apply({frontalHit(0)}, true);
  for (size_t i = 0; i < bodies.body(0).vertexCount(); ++i)
    ASSERT_EQ(bodies.body(0).positions()[i], reference.body(0).positions()[i]) << "vertex " << i;
}

TEST_F(TwoCarBodies, NonFiniteEventIsRejectedAndLeavesTheBodyUntouched) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  physics::ImpactEvent badPoint = frontalHit(0), badNormal = frontalHit(0), badImpulse = frontalHit(0);
  badPoint.localPoint.x = nan;
  badNormal.localNormal = {0.0, std::numeric_limits<double>::infinity(), 0.0};
  badImpulse.impulse = nan;
  bodies.apply({badPoint, badNormal, badImpulse}, false);
  EXPECT_EQ(bodies.stats().rejected, 3);
  EXPECT_EQ(bodies.stats().impacts, 0);
  EXPECT_TRUE(atRest(bodies.body(0)));
  EXPECT_TRUE(atRest(bodies.body(1)));
  EXPECT_TRUE(bodies.body(0).takeDirtyRanges().empty());
  // The body still takes a good impact afterwards.
  bodies.apply({frontalHit(0)}, false);
  EXPECT_EQ(bodies.stats().impacts, 1);
  EXPECT_GT(bodies.body(0).maxDisplacement(), 0.0f);
}

TEST_F(TwoCarBodies, EventForACarThatDoesNotExistIsIgnored) {
  bodies.apply({frontalHit(2), frontalHit(-1)}, false);
  EXPECT_EQ(bodies.stats().impacts, 0);
  EXPECT_TRUE(atRest(bodies.body(0)));
  EXPECT_TRUE(atRest(bodies.body(1)));
}

TEST_F(TwoCarBodies, RepairReturnsTheRestPose) {
  bodies.apply({frontalHit(0)}, false);
  ASSERT_FALSE(atRest(bodies.body(0)));
  bodies.repair(0);
  EXPECT_TRUE(atRest(bodies.body(0)));
  EXPECT_EQ(bodies.body(0).maxDisplacement(), 0.0f);
}

// A pile-up crushes several cars in the same frames; drawing them all at once (split between two
// threads) must give bit for bit the bodies that drawing them one by one gives.
TEST(CarBodiesDrawDamage, ManyCarsAtOnceDrawTheSameBodiesAsOneByOne) {
  game::ScenarioSettings pileup;
  pileup.kind = game::ScenarioKind::Pileup;
  game::Session session(pileup);
  const int cars = session.carCount();
  CarBodies together(frontFace(), cars, warp::WarpSettings{}), oneByOne(frontFace(), cars, warp::WarpSettings{});
  long redrawnInOneCall = 0;
  for (int frame = 0; frame < 240; ++frame) {
    session.step();
    const long before = together.stats().impacts;
    together.drawDamage(session.world(), false);
    redrawnInOneCall = std::max(redrawnInOneCall, together.stats().impacts - before);
    for (int car = 0; car < cars; ++car) oneByOne.drawDamage(car, session.world().damage(car), false);
  }
  EXPECT_GE(redrawnInOneCall, 2) << "no frame redrew two cars: the shared path was not exercised";
  EXPECT_EQ(together.stats().impacts, oneByOne.stats().impacts);
  EXPECT_GT(together.stats().verticesMoved, 0);
  EXPECT_EQ(together.stats().verticesMoved, oneByOne.stats().verticesMoved);
  for (int car = 0; car < cars; ++car) EXPECT_EQ(bodyHash(together.body(car)), bodyHash(oneByOne.body(car))) << "car " << car;
}

// The game hands a frame's redraws to a helper and simulates on while they run (beginDrawDamage,
// then finishDrawDamage before drawing): the bodies must be those that drawing at once gives, with
// no more redraws (a crush changed in frames in a row is drawn once for two), and a repair in
// between must wait for the redraws rather than race them.
TEST(CarBodiesDrawDamage, RedrawsHandedOverDrawTheSameBodiesWhileTheCallerSimulatesOn) {
  game::ScenarioSettings pileup;
  pileup.kind = game::ScenarioKind::Pileup;
  game::Session session(pileup), same(pileup);
  const int cars = session.carCount();
  CarBodies handedOver(frontFace(), cars, warp::WarpSettings{}), atOnce(frontFace(), cars, warp::WarpSettings{});
  // Each car's damage of frame 150, drawn again mid-flight (as a replay moment is) over the first
  // car whose crush grows after frame 210: the one-car draw must wait for that car's redraw.
  std::vector<physics::DamageState> earlier;
  int drawnOver = -1;
  for (int frame = 0; frame < 240; ++frame) {
    std::vector<uint32_t> revisions;
    for (int car = 0; car < cars; ++car) revisions.push_back(session.world().damage(car).revision);
    session.step();
    same.step();
    if (frame == 150)
      for (int car = 0; car < cars; ++car) earlier.push_back(session.world().damage(car));
    handedOver.beginDrawDamage(session.world(), false);
    for (int car = 0; frame > 210 && drawnOver < 0 && car < cars; ++car) {
      if (car == 2 || session.world().damage(car).revision == revisions[size_t(car)]) continue;
      drawnOver = car;
      handedOver.drawDamage(car, earlier[size_t(car)], false);
      atOnce.drawDamage(same.world(), false);
      atOnce.drawDamage(car, earlier[size_t(car)], false);
      EXPECT_EQ(bodyHash(handedOver.body(car)), bodyHash(atOnce.body(car))) << "car " << car;
    }
    if (frame == 200) {
      handedOver.repair(2);  // waits for the redraws in flight, as the player's repair key does
      session.world().repairCar(2);
      atOnce.drawDamage(same.world(), false);
      atOnce.repair(2);
      same.world().repairCar(2);
    }
    session.step();  // the next frame's physics, while the redraws of this one run
    same.step();
    handedOver.finishDrawDamage();
    atOnce.drawDamage(same.world(), false);
  }
  ASSERT_GE(drawnOver, 0) << "no crush grew after frame 210";
  handedOver.drawDamage(session.world(), false);  // the crush of the last frame, due in the next
  EXPECT_GT(handedOver.stats().verticesMoved, 0);
  EXPECT_LT(handedOver.stats().impacts, atOnce.stats().impacts);
  EXPECT_LE(handedOver.stats().lagFramesMax, 1) << "finished in the frame: one frame late at most";
  for (int car = 0; car < cars; ++car) EXPECT_EQ(bodyHash(handedOver.body(car)), bodyHash(atOnce.body(car))) << "car " << car;
}

// Headless, each frame hands its redraws over and the next frame's begin waits for them, a crush
// drawn a frame after it changed, with a repair now and then: at the end every body, positions and
// normals, is what a fresh body drawn once in full from the car's last damage gives, and no crush
// showed more than two frames late.
TEST(CarBodiesDrawDamage, RedrawsInFlightFrameAfterFrameEndAsAFreshFullRedraw) {
  game::ScenarioSettings pileup;
  pileup.kind = game::ScenarioKind::Pileup;
  game::Session session(pileup);
  const int cars = session.carCount();
  const warp::SurfaceMesh mesh = frontFace();
  CarBodies pipelined(mesh, cars, warp::WarpSettings{});
  for (int frame = 0; frame < 240; ++frame) {
    session.step();
    pipelined.beginDrawDamage(session.world(), false);
    if (frame % 70 == 69) {
      const int car = (frame / 70) % cars;
      session.world().repairCar(car);
      pipelined.repair(car);
    }
  }
  EXPECT_EQ(pipelined.stats().lagFramesMax, 2);
  pipelined.drawDamage(session.world(), false);  // what the last frames changed
  EXPECT_GT(pipelined.stats().redrawCpuMs, 0.0);
  for (int car = 0; car < cars; ++car) {
    warp::DeformableBody fresh(mesh, warp::WarpSettings{});
    fresh.applyCrushBruteForce(toWarpCrush(session.world().damage(car)));
    const warp::DeformableBody& drawn = pipelined.body(car);
    EXPECT_EQ(bodyHash(drawn), bodyHash(fresh)) << "car " << car;
    for (size_t v = 0; v < fresh.vertexCount(); ++v) ASSERT_EQ(drawn.normals()[v], fresh.normals()[v]) << "car " << car << " vertex " << v;
  }
}

}  // namespace
}  // namespace crumple::app
