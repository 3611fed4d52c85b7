// fps_bench: what deformation costs in frames per second. Runs the game (a real window, the 12-car
// charge arena: some body is hit in most frames) in five arms: deformation on (indexed), off
// (--no-deform), the naive peer (--warp naive), a control that is "on" once more, and on without
// effects (nofx). Each round runs every arm once, all at the same time but drawing in turn, frame by
// frame (the game's --turns), in an order rotated from round to round: drift in the machine's speed,
// which on a shared machine is larger than what deformation costs, then falls on every arm's frame
// i alike. scripts/bench drives it (and the warp micro-benchmarks and the plot); run it alone as
//
//   fps_bench --game PATH --out DIR --car NAME=PATH.glb [--car ...] [--rounds N] [--frames N]
//             [--warmup N] [--fast-forward N] [--seed S] [--width W] [--height H]
//             [--low-res WxH] [--gl-threads N] [--cpu N] [--arms LIST] [--resamples N] [--block N]
//
// Every run simulates --fast-forward frames undrawn (the approach), then draws --frames frames; the
// first --warmup drawn frames (shader compilation, first uploads) are left out of every figure. The
// runs are deterministic (the state hash of every run must agree, or fps_bench fails), so frame i
// shows the same scene in every arm: the arms are compared frame by frame, round by round.
// --gl-threads sets LP_NUM_THREADS, the software GL's rasteriser threads (default 0: it rasterises
// in the game's main thread, so that thread's CPU time is the whole frame's work); a GPU driver
// ignores it. --cpu N runs every game's frame loop on CPU N (the game's --cpu): the cores of a
// shared machine differ in speed by up to a quarter, and an arm must not be timed on the faster
// one. --arms on,off,naive,control leaves the effects arm (nofx) out. Each run leaves
// DIR/runs/<car>-<arm>-<round>[-low].{json,csv,log}: the game's report, its per-frame CSV and its
// output, and DIR/runs/ogre/<run>/ogre.log.
//
// DIR/fps.json:
//   settings: scenario (arena at --speed 40), speed, cars_in_scene, seed, width, height, rounds, frames, warmup, fast_forward, gl_threads, cpu (-1: not pinned)
//             (LP_NUM_THREADS), renderer (GL_RENDERER, GL_VERSION from Ogre's log), resamples, block
//   cars[]: name, path, vertices (per car body), state_hash (the same in every run)
//     arms.{on,off,naive,control,nofx}:  (nofx: deformation on, --no-effects; absent when --arms leaves it out)
//       args                     the game options that make the arm
//       fps                      median over rounds of the run's fps: timed frames / their summed wall time
//       frame_ms.p50, .p99       medians over rounds of the run's frame-time percentiles, ms
//       cpu_ms_per_frame         median over rounds of the CPU ms per timed frame of the main thread
//                                and of the helper that redraws crush beside it
//       breakdown_ms_per_frame   medians over rounds of ms per timed frame in physics, warp (the
//                                main thread's part: drawing bodies itself, or waiting for them), upload,
//                                scene (poses, camera, HUD to Ogre), render (Ogre's renderFrame),
//                                swap (presenting; software GL finishes rasterising there), other
//                                (the rest of the frame: input, bookkeeping)
//       redraw_ms_per_frame      median over rounds of the crush redraws' wall ms per timed frame, from
//                                handing them to the helper to the last body drawn; it overlaps swap
//       frames_with_impacts      fraction of timed frames in which physics reported an impact event
//                                or a body was redrawn because its crush grew (either counts)
//       frames_with_events, frames_with_redraws   the two parts of that, fractions of timed frames
//       redraws_timed            body redraws (smooth) or dents (paper) that moved vertices, timed frames
//       report                   from the game's report, whole run including fast-forward and warm-up:
//                                impacts, vertices_moved, upload_bytes, cpu_ms (deform.cpu_ms, median)
//       rounds[]                 per round: fps, p50_ms, p99_ms, cpu_ms, order (position in the
//                                round, 0 = first), csv (the run's frame-times file)
//     ratios.{fps_on_off, fps_naive_off, fps_on_on, p99_on_off, p99_naive_off, fps_on_nofx, p99_on_nofx (with nofx)}:
//       {median, ci_low, ci_high}
//       fps_a_b: arm a against arm b frame by frame (b's frame time over a's for the same frame of
//       the same round): median over every timed frame of every round, > 1 when a is faster;
//       whole_run: b's summed frame time over a's (fps of a / fps of b over all timed frames).
//       fps_on_on is "on" against the control: the noise floor. p99_a_b: a's 99th-percentile frame
//       time over b's, all timed frames of all rounds. ci_low, ci_high: 2.5th and 97.5th percentile
//       of the statistic over --resamples paired bootstrap resamples. A resample draws the rounds
//       with replacement, then within each drawn round blocks of --block consecutive timed frames
//       (circularly) with replacement; the same rounds and frames are taken from both arms, so a
//       frame is always compared with itself. Drawing rounds carries the run-to-run changes of the
//       machine's load into the interval, blocks the frame-to-frame correlation of that load.
//     cpu_ratios: the same, from the frame's CPU time (cpu_ms_per_frame's) instead of wall time
//   low_res: {settings, cars[]} with the same layout, the same runs at --low-res (absent without it)
//   plot: the round drawn in fps.png for each car (the one whose fps on/off ratio is the median)
//
// DIR/fps.gp is the gnuplot script that draws DIR/fps.png from the runs' CSV files.
#include "bench_cli.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sched.h>  // CPU_SETSIZE
#include <sys/personality.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using bench::integerOption;
using bench::readJson;
using bench::UsageError;

struct Arm {
  const char* name;
  std::vector<std::string> args;
};
// The control is the "on" arm once more: on against it shows what two identical arms differ by.
const std::vector<Arm> kArms = {
    {"on", {}}, {"off", {"--no-deform"}}, {"naive", {"--warp", "naive"}}, {"control", {}}, {"nofx", {"--no-effects"}}};

struct Settings {
  std::string game;
  fs::path out;
  std::vector<std::pair<std::string, std::string>> cars;  // name, model path
  int rounds = 5;
  long frames = 150;
  long warmup = 15;
  long fastForward = 30;
  long seed = 1;
  int width = 1280;
  int height = 720;
  int lowWidth = 0, lowHeight = 0;    // 0: no low-resolution runs
  int glThreads = 0;                  // LP_NUM_THREADS
  int cpu = -1;                       // the one CPU every game's frame loop runs on; -1: any
  std::vector<Arm> arms = kArms;      // --arms: nofx may be left out
  int resamples = 4000;               // bootstrap resamples
  int block = 8;                      // frames per bootstrap block
};

// The per-frame columns of the game's --frame-times file.
const char* const kHeader = "frame,ms,warp_ms,upload_ms,impacts,physics_ms,scene_ms,render_ms,swap_ms,cpu_ms,events,redraw_ms";
enum Column { kMs, kWarp, kUpload, kImpacts, kPhysics, kScene, kRender, kSwap, kCpu, kEvents, kRedraw, kColumns };

// One run's timed frames (after the warm-up), column by column.
struct Run {
  std::vector<double> column[kColumns];
  int order = 0;  // position of the run in its round
  json report;
  fs::path csv;
  double fps() const;
};

double sum(const std::vector<double>& values) {
  double total = 0.0;
  for (double v : values) total += v;
  return total;
}

double Run::fps() const { return 1000.0 * double(column[kMs].size()) / sum(column[kMs]); }

// on,off,naive,control[,nofx] in any order: the four the ratios compare, and the effects arm if wanted.
std::vector<Arm> armsOption(const std::string& list) {
  std::vector<Arm> arms;
  std::stringstream stream(list);
  for (std::string name; std::getline(stream, name, ',');) {
    const auto known = std::find_if(kArms.begin(), kArms.end(), [&](const Arm& a) { return name == a.name; });
    if (known == kArms.end()) throw UsageError{"--arms: unknown arm '" + name + "'"};
    if (std::any_of(arms.begin(), arms.end(), [&](const Arm& a) { return name == a.name; }))
      throw UsageError{"--arms: '" + name + "' twice"};
    arms.push_back(*known);
  }
  for (const char* needed : {"on", "off", "naive", "control"})
    if (std::none_of(arms.begin(), arms.end(), [&](const Arm& a) { return std::string(needed) == a.name; }))
      throw UsageError{std::string("--arms: must include ") + needed};
  return arms;
}

Settings parseSettings(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    const std::string value = bench::optionValue(argc, argv, i);
    if (option == "--game") s.game = fs::absolute(value).string();  // the runs start in DIR/runs
    else if (option == "--out") s.out = value;
    else if (option == "--car") s.cars.push_back(bench::carOption(value));
    else if (option == "--rounds") s.rounds = int(integerOption(option, value, 1, 100));
    else if (option == "--frames") s.frames = integerOption(option, value, 1, 1'000'000);
    else if (option == "--warmup") s.warmup = integerOption(option, value, 0, 1'000'000);
    else if (option == "--fast-forward") s.fastForward = integerOption(option, value, 0, 1'000'000);
    else if (option == "--seed") s.seed = integerOption(option, value, 0, 4294967295L);
    else if (option == "--width") s.width = int(integerOption(option, value, 320, 7680));
    else if (option == "--height") s.height = int(integerOption(option, value, 240, 4320));
    else if (option == "--low-res") {
      const size_t x = value.find('x');
      if (x == std::string::npos) throw UsageError{"--low-res: expected WxH, got '" + value + "'"};
      s.lowWidth = int(integerOption(option, value.substr(0, x), 320, 7680));
      s.lowHeight = int(integerOption(option, value.substr(x + 1), 240, 4320));
    } else if (option == "--gl-threads") s.glThreads = int(integerOption(option, value, 0, 64));
    else if (option == "--cpu") s.cpu = int(integerOption(option, value, -1, CPU_SETSIZE - 1));
    else if (option == "--arms") s.arms = armsOption(value);
    else if (option == "--resamples") s.resamples = int(integerOption(option, value, 100, 1'000'000));
    else if (option == "--block") s.block = int(integerOption(option, value, 1, 10'000));
    else throw UsageError{option + ": unknown option"};
  }
  if (s.game.empty() || s.out.empty() || s.cars.empty()) throw UsageError{"--game, --out and at least one --car are required"};
  if (s.warmup >= s.frames) throw UsageError{"--warmup: must be less than --frames"};
  return s;
}

// Starts the game in `dir` (its ogre.log lands there), output to `log`, with LP_NUM_THREADS set and
// the pipe ends `turnRead` and `turnWrite` as its descriptors kTurnRead and kTurnWrite.
constexpr int kTurnRead = 200, kTurnWrite = 201;  // out of the way of what the game opens itself
pid_t startGame(const Settings& s, const std::vector<std::string>& args, const fs::path& dir, const fs::path& log,
                int turnRead, int turnWrite) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(s.game.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string threads = std::to_string(s.glThreads);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // vblank_mode (Mesa) and __GL_SYNC_TO_VBLANK (NVIDIA) keep a driver's own vsync setting from
    // overriding --no-vsync.
    if (setenv("LP_NUM_THREADS", threads.c_str(), 1) != 0 || setenv("vblank_mode", "0", 1) != 0 ||
        setenv("__GL_SYNC_TO_VBLANK", "0", 1) != 0)
      _exit(127);
    // The same address-space layout in every run: where the big vertex buffers fall against each
    // other in the caches otherwise makes one process of the same arm several % slower than another.
    if (personality(ADDR_NO_RANDOMIZE) < 0) _exit(127);
    // dup2 clears close-on-exec on the copies only: the game keeps its two ends of the ring.
    if (dup2(turnRead, kTurnRead) < 0 || dup2(turnWrite, kTurnWrite) < 0) _exit(127);
    if (chdir(dir.c_str()) != 0 || !std::freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(127);
    execv(s.game.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// The exit status of a started game.
int waitForGame(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// Nearest-rank percentile, as the game's report computes it.
double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * double(values.size()));
  return values[size_t(std::clamp(rank, 1.0, double(values.size()))) - 1];
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// The frame-times CSV; rows before `warmup` are left out.
Run readFrames(const fs::path& csv, long warmup, long frames) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line) || line != kHeader) throw std::runtime_error(csv.string() + ": not a frame-times file with the breakdown columns");
  Run run;
  run.csv = csv;
  long rows = 0;
  for (; std::getline(in, line); ++rows) {
    std::istringstream fields(line);
    std::string field;
    double values[kColumns + 1];
    int n = 0;
    for (; n <= kColumns && std::getline(fields, field, ','); ++n) {
      char* end = nullptr;
      values[n] = std::strtod(field.c_str(), &end);
      if (field.empty() || *end != '\0' || !std::isfinite(values[n])) break;
    }
    if (n != kColumns + 1 || fields.rdbuf()->in_avail() > 0) throw std::runtime_error(csv.string() + ": malformed row '" + line + "'");
    if (long(values[0]) < warmup) continue;
    for (int c = 0; c < kColumns; ++c) run.column[c].push_back(values[c + 1]);
  }
  if (rows != frames) throw std::runtime_error(csv.string() + ": " + std::to_string(rows) + " frames, expected " + std::to_string(frames));
  return run;
}

std::string glRenderer(const fs::path& ogreLog) {
  std::ifstream in(ogreLog);
  std::string renderer = "unknown", version;
  for (std::string line; std::getline(in, line);) {
    if (const size_t at = line.find("GL_RENDERER = "); at != std::string::npos) renderer = line.substr(at + 14);
    if (const size_t at = line.find("GL_VERSION = "); at != std::string::npos) version = line.substr(at + 13);
  }
  return version.empty() ? renderer : renderer + ", " + version;
}

// Paired bootstrap of a ratio between two arms. Both arms' runs have the same timed frames; a
// resample picks rounds, then blocks of frames in them, and takes the same picks from both arms.
class PairedBootstrap {
 public:
  PairedBootstrap(size_t rounds, size_t frames, const Settings& s) : rounds_(rounds), frames_(frames), s_(s) {}

  // statistic(a values, b values) over the picked frames of all picked rounds.
  template <class Statistic>
  json ratio(const std::vector<Run>& a, const std::vector<Run>& b, Column column, Statistic statistic) const {
    std::vector<double> pickedA, pickedB;
    const auto pickAll = [&](const std::vector<size_t>& rounds, const std::vector<std::vector<size_t>>& frames) {
      pickedA.clear();
      pickedB.clear();
      for (size_t k = 0; k < rounds.size(); ++k)
        for (size_t i : frames[k]) {
          pickedA.push_back(a[rounds[k]].column[column][i]);
          pickedB.push_back(b[rounds[k]].column[column][i]);
        }
    };
    std::vector<size_t> identityRounds(rounds_);
    std::vector<std::vector<size_t>> identityFrames(rounds_);
    for (size_t r = 0; r < rounds_; ++r) {
      identityRounds[r] = r;
      for (size_t i = 0; i < frames_; ++i) identityFrames[r].push_back(i);
    }
    pickAll(identityRounds, identityFrames);
    const double point = statistic(pickedA, pickedB);

    std::mt19937_64 random(0x5eedu);  // the same resamples for every ratio and every run of the benchmark
    std::vector<double> replicates;
    replicates.reserve(size_t(s_.resamples));
    std::vector<size_t> rounds(rounds_);
    std::vector<std::vector<size_t>> frames(rounds_);
    const size_t block = std::min(frames_, size_t(s_.block));
    const size_t blocks = (frames_ + block - 1) / block;
    for (int rep = 0; rep < s_.resamples; ++rep) {
      for (size_t k = 0; k < rounds_; ++k) {
        rounds[k] = std::uniform_int_distribution<size_t>(0, rounds_ - 1)(random);
        frames[k].clear();
        for (size_t j = 0; j < blocks; ++j) {
          const size_t start = std::uniform_int_distribution<size_t>(0, frames_ - 1)(random);
          for (size_t i = 0; i < block && frames[k].size() < frames_; ++i) frames[k].push_back((start + i) % frames_);
        }
      }
      pickAll(rounds, frames);
      replicates.push_back(statistic(pickedA, pickedB));
    }
    return {{"median", point}, {"ci_low", percentile(replicates, 2.5)}, {"ci_high", percentile(replicates, 97.5)}};
  }

 private:
  size_t rounds_, frames_;
  const Settings& s_;
};

// fps of a over fps of b, frame by frame (b's frame time over a's for the same frame), the median
// over the frames: a frame that the machine's load slowed in one arm moves it little.
double fpsRatio(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> perFrame(a.size());
  for (size_t i = 0; i < a.size(); ++i) perFrame[i] = b[i] / a[i];
  return median(perFrame);
}
double p99Ratio(const std::vector<double>& a, const std::vector<double>& b) { return percentile(a, 99.0) / percentile(b, 99.0); }

json ratios(const std::map<std::string, std::vector<Run>>& arms, const Settings& s, long timed, Column column) {
  const PairedBootstrap bootstrap(size_t(s.rounds), size_t(timed), s);
  const auto& on = arms.at("on");
  const auto& off = arms.at("off");
  const auto& naive = arms.at("naive");
  // fps of a over fps of b over the whole of the timed frames: b's summed time over a's.
  const auto wholeRun = [&](const std::vector<Run>& a, const std::vector<Run>& b) {
    double ta = 0.0, tb = 0.0;
    for (size_t r = 0; r < a.size(); ++r) ta += sum(a[r].column[column]), tb += sum(b[r].column[column]);
    return tb / ta;
  };
  const auto fps = [&](const std::vector<Run>& a, const std::vector<Run>& b) {
    json r = bootstrap.ratio(a, b, column, fpsRatio);
    r["whole_run"] = wholeRun(a, b);
    return r;
  };
  json result = {{"fps_on_off", fps(on, off)},
                 {"fps_naive_off", fps(naive, off)},
                 {"fps_on_on", fps(on, arms.at("control"))},
                 {"p99_on_off", bootstrap.ratio(on, off, column, p99Ratio)},
                 {"p99_naive_off", bootstrap.ratio(naive, off, column, p99Ratio)}};
  // What the effects (sparks, smoke, skid marks, the damage diagram) cost: on against on without them.
  if (arms.count("nofx")) {
    result["fps_on_nofx"] = fps(on, arms.at("nofx"));
    result["p99_on_nofx"] = bootstrap.ratio(on, arms.at("nofx"), column, p99Ratio);
  }
  return result;
}

// Fraction of timed frames in which any of the columns is non-zero.
double fractionOfFrames(const Run& run, std::initializer_list<Column> columns) {
  const size_t n = run.column[kMs].size();
  size_t hit = 0;
  for (size_t i = 0; i < n; ++i)
    hit += std::any_of(columns.begin(), columns.end(), [&](Column c) { return run.column[c][i] > 0.0; });
  return double(hit) / double(n);
}

json armJson(const Arm& arm, const std::vector<Run>& runs) {
  std::vector<double> fps, p50, p99, cpu, redraw, deformCpu;
  std::map<std::string, std::vector<double>> parts;
  const std::pair<const char*, Column> named[] = {{"physics", kPhysics}, {"warp", kWarp},     {"upload", kUpload},
                                                  {"scene", kScene},     {"render", kRender}, {"swap", kSwap}};
  json rounds = json::array();
  for (const Run& r : runs) {
    const double n = double(r.column[kMs].size());
    fps.push_back(r.fps());
    p50.push_back(percentile(r.column[kMs], 50.0));
    p99.push_back(percentile(r.column[kMs], 99.0));
    cpu.push_back(sum(r.column[kCpu]) / n);
    redraw.push_back(sum(r.column[kRedraw]) / n);
    double accounted = 0.0;
    for (const auto& [name, column] : named) {
      parts[name].push_back(sum(r.column[column]) / n);
      accounted += sum(r.column[column]);
    }
    parts["other"].push_back((sum(r.column[kMs]) - accounted) / n);
    deformCpu.push_back(r.report["deform"]["cpu_ms"].get<double>());
    rounds.push_back({{"fps", fps.back()}, {"p50_ms", p50.back()}, {"p99_ms", p99.back()}, {"cpu_ms", cpu.back()},
                      {"order", r.order}, {"csv", r.csv.string()}});
  }
  json breakdown;
  for (const auto& [name, values] : parts) breakdown[name] = median(values);
  const Run& first = runs.front();  // impacts and redraws are the same in every round: the physics is
  const json& d = first.report["deform"];
  return {{"args", arm.args},
          {"fps", median(fps)},
          {"frame_ms", {{"p50", median(p50)}, {"p99", median(p99)}}},
          {"cpu_ms_per_frame", median(cpu)},
          {"breakdown_ms_per_frame", breakdown},
          {"redraw_ms_per_frame", median(redraw)},
          {"frames_with_impacts", fractionOfFrames(first, {kImpacts, kEvents})},
          {"frames_with_events", fractionOfFrames(first, {kEvents})},
          {"frames_with_redraws", fractionOfFrames(first, {kImpacts})},
          {"redraws_timed", long(sum(first.column[kImpacts]))},
          {"report",
           {{"impacts", d["impacts"]}, {"vertices_moved", d["vertices_moved"]}, {"upload_bytes", d["upload_bytes"]},
            {"cpu_ms", median(deformCpu)}}},
          {"rounds", rounds}};
}

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string interval(const json& r) {
  return fixed(r["median"], 3) + " [" + fixed(r["ci_low"], 3) + ", " + fixed(r["ci_high"], 3) + "]";
}

void printTable(const json& car) {
  std::printf("\n%s: %ld vertices per body, state hash %s\n", car["name"].get<std::string>().c_str(),
              car["vertices"].get<long>(), car["state_hash"].get<std::string>().c_str());
  std::printf("  %-8s %6s %7s %7s %7s %7s %7s %7s %7s %7s %7s %6s %7s\n", "arm", "fps", "p50 ms", "p99 ms", "cpu ms", "physics",
              "warp", "upload", "scene", "render", "swap", "impact", "redraw");
  for (const Arm& arm : kArms) {
    if (!car["arms"].contains(arm.name)) continue;
    const json& a = car["arms"][arm.name];
    const json& b = a["breakdown_ms_per_frame"];
    std::printf("  %-8s %6.2f %7.1f %7.1f %7.1f %7.2f %7.3f %7.3f %7.2f %7.1f %7.1f %5.0f%% %7.3f\n", arm.name, a["fps"].get<double>(),
                a["frame_ms"]["p50"].get<double>(), a["frame_ms"]["p99"].get<double>(), a["cpu_ms_per_frame"].get<double>(),
                b["physics"].get<double>(), b["warp"].get<double>(), b["upload"].get<double>(), b["scene"].get<double>(),
                b["render"].get<double>(), b["swap"].get<double>(), 100.0 * a["frames_with_impacts"].get<double>(),
                a["redraw_ms_per_frame"].get<double>());
  }
  for (const char* kind : {"ratios", "cpu_ratios"}) {
    const json& r = car[kind];
    std::printf("  %-10s fps on/off %s  naive/off %s  on/control %s  p99 on/off %s\n", kind, interval(r["fps_on_off"]).c_str(),
                interval(r["fps_naive_off"]).c_str(), interval(r["fps_on_on"]).c_str(), interval(r["p99_on_off"]).c_str());
  }
}

using RunsByCar = std::map<std::string, std::map<std::string, std::vector<Run>>>;  // car, arm, rounds

// All rounds of every arm for the given cars at one resolution; false if a run failed. A round's
// arms run at once and take turns frame by frame (the game's --turns) in a ring of pipes whose
// order rotates from round to round: arm k draws its frame i after arm k-1's and before arm k+1's.
bool runAll(const Settings& s, const std::vector<std::pair<std::string, std::string>>& cars, int width, int height,
            const std::string& suffix, RunsByCar& runs, std::string& renderer) {
  const fs::path runsDir = s.out / "runs";
  const size_t arms = s.arms.size();
  const auto runFile = [&](const std::string& stem, const char* extension) { return fs::absolute(runsDir / (stem + extension)); };
  for (int round = 0; round < s.rounds; ++round) {
    for (const auto& [car, model] : cars) {
      std::vector<std::array<int, 2>> ring(arms);
      for (auto& link : ring)
        if (pipe2(link.data(), O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
      std::vector<pid_t> pids;
      std::vector<std::string> stems;
      for (size_t k = 0; k < arms; ++k) {
        const Arm& arm = s.arms[(k + size_t(round)) % arms];
        const std::string stem = car + "-" + arm.name + "-" + std::to_string(round + 1) + suffix;
        std::vector<std::string> args = {"--scenario", "arena", "--speed", "40", "--seed", std::to_string(s.seed), "--car", model,
                                         "--frames", std::to_string(s.frames), "--fast-forward", std::to_string(s.fastForward),
                                         "--no-vsync", "--width", std::to_string(width), "--height", std::to_string(height),
                                         "--report", runFile(stem, ".json").string(), "--frame-times", runFile(stem, ".csv").string(),
                                         "--turns", std::to_string(kTurnRead) + "," + std::to_string(kTurnWrite)};
        if (s.cpu >= 0) args.insert(args.end(), {"--cpu", std::to_string(s.cpu)});
        args.insert(args.end(), arm.args.begin(), arm.args.end());
        const fs::path ogreDir = runsDir / "ogre" / stem;  // the game writes ogre.log where it runs
        fs::create_directories(ogreDir);
        pids.push_back(startGame(s, args, ogreDir, runFile(stem, ".log"), ring[k][0], ring[(k + 1) % arms][1]));
        stems.push_back(stem);
      }
      // The first arm's first turn; then only the games hold the ring, so a game that dies breaks it
      // (its peers then read end-of-file and run on alone) instead of hanging them.
      const char token = 1;
      if (write(ring[0][1], &token, 1) != 1) throw std::runtime_error(std::string("write: ") + std::strerror(errno));
      for (const auto& link : ring) {
        close(link[0]);
        close(link[1]);
      }
      std::vector<int> statuses;
      for (const pid_t pid : pids) statuses.push_back(waitForGame(pid));
      for (size_t k = 0; k < arms; ++k) {
        const Arm& arm = s.arms[(k + size_t(round)) % arms];
        std::printf("round %d/%d  %dx%d %-7s %-8s", round + 1, s.rounds, width, height, car.c_str(), arm.name);
        if (statuses[k] != 0) {
          std::printf("\n");
          std::cerr << "fps_bench: " << stems[k] << " exited with status " << statuses[k] << ", see " << runFile(stems[k], ".log").string() << '\n';
          return false;
        }
        Run run = readFrames(runFile(stems[k], ".csv"), s.warmup, s.frames);
        run.report = readJson(runFile(stems[k], ".json"));
        run.order = int(k);
        std::printf("  %6.2f fps  cpu %6.1f ms/frame  hash %s\n", run.fps(), sum(run.column[kCpu]) / double(run.column[kCpu].size()),
                    run.report["state_hash"].get<std::string>().c_str());
        runs[car][arm.name].push_back(std::move(run));
      }
      if (renderer.empty()) renderer = glRenderer(runsDir / "ogre" / stems[0] / "ogre.log");
    }
  }
  return true;
}

// fps.json's layout for one resolution; false if the arms' state hashes differ.
bool summarise(const Settings& s, const std::vector<std::pair<std::string, std::string>>& cars, int width, int height,
               const std::string& renderer, RunsByCar& runs, json& result) {
  result = {{"settings",
             {{"scenario", "arena"}, {"speed", 40}, {"seed", s.seed}, {"width", width}, {"height", height}, {"rounds", s.rounds},
              {"frames", s.frames}, {"warmup", s.warmup}, {"fast_forward", s.fastForward}, {"gl_threads", s.glThreads}, {"cpu", s.cpu},
              {"renderer", renderer}, {"resamples", s.resamples}, {"block", s.block}}},
            {"cars", json::array()}};
  result["settings"]["cars_in_scene"] = runs.begin()->second["on"].front().report["cars"].size();
  bool hashesAgree = true;
  const long timed = s.frames - s.warmup;
  for (const auto& [car, model] : cars) {
    auto& arms = runs[car];
    const std::string hash = arms["on"].front().report["state_hash"];
    for (const Arm& arm : s.arms)
      for (size_t i = 0; i < arms[arm.name].size(); ++i)
        if (const std::string h = arms[arm.name][i].report["state_hash"]; h != hash) {
          std::cerr << "fps_bench: " << car << " " << arm.name << " round " << i + 1 << " at " << width << "x" << height
                    << ": state hash " << h << " differs from " << hash << " (deformation changed the physics)\n";
          hashesAgree = false;
        }
    json entry = {{"name", car}, {"path", model}, {"vertices", arms["on"].front().report["cars"][0]["vertices"]}, {"state_hash", hash}};
    for (const Arm& arm : s.arms) entry["arms"][arm.name] = armJson(arm, arms[arm.name]);
    entry["ratios"] = ratios(arms, s, timed, kMs);
    entry["cpu_ratios"] = ratios(arms, s, timed, kCpu);
    // Plot the round that is typical of the on/off comparison, not the luckiest or the unluckiest.
    std::vector<std::pair<double, int>> perRound;
    for (int r = 0; r < s.rounds; ++r) perRound.emplace_back(arms["on"][size_t(r)].fps() / arms["off"][size_t(r)].fps(), r);
    std::sort(perRound.begin(), perRound.end());
    entry["plot_round"] = perRound[perRound.size() / 2].second;
    result["cars"].push_back(entry);
  }
  return hashesAgree;
}

// Per car: the frame times of one round of every arm, then where the "on" arm's frames went
// (stacked), with the naive arm's warp + upload beside it.
std::string gnuplotScript(const json& result, const Settings& s) {
  std::ostringstream gp;
  const size_t panels = 2 * result["cars"].size();
  gp << "set terminal pngcairo size 1280," << 360 * panels << " font 'DejaVu Sans,10' noenhanced\n"
     << "set output '" << (s.out / "fps.png").string() << "'\n"
     << "set datafile separator ','\nset key below horizontal\nset grid\n"
     << "set xlabel 'simulated time (s)'\nset yrange [0:*]\n"
     << "set multiplot layout " << panels << ",1\n";
  const double first = double(s.fastForward + s.warmup) / 60.0;
  const std::string x = "(($1+" + std::to_string(s.fastForward) + ")/60.0)";
  for (const json& car : result["cars"]) {
    const int round = car["plot_round"];
    const std::string name = car["name"].get<std::string>() + " (" + std::to_string(car["vertices"].get<long>()) + " vertices)";
    const auto csvOf = [&](const char* arm) { return car["arms"][arm]["rounds"][round]["csv"].get<std::string>(); };
    gp << "set title '" << name << ", " << result["settings"]["cars_in_scene"].get<size_t>() << "-car arena, " << s.width << "x" << s.height << ", round " << round + 1
       << ": frame time of every arm; frames before " << fixed(first, 2) << " s are warm-up'\n"
       << "set ylabel 'frame time (ms)'\n"
       << "set arrow 1 from " << first << ", graph 0 to " << first << ", graph 1 nohead dashtype 2\n"
       << "plot ";
    const char* colours[] = {"#d62728", "#1f77b4", "#7f7f7f", "#ff9896", "#2ca02c"};
    for (size_t a = 0; a < s.arms.size(); ++a)
      gp << "'" << csvOf(s.arms[a].name) << "' skip 1 using " << x << ":2 with lines lw 1.3 lc rgb '" << colours[a] << "' title '"
         << s.arms[a].name << "'" << (a + 1 < s.arms.size() ? ", " : "\n");
    // Stacked: each curve is the sum of its part and every part below it. Columns: 3 warp, 4 upload,
    // 6 physics, 7 scene, 8 render, 9 swap.
    const std::string on = csvOf("on");
    const std::pair<const char*, const char*> layers[] = {
        {"($6+$3+$4+$7+$8+$9)", "swap"}, {"($6+$3+$4+$7+$8)", "render"}, {"($6+$3+$4+$7)", "scene"},
        {"($6+$3+$4)", "upload"},        {"($6+$3)", "warp"},            {"($6)", "physics"}};
    const char* layerColours[] = {"#9edae5", "#aec7e8", "#98df8a", "#ffbb78", "#d62728", "#c5b0d5"};
    gp << "set title '" << name << ": where the frames of \"on\" went (stacked), and the naive arm''s warp + upload'\n"
       << "set ylabel 'ms per frame'\nplot ";
    for (size_t l = 0; l < 6; ++l)
      gp << "'" << on << "' skip 1 using " << x << ":" << layers[l].first << " with filledcurves x1 lc rgb '" << layerColours[l]
         << "' title 'on: " << layers[l].second << "', ";
    gp << "'" << on << "' skip 1 using " << x << ":2 with lines lw 1 lc rgb '#000000' title 'on: wall time', "
       << "'" << on << "' skip 1 using " << x << ":12 with impulses lw 2 lc rgb '#8c564b' title 'on: crush redraws (beside the present)', "
       << "'" << csvOf("naive") << "' skip 1 using " << x << ":($3+$4) with impulses lw 2 lc rgb '#7f7f7f' title 'naive: warp + upload'\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

int benchmark(const Settings& s) {
  fs::create_directories(s.out / "runs");
  RunsByCar runs, lowRuns;
  std::string renderer;
  if (!runAll(s, s.cars, s.width, s.height, "", runs, renderer)) return 1;
  const bool low = s.lowWidth > 0;
  if (low && !runAll(s, s.cars, s.lowWidth, s.lowHeight, "-low", lowRuns, renderer)) return 1;

  json result, lowResult;
  bool hashesAgree = summarise(s, s.cars, s.width, s.height, renderer, runs, result);
  if (low) {
    hashesAgree = summarise(s, s.cars, s.lowWidth, s.lowHeight, renderer, lowRuns, lowResult) && hashesAgree;
    result["low_res"] = lowResult;
  }
  std::ofstream(s.out / "fps.json") << result.dump(2) << '\n';
  std::ofstream(s.out / "fps.gp") << gnuplotScript(result, s);
  std::printf("\n%zu-car arena, seed %ld, %s, LP_NUM_THREADS=%d; %d rounds of %ld drawn frames (first %ld warm-up) after %ld "
              "fast-forwarded; ratios: median [95 %% CI] of %d paired bootstrap resamples\n",
              result["settings"]["cars_in_scene"].get<size_t>(), s.seed, renderer.c_str(), s.glThreads, s.rounds, s.frames, s.warmup, s.fastForward, s.resamples);
  std::printf("\n%dx%d\n", s.width, s.height);
  for (const json& car : result["cars"]) printTable(car);
  if (low) {
    std::printf("\n%dx%d (low_res)\n", s.lowWidth, s.lowHeight);
    for (const json& car : lowResult["cars"]) printTable(car);
  }
  if (!hashesAgree) {
    std::cerr << "fps_bench: the arms' state hashes differ: the runs did not simulate the same physics\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::runOrSay("fps_bench", [&] { return benchmark(parseSettings(argc, argv)); });
}
