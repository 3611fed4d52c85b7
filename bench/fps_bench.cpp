// fps_bench: what deformation and effects cost in frames per second. Runs the game (a real window,
// the 8-car pile-up) with deformation on (indexed), off (--no-deform), the naive peer (--warp naive)
// and effects off (--no-effects, deformation on), alternating on, off, naive, nofx, on, off, ... so
// that drift in the machine's load falls on every arm alike; then compares the arms round by round. scripts/bench drives it (and the warp
// micro-benchmarks and the plot); run it alone as
//
//   fps_bench --game PATH --out DIR --car NAME=PATH.glb [--car ...] [--rounds N] [--frames N]
//             [--warmup N] [--fast-forward N] [--seed S] [--width W] [--height H]
//
// Every run simulates --fast-forward frames undrawn (the approach: cars far apart, nothing to
// measure), then draws --frames frames; the first --warmup drawn frames (shader compilation, first
// uploads) are left out of every figure. Each run leaves DIR/runs/<car>-<arm>-<round>.{json,csv,log}:
// the game's report, its per-frame CSV and its output.
//
// DIR/fps.json:
//   settings: scenario, seed, width, height, rounds, frames, warmup, fast_forward, renderer (GL_RENDERER)
//   cars[]: name, path, vertices (per car body), state_hash (the same in every run, or fps_bench fails)
//     arms.{on,off,naive,nofx}:
//       args                     the game options that make the arm
//       fps                      median over rounds of the run's fps: timed frames / their summed wall time
//       frame_ms.p50, .p99       medians over rounds of the run's frame-time percentiles, ms
//       deform_ms_per_frame      median over rounds of (warp + upload) ms per timed frame
//       warp_ms_per_frame        ... finding and moving vertices, normals
//       upload_ms_per_frame      ... writing them to the vertex buffers
//       impacts_timed            impacts that dented a body during the timed frames
//       report                   from the game's report, whole run including fast-forward and warm-up:
//                                impacts, vertices_moved, upload_bytes, cpu_ms (deform.cpu_ms, median)
//       rounds[]                 per round: fps, p50_ms, p99_ms, warp_ms, upload_ms (summed over timed
//                                frames), impacts_timed, csv (the run's frame-times file)
//     ratios.{fps_on_off, fps_naive_off, p99_on_off, p99_naive_off, fps_on_nofx, p99_on_nofx}:
//       median, min, max over rounds, rounds[] — round i of one arm against round i of the other
//   plot: the round drawn in fps.png for each car (the one whose fps on/off ratio is the median)
//
// DIR/fps.gp is the gnuplot script that draws DIR/fps.png from the runs' CSV files.
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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
};

struct Arm {
  const char* name;
  const char* title;  // in the plot
  std::vector<std::string> args;
};
const std::vector<Arm> kArms = {{"on", "deform on", {}},
                                {"off", "deform off", {"--no-deform"}},
                                {"naive", "deform naive", {"--warp", "naive"}},
                                {"nofx", "effects off", {"--no-effects"}}};

// One run, reduced to what the timed frames (after the warm-up) cost.
struct Run {
  double fps = 0.0, p50 = 0.0, p99 = 0.0, warpMs = 0.0, uploadMs = 0.0;
  long impactsTimed = 0;
  json report;
  fs::path csv;
};

struct UsageError {
  std::string message;
};

long integerOption(const std::string& option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || value < lo || value > hi)
    throw UsageError{option + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + text + "'"};
  return value;
}

Settings parseSettings(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    if (i + 1 >= argc) throw UsageError{option + ": needs a value (or unknown option)"};
    const std::string value = argv[++i];
    if (option == "--game") s.game = value;
    else if (option == "--out") s.out = value;
    else if (option == "--car") {
      const size_t eq = value.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == value.size()) throw UsageError{"--car: expected NAME=PATH, got '" + value + "'"};
      s.cars.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    } else if (option == "--rounds") s.rounds = int(integerOption(option, value, 1, 100));
    else if (option == "--frames") s.frames = integerOption(option, value, 1, 1'000'000);
    else if (option == "--warmup") s.warmup = integerOption(option, value, 0, 1'000'000);
    else if (option == "--fast-forward") s.fastForward = integerOption(option, value, 0, 1'000'000);
    else if (option == "--seed") s.seed = integerOption(option, value, 0, 4294967295L);
    else if (option == "--width") s.width = int(integerOption(option, value, 320, 7680));
    else if (option == "--height") s.height = int(integerOption(option, value, 240, 4320));
    else throw UsageError{option + ": unknown option"};
  }
  if (s.game.empty() || s.out.empty() || s.cars.empty()) throw UsageError{"--game, --out and at least one --car are required"};
  if (s.warmup >= s.frames) throw UsageError{"--warmup: must be less than --frames"};
  return s;
}

// Runs the game in `dir` (its ogre.log lands there), output to `log`; returns its exit status.
int runGame(const std::string& game, const std::vector<std::string>& args, const fs::path& dir, const fs::path& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(game.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0 || !std::freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(127);
    execv(game.c_str(), argv.data());
    _exit(127);
  }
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

// The frame-times CSV: frame,ms,warp_ms,upload_ms,impacts; rows before `warmup` are left out.
Run readFrames(const fs::path& csv, long warmup, long frames) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line) || line != "frame,ms,warp_ms,upload_ms,impacts")
    throw std::runtime_error(csv.string() + ": not a frame-times file with deformation columns");
  Run run;
  run.csv = csv;
  std::vector<double> ms;
  double totalMs = 0.0;
  long rows = 0;
  for (; std::getline(in, line); ++rows) {
    long frame = 0, impacts = 0;
    double frameMs = 0, warpMs = 0, uploadMs = 0;
    if (std::sscanf(line.c_str(), "%ld,%lf,%lf,%lf,%ld", &frame, &frameMs, &warpMs, &uploadMs, &impacts) != 5)
      throw std::runtime_error(csv.string() + ": malformed row '" + line + "'");
    if (frame < warmup) continue;
    ms.push_back(frameMs);
    totalMs += frameMs;
    run.warpMs += warpMs;
    run.uploadMs += uploadMs;
    run.impactsTimed += impacts;
  }
  if (rows != frames) throw std::runtime_error(csv.string() + ": " + std::to_string(rows) + " frames, expected " + std::to_string(frames));
  run.fps = 1000.0 * double(ms.size()) / totalMs;
  run.p50 = percentile(ms, 50.0);
  run.p99 = percentile(ms, 99.0);
  return run;
}

json readJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  return json::parse(in);
}

std::string glRenderer(const fs::path& ogreLog) {
  std::ifstream in(ogreLog);
  for (std::string line; std::getline(in, line);)
    if (const size_t at = line.find("GL_RENDERER = "); at != std::string::npos) return line.substr(at + 14);
  return "unknown";
}

// Round i of arm a against round i of arm b.
json ratio(const std::vector<Run>& a, const std::vector<Run>& b, double Run::*field) {
  std::vector<double> r;
  for (size_t i = 0; i < a.size(); ++i) r.push_back(a[i].*field / b[i].*field);
  return {{"median", median(r)}, {"min", *std::min_element(r.begin(), r.end())},
          {"max", *std::max_element(r.begin(), r.end())}, {"rounds", r}};
}

json armJson(const Arm& arm, const std::vector<Run>& runs, long timedFrames) {
  std::vector<double> fps, p50, p99, warp, upload, cpu;
  json rounds = json::array();
  for (const Run& r : runs) {
    fps.push_back(r.fps);
    p50.push_back(r.p50);
    p99.push_back(r.p99);
    warp.push_back(r.warpMs / double(timedFrames));
    upload.push_back(r.uploadMs / double(timedFrames));
    cpu.push_back(r.report["deform"]["cpu_ms"].get<double>());
    rounds.push_back({{"fps", r.fps}, {"p50_ms", r.p50}, {"p99_ms", r.p99}, {"warp_ms", r.warpMs},
                      {"upload_ms", r.uploadMs}, {"impacts_timed", r.impactsTimed}, {"csv", r.csv.string()}});
  }
  std::vector<double> deform(warp.size());
  for (size_t i = 0; i < warp.size(); ++i) deform[i] = warp[i] + upload[i];
  const json& d = runs.front().report["deform"];  // the same in every round: the physics is
  return {{"args", arm.args},
          {"fps", median(fps)},
          {"frame_ms", {{"p50", median(p50)}, {"p99", median(p99)}}},
          {"deform_ms_per_frame", median(deform)},
          {"warp_ms_per_frame", median(warp)},
          {"upload_ms_per_frame", median(upload)},
          {"impacts_timed", runs.front().impactsTimed},
          {"report",
           {{"impacts", d["impacts"]}, {"vertices_moved", d["vertices_moved"]}, {"upload_bytes", d["upload_bytes"]},
            {"cpu_ms", median(cpu)}}},
          {"rounds", rounds}};
}

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string spread(const json& r, int decimals) {
  return fixed(r["median"], decimals) + " [" + fixed(r["min"], decimals) + ".." + fixed(r["max"], decimals) + "]";
}

void printTable(const json& car, const Settings& s) {
  std::printf("\n%s: %ld vertices per body, state hash %s\n", car["name"].get<std::string>().c_str(),
              car["vertices"].get<long>(), car["state_hash"].get<std::string>().c_str());
  std::printf("  %-6s %7s %8s %8s %11s %11s %8s %9s %10s\n", "arm", "fps", "p50 ms", "p99 ms", "warp ms/f", "upload ms/f",
              "impacts", "verts", "upload MB");
  for (const Arm& arm : kArms) {
    const json& a = car["arms"][arm.name];
    std::printf("  %-6s %7.2f %8.1f %8.1f %11.3f %11.3f %8ld %9ld %10.1f\n", arm.name, a["fps"].get<double>(),
                a["frame_ms"]["p50"].get<double>(), a["frame_ms"]["p99"].get<double>(), a["warp_ms_per_frame"].get<double>(),
                a["upload_ms_per_frame"].get<double>(), a["report"]["impacts"].get<long>(),
                a["report"]["vertices_moved"].get<long>(), a["report"]["upload_bytes"].get<double>() / 1e6);
  }
  const json& r = car["ratios"];
  std::printf("  fps on/off %s   naive/off %s   p99 on/off %s   naive/off %s   (median [min..max] of %d rounds)\n",
              spread(r["fps_on_off"], 3).c_str(), spread(r["fps_naive_off"], 3).c_str(), spread(r["p99_on_off"], 3).c_str(),
              spread(r["p99_naive_off"], 3).c_str(), s.rounds);
  std::printf("  effects: fps on/nofx %s   p99 on/nofx %s\n", spread(r["fps_on_nofx"], 3).c_str(),
              spread(r["p99_on_nofx"], 3).c_str());
}

// Frame times of one round of every arm, a panel per car; deformation ms of the deforming arms on
// the right-hand axis, so a spike in frame time can be matched to the dent that caused it.
std::string gnuplotScript(const json& result, const Settings& s) {
  std::ostringstream gp;
  const size_t panels = result["cars"].size();
  gp << "set terminal pngcairo size 1280," << 420 * panels << " font 'DejaVu Sans,10' noenhanced\n"
     << "set output '" << (s.out / "fps.png").string() << "'\n"
     << "set datafile separator ','\nset key below horizontal\nset grid\n"
     << "set xlabel 'simulated time (s)'\nset ylabel 'frame time (ms)'\nset y2label 'deformation, warp + upload (ms)'\n"
     << "set ytics nomirror\nset y2tics\nset yrange [0:*]\nset y2range [0:*]\n"
     << "set multiplot layout " << panels << ",1\n";
  const double first = double(s.fastForward + s.warmup) / 60.0;
  for (const json& car : result["cars"]) {
    const int round = car["plot_round"];
    gp << "set title '" << car["name"].get<std::string>() << " (" << car["vertices"].get<long>()
       << " vertices), 8-car pile-up, " << s.width << "x" << s.height << ", round " << round + 1
       << "; frames before " << fixed(first, 2) << " s are warm-up'\n"
       << "set arrow 1 from " << first << ", graph 0 to " << first << ", graph 1 nohead dashtype 2\n"
       << "plot ";
    const char* colours[] = {"#d62728", "#1f77b4", "#7f7f7f", "#2ca02c"};
    for (size_t a = 0; a < kArms.size(); ++a) {
      const std::string csv = car["arms"][kArms[a].name]["rounds"][round]["csv"];
      gp << "'" << csv << "' skip 1 using (($1+" << s.fastForward << ")/60.0):2 with lines lw 1.5 lc rgb '" << colours[a]
         << "' title '" << kArms[a].title << "', ";
    }
    for (size_t a : {size_t(0), size_t(2)}) {
      const std::string csv = car["arms"][kArms[a].name]["rounds"][round]["csv"];
      gp << "'" << csv << "' skip 1 using (($1+" << s.fastForward << ")/60.0):($3+$4) axes x1y2 with impulses lw 2 lc rgb '"
         << colours[a] << "' title '" << kArms[a].name << ": deformation ms'" << (a == 0 ? ", " : "\n");
    }
  }
  gp << "unset multiplot\n";
  return gp.str();
}

int benchmark(const Settings& s) {
  const fs::path runsDir = s.out / "runs";
  fs::create_directories(runsDir);
  std::map<std::string, std::map<std::string, std::vector<Run>>> runs;  // car, arm, rounds
  std::string renderer;
  for (int round = 0; round < s.rounds; ++round) {
    for (const auto& [car, model] : s.cars) {
      for (const Arm& arm : kArms) {
        const std::string stem = car + "-" + arm.name + "-" + std::to_string(round + 1);
        const fs::path report = fs::absolute(runsDir / (stem + ".json")), csv = fs::absolute(runsDir / (stem + ".csv"));
        std::vector<std::string> args = {"--scenario", "pileup", "--seed", std::to_string(s.seed), "--car", model,
                                         "--frames", std::to_string(s.frames), "--fast-forward", std::to_string(s.fastForward),
                                         "--no-vsync", "--width", std::to_string(s.width), "--height", std::to_string(s.height),
                                         "--report", report.string(), "--frame-times", csv.string()};
        args.insert(args.end(), arm.args.begin(), arm.args.end());
        std::printf("round %d/%d  %-7s %-6s", round + 1, s.rounds, car.c_str(), arm.name);
        const int status = runGame(s.game, args, runsDir, runsDir / (stem + ".log"));
        if (status != 0) {
          std::printf("\n");
          std::cerr << "fps_bench: " << stem << " exited with status " << status << ", see " << (runsDir / (stem + ".log")).string() << '\n';
          return 1;
        }
        Run run = readFrames(csv, s.warmup, s.frames);
        run.report = readJson(report);
        std::printf("  %6.2f fps  p99 %7.1f ms  hash %s\n", run.fps, run.p99, run.report["state_hash"].get<std::string>().c_str());
        runs[car][arm.name].push_back(std::move(run));
        if (renderer.empty()) renderer = glRenderer(runsDir / "ogre.log");
      }
    }
  }

  json result = {{"settings",
                  {{"scenario", "pileup"}, {"seed", s.seed}, {"width", s.width}, {"height", s.height}, {"rounds", s.rounds},
                   {"frames", s.frames}, {"warmup", s.warmup}, {"fast_forward", s.fastForward}, {"renderer", renderer}}},
                 {"cars", json::array()}};
  bool hashesAgree = true;
  for (const auto& [car, model] : s.cars) {
    auto& arms = runs[car];
    const std::string hash = arms["on"].front().report["state_hash"];
    for (const Arm& arm : kArms)
      for (size_t i = 0; i < arms[arm.name].size(); ++i)
        if (const std::string h = arms[arm.name][i].report["state_hash"]; h != hash) {
          std::cerr << "fps_bench: " << car << " " << arm.name << " round " << i + 1 << ": state hash " << h << " differs from "
                    << hash << " (deformation changed the physics)\n";
          hashesAgree = false;
        }
    json entry = {{"name", car}, {"path", model}, {"vertices", arms["on"].front().report["cars"][0]["vertices"]}, {"state_hash", hash}};
    const long timed = s.frames - s.warmup;
    for (const Arm& arm : kArms) entry["arms"][arm.name] = armJson(arm, arms[arm.name], timed);
    entry["ratios"] = {{"fps_on_off", ratio(arms["on"], arms["off"], &Run::fps)},
                       {"fps_naive_off", ratio(arms["naive"], arms["off"], &Run::fps)},
                       {"p99_on_off", ratio(arms["on"], arms["off"], &Run::p99)},
                       {"p99_naive_off", ratio(arms["naive"], arms["off"], &Run::p99)},
                       {"fps_on_nofx", ratio(arms["on"], arms["nofx"], &Run::fps)},
                       {"p99_on_nofx", ratio(arms["on"], arms["nofx"], &Run::p99)}};
    // Plot the round that is typical of the on/off comparison, not the luckiest or the unluckiest.
    const std::vector<double> perRound = entry["ratios"]["fps_on_off"]["rounds"];
    std::vector<size_t> order(perRound.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return perRound[a] < perRound[b]; });
    entry["plot_round"] = order[order.size() / 2];
    result["cars"].push_back(entry);
  }

  std::ofstream(s.out / "fps.json") << result.dump(2) << '\n';
  std::ofstream(s.out / "fps.gp") << gnuplotScript(result, s);
  std::printf("\n8-car pile-up, seed %ld, %dx%d, %s; %d rounds of %ld drawn frames (first %ld warm-up) after %ld fast-forwarded\n",
              s.seed, s.width, s.height, renderer.c_str(), s.rounds, s.frames, s.warmup, s.fastForward);
  for (const json& car : result["cars"]) printTable(car, s);
  if (!hashesAgree) {
    std::cerr << "fps_bench: the arms' state hashes differ: the runs did not simulate the same physics\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Settings settings;
  try {
    settings = parseSettings(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "fps_bench: " << e.message << '\n';
    return 2;
  }
  try {
    return benchmark(settings);
  } catch (const std::exception& e) {
    std::cerr << "fps_bench: " << e.what() << '\n';
    return 1;
  }
}
