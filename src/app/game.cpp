#include "crumple/app/game.hpp"

#include "crumple/app/replay.hpp"
#include "crumple/app/user_settings.hpp"
#include "crumple/files/bounded_read.hpp"
#include "loop.hpp"
#include "screens.hpp"

#include <malloc.h>

#include <filesystem>
#include <iostream>
#include <stdexcept>

namespace crumple::app {

bool keepFreedMemory() {
  const bool mmap = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  const bool trim = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
  return mmap && trim;
}

namespace {

// The options a replay file decides: the set-up it was recorded with. Throws std::runtime_error
// "<file>: <reason>" for a set-up this game cannot run or a car model that is not the recorded one.
void applyReplay(const Replay& r, const std::string& path, Options& o) {
  auto bad = [&](const std::string& reason) { return std::runtime_error(files::escapeControl(path) + ": " + reason); };
  const auto kind = game::parseScenarioKind(r.scenario);
  const auto skill = parseDifficulty(r.difficulty);
  if (!kind) throw bad("unknown scenario '" + files::escapeControl(r.scenario) + "'");
  if (!skill) throw bad("unknown difficulty '" + files::escapeControl(r.difficulty) + "'");
  if (r.mode != "smooth" && r.mode != "paper") throw bad("unknown deformation mode '" + files::escapeControl(r.mode) + "'");
  o.scenario.kind = *kind;
  o.scenario.speed = r.speed;
  o.scenario.overlap = r.overlap;
  o.scenario.angle = r.angle;
  o.scenario.opponents = r.opponents;
  o.scenario.laps = r.laps;
  o.scenario.seed = r.seed;
  o.scenario.aiSkill = *skill;
  o.scenarioGiven = true;
  o.deform = r.deform;
  o.warp.mode = r.mode == "paper" ? warp::Mode::Paper : warp::Mode::Smooth;
  o.warp.tolerance = glm::vec3(float(r.tolerance[0]), float(r.tolerance[1]), float(r.tolerance[2]));
  o.warp.k = float(r.k);
  if (const std::string problem = warp::validate(o.warp); !problem.empty()) throw bad(problem);
  o.carPath = r.carPath;
  o.car.forward.reset();
  if (!r.carForward.empty()) {
    o.car.forward = model::parseAxis(r.carForward);
    if (!o.car.forward) throw bad("unknown car axis '" + files::escapeControl(r.carForward) + "'");
  }
  o.car.length.reset();
  if (r.carLength > 0.0) o.car.length = r.carLength;
  std::string hash;
  try {
    hash = carContentHash(r.carPath);
  } catch (const std::runtime_error& e) {
    throw bad(std::string("its car model cannot be read: ") + e.what());
  }
  if (hash != r.carHash) throw bad("recorded with another car model (" + r.carPath + " has changed)");
}

}  // namespace

int runGame(const Options& commandLine) {
  Options options = commandLine;
  UserSettings settings;
  settings.keys = defaultKeyBindings();
  Records records;
  std::shared_ptr<const Replay> playback;
  try {
    if (options.resetSettings) std::filesystem::remove(settingsPath());
    // Headless runs are reproducible set-ups: nothing saved changes them.
    if (!options.headless) {
      settings = loadSettings(settingsPath());
      records = loadRecords(recordsPath());
    }
    if (!options.replayPath.empty()) {
      auto replay = std::make_shared<Replay>(readReplay(options.replayPath));
      applyReplay(*replay, options.replayPath, options);
      playback = std::move(replay);
    }
  } catch (const std::exception& e) {  // a malformed settings, records or replay file
    std::cerr << "crumple: " << e.what() << '\n';
    return 2;
  }
  try {
    Loop loop(options, std::move(settings), std::move(records));
    return loop.run(options.showsMenu() ? menuScreen(loop) : raceScreen(loop, options, playback));
  } catch (const model::ModelError& e) {
    std::cerr << "crumple: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {  // settings the session or the warp module refused
    std::cerr << "crumple: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace crumple::app
