// The game's command line (docs/CONTRACT.md): every bad value is a one-line error naming its option;
// good ones land in the right fields; the defaults are the documented ones.
#include "crumple/app/options.hpp"
#include "crumple/vocab.hpp"

#include <gtest/gtest.h>

#include <sched.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace crumple::app {
namespace {

struct BadCase {
  std::vector<std::string> args;
  std::string option;  // the option the message must name
};

std::ostream& operator<<(std::ostream& out, const BadCase& c) {
  for (const std::string& a : c.args) out << a << ' ';
  return out;
}

class BadOption : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadOption, FailsWithOneLineNamingTheOption) {
  const ParseResult result = parseOptions(GetParam().args);
  ASSERT_FALSE(result.error.empty()) << "accepted";
  EXPECT_EQ(result.error.find('\n'), std::string::npos) << result.error;
  EXPECT_EQ(result.error.rfind(GetParam().option, 0), 0u) << "message should start with the option: " << result.error;
}

const std::string kMissingDir = "/nonexistent-crumple-dir/sub";

INSTANTIATE_TEST_SUITE_P(
    Options, BadOption,
    ::testing::Values(
        // Numbers: not a number, trailing junk, NaN, infinities, out of range, missing value.
        BadCase{{"--speed", "abc"}, "--speed"}, BadCase{{"--speed", "30x"}, "--speed"},
        BadCase{{"--speed", "nan"}, "--speed"}, BadCase{{"--speed", "NaN"}, "--speed"},
        BadCase{{"--speed", "inf"}, "--speed"}, BadCase{{"--speed", "-inf"}, "--speed"},
        BadCase{{"--speed", "0"}, "--speed"}, BadCase{{"--speed", "1e9"}, "--speed"},
        BadCase{{"--speed", ""}, "--speed"}, BadCase{{"--speed"}, "--speed"},
        BadCase{{"--speed", "--headless"}, "--speed"},
        BadCase{{"--k", "0"}, "--k"}, BadCase{{"--k", "-0.5"}, "--k"}, BadCase{{"--k", "nan"}, "--k"},
        BadCase{{"--k", "0.7.1"}, "--k"}, BadCase{{"--k"}, "--k"},
        BadCase{{"--frames", "-3"}, "--frames"}, BadCase{{"--frames", "0"}, "--frames"},
        BadCase{{"--frames", "1.5"}, "--frames"}, BadCase{{"--frames", "10x"}, "--frames"},
        BadCase{{"--frames", "99999999999999999999"}, "--frames"}, BadCase{{"--frames"}, "--frames"},
        BadCase{{"--opponents", "16"}, "--opponents"}, BadCase{{"--opponents", "-1"}, "--opponents"},
        BadCase{{"--opponents", "two"}, "--opponents"},
        BadCase{{"--laps", "0"}, "--laps"}, BadCase{{"--laps", "3.0"}, "--laps"}, BadCase{{"--laps", "0x3"}, "--laps"},
        BadCase{{"--seed", "-1"}, "--seed"}, BadCase{{"--seed", "4294967296"}, "--seed"}, BadCase{{"--seed", "s"}, "--seed"},
        BadCase{{"--width", "100"}, "--width"}, BadCase{{"--height", "abc"}, "--height"},
        // --tolerance: three positive numbers, nothing more or less.
        BadCase{{"--tolerance", "0.1,0.4"}, "--tolerance"}, BadCase{{"--tolerance", "0.1,0.4,0.15,0.2"}, "--tolerance"},
        BadCase{{"--tolerance", "0.1,0.4,"}, "--tolerance"}, BadCase{{"--tolerance", "0.1,,0.15"}, "--tolerance"},
        BadCase{{"--tolerance", "0.1,nan,0.15"}, "--tolerance"}, BadCase{{"--tolerance", "0.1,0.4,inf"}, "--tolerance"},
        BadCase{{"--tolerance", "0.1,-0.4,0.15"}, "--tolerance"}, BadCase{{"--tolerance", "0.1,0,0.15"}, "--tolerance"},
        BadCase{{"--tolerance", "1,2"}, "--tolerance"}, BadCase{{"--tolerance", ""}, "--tolerance"},
        BadCase{{"--tolerance", "0.1 0.4 0.15"}, "--tolerance"}, BadCase{{"--tolerance"}, "--tolerance"},
        // Choices.
        BadCase{{"--mode", "fancy"}, "--mode"}, BadCase{{"--mode", "Smooth"}, "--mode"},
        BadCase{{"--scenario", "drag"}, "--scenario"}, BadCase{{"--scenario"}, "--scenario"},
        BadCase{{"--camera", "top"}, "--camera"}, BadCase{{"--warp", "fast"}, "--warp"},
        BadCase{{"--follow", "-1"}, "--follow"}, BadCase{{"--follow", "first"}, "--follow"},
        // Output files: extension, existing directory, not with --headless.
        BadCase{{"--screenshot", "shot.jpg"}, "--screenshot"}, BadCase{{"--screenshot", "shot"}, "--screenshot"},
        BadCase{{"--report", "r.txt"}, "--report"}, BadCase{{"--report", "r.json.bak"}, "--report"},
        BadCase{{"--report", kMissingDir + "/r.json"}, "--report"},
        BadCase{{"--screenshot", kMissingDir + "/s.png"}, "--screenshot"},
        BadCase{{"--frame-times", "t.json"}, "--frame-times"}, BadCase{{"--report", ""}, "--report"},
        BadCase{{"--screenshot", "s.png", "--headless"}, "--screenshot"},
        BadCase{{"--headless", "--screenshot", "s.png"}, "--screenshot"},
        // The game's: difficulty, livery, sound, replays, the menu.
        BadCase{{"--difficulty", "insane"}, "--difficulty"}, BadCase{{"--colour", "mauve"}, "--colour"},
        BadCase{{"--audio-out", "mix.mp3"}, "--audio-out"}, BadCase{{"--audio-out", kMissingDir + "/a.wav"}, "--audio-out"},
        BadCase{{"--audio-channels", "3"}, "--audio-channels"}, BadCase{{"--record", kMissingDir + "/r.replay"}, "--record"},
        BadCase{{"--replay", ""}, "--replay"}, BadCase{{"--record", "a.replay", "--replay", "b.replay"}, "--record"},
        BadCase{{"--menu", "--headless"}, "--menu"},
        // Unknown options, and a stray value.
        BadCase{{"--bogus"}, "--bogus"}, BadCase{{"--speed=30"}, "--speed=30"}, BadCase{{"30"}, "30"},
        BadCase{{"--headless", "--frames", "10", "--nodeform"}, "--nodeform"},
        // Network races: HOST:PORT, players 1-8, the options of one side only.
        BadCase{{"--serve", "localhost"}, "--serve"}, BadCase{{"--serve", "localhost:0"}, "--serve"},
        BadCase{{"--join", ":4000"}, "--join"}, BadCase{{"--join", "host:port"}, "--join"},
        BadCase{{"--serve", "h:4000", "--clients", "0"}, "--clients"}, BadCase{{"--serve", "h:4000", "--clients", "9"}, "--clients"},
        BadCase{{"--serve", "h:4000", "--wait", "0"}, "--wait"}, BadCase{{"--clients", "2"}, "--clients"},
        BadCase{{"--join", "h:4000", "--wait", "5"}, "--wait"}, BadCase{{"--serve", "h:1", "--join", "h:2"}, "--join"},
        BadCase{{"--join", "h:4000", "--scenario", "race"}, "--scenario"},
        BadCase{{"--join", "h:4000", "--warp", "naive"}, "--warp"}, BadCase{{"--join", "h:4000", "--mode", "smooth"}, "--mode"},
        BadCase{{"--join", "h:4000", "--no-deform"}, "--no-deform"},
        // Benchmark plumbing: two different open descriptors; a CPU this process may use.
        BadCase{{"--turns", "1"}, "--turns"}, BadCase{{"--turns", "1,1"}, "--turns"},
        BadCase{{"--turns", "1,x"}, "--turns"}, BadCase{{"--turns", "1,1000"}, "--turns"},
        BadCase{{"--turns", "-1,2"}, "--turns"}, BadCase{{"--cpu", "-1"}, "--cpu"},
        BadCase{{"--cpu", std::to_string(CPU_SETSIZE - 1)}, "--cpu"}, BadCase{{"--cpu", "one"}, "--cpu"}));

TEST(Options, TurnsTakeOpenDescriptorsAndCpuAnAllowedOne) {
  int ends[2];
  ASSERT_EQ(pipe(ends), 0);
  const ParseResult turns = parseOptions({"--turns", std::to_string(ends[0]) + "," + std::to_string(ends[1]), "--cpu", "0"});
  EXPECT_EQ(turns.error, "");
  ASSERT_TRUE(turns.options.turns);
  EXPECT_EQ(turns.options.turns->first, ends[0]);
  EXPECT_EQ(turns.options.turns->second, ends[1]);
  EXPECT_EQ(turns.options.cpu, 0);
  close(ends[1]);  // a closed descriptor is refused by its number
  const ParseResult closed = parseOptions({"--turns", std::to_string(ends[0]) + "," + std::to_string(ends[1])});
  EXPECT_EQ(closed.error, "--turns: descriptor " + std::to_string(ends[1]) + " is not open");
  close(ends[0]);
}

TEST(Options, NetworkRaceOptionsLandInTheirFields) {
  const ParseResult serve = parseOptions({"--serve", "0.0.0.0:4000", "--clients", "8", "--wait", "2.5", "--scenario", "pileup"});
  ASSERT_TRUE(serve.error.empty()) << serve.error;
  EXPECT_EQ(serve.options.serve, "0.0.0.0:4000");
  EXPECT_EQ(serve.options.clients, 8);
  EXPECT_EQ(serve.options.wait, 2.5);
  EXPECT_TRUE(serve.options.join.empty());
  const ParseResult join = parseOptions({"--join", "192.168.1.20:65535"});
  ASSERT_TRUE(join.error.empty()) << join.error;
  EXPECT_EQ(join.options.join, "192.168.1.20:65535");
  EXPECT_EQ(join.options.clients, 1);   // the defaults: one player, a minute's wait
  EXPECT_EQ(join.options.wait, 60.0);
}

TEST(Options, DefaultsMatchTheDesign) {
  const ParseResult result = parseOptions({});
  ASSERT_EQ(result.error, "");
  const Options& o = result.options;
  EXPECT_FLOAT_EQ(o.warp.tolerance.x, 0.10f);
  EXPECT_FLOAT_EQ(o.warp.tolerance.y, 0.40f);
  EXPECT_FLOAT_EQ(o.warp.tolerance.z, 0.15f);
  EXPECT_FLOAT_EQ(o.warp.k, 0.7f);
  EXPECT_EQ(o.warp.mode, warp::Mode::Smooth);
  EXPECT_TRUE(o.deform);
  EXPECT_EQ(o.warpPath, WarpPath::Indexed);
  EXPECT_EQ(o.scenario.kind, game::ScenarioKind::Race);
  EXPECT_FALSE(o.scenarioGiven);
  EXPECT_DOUBLE_EQ(o.scenario.speed, 30.0);
  EXPECT_EQ(o.scenario.laps, 3);
  EXPECT_EQ(o.scenario.seed, 1u);
  EXPECT_EQ(o.scenario.opponents, -1) << "the scenario's own default (3 in a race)";
  EXPECT_EQ(o.frames, -1);
  EXPECT_FALSE(o.headless);
  EXPECT_TRUE(o.screenshotPath.empty());
  EXPECT_TRUE(o.reportPath.empty());
  EXPECT_FALSE(o.camera.has_value());
  EXPECT_EQ(o.carPath, defaultCarPath());
  EXPECT_TRUE(std::filesystem::exists(defaultCarPath())) << defaultCarPath();
}

TEST(Options, EveryOptionLandsInItsField) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const ParseResult result = parseOptions({"--car", "some/car.gltf", "--scenario", "headon", "--speed", "42.5",
                                           "--opponents", "5", "--laps", "7", "--seed", "4294967295", "--no-deform",
                                           "--no-effects", "--mode", "paper", "--tolerance", "0.2,0.5,1e-1", "--k", "1.5", "--warp",
                                           "naive", "--frames", "240", "--headless", "--report", dir + "/r.json",
                                           "--frame-times", dir + "/t.csv", "--camera", "orbit", "--width", "640",
                                           "--height", "480", "--no-vsync", "--follow", "2"});
  ASSERT_EQ(result.error, "");
  const Options& o = result.options;
  EXPECT_EQ(o.carPath, "some/car.gltf");
  EXPECT_EQ(o.scenario.kind, game::ScenarioKind::Headon);
  EXPECT_TRUE(o.scenarioGiven);
  EXPECT_DOUBLE_EQ(o.scenario.speed, 42.5);
  EXPECT_EQ(o.scenario.opponents, 5);
  EXPECT_EQ(o.scenario.laps, 7);
  EXPECT_EQ(o.scenario.seed, 4294967295u);
  EXPECT_FALSE(o.deform);
  EXPECT_FALSE(o.effects);
  EXPECT_EQ(o.warp.mode, warp::Mode::Paper);
  EXPECT_FLOAT_EQ(o.warp.tolerance.x, 0.2f);
  EXPECT_FLOAT_EQ(o.warp.tolerance.y, 0.5f);
  EXPECT_FLOAT_EQ(o.warp.tolerance.z, 0.1f);
  EXPECT_FLOAT_EQ(o.warp.k, 1.5f);
  EXPECT_EQ(o.warpPath, WarpPath::Naive);
  EXPECT_EQ(o.frames, 240);
  EXPECT_TRUE(o.headless);
  EXPECT_EQ(o.reportPath, dir + "/r.json");
  EXPECT_EQ(o.follow, 2);
  EXPECT_EQ(o.frameTimesPath, dir + "/t.csv");
  EXPECT_EQ(o.camera, CameraMode::Orbit);
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, 480);
  EXPECT_FALSE(o.vsync);
}

TEST(Options, ThePullTestHitsItsPostAtASpeedThatBendsTheWheelUnlessToldOtherwise) {
  EXPECT_DOUBLE_EQ(parseOptions({"--scenario", "pull"}).options.scenario.speed, 23.0);
  EXPECT_DOUBLE_EQ(parseOptions({"--scenario", "pull"}).options.scenario.speed, game::defaultSpeed(game::ScenarioKind::Pull));
  EXPECT_DOUBLE_EQ(parseOptions({"--scenario", "pull", "--speed", "30"}).options.scenario.speed, 30.0);
  EXPECT_DOUBLE_EQ(parseOptions({"--speed", "0", "--scenario", "pull"}).options.scenario.speed, 0.0);
  EXPECT_DOUBLE_EQ(parseOptions({"--scenario", "wall"}).options.scenario.speed, 30.0);
  EXPECT_FALSE(parseOptions({"--scenario", "pull"}).options.speedGiven);
  EXPECT_TRUE(parseOptions({"--speed", "12"}).options.speedGiven);
}

TEST(Options, WindowedRunWithScreenshotAndEveryScenario) {
  ParseResult result = parseOptions({"--screenshot", "shot.png", "--frames", "1"});
  ASSERT_EQ(result.error, "");
  EXPECT_EQ(result.options.screenshotPath, "shot.png");
  for (const char* name : {"race", "headon", "pileup", "wall", "tbone", "rear"}) {
    result = parseOptions({"--scenario", name});
    ASSERT_EQ(result.error, "") << name;
    EXPECT_STREQ(game::scenarioName(result.options.scenario.kind), name);
  }
  result = parseOptions({"--help"});
  EXPECT_EQ(result.error, "");
  EXPECT_TRUE(result.options.help);
}

// Every scenario the vocabulary names is parsed by --scenario and printed back by scenarioName
// under the same name; --help and the parser's refusal list all of them, in the table's order.
TEST(Options, EveryScenarioNameRoundTripsThroughTheParserAndThePrinter) {
  std::string listed;
  for (const vocab::ScenarioKind kind : vocab::kScenarioNames.all()) {
    const std::string name = vocab::kScenarioNames[kind];
    const ParseResult result = parseOptions({"--scenario", name});
    ASSERT_EQ(result.error, "") << name;
    EXPECT_EQ(result.options.scenario.kind, kind) << name;
    EXPECT_TRUE(result.options.scenarioGiven) << name;
    EXPECT_EQ(game::scenarioName(result.options.scenario.kind), name);
    EXPECT_EQ(game::parseScenarioKind(game::scenarioName(kind)), kind) << name;
    listed += (listed.empty() ? "" : "|") + name;
  }
  EXPECT_EQ(listed, "race|headon|pileup|wall|tbone|rear|pull|arena|swipe|derby");
  EXPECT_NE(usage().find("  --scenario " + listed + "   "), std::string::npos) << usage();
  EXPECT_EQ(parseOptions({"--scenario", "Race"}).error, "--scenario: expected " + listed + ", got 'Race'");
  EXPECT_STREQ(game::scenarioName(vocab::ScenarioKind(vocab::kScenarioNames.size())), "?");
}

TEST(Options, GameOptionsLandAndDecideTheMenu) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  ParseResult result = parseOptions({"--difficulty", "hard", "--colour", "lime", "--mute", "--audio-out", dir + "/a.wav",
                                     "--audio-channels", "1", "--record", dir + "/r.replay", "--reset-settings"});
  ASSERT_EQ(result.error, "");
  const Options& o = result.options;
  EXPECT_EQ(o.scenario.aiSkill, game::kHardAiSkill);
  EXPECT_STREQ(difficultyName(o.scenario.aiSkill), "hard");
  EXPECT_EQ(o.colour, "lime");
  EXPECT_TRUE(o.mute);
  EXPECT_EQ(o.audioOutPath, dir + "/a.wav");
  EXPECT_EQ(o.audioChannels, 1);
  EXPECT_EQ(o.recordPath, dir + "/r.replay");
  EXPECT_TRUE(o.resetSettings);
  EXPECT_TRUE(o.showsMenu()) << "none of these starts a run by itself";
  for (const std::vector<std::string>& skip : {std::vector<std::string>{"--scenario", "race"}, {"--frames", "10"},
                                               {"--headless"}, {"--replay", "x.replay"}}) {
    result = parseOptions(skip);
    ASSERT_EQ(result.error, "") << skip[0];
    EXPECT_FALSE(result.options.showsMenu()) << skip[0];
    std::vector<std::string> forced = skip;
    forced.push_back("--menu");
    result = parseOptions(forced);
    if (skip[0] != "--headless") {  // --menu --headless is refused (above)
      EXPECT_TRUE(result.options.showsMenu()) << skip[0] << " --menu";
    }
  }
}

TEST(Options, LaterValueOfARepeatedOptionWins) {
  const ParseResult result = parseOptions({"--speed", "20", "--speed", "50"});
  ASSERT_EQ(result.error, "");
  EXPECT_DOUBLE_EQ(result.options.scenario.speed, 50.0);
}

TEST(Options, UsageListsEveryContractOption) {
  const std::string text = usage();
  for (const char* option : {"--car", "--scenario", "--speed", "--opponents", "--laps", "--seed", "--no-deform", "--mode",
                             "--tolerance", "--k", "--frames", "--headless", "--screenshot", "--report", "--no-effects",
                             "--shadows", "--menu",
                             "--mute", "--audio-out", "--record", "--replay", "--reset-settings", "--difficulty", "--colour"})
    EXPECT_NE(text.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace crumple::app
