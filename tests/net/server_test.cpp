// The server's side of a player, in one process: whose input drives the player's car, and who puts
// it back on its wheels when it lies on its roof.
#include "crumple/net/client.hpp"
#include "crumple/net/server.hpp"
#include "loopback.hpp"

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include <atomic>
#include <cmath>
#include <sstream>
#include <thread>

namespace {

using namespace crumple;

double uprightness(const physics::VehicleState& state) { return (state.chassis.rotation * glm::dvec3(0, 1, 0)).y; }

void turnOver(game::Session& session, int car) {
  physics::Pose upsideDown = session.world().car(car).chassis;
  upsideDown.position.y = 1.0;
  upsideDown.rotation = glm::angleAxis(M_PI, glm::dvec3(0, 0, 1)) * upsideDown.rotation;
  session.world().setCarPose(car, upsideDown);
}

// A headless player (no one at the wheel) drives its car with its input like any player, and the
// server puts its car back on its wheels as it does the AI's; a player at the wheel has the reset key.
TEST(Server, AHeadlessPlayersFlippedCarIsPutBackAndAPlayersIsNot) {
  game::ScenarioSettings scenario;
  scenario.opponents = 3;
  game::Session session(scenario);
  const net::Endpoint at{"127.0.0.1", net_test::freePort()};
  std::ostringstream log;
  net::Server server(session, at, net::Hello{1, 2, false}, net::ServerSettings{}, log);
  std::atomic<bool> joined{false};
  std::thread pump([&] {
    while (!joined) server.poll(10);
  });
  std::ostringstream clientLog;
  {
    // Each client returns once welcomed, and the server has given it its car before the Welcome.
    net::Client headless(at, net::Hello{1, 2, true}, net::ClientSettings{}, clientLog);
    net::Client attended(at, net::Hello{1, 2, false}, net::ClientSettings{}, clientLog);
    joined = true;
    pump.join();
    ASSERT_EQ(headless.welcome().car, 0) << log.str();
    ASSERT_EQ(attended.welcome().car, 1) << log.str();
  }
  EXPECT_TRUE(session.humanDriven(0));
  EXPECT_TRUE(session.unattended(0));
  EXPECT_TRUE(session.humanDriven(1));
  EXPECT_FALSE(session.unattended(1));
  EXPECT_NE(log.str().find("drives car 0 (" + session.carName(0) + "), no one at the wheel"), std::string::npos) << log.str();
  turnOver(session, 0);
  turnOver(session, 1);
  for (int i = 0; i < 6 * 120; ++i) session.step();
  EXPECT_EQ(session.flipResets(), 1);
  EXPECT_GT(uprightness(session.world().car(0)), 0.9);
  EXPECT_LT(uprightness(session.world().car(1)), 0.3);
}

}  // namespace
