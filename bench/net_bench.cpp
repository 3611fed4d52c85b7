// net_bench: what a network race costs. Runs one server (headless) and its clients on loopback
// through the crumple binary — --clients headless ones and, with --windowed, one more that draws the
// race in a window — then the same scenario for the same frames on one machine (headless, the
// reference), all in one run. scripts/bench drives it; alone:
//
//   net_bench --game PATH --out DIR [--clients N] [--windowed] [--frames F] [--port P]
//             [--scenario pileup|race] [--opponents N]
//
// CPU time is each process's own (wait4's rusage: user + system), so no process's figure depends
// on what it reports of itself. Every client's bodies must end bit-identical to the server's
// (cars[].body_hash), or net_bench exits 1.
//
// DIR/net.json:
//   settings: scenario, opponents, frames, clients, windowed
//   server: cpu_s, cpu_ms_per_frame, sent_kbit_per_s (all clients), damage_messages
//   clients[]: kind (headless|windowed), kbit_per_s (received), snapshots, damage_messages, dents,
//              dent_latency_steps {mean, max}, cpu_s, cpu_ms_per_frame (the whole process, loading the car
//              and building its bodies included), loop_cpu_ms_per_frame (the client's own figure for
//              its frame loop alone), bodies_equal
//   offline: cpu_s, cpu_ms_per_frame (the same race simulated and dented on one machine, loading
//            included)
//   ratios: headless_client_cpu_per_offline, windowed_client_cpu_per_offline, server_cpu_per_offline
// DIR/net-runs/ keeps every process's report and log.
#include "bench_cli.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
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
  int clients = 3;
  bool windowed = false;
  long frames = 600;
  int port = 47117;
  std::string scenario = "pileup";
  int opponents = 7;
};

Settings parse(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string o = argv[i];
    if (o == "--windowed") {
      s.windowed = true;
      continue;
    }
    const std::string v = bench::optionValue(argc, argv, i);
    if (o == "--game") s.game = v;
    else if (o == "--out") s.out = v;
    else if (o == "--clients") s.clients = int(integerOption(o, v, 0, 7));
    else if (o == "--frames") s.frames = integerOption(o, v, 60, 100000);
    else if (o == "--port") s.port = int(integerOption(o, v, 1024, 65535));
    else if (o == "--scenario") s.scenario = v;
    else if (o == "--opponents") s.opponents = int(integerOption(o, v, 0, 11));
    else throw UsageError{o + ": unknown option"};
  }
  if (s.game.empty() || s.out.empty()) throw UsageError{"--game and --out are required"};
  if (s.clients + (s.windowed ? 1 : 0) < 1) throw UsageError{"--clients: at least one client (or --windowed)"};
  return s;
}

// A started process of the game; finish() waits for it and gives its CPU seconds.
struct Child {
  pid_t pid = -1;
  std::string name;
};

Child launch(const Settings& s, const fs::path& runs, const std::string& name, std::vector<std::string> args) {
  args.insert(args.end(), {"--report", (runs / (name + ".json")).string()});
  std::vector<char*> argv{const_cast<char*>(s.game.c_str())};
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    const fs::path log = runs / (name + ".log");
    // In the runs folder, so a windowed client's ogre.log lands there too.
    if (chdir(runs.c_str()) != 0 || !std::freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(127);
    execv(s.game.c_str(), argv.data());
    _exit(127);
  }
  return {pid, name};
}

double finish(const Child& child) {
  int status = 0;
  rusage usage{};
  if (wait4(child.pid, &status, 0, &usage) != child.pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(child.name + " failed (see its log in net-runs/)");
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

std::vector<std::string> bodyHashes(const json& report) {
  std::vector<std::string> out;
  for (const json& car : report["cars"]) out.push_back(car["body_hash"]);
  return out;
}

int run(const Settings& s) {
  const fs::path runs = s.out / "net-runs";
  fs::create_directories(runs);
  const std::string address = "127.0.0.1:" + std::to_string(s.port);
  const std::vector<std::string> scenario{"--scenario", s.scenario, "--opponents", std::to_string(s.opponents)};
  const int players = s.clients + (s.windowed ? 1 : 0);
  std::vector<std::string> serverArgs{"--serve", address, "--clients", std::to_string(players), "--frames", std::to_string(s.frames),
                                      "--headless", "--wait", "120"};
  serverArgs.insert(serverArgs.end(), scenario.begin(), scenario.end());
  const Child server = launch(s, runs, "server", serverArgs);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::vector<Child> clients;
  for (int i = 0; i < s.clients; ++i) clients.push_back(launch(s, runs, "headless-" + std::to_string(i), {"--join", address, "--headless"}));
  if (s.windowed) clients.push_back(launch(s, runs, "windowed", {"--join", address, "--camera", "orbit"}));
  const double serverCpu = finish(server);
  std::vector<double> clientCpu;
  for (const Child& c : clients) clientCpu.push_back(finish(c));
  // The reference, after the race so it does not compete with it for the CPU.
  std::vector<std::string> offlineArgs{"--headless", "--frames", std::to_string(s.frames)};
  offlineArgs.insert(offlineArgs.end(), scenario.begin(), scenario.end());
  const double offlineCpu = finish(launch(s, runs, "offline", offlineArgs));

  const json serverReport = readJson(runs / "server.json");
  const double frames = double(s.frames);
  json out;
  out["settings"] = {{"scenario", s.scenario}, {"opponents", s.opponents}, {"frames", s.frames}, {"clients", s.clients}, {"windowed", s.windowed}};
  out["server"] = {{"cpu_s", serverCpu},
                   {"cpu_ms_per_frame", 1000.0 * serverCpu / frames},
                   {"sent_kbit_per_s", serverReport["net"]["sent_kbit_per_s"]},
                   {"damage_messages", serverReport["net"]["damage_sequence"]}};
  out["offline"] = {{"cpu_s", offlineCpu}, {"cpu_ms_per_frame", 1000.0 * offlineCpu / frames}};
  bool allEqual = true;
  double headlessCpu = 0.0, windowedCpu = 0.0;
  for (size_t i = 0; i < clients.size(); ++i) {
    const json r = readJson(runs / (clients[i].name + ".json"));
    const bool equal = bodyHashes(r) == bodyHashes(serverReport);
    allEqual = allEqual && equal;
    const bool windowed = clients[i].name == "windowed";
    (windowed ? windowedCpu : headlessCpu) += clientCpu[i];
    out["clients"].push_back({{"kind", windowed ? "windowed" : "headless"},
                              {"kbit_per_s", r["net"]["kbit_per_s"]},
                              {"snapshots", r["net"]["snapshots"]},
                              {"damage_messages", r["net"]["damage_messages"]},
                              {"dents", r["net"]["dents"]},
                              {"dent_latency_steps", r["net"]["dent_latency_steps"]},
                              {"cpu_s", clientCpu[i]},
                              {"cpu_ms_per_frame", 1000.0 * clientCpu[i] / frames},
                              {"loop_cpu_ms_per_frame", r["net"]["cpu_ms_per_frame"]},
                              {"bodies_equal", equal}});
  }
  out["ratios"] = {{"server_cpu_per_offline", serverCpu / offlineCpu}};
  if (s.clients > 0) out["ratios"]["headless_client_cpu_per_offline"] = headlessCpu / s.clients / offlineCpu;
  if (s.windowed) out["ratios"]["windowed_client_cpu_per_offline"] = windowedCpu / offlineCpu;
  std::ofstream(s.out / "net.json") << out.dump(2) << '\n';
  std::cout << out.dump(2) << '\n';
  if (!allEqual) {
    std::cerr << "net_bench: a client's bodies differ from the server's\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::runOrSay("net_bench", [&] { return run(parse(argc, argv)); });
}
