// budget_bench: the deformation's budget, headless, where nothing hides it: the 12-car charge arena
// with each body for --frames frames, and what the game's report says deformation cost per frame on
// the critical path (deform.frame_ms: the main thread drawing crush or waiting for it, + upload)
// and in CPU time on all threads (deform.frame_cpu_ms). It measures the work itself, so it
// resolves on any machine, GPU or none. With the warp micro-benchmarks' JSON (--warp-json) it adds
// the 100k dent's time over its floor's. scripts/bench runs it after fps_bench; alone:
//
//   budget_bench --game PATH --out DIR --car NAME=PATH.glb [--car ...] [--frames N] [--seed S]
//                [--warp-json PATH]
//
// It adds to DIR/fps.json (made when missing; its other fields are kept):
//   budget.<name>: p50, p99, max (deform.frame_ms, ms), cpu_p50, cpu_p99, cpu_max (deform.frame_cpu_ms),
//                  lag_frames_max, vertices (per car body), state_hash, frames, seed
//   micro: dent_us, floor_us (cpu_time of BM_WarpImpact/indexed/100000 and BM_WarpFloor/100000),
//          floor_ratio (dent_us / floor_us); absent without --warp-json
// Each run leaves DIR/runs/budget-<name>.{json,log}.
#include "bench_cli.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using bench::integerOption;
using bench::readJson;
using bench::UsageError;

struct Settings {
  std::string game;
  fs::path out;
  std::vector<std::pair<std::string, std::string>> cars;  // name, model path
  long frames = 600;
  long seed = 1;
  fs::path warpJson;  // empty: no micro section
};

Settings parse(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    const std::string value = bench::optionValue(argc, argv, i);
    if (option == "--game") s.game = fs::absolute(value).string();
    else if (option == "--out") s.out = value;
    else if (option == "--car") s.cars.push_back(bench::carOption(value));
    else if (option == "--frames") s.frames = integerOption(option, value, 1, 1'000'000);
    else if (option == "--seed") s.seed = integerOption(option, value, 0, 4294967295L);
    else if (option == "--warp-json") s.warpJson = value;
    else throw UsageError{"unknown option '" + option + "'"};
  }
  if (s.game.empty() || s.out.empty() || s.cars.empty()) throw UsageError{"--game, --out and at least one --car are needed"};
  return s;
}

std::string quoted(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) {
    if (c == '\'') q.append("'\\''");
    else q.push_back(c);
  }
  return q + "'";
}

// One body's headless arena run; its budget entry.
json budgetOf(const Settings& s, const std::string& name, const std::string& model) {
  const fs::path report = s.out / "runs" / ("budget-" + name + ".json"), log = s.out / "runs" / ("budget-" + name + ".log");
  std::string command = quoted(s.game);
  for (const std::string& a : {std::string("--headless"), std::string("--scenario"), std::string("arena"), std::string("--car"), model,
                               std::string("--seed"), std::to_string(s.seed), std::string("--frames"), std::to_string(s.frames),
                               std::string("--report"), report.string()}) {
    // Appended piecewise: "literal" + std::string trips a false -Wrestrict in GCC 12.
    command += ' ';
    command += quoted(a);
  }
  command += " >";
  command += quoted(log.string());
  command += " 2>&1";
  if (std::system(command.c_str()) != 0) throw std::runtime_error(name + ": the game failed (see " + log.string() + ")");
  const json r = readJson(report);
  const json& ms = r.at("deform").at("frame_ms");
  const json& cpu = r.at("deform").at("frame_cpu_ms");
  return {{"p50", ms.at("p50")},   {"p99", ms.at("p99")},       {"max", ms.at("max")},
          {"cpu_p50", cpu.at("p50")}, {"cpu_p99", cpu.at("p99")}, {"cpu_max", cpu.at("max")},
          {"lag_frames_max", r.at("deform").at("lag_frames_max")}, {"vertices", r.at("cars").at(0).at("vertices")},
          {"state_hash", r.at("state_hash")}, {"frames", s.frames}, {"seed", s.seed}};
}

// cpu_time of a named benchmark in Google Benchmark's JSON, us.
double cpuMicroseconds(const json& results, const std::string& name) {
  for (const json& b : results.at("benchmarks"))
    if (b.at("name") == name) {
      const std::string unit = b.value("time_unit", "ns");
      const double scale = unit == "ns" ? 1e-3 : unit == "us" ? 1.0 : unit == "ms" ? 1e3 : 1e6;
      return b.at("cpu_time").get<double>() * scale;
    }
  throw std::runtime_error("no " + name + " in the warp benchmarks' results");
}

int run(const Settings& s) {
  fs::create_directories(s.out / "runs");
  const fs::path fpsJson = s.out / "fps.json";
  json result = fs::exists(fpsJson) ? readJson(fpsJson) : json::object();
  std::printf("deformation budget: %zu-body headless arena, seed %ld, %ld frames (ms per frame)\n", s.cars.size(), s.seed, s.frames);
  std::printf("%-10s %9s %9s %9s %9s %9s %5s\n", "body", "p50", "p99", "max", "cpu_p99", "cpu_max", "lag");
  for (const auto& [name, model] : s.cars) {
    const json b = budgetOf(s, name, model);
    result["budget"][name] = b;
    std::printf("%-10s %9.3f %9.3f %9.3f %9.3f %9.3f %5d\n", name.c_str(), b["p50"].get<double>(), b["p99"].get<double>(),
                b["max"].get<double>(), b["cpu_p99"].get<double>(), b["cpu_max"].get<double>(), b["lag_frames_max"].get<int>());
  }
  if (!s.warpJson.empty()) {
    const json warp = readJson(s.warpJson);
    const double dent = cpuMicroseconds(warp, "BM_WarpImpact/indexed/100000"), floor = cpuMicroseconds(warp, "BM_WarpFloor/100000");
    result["micro"] = {{"dent_us", dent}, {"floor_us", floor}, {"floor_ratio", dent / floor}};
    std::printf("100k dent %.2f us, its floor %.2f us: %.2fx the floor\n", dent, floor, dent / floor);
  }
  std::ofstream out(fpsJson);
  out << result.dump(2) << '\n';
  if (!out) throw std::runtime_error(fpsJson.string() + ": cannot write");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::runOrSay("budget_bench", [&] { return run(parse(argc, argv)); });
}
