#pragma once
// The game's command line (README.md lists every option; docs/CONTRACT.md is the contract).
#include "crumple/app/car_setup.hpp"
#include "crumple/game/session.hpp"
#include "crumple/warp/warp.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace crumple::app {

enum class CameraMode { Chase, Hood, Orbit, Crash };
enum class WarpPath {
  Indexed,  // spatial index + dirty-range uploads (the product)
  Naive,    // every vertex tested, whole buffer re-uploaded with discard (a benchmark peer)
};

// The reports' names: "smooth"|"paper", "indexed"|"naive".
const char* warpModeName(warp::Mode mode);
const char* warpPathName(WarpPath path);

struct Options {
  std::string carPath;                 // empty: the default model in media/
  CarOverrides car;                    // --car-forward, --car-length
  game::ScenarioSettings scenario;
  bool scenarioGiven = false;          // --scenario on the command line: every car drives itself
  bool speedGiven = false;             // --speed on the command line; else the scenario's default speed
  bool deform = true;
  bool effects = true;                 // sparks, smoke, skid marks and the HUD's damage diagram
  warp::WarpSettings warp;
  WarpPath warpPath = WarpPath::Indexed;
  long frames = -1;                    // -1: run until the window closes
  long fastForward = 0;                // frames simulated (and dented) before the first drawn one
  // --turns R,W: draw each frame on a token read from descriptor R, then write it to W (fps_bench).
  std::optional<std::pair<int, int>> turns;
  std::optional<int> cpu;              // --cpu N: the frame loop runs on CPU N (benchmarks)
  bool headless = false;
  std::string screenshotPath;
  std::string reportPath;
  std::string frameTimesPath;          // CSV of per-frame milliseconds
  std::optional<int> width;           // pixels; default: the saved settings' (1280 x 720 at first)
  std::optional<int> height;
  bool vsync = true;
  bool shadowMaps = false;  // --shadows: real shadow maps instead of blobs (for GPUs)
  std::optional<CameraMode> camera;    // default: chase in a race, crash view in scripted scenarios
  int follow = 0;                      // the car the camera and the HUD follow
  std::string colour;                  // the player's car's livery (game::liveryNames); empty: its own
  bool menu = false;                   // --menu: the start menu even with options that skip it
  bool menuSkipped = false;            // an option that starts a run directly was given (see showsMenu)
  bool mute = false;
  std::string audioOutPath;            // --audio-out FILE.wav: the mix rendered in simulated time
  int audioChannels = 2;               // --audio-channels 1|2
  std::string recordPath;              // --record FILE
  std::string replayPath;              // --replay FILE
  bool resetSettings = false;
  bool help = false;

  // The start menu opens for a plain interactive run, or when --menu forces it.
  bool showsMenu() const { return menu || (!menuSkipped && !headless); }
  // Network race (README "LAN race"): serve, or join, HOST:PORT; empty for a game on this machine.
  std::string serve;
  std::string join;
  int clients = 1;                     // --clients: players the server waits for before the start
  double wait = 60.0;                  // --wait: s the server waits for them
};

// easy|normal|hard and their game::ScenarioSettings::aiSkill.
std::optional<double> parseDifficulty(const std::string& name);
const char* difficultyName(double aiSkill);

struct ParseResult {
  Options options;
  std::string error;  // empty on success, else one line naming the option and the reason
};

ParseResult parseOptions(const std::vector<std::string>& args);
std::string usage();
std::string defaultCarPath();
// The race field's built-in body styles, which the AI cars of a race take in turn: sedan, pickup,
// hatchback (media/).
std::vector<std::string> fieldCarPaths();

}  // namespace crumple::app
