// The game a person picks up, through the built binary: replays (--record/--replay), the sound it
// renders (--audio-out), the start menu (--menu), the saved settings and the warning of a machine
// without sound. Checked against numbers derived here, not against the game's own figures.
#include "cli_fixture.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/options.hpp"
#include "crumple/app/replay.hpp"
#include "crumple/audio/wav.hpp"
#include "crumple/game/session.hpp"

#include <stb_image.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace crumple::cli;
namespace app = crumple::app;

void expectOneLine(const Outcome& r, const std::string& what) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << "stderr should name " << what << ": " << r.err;
}

void expectSameRun(const json& recorded, const json& replayed) {
  EXPECT_EQ(recorded.at("state_hash"), replayed.at("state_hash"));
  EXPECT_EQ(recorded.at("frames"), replayed.at("frames"));
  EXPECT_EQ(recorded.at("sim_seconds"), replayed.at("sim_seconds"));
  ASSERT_EQ(recorded.at("cars").size(), replayed.at("cars").size());
  for (size_t i = 0; i < recorded["cars"].size(); ++i) {
    EXPECT_EQ(recorded["cars"][i].at("max_displacement"), replayed["cars"][i].at("max_displacement")) << "car " << i;
    EXPECT_EQ(recorded["cars"][i].at("crush"), replayed["cars"][i].at("crush")) << "car " << i;
  }
}

TEST_F(Cli, RecordedRunsReplayToTheSameHashAndDents) {
  for (const std::vector<std::string>& setUp : {std::vector<std::string>{"--scenario", "headon", "--speed", "30", "--frames", "240"},
                                                std::vector<std::string>{"--opponents", "2", "--frames", "300", "--seed", "7"}}) {
    const std::string file = (dir / "run.replay").string();
    std::vector<std::string> record = setUp;
    record.insert(record.end(), {"--record", file});
    const json recorded = report(record, "recorded.json");
    // Nothing but the file: scenario, seed, opponents and length come from it.
    const json replayed = report({"--replay", file}, "replayed.json");
    expectSameRun(recorded, replayed);
    if (setUp[1] == "headon") {
      EXPECT_GT(replayed["cars"][0]["max_displacement"].get<double>(), 0.05) << "the crash dented";
    }
  }
}

// The player's inputs and actions are what a replay adds to a scripted run: steering, throttle and a
// reset stepped by hand on a session here must give the hash the binary gets from the same file.
TEST_F(Cli, ReplayedPlayerInputsGiveTheHashOfTheSameInputsSteppedByHand) {
  const app::PreparedCar car = app::prepareCar(app::defaultCarPath(), {});
  crumple::game::ScenarioSettings settings;
  settings.opponents = 1;
  // The field the game gives a race: the built-in styles, before the player's car is fitted.
  for (const std::string& path : app::fieldCarPaths())
    settings.fieldVehicles.push_back(app::vehicleSettingsFor(app::prepareCar(path, {}), settings.vehicle));
  settings.vehicle = app::vehicleSettingsFor(car, settings.vehicle);
  crumple::game::Session session(settings);
  session.setPlayerControl(true);
  app::Replay replay;
  replay.opponents = 1;
  replay.carPath = app::defaultCarPath();
  replay.carHash = app::carContentHash(replay.carPath);
  replay.playerControl = true;
  constexpr int kSteps = 1200;  // 10 s: past the countdown, then weaving down the straight
  for (int step = 0; step < kSteps; ++step) {
    crumple::physics::VehicleInput input;
    input.throttle = 1.0;
    input.steer = 0.6 * std::sin(step * 0.01);
    input.handbrake = step % 400 > 380;
    if (step == 900) {
      session.resetCar(0);
      replay.actions.push_back({uint64_t(step), app::ReplayAction::ResetCar, 0});
    }
    session.setPlayerInput(input);
    session.step();
    replay.inputs.push_back(input);
  }
  const std::string file = (dir / "hand.replay").string();
  app::writeReplay(replay, file);
  const json replayed = report({"--replay", file});
  EXPECT_EQ(replayed.at("state_hash").get<std::string>(), session.world().stateHash());
  EXPECT_EQ(replayed.at("frames"), kSteps / 2);
  // The player really drove: the AI car it raced is elsewhere.
  const crumple::physics::VehicleState me = session.world().car(0);
  EXPECT_GT(std::abs(me.chassis.position.x - session.world().car(1).chassis.position.x) +
                std::abs(me.chassis.position.z - session.world().car(1).chassis.position.z), 1.0);
}

TEST_F(Cli, BadReplayFilesAreRefused) {
  const fs::path good = dir / "good.replay";
  report({"--scenario", "wall", "--frames", "60", "--record", good.string()});
  const std::string bytes = slurp(good);
  auto variant = [&](const std::string& name, const std::string& content) {
    const fs::path path = dir / name;
    std::ofstream(path, std::ios::binary) << content;
    return path.string();
  };
  auto refused = [&](const std::string& path, const std::string& reason) {
    const Outcome r = run({"--replay", path, "--headless", "--report", (dir / "no.json").string()});
    expectOneLine(r, path);
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "no.json"));
  };
  refused((dir / "missing.replay").string(), "cannot read");
  refused(variant("text.replay", "this is not a replay\n"), "bad magic");
  refused(variant("empty.replay", ""), "bad magic");
  refused(variant("short.replay", bytes.substr(0, bytes.size() / 2)), "checksum");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  refused(variant("flipped.replay", flipped), "checksum");
  std::string future = bytes;
  future[8] = 9;  // the version field follows the 8-byte magic
  refused(variant("future.replay", future), "version 9");

  // Made with another car model: the model at the recorded path is not the one it was recorded with.
  const fs::path model = dir / "mine.glb";
  fs::copy_file(app::defaultCarPath(), model);
  const fs::path mine = dir / "mine.replay";
  report({"--car", model.string(), "--scenario", "wall", "--frames", "30", "--record", mine.string()}, "mine.json");
  std::ofstream(model, std::ios::binary | std::ios::app) << '\0';
  refused(mine.string(), "another car model");
}

// 240 frames of head-on at 30 m/s, heard from where the crash camera is: the engines before the crash,
// the crash itself well above them.
TEST_F(Cli, HeadonSoundHasTheEnginesAndALoudCrash) {
  const fs::path wav = dir / "headon.wav";
  report({"--scenario", "headon", "--speed", "30", "--frames", "240", "--audio-out", wav.string()});
  const crumple::audio::WavData sound = crumple::audio::readWav(wav.string());
  ASSERT_EQ(sound.channels, 2);
  EXPECT_NEAR(sound.seconds(), 4.0, 1.0 / sound.sampleRate) << "the run's simulated time";
  const size_t half = size_t(0.5 * sound.sampleRate) * size_t(sound.channels);
  double sum = 0.0, loudestBefore = 0.0, loudest = 0.0;
  size_t loudestAt = 0;
  for (size_t i = 0; i < sound.samples.size(); ++i) {
    const double s = std::abs(sound.samples[i]);
    if (i < half) {
      sum += s * s;
      loudestBefore = std::max(loudestBefore, s);
    }
    if (s > loudest) loudest = s, loudestAt = i;
  }
  const double rms = std::sqrt(sum / double(half));
  EXPECT_GE(rms, 0.01) << "the engines before the crash";
  EXPECT_GE(loudest, 0.3) << "the crash";
  EXPECT_GE(loudest, 2.0 * loudestBefore) << "the crash stands out from the engines";
  // The cars meet about a second in (1 s of approach at 15 m/s each, from 30 m + two car lengths apart).
  const double crashSeconds = double(loudestAt / size_t(sound.channels)) / sound.sampleRate;
  EXPECT_GT(crashSeconds, 0.8);
  EXPECT_LT(crashSeconds, 1.6);
  RecordProperty("engine_rms", std::to_string(rms));
  RecordProperty("crash_peak", std::to_string(loudest));
}

TEST_F(Cli, MenuScreenshotShowsItsItems) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "needs a display: ./scripts/test runs ctest under xvfb-run";
  const fs::path shot = dir / "menu.png";
  const Outcome r = run({"--menu", "--frames", "5", "--width", "640", "--height", "480", "--screenshot", shot.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  int width = 0, height = 0, channels = 0;
  stbi_uc* pixels = stbi_load(shot.string().c_str(), &width, &height, &channels, 3);
  ASSERT_NE(pixels, nullptr) << shot;
  ASSERT_EQ(width, 640);
  auto white = [](const stbi_uc* p) { return p[0] > 220 && p[1] > 220 && p[2] > 220; };
  auto orange = [](const stbi_uc* p) { return p[0] > 180 && p[1] > 90 && p[1] < 160 && p[2] < 70; };
  // Text lines are runs of rows with white glyph pixels; the highlight bar is rows of orange.
  int lines = 0, orangeRows = 0;
  bool inLine = false;
  for (int y = 0; y < height; ++y) {
    int whites = 0, oranges = 0;
    for (int x = 0; x < width; ++x) {
      whites += white(pixels + 3 * (y * width + x));
      oranges += orange(pixels + 3 * (y * width + x));
    }
    if (whites > 3 && !inLine) ++lines;
    inLine = whites > 3;
    orangeRows += oranges > 200;
  }
  stbi_image_free(pixels);
  EXPECT_GE(lines, 9) << "mode, car, colour, opponents, laps, AI, volume, start, quit";
  EXPECT_GE(orangeRows, 20) << "the selected item's bar";
}

// Share of a screenshot's pixels that are near-black (every channel below 30), in percent.
double nearBlackPercent(const fs::path& shot) {
  int width = 0, height = 0, channels = 0;
  stbi_uc* pixels = stbi_load(shot.string().c_str(), &width, &height, &channels, 3);
  if (!pixels) return -1.0;
  long dark = 0;
  for (long i = 0; i < long(width) * height; ++i) dark += pixels[3 * i] < 30 && pixels[3 * i + 1] < 30 && pixels[3 * i + 2] < 30;
  stbi_image_free(pixels);
  return 100.0 * double(dark) / (double(width) * height);
}

TEST_F(Cli, CrushedBodiesShowNoBlackWedges) {
  // A 50 m/s head-on at frame 240, the crash camera (the same view either way): a fold that turns
  // a panel over must show steel, not near-black patches the undeformed frame does not have.
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "needs a display: ./scripts/test runs ctest under xvfb-run";
  double share[2];
  for (int deform = 0; deform < 2; ++deform) {
    const fs::path shot = dir / (deform ? "on.png" : "off.png");
    std::vector<std::string> args = {"--scenario", "headon", "--speed", "50", "--seed", "4", "--fast-forward", "234", "--frames", "6",
                                     "--width", "640", "--height", "360", "--mute", "--screenshot", shot.string()};
    if (!deform) args.push_back("--no-deform");
    const Outcome r = run(args);
    ASSERT_EQ(r.status, 0) << r.err;
    share[deform] = nearBlackPercent(shot);
    ASSERT_GE(share[deform], 0.0) << shot;
  }
  std::printf("[ measured ] headon 50 at frame 240: near-black %.3f %% deformed, %.3f %% with --no-deform\n", share[1], share[0]);
  EXPECT_LE(share[1] - share[0], 0.15);
}

TEST_F(Cli, MalformedSettingsAreRefusedUntilReset) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "needs a display: ./scripts/test runs ctest under xvfb-run";
  const fs::path settings = dir / "config" / "crumple" / "settings.json";
  fs::create_directories(settings.parent_path());
  const std::vector<std::string> run2 = {"--scenario", "wall", "--frames", "2", "--width", "320", "--height", "240"};
  for (const auto& [text, what] : std::vector<std::pair<std::string, std::string>>{
           {"{nope", "not a JSON object"}, {R"({"volume": 3})", "volume"}, {R"({"keys": {"brake": ["Nope"]}})", "Nope"}}) {
    std::ofstream(settings) << text;
    const Outcome r = run(run2);
    expectOneLine(r, settings.string());
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }
  std::vector<std::string> reset = run2;
  reset.push_back("--reset-settings");
  const Outcome r = run(reset);
  EXPECT_EQ(r.status, 0) << r.err;
  // The run saved fresh settings; the next run reads them.
  EXPECT_EQ(json::parse(slurp(settings)).at("volume").get<double>(), 0.8f);
  EXPECT_EQ(run(run2).status, 0);
}

TEST_F(Cli, NoSoundDeviceMeansOneWarningAndMuteMeansNone) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "needs a display: ./scripts/test runs ctest under xvfb-run";
  env = "ALSOFT_DRIVERS=wave";  // OpenAL's file writer with no file configured: no device opens
  const std::vector<std::string> args = {"--scenario", "wall", "--frames", "3", "--width", "320", "--height", "240"};
  const Outcome silent = run(args);
  EXPECT_EQ(silent.status, 0) << silent.err;
  EXPECT_EQ(std::count(silent.err.begin(), silent.err.end(), '\n'), 1) << silent.err;
  EXPECT_NE(silent.err.find("no audio device"), std::string::npos) << silent.err;
  std::vector<std::string> muted = args;
  muted.push_back("--mute");
  const Outcome quiet = run(muted);
  EXPECT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

}  // namespace
