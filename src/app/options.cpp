#include "crumple/app/options.hpp"

#include "crumple/app/set_up_ranges.hpp"
#include "crumple/files/bounded_read.hpp"

#include "crumple/net/host.hpp"
#include "crumple/net/protocol.hpp"
#include "crumple/vocab.hpp"

#include <fcntl.h>
#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

namespace crumple::app {

namespace {

// One failure of one option; caught once in parseOptions and turned into the one-line error.
struct OptionError {
  std::string message;
};

[[noreturn]] void fail(const std::string& option, const std::string& reason) { throw OptionError{option + ": " + reason}; }

// Plain decimal digits as the contract writes numbers: no sign, no spaces, no hex, no "inf".
bool isDecimal(const std::string& text, bool fraction) {
  size_t at = 0;
  const auto digits = [&] {
    const size_t start = at;
    while (at < text.size() && text[at] >= '0' && text[at] <= '9') ++at;
    return at - start;
  };
  size_t whole = digits();
  if (fraction && at < text.size() && text[at] == '.') {
    ++at;
    whole += digits();
  }
  if (whole == 0) return false;
  if (fraction && at < text.size() && (text[at] == 'e' || text[at] == 'E')) {
    ++at;
    if (at < text.size() && (text[at] == '+' || text[at] == '-')) ++at;
    if (digits() == 0) return false;
  }
  return at == text.size();
}

double parseNumber(const std::string& option, const std::string& text, double lo, double hi) {
  if (!isDecimal(text, true)) fail(option, "expected a decimal number, got '" + text + "'");
  errno = 0;
  const double value = std::strtod(text.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(value)) fail(option, "expected a decimal number, got '" + text + "'");
  if (value < lo || value > hi) {
    std::ostringstream reason;
    reason << "must be between " << lo << " and " << hi << ", got " << text;
    fail(option, reason.str());
  }
  return value;
}

long parseInteger(const std::string& option, const std::string& text, long lo, long hi) {
  if (!isDecimal(text, false)) fail(option, "expected a whole number, got '" + text + "'");
  errno = 0;
  const long value = std::strtol(text.c_str(), nullptr, 10);
  if (errno == ERANGE) fail(option, "expected a whole number, got '" + text + "'");
  if (value < lo || value > hi)
    fail(option, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + text);
  return value;
}

// R,W: two different descriptors, both open.
std::pair<int, int> turnDescriptors(const std::string& option, const std::string& text) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) fail(option, "expected two descriptors R,W, got '" + text + "'");
  const int readFd = int(parseInteger(option, text.substr(0, comma), 0, 1023));
  const int writeFd = int(parseInteger(option, text.substr(comma + 1), 0, 1023));
  if (readFd == writeFd) fail(option, "R and W must differ, got '" + text + "'");
  for (const int fd : {readFd, writeFd})
    if (fcntl(fd, F_GETFD) < 0) fail(option, "descriptor " + std::to_string(fd) + " is not open");
  return {readFd, writeFd};
}

// A CPU this process may run on.
int allowedCpu(const std::string& option, const std::string& text) {
  const int cpu = int(parseInteger(option, text, 0, CPU_SETSIZE - 1));
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0 || !CPU_ISSET(cpu, &allowed))
    fail(option, "CPU " + text + " is not one this process may run on");
  return cpu;
}

glm::vec3 parseTriple(const std::string& option, const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');) parts.push_back(part);
  if (parts.size() != 3 || text.back() == ',') fail(option, "expected three numbers X,Y,Z, got '" + text + "'");
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) out[i] = float(parseNumber(option, parts[size_t(i)], ranges::kMinTolerance, ranges::kMaxTolerance));
  return out;
}

// The directory a file is to be written in must exist; the name must have the given extension.
std::string outputPath(const std::string& option, const std::string& text, const std::string& extension) {
  namespace fs = std::filesystem;
  const fs::path path(text);
  if (text.empty()) fail(option, "expected a file path");
  if (!extension.empty() && path.extension() != extension) fail(option, "expected a " + extension + " file, got '" + text + "'");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(option, "directory '" + dir.string() + "' does not exist");
  return text;
}

template <typename Enum>
Enum parseChoice(const std::string& option, const std::string& text, const std::map<std::string, Enum>& choices) {
  const auto it = choices.find(text);
  if (it != choices.end()) return it->second;
  std::string names;
  for (const auto& [name, value] : choices) names += (names.empty() ? "" : "|") + name;
  fail(option, "expected " + names + ", got '" + text + "'");
}

// HOST:PORT, checked here so a typo is a one-line error before anything starts.
std::string endpoint(const std::string& option, const std::string& text) {
  std::string error;
  if (!net::parseEndpoint(text, error)) fail(option, error);
  return text;
}

using OptionHandler = std::function<void(const std::string&)>;

// Options with a value that set up the car, the scenario and the deformation.
std::map<std::string, OptionHandler> setUpOptions(Options& o) {
  return {
    {"--car", [&](const std::string& v) { o.carPath = v; }},
    {"--car-forward",
     [&](const std::string& v) {
       o.car.forward = model::parseAxis(v);
       if (!o.car.forward) fail("--car-forward", "expected +x|-x|+z|-z, got '" + v + "'");
     }},
    {"--car-length", [&](const std::string& v) { o.car.length = parseNumber("--car-length", v, ranges::kMinCarLength, ranges::kMaxCarLength); }},
    {"--scenario",
     [&](const std::string& v) {
       const auto kind = game::parseScenarioKind(v);
       if (!kind) fail("--scenario", "expected " + vocab::kScenarioNames.joined("|") + ", got '" + v + "'");
       o.scenario.kind = *kind;
       o.scenarioGiven = true;
       o.menuSkipped = true;
     }},
    {"--difficulty",
     [&](const std::string& v) {
       const auto skill = parseDifficulty(v);
       if (!skill) fail("--difficulty", "expected easy|normal|hard, got '" + v + "'");
       o.scenario.aiSkill = *skill;
     }},
    {"--colour",
     [&](const std::string& v) {
       if (!game::liveryPaint(v)) fail("--colour", "expected one of the liveries (red, blue, ...), got '" + v + "'");
       o.colour = v;
     }},
    {"--speed",
     [&](const std::string& v) {
       o.scenario.speed = parseNumber("--speed", v, ranges::kMinSpeed, ranges::kMaxSpeed);
       o.speedGiven = true;
     }},
    {"--overlap", [&](const std::string& v) { o.scenario.overlap = parseNumber("--overlap", v, ranges::kMinOverlap, ranges::kMaxOverlap); }},
    {"--angle",
     [&](const std::string& v) {
       o.scenario.angle = parseNumber("--angle", v, ranges::kMinAngle, ranges::kMaxAngle);
       if (!(o.scenario.angle > 0.0)) fail("--angle", "must be more than 0 degrees, got '" + v + "'");
     }},
    {"--opponents", [&](const std::string& v) { o.scenario.opponents = int(parseInteger("--opponents", v, ranges::kMinOpponents, ranges::kMaxOpponents)); }},
    {"--laps", [&](const std::string& v) { o.scenario.laps = int(parseInteger("--laps", v, ranges::kMinLaps, ranges::kMaxLaps)); }},
    {"--seed", [&](const std::string& v) { o.scenario.seed = uint32_t(parseInteger("--seed", v, ranges::kMinSeed, ranges::kMaxSeed)); }},
    {"--mode",
     [&](const std::string& v) {
       o.warp.mode = parseChoice<warp::Mode>("--mode", v, {{"smooth", warp::Mode::Smooth}, {"paper", warp::Mode::Paper}});
     }},
    {"--tolerance", [&](const std::string& v) { o.warp.tolerance = parseTriple("--tolerance", v); }},
    {"--k", [&](const std::string& v) { o.warp.k = float(parseNumber("--k", v, ranges::kMinK, ranges::kMaxK)); }},
    {"--warp",
     [&](const std::string& v) {
       o.warpPath = parseChoice<WarpPath>("--warp", v, {{"indexed", WarpPath::Indexed}, {"naive", WarpPath::Naive}});
     }},
  };
}

// Options with a value for how the run goes: its length, outputs, window, camera and network.
std::map<std::string, OptionHandler> runOptions(Options& o) {
  return {
    {"--audio-out", [&](const std::string& v) { o.audioOutPath = outputPath("--audio-out", v, ".wav"); }},
    {"--audio-channels", [&](const std::string& v) { o.audioChannels = int(parseInteger("--audio-channels", v, 1, 2)); }},
    {"--record", [&](const std::string& v) { o.recordPath = outputPath("--record", v, ""); }},
    {"--replay",
     [&](const std::string& v) {
       if (v.empty()) fail("--replay", "expected a file path");
       o.replayPath = v;
       o.menuSkipped = true;
     }},
    {"--frames",
     [&](const std::string& v) {
       o.frames = parseInteger("--frames", v, ranges::kMinFrames, ranges::kMaxFrames);
       o.menuSkipped = true;
     }},
    {"--fast-forward", [&](const std::string& v) { o.fastForward = parseInteger("--fast-forward", v, 0, 100000000); }},
    {"--turns", [&](const std::string& v) { o.turns = turnDescriptors("--turns", v); }},
    {"--cpu", [&](const std::string& v) { o.cpu = allowedCpu("--cpu", v); }},
    {"--screenshot", [&](const std::string& v) { o.screenshotPath = outputPath("--screenshot", v, ".png"); }},
    {"--report", [&](const std::string& v) { o.reportPath = outputPath("--report", v, ".json"); }},
    {"--frame-times", [&](const std::string& v) { o.frameTimesPath = outputPath("--frame-times", v, ".csv"); }},
    {"--camera",
     [&](const std::string& v) {
       o.camera = parseChoice<CameraMode>("--camera", v,
                                          {{"chase", CameraMode::Chase}, {"hood", CameraMode::Hood},
                                           {"orbit", CameraMode::Orbit}, {"crash", CameraMode::Crash}});
     }},
    {"--follow", [&](const std::string& v) { o.follow = int(parseInteger("--follow", v, 0, game::kMaxOpponents)); }},
    {"--width", [&](const std::string& v) { o.width = int(parseInteger("--width", v, 320, 7680)); }},
    {"--height", [&](const std::string& v) { o.height = int(parseInteger("--height", v, 240, 4320)); }},
    {"--serve",
     [&](const std::string& v) {
       o.serve = endpoint("--serve", v);
       o.menuSkipped = true;
     }},
    {"--join",
     [&](const std::string& v) {
       o.join = endpoint("--join", v);
       o.menuSkipped = true;
     }},
    {"--clients", [&](const std::string& v) { o.clients = int(parseInteger("--clients", v, 1, net::kMaxPlayers)); }},
    {"--wait", [&](const std::string& v) { o.wait = parseNumber("--wait", v, 0.1, 86400.0); }},
  };
}

// Options without a value.
std::map<std::string, std::function<void()>> flagOptions(Options& o) {
  return {
    {"--no-deform", [&] { o.deform = false; }},
    {"--no-effects", [&] { o.effects = false; }},
    {"--headless", [&] { o.headless = true; }},
    {"--no-vsync", [&] { o.vsync = false; }},
    {"--shadows", [&] { o.shadowMaps = true; }},
    {"--menu", [&] { o.menu = true; }},
    {"--mute", [&] { o.mute = true; }},
    {"--reset-settings", [&] { o.resetSettings = true; }},
    {"--help", [&] { o.help = true; }},
    {"-h", [&] { o.help = true; }},
  };
}

// Options that make no sense together, or out of their context.
void checkCombinations(const Options& o, const std::vector<std::string>& args) {
  if (!o.serve.empty() && !o.join.empty()) fail("--join", "a process either serves or joins, not both");
  const auto given = [&](const char* name) { return std::find(args.begin(), args.end(), name) != args.end(); };
  for (const char* serverOnly : {"--clients", "--wait"})
    if (given(serverOnly) && o.serve.empty()) fail(serverOnly, "only with --serve");
  if (!o.join.empty() && o.scenarioGiven) fail("--scenario", "the server chooses the scenario; give it to --serve");
  for (const char* drawing : {"--warp", "--mode", "--no-deform"})
    if (given(drawing) && !o.join.empty()) fail(drawing, "the server chooses how the bodies are drawn; give it to --serve");
  if (o.headless && !o.screenshotPath.empty()) fail("--screenshot", "needs rendering; it cannot be used with --headless");
  // Only the pull test has a meaning for no speed (drive past the post); elsewhere nothing would move.
  if (o.scenario.speed < 1.0 && o.scenario.kind != game::ScenarioKind::Pull)
    fail("--speed", "must be at least 1 m/s (0 is valid for --scenario pull only)");
  if (o.headless && o.menu) fail("--menu", "needs a window; it cannot be used with --headless");
  if (!o.recordPath.empty() && !o.replayPath.empty()) fail("--record", "cannot record while replaying (--replay)");
  if (const std::string problem = warp::validate(o.warp); !problem.empty()) fail("--tolerance/--k", problem);
}

}  // namespace

std::optional<double> parseDifficulty(const std::string& name) {
  if (name == "easy") return game::kEasyAiSkill;
  if (name == "normal") return 1.0;
  if (name == "hard") return game::kHardAiSkill;
  return std::nullopt;
}

const char* difficultyName(double aiSkill) {
  if (aiSkill == game::kEasyAiSkill) return "easy";
  if (aiSkill == game::kHardAiSkill) return "hard";
  return "normal";
}

// An installed game keeps its media in PREFIX/share/crumple/media beside PREFIX/bin/crumple; a
// build tree has none there and uses the media the build generated in the source tree.
std::string mediaDir() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = executable.parent_path().parent_path() / CRUMPLE_INSTALLED_MEDIA_DIR;
    if (std::filesystem::is_regular_file(installed / "car.glb", error)) return installed.string();
  }
  return CRUMPLE_MEDIA_DIR;
}

std::string defaultCarPath() { return mediaDir() + "/car.glb"; }

std::vector<std::string> fieldCarPaths() {
  const std::string media = mediaDir();
  return {media + "/sedan.glb", media + "/pickup.glb", media + "/car.glb"};
}

const char* warpModeName(warp::Mode mode) { return mode == warp::Mode::Paper ? "paper" : "smooth"; }
const char* warpPathName(WarpPath path) { return path == WarpPath::Naive ? "naive" : "indexed"; }

std::string usage() {
  return "usage: crumple [options]\n"
         "  --car PATH                 car body model, .glb or .gltf (default: " + defaultCarPath() + ")\n"
         "  --car-forward +x|-x|+z|-z  the model's axis its front faces (default: found from names/shape)\n"
         "  --car-length M             scale the car to M metres long (default: as is if 3-6 m, else 4.2)\n"
         "  --scenario " + vocab::kScenarioNames.joined("|") + "   the race, a scripted crash or a derby (default: race)\n"
         "  --speed V                  closing speed of scripted scenarios, m/s (default 30, pull 23)\n"
         "  --overlap F                headon: share of the width the fronts overlap, 0..1 (default 0.5)\n"
         "  --angle DEG                swipe: degrees between the car's heading and the wall, (0, 90] (default 15)\n"
         "  --opponents N --laps N --seed S      race set-up (defaults 3, 3, 1)\n"
         "  --difficulty easy|normal|hard        the race AI's pace (default normal)\n"
         "  --colour NAME              the player's livery: red|blue|yellow|green|... (default red)\n"
         "  --no-deform                deformation off (physics identical)\n"
         "  --no-effects               no sparks, smoke, skid marks or damage diagram (physics identical)\n"
         "  --mode smooth|paper        deformation mode (default smooth)\n"
         "  --tolerance X,Y,Z --k K    warping parameters (defaults 0.10,0.40,0.15 and 0.7)\n"
         "  --warp indexed|naive       how dents are drawn and uploaded (naive: benchmark peer, in the frame)\n"
         "  --frames N                 run N frames of 1/60 s each, then exit\n"
         "  --fast-forward N           first simulate N frames without drawing them (benchmarks)\n"
         "  --turns R,W                draw a frame only on a byte from descriptor R, then write one to W\n"
         "                             (fps_bench runs its arms in turn)\n"
         "  --cpu N                    run the frame loop on CPU N (benchmarks)\n"
         "  --headless                 no window, no GL: physics and deformation only\n"
         "  --screenshot PATH.png      save the last rendered frame\n"
         "  --report PATH.json         write the run report\n"
         "  --frame-times PATH.csv     write every frame's time and where it went (physics, warp, upload, ...), ms\n"
         "  --camera chase|hood|orbit|crash   starting camera\n"
         "  --follow N                 the car the camera and HUD follow (default 0)\n"
         "  --width W --height H       window size (default 1280x720)\n"
         "  --no-vsync                 do not wait for the display between frames\n"
         "  --shadows                  shadow maps from the sun instead of blob shadows (for GPUs)\n"
         "  --menu                     open the start menu (a plain windowed run does; other run options skip it)\n"
         "  --mute                     no sound\n"
         "  --audio-out PATH.wav       render the sound in simulated time into a 16-bit WAV (plays nothing)\n"
         "  --audio-channels 1|2       of that WAV (default 2)\n"
         "  --record FILE              save the run's set-up and every step's input, to --replay it\n"
         "  --replay FILE              play a recorded run back (its set-up comes from the file)\n"
         "  --reset-settings           forget the saved settings (window, volume, keys, menu choices)\n"
         "  --serve HOST:PORT --clients N    serve a network race to N players (1-8); --wait S for them (default 60)\n"
         "  --join HOST:PORT           drive in a network race\n";
}

ParseResult parseOptions(const std::vector<std::string>& args) {
  ParseResult result;
  Options& o = result.options;
  o.carPath = defaultCarPath();
  std::map<std::string, OptionHandler> withValue = setUpOptions(o);
  withValue.merge(runOptions(o));
  const std::map<std::string, std::function<void()>> flags = flagOptions(o);
  try {
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& arg = args[i];
      if (const auto flag = flags.find(arg); flag != flags.end()) {
        flag->second();
      } else if (const auto option = withValue.find(arg); option != withValue.end()) {
        if (i + 1 >= args.size()) fail(arg, "needs a value");
        option->second(args[++i]);
      } else {
        fail(arg, "unknown option (see --help)");
      }
    }
    if (!o.speedGiven) o.scenario.speed = game::defaultSpeed(o.scenario.kind);
    checkCombinations(o, args);
  } catch (const OptionError& e) {
    result.error = files::escapeControl(e.message);  // a value with a newline stays on the message's line
  }
  return result;
}

}  // namespace crumple::app
