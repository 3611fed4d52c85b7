// The derby through the game binary: it ends its own run with a winner and reports it.
#include "app/cli_fixture.hpp"

namespace crumple::cli {
namespace {

TEST_F(Cli, ADerbyEndsWithItsWinnerAndReportsTheSameWithoutDeformation) {
  const std::vector<std::string> derby = {"--scenario", "derby", "--opponents", "2", "--seed", "1", "--frames", "18000"};
  const json j = report(derby);
  ASSERT_TRUE(j.contains("derby")) << j.dump();
  const json& d = j["derby"];
  const int winner = d["winner"].get<int>();
  ASSERT_GE(winner, 0);
  ASSERT_LT(winner, 3);
  EXPECT_EQ(d["order"].size(), 2u);
  // The run ended with the derby, long before --frames ran out.
  EXPECT_LT(j["frames"].get<long>(), 18000);
  EXPECT_NEAR(j["sim_seconds"].get<double>(), d["duration_s"].get<double>(), 1.0 / 60.0 + 1e-9);
  for (size_t i = 0; i < j["cars"].size(); ++i) {
    const json& car = j["cars"][i];
    EXPECT_EQ(car["wrecked"].get<bool>(), int(i) != winner) << i;
    EXPECT_LE(car["wrecked_at_s"].get<double>(), d["duration_s"].get<double>());
    EXPECT_GE(car["score"].get<double>(), car["damage_dealt_kj"].get<double>());
  }
  const json plain = report({"--frames", "1"}, "race.json");
  EXPECT_FALSE(plain.contains("derby"));
  EXPECT_FALSE(plain["cars"][0].contains("score"));

  std::vector<std::string> noDeform = derby;
  noDeform.push_back("--no-deform");
  const json k = report(noDeform, "nodeform.json");
  EXPECT_EQ(k["derby"], d);
  EXPECT_EQ(k["state_hash"], j["state_hash"]);
  for (size_t i = 0; i < j["cars"].size(); ++i) EXPECT_EQ(k["cars"][i]["score"], j["cars"][i]["score"]);
}

TEST_F(Cli, AReplayedDerbyHasTheRecordedResultsAndBodies) {
  const std::string replay = (dir / "derby.replay").string();
  const json recorded = report({"--scenario", "derby", "--opponents", "2", "--seed", "1", "--frames", "18000", "--record", replay}, "rec.json");
  const json replayed = report({"--replay", replay}, "play.json");
  ASSERT_TRUE(recorded.contains("derby"));
  EXPECT_GE(recorded["derby"]["winner"].get<int>(), 0);
  EXPECT_EQ(replayed["derby"], recorded["derby"]);
  EXPECT_EQ(replayed["state_hash"], recorded["state_hash"]);
  ASSERT_EQ(replayed["cars"].size(), recorded["cars"].size());
  for (size_t i = 0; i < recorded["cars"].size(); ++i) {
    EXPECT_EQ(replayed["cars"][i]["body_hash"], recorded["cars"][i]["body_hash"]) << i;
    EXPECT_EQ(replayed["cars"][i]["score"], recorded["cars"][i]["score"]) << i;
  }
}

TEST_F(Cli, ADerbyNeedsAnOpponent) { expectRefused({"--scenario", "derby", "--opponents", "0"}, "opponent"); }

}  // namespace
}  // namespace crumple::cli
