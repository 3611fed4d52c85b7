// Network races on loopback through the real binary: a server and headless clients as processes,
// every one of them under a deadline (a hang fails the test). The bodies must come out bit-identical
// everywhere (cars[].body_hash), through a late join, a disconnect, a killed peer, packet loss and
// reordering (a UDP relay in this test between a client and the server), and bad packets.
#include "crumple/net/client.hpp"
#include "crumple/net/host.hpp"
#include "crumple/net/protocol.hpp"
#include "loopback.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <chrono>
#include <deque>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace crumple;

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

using net_test::freePort;

// One crumple (or crumple-server) process with its stdout and stderr in files.
class Process {
 public:
  Process(const fs::path& dir, const std::string& name, const std::vector<std::string>& args, const char* exe = CRUMPLE_EXE)
      : err_(dir / (name + ".err")), out_(dir / (name + ".out")) {
    std::vector<std::string> argv{exe};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> raw;
    for (std::string& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, exe, &files, nullptr, raw.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&files);
  }
  ~Process() {
    if (pid_ > 0 && status_ < 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // The exit status, or -1 when it had to be killed at the deadline.
  int wait(double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (status_ < 0) {
      int raw = 0;
      if (waitpid(pid_, &raw, WNOHANG) == pid_) {
        status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
        break;
      }
      if (Clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        status_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return status_;
  }
  // Whether it has exited (or been killed) by now; it is left running.
  bool exited() {
    int raw = 0;
    if (status_ == -100 && waitpid(pid_, &raw, WNOHANG) == pid_) status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    return status_ != -100;
  }
  void killNow() { kill(pid_, SIGKILL); }
  void signal(int number) { kill(pid_, number); }
  // Its resident memory now, kB (0 once it has gone).
  long rssKb() const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    return 0;
  }
  // Waits (bounded) until stderr has `what` at least `count` times.
  bool waitForCount(const std::string& what, int count, double seconds) const {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < deadline) {
      if (countOf(err(), what) >= count) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  std::string err() const { return slurp(err_); }
  std::string out() const { return slurp(out_); }
  // Waits (bounded) until the process has written `what` to stderr.
  bool waitForLog(const std::string& what, double seconds) const {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < deadline) {
      if (err().find(what) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -100;
  fs::path err_, out_;
};

// A UDP relay between one client and the server that loses and reorders datagrams: each one is
// dropped with probability `loss`, and with probability `reorder` held back until the next one in
// the same direction has gone, or for kMaxHold at most. Both directions, ENet's acknowledgements
// and resends included.
// Server-to-player datagrams that carry `marker` are dropped for `seconds` after the first of them.
struct Blackout {
  std::vector<uint8_t> marker;
  double seconds = 0.0;
};

// `oneWaySeconds`: each datagram is delivered that long after it came (both ways: the round trip is
// twice it).
class LossyRelay {
 public:
  LossyRelay(uint16_t serverPort, double loss, double reorder, Blackout blackout = {}, double oneWaySeconds = 0.0)
      : loss_(loss), reorder_(reorder), blackout_(std::move(blackout)),
        delay_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(oneWaySeconds))) {
    front_ = socket(AF_INET, SOCK_DGRAM, 0);
    back_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(front_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    bind(back_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(front_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    server_ = a;
    server_.sin_port = htons(serverPort);
    up_.fd = back_;
    up_.to = &server_;
    down_.fd = front_;
    down_.to = &client_;
    thread_ = std::thread([this] { run(); });
  }
  ~LossyRelay() {
    stop_ = true;
    thread_.join();
    close(front_);
    close(back_);
  }
  uint16_t port() const { return port_; }
  long dropped() const { return dropped_; }
  long reordered() const { return reordered_; }
  long blackedOut() const { return blackedOut_; }

 private:
  using Clock = std::chrono::steady_clock;
  // A bad link reorders within tens of milliseconds: long enough here for a held snapshot to be
  // overtaken by the next (50 ms later). Held until the next datagram alone, one sent before a pause
  // (connecting, waiting for players) would come seconds late; ENet would take that for the link's
  // round trip and wait seconds before resending anything, and the reliable channel would stall.
  static constexpr auto kMaxHold = std::chrono::milliseconds(60);
  struct Direction {
    int fd = -1;
    const sockaddr_in* to = nullptr;
    std::vector<uint8_t> held;
    bool holding = false;
    Clock::time_point heldSince;
    std::deque<std::pair<Clock::time_point, std::vector<uint8_t>>> inFlight;  // (due, datagram)
  };
  void send(Direction& dir, const std::vector<uint8_t>& p) const { dir.inFlight.push_back({Clock::now() + delay_, p}); }
  static void deliverDue(Direction& dir) {
    while (!dir.inFlight.empty() && dir.inFlight.front().first <= Clock::now()) {
      const std::vector<uint8_t>& p = dir.inFlight.front().second;
      sendto(dir.fd, p.data(), p.size(), 0, reinterpret_cast<const sockaddr*>(dir.to), sizeof *dir.to);
      dir.inFlight.pop_front();
    }
  }
  void forward(Direction& dir, const std::vector<uint8_t>& packet) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    if (unit(random_) < loss_) {
      ++dropped_;
      return;
    }
    if (!dir.holding && unit(random_) < reorder_) {
      dir.held = packet;
      dir.holding = true;
      dir.heldSince = Clock::now();
      ++reordered_;
      return;
    }
    send(dir, packet);
    if (dir.holding) {
      send(dir, dir.held);
      dir.holding = false;
    }
  }
  void releaseLate(Direction& dir) const {
    if (!dir.holding || Clock::now() - dir.heldSince < kMaxHold) return;
    send(dir, dir.held);
    dir.holding = false;
  }
  bool blackedOut(std::span<const uint8_t> datagram) {
    if (blackout_.marker.empty() || std::ranges::search(datagram, blackout_.marker).empty()) return false;
    const auto now = Clock::now();
    if (!blackoutStart_) blackoutStart_ = now;
    if (std::chrono::duration<double>(now - *blackoutStart_).count() >= blackout_.seconds) return false;
    ++blackedOut_;
    return true;
  }
  void run() {
    bool haveClient = false;
    std::vector<uint8_t> buffer(65536);
    while (!stop_) {
      pollfd fds[2] = {{front_, POLLIN, 0}, {back_, POLLIN, 0}};
      if (::poll(fds, 2, 1) > 0) {
        if (fds[0].revents & POLLIN) {
          socklen_t len = sizeof client_;
          const ssize_t n = recvfrom(front_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&client_), &len);
          haveClient = true;
          if (n > 0) forward(up_, {buffer.begin(), buffer.begin() + n});
        }
        if (fds[1].revents & POLLIN) {
          const ssize_t n = recv(back_, buffer.data(), buffer.size(), 0);
          if (n > 0 && haveClient && !blackedOut({buffer.begin(), buffer.begin() + n}))
            forward(down_, {buffer.begin(), buffer.begin() + n});
        }
      }
      releaseLate(up_);
      releaseLate(down_);
      deliverDue(up_);
      deliverDue(down_);
    }
  }
  double loss_, reorder_;
  Blackout blackout_;
  Clock::duration delay_;
  std::optional<Clock::time_point> blackoutStart_;
  int front_ = -1, back_ = -1;
  uint16_t port_ = 0;
  sockaddr_in server_{}, client_{};
  Direction up_, down_;
  std::mt19937 random_{17};
  std::atomic<bool> stop_{false};
  std::atomic<long> dropped_{0}, reordered_{0}, blackedOut_{0};
  std::thread thread_;
};

class NetRace : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "crumple-net-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir = pattern;
    port = freePort();
    address = "127.0.0.1:" + std::to_string(port);
  }
  void TearDown() override { fs::remove_all(dir); }

  std::unique_ptr<Process> start(const std::string& name, std::vector<std::string> args) const {
    args.insert(args.end(), {"--headless", "--report", (dir / (name + ".json")).string()});
    return std::make_unique<Process>(dir, name, args);
  }
  std::unique_ptr<Process> server(int clients, int frames, std::vector<std::string> more = {}) const {
    std::vector<std::string> args{"--serve", address, "--clients", std::to_string(clients), "--frames", std::to_string(frames),
                                  "--scenario", "pileup", "--wait", "20"};
    args.insert(args.end(), more.begin(), more.end());
    return start("server", args);
  }
  std::unique_ptr<Process> client(const std::string& name, std::vector<std::string> more = {}, const std::string& to = "") const {
    std::vector<std::string> args{"--join", to.empty() ? address : to};
    args.insert(args.end(), more.begin(), more.end());
    return start(name, args);
  }
  json report(const std::string& name) const {
    const std::string text = slurp(dir / (name + ".json"));
    return text.empty() ? json() : json::parse(text);
  }
  static std::vector<std::string> hashes(const json& r) {
    std::vector<std::string> out;
    for (const json& car : r["cars"]) out.push_back(car["body_hash"]);
    return out;
  }

  fs::path dir;
  uint16_t port = 0;
  std::string address;
};

// Deadlines: sessions are a few seconds of real time; building eight bodies takes a few more on a
// loaded machine.
constexpr double kDeadline = 60.0;

TEST_F(NetRace, TwoClientsThroughAPileUpEndWithTheServersBodies) {
  auto s = server(2, 240);
  auto a = client("a");
  auto b = client("b");
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err();
  ASSERT_EQ(a->wait(kDeadline), 0) << a->err();
  ASSERT_EQ(b->wait(kDeadline), 0) << b->err();
  const json rs = report("server"), ra = report("a"), rb = report("b");
  ASSERT_EQ(rs["cars"].size(), 8u);
  EXPECT_EQ(hashes(ra), hashes(rs));
  EXPECT_EQ(hashes(rb), hashes(rs));
  // The rest of the damage is the server's too: paint scraped (to the bit), glass broken, parts hanging.
  double scraped = 0.0;
  for (const json* r : {&ra, &rb})
    for (size_t c = 0; c < rs["cars"].size(); ++c)
      for (const char* field : {"scraped_m2", "broken", "hanging_parts", "parts_off"})
        EXPECT_EQ((*r)["cars"][c]["damage"][field], rs["cars"][c]["damage"][field]) << "car " << c << " " << field;
  for (const json& car : rs["cars"]) scraped += car["damage"]["scraped_m2"].get<double>();
  EXPECT_GT(scraped, 0.0);
  // The glass that broke in the players' sight burst into shards on their screens too.
  size_t broken = 0;
  for (const json& car : rs["cars"]) broken += car["damage"]["broken"].size();
  EXPECT_GT(broken, 0u);
  for (const json* r : {&ra, &rb}) EXPECT_GT((*r)["effects"]["shards"].get<long>(), 0) << (*r)["effects"];
  // And where it was scraped, as the floats the strokes travel as (what both draw).
  size_t strokes = 0;
  const auto asFloat = [](const json& v) { return double(float(v.get<double>())); };
  for (const json* r : {&ra, &rb})
    for (size_t c = 0; c < rs["cars"].size(); ++c) {
      const json &mine = (*r)["cars"][c]["damage"]["scrape_strokes"], &theirs = rs["cars"][c]["damage"]["scrape_strokes"];
      ASSERT_EQ(mine.size(), theirs.size()) << "car " << c;
      strokes += theirs.size();
      for (size_t i = 0; i < theirs.size(); ++i) {
        EXPECT_EQ(mine[i]["zone"], theirs[i]["zone"]);
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(mine[i]["from"][k].get<double>(), asFloat(theirs[i]["from"][k])) << "car " << c << " stroke " << i;
          EXPECT_EQ(mine[i]["to"][k].get<double>(), asFloat(theirs[i]["to"][k])) << "car " << c << " stroke " << i;
        }
        EXPECT_EQ(mine[i]["width"].get<double>(), asFloat(theirs[i]["width"]));
      }
    }
  EXPECT_GT(strokes, 0u);
  // Something was dented, and the changes came as numbered messages without a gap.
  int dented = 0;
  for (const json& car : rs["cars"]) dented += car["max_displacement"].get<double>() > 0.01 ? 1 : 0;
  EXPECT_GE(dented, 2);
  EXPECT_GT(rs["net"]["damage_sequence"].get<int>(), 0);
  EXPECT_EQ(ra["net"]["damage_sequence"], rs["net"]["damage_sequence"]);
  EXPECT_EQ(ra["net"]["sequence_gaps"], 0);
  EXPECT_GT(ra["net"]["dents"].get<int>(), 0);
  // The server simulated exactly 240 frames of 1/60 s; the headless players' cars are driven by
  // their drivers run on the players' machines.
  EXPECT_EQ(rs["frames"], 240);
  EXPECT_EQ(rs["cars"][0]["driver"], "remote");
  EXPECT_EQ(rs["cars"][2]["driver"], "ai");
  EXPECT_EQ(rs["net"]["players"], 2);
  EXPECT_EQ(countOf(s->err(), ", no one at the wheel"), 2) << s->err();  // headless: put back on its wheels when flipped
  // 8 cars' snapshots at 20 Hz: 559 bytes of message + ENet's framing, about 90-100 kbit/s of
  // simulated time. Per simulated second, not over the wall time `kbit_per_s` divides by: on a loaded
  // machine the race runs late and the same bytes spread over more seconds.
  const double simSeconds = rs["sim_seconds"].get<double>();
  for (const json* r : {&ra, &rb}) {
    const double kbitPerSimSecond = (*r)["net"]["received_bytes"].get<double>() * 8.0 / 1000.0 / simSeconds;
    EXPECT_GT(kbitPerSimSecond, 60.0);
    EXPECT_LE(kbitPerSimSecond, 128.0);
    EXPECT_GT((*r)["net"]["kbit_per_s"].get<double>(), 0.0);
  }
}

TEST_F(NetRace, ALateJoinerGetsTheFullDamageStateAndEndsEqual) {
  // 10 s of race: the late player joins 2.5 s in, after its own start-up (loading and fitting the
  // car takes seconds on a sanitizer build of a loaded machine), with the server still racing.
  auto s = server(1, 600);
  auto a = client("a");
  // After the first crush has happened on the server (the cars meet within 2 s of the start).
  ASSERT_TRUE(s->waitForLog("the race starts", kDeadline)) << s->err();
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  auto late = client("late");
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err();
  ASSERT_EQ(a->wait(kDeadline), 0) << a->err();
  ASSERT_EQ(late->wait(kDeadline), 0) << late->err();
  const json rs = report("server"), rl = report("late");
  EXPECT_EQ(rs["net"]["late_joins"], 1) << s->err();
  EXPECT_EQ(hashes(rl), hashes(rs));
  EXPECT_EQ(hashes(report("a")), hashes(rs));
  // It came in after some damage messages had gone out, and never saw a gap.
  EXPECT_LT(rl["net"]["damage_messages"].get<int>(), report("a")["net"]["damage_messages"].get<int>());
  EXPECT_EQ(rl["net"]["sequence_gaps"], 0);
  EXPECT_EQ(rl["net"]["damage_sequence"], rs["net"]["damage_sequence"]);
}

TEST_F(NetRace, ALeavingAndAKilledClientHandTheirCarsToTheAi) {
  // 10 s: room for the killed player's timeout (up to 5 s) on a slow (sanitizer) build.
  auto s = server(3, 600);
  auto stays = client("stays");
  auto leaves = client("leaves", {"--frames", "60"});
  auto killed = client("killed");
  ASSERT_TRUE(s->waitForLog("the race starts", kDeadline)) << s->err();
  killed->killNow();
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err();
  ASSERT_EQ(stays->wait(kDeadline), 0) << stays->err();
  EXPECT_EQ(leaves->wait(kDeadline), 0) << leaves->err();
  const json rs = report("server");
  EXPECT_EQ(rs["net"]["disconnects"], 2) << s->err();
  EXPECT_EQ(countOf(s->err(), "left; the AI drives it"), 1) << s->err();
  EXPECT_EQ(countOf(s->err(), "timed out; the AI drives it"), 1) << s->err();
  int remote = 0;
  for (const json& car : rs["cars"]) remote += car["driver"] == "remote" ? 1 : 0;
  EXPECT_EQ(remote, 1);
  EXPECT_EQ(hashes(report("stays")), hashes(rs));
}

TEST_F(NetRace, LossAndReorderingStillEndWithTheServersBodies) {
  auto s = server(2, 300);
  LossyRelay relay(port, 0.1, 0.1);
  auto direct = client("direct");
  auto lossy = client("lossy", {}, "127.0.0.1:" + std::to_string(relay.port()));
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err();
  ASSERT_EQ(direct->wait(kDeadline), 0) << direct->err();
  ASSERT_EQ(lossy->wait(kDeadline), 0) << lossy->err() << "server:\n" << s->err();
  const json rs = report("server"), rl = report("lossy"), rd = report("direct");
  EXPECT_GT(relay.dropped(), 30);
  EXPECT_GT(relay.reordered(), 10);
  EXPECT_EQ(hashes(rl), hashes(rs));
  EXPECT_EQ(hashes(rd), hashes(rs));
  // Damage is reliable: resent until it arrived, in order, nothing missing.
  EXPECT_EQ(rl["net"]["sequence_gaps"], 0);
  EXPECT_EQ(rl["net"]["damage_sequence"], rs["net"]["damage_sequence"]);
  // Snapshots are not: a tenth lost, a tenth of the rest overtaken by a newer one (ENet drops those,
  // as it should for sequenced unreliable packets), none resent.
  EXPECT_LT(rl["net"]["snapshots"].get<int>(), rd["net"]["snapshots"].get<int>() * 95 / 100);
}

TEST_F(NetRace, OwnCarAnswersAtOnceThrough100MsRoundTripAnd2PercentLoss) {
  // A race (the cars drive, steer and brake on the circuit): the headless client's car is driven by
  // its driver run on the client, so the client knows each input as it changes.
  auto s = server(1, 600, {"--scenario", "race", "--opponents", "3"});
  LossyRelay relay(port, 0.02, 0.0, {}, 0.05);
  auto player = client("player", {}, "127.0.0.1:" + std::to_string(relay.port()));
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err();
  ASSERT_EQ(player->wait(kDeadline), 0) << player->err() << "server:\n" << s->err();
  const json rs = report("server"), rp = report("player");
  EXPECT_GT(relay.dropped(), 5);
  EXPECT_EQ(hashes(rp), hashes(rs));
  const json& n = rp["net"];
  std::cout << "input_delay_frames " << n["input_delay_frames"] << " (max " << n["input_delay_frames_max"] << ", "
            << n["input_changes"] << " changes), correction_m " << n["correction_m"].dump() << '\n';
  EXPECT_GT(n["input_changes"].get<int>(), 100);
  EXPECT_LE(n["input_delay_frames"].get<int>(), 1);
  EXPECT_LE(n["correction_m"]["p99"].get<double>(), 0.25) << n.dump();
  EXPECT_GT(n["correction_m"]["p99"].get<double>(), 0.0);
}

TEST_F(NetRace, AServedDerbyGivesEveryProcessTheSameDerbyAndBodies) {
  // Both cars are the players', their derby drivers run on the headless clients: they meet within
  // 3 s. How soon the derby has its winner depends on the players' timing: measured on seed 1,
  // 12.6-13.4 s in 6 of 10 runs, 27.6 and 41.5 s in two, and in one the two cars shoved each other
  // about for all 60 s of --frames without either being wrecked. The network runs in real time, so
  // the deadline leaves room for the whole 60 s.
  auto s = server(2, 3600, {"--scenario", "derby", "--opponents", "1", "--seed", "1"});
  auto a = client("a");
  auto b = client("b");
  constexpr double kDerbyDeadline = 90.0;  // s: the whole 60 s of --frames and a loaded machine's start-up
  ASSERT_EQ(s->wait(kDerbyDeadline), 0) << s->err();
  ASSERT_EQ(a->wait(kDerbyDeadline), 0) << a->err();
  ASSERT_EQ(b->wait(kDerbyDeadline), 0) << b->err();
  const json rs = report("server"), ra = report("a"), rb = report("b");
  ASSERT_TRUE(rs.contains("derby")) << rs.dump();
  const json& derby = rs["derby"];
  std::cout << "served derby: " << derby.dump() << '\n';
  // Won or not, every process has the server's derby and bodies.
  EXPECT_EQ(ra["derby"], derby);
  EXPECT_EQ(rb["derby"], derby);
  EXPECT_EQ(hashes(ra), hashes(rs));
  EXPECT_EQ(hashes(rb), hashes(rs));
  ASSERT_EQ(rs["cars"].size(), 2u);
  const int winner = derby["winner"].get<int>();
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(rs["cars"][i]["driver"], "remote") << i;
    EXPECT_EQ(rs["cars"][i]["wrecked"].get<bool>(), winner >= 0 && int(i) != winner) << i;
    EXPECT_GT(rs["cars"][i]["damage_dealt_kj"].get<double>(), 0.0) << "they met: " << i;
  }
  // The winner ends the session, before --frames runs out; without one it lasts all of them.
  if (winner >= 0) EXPECT_LT(rs["frames"].get<long>(), 3600);
  else EXPECT_EQ(rs["frames"].get<long>(), 3600);
}

TEST_F(NetRace, AnEndLostForSecondsStillReachesThePlayer) {
  // Every datagram with the End in it is lost for 1.6 s: ENet's resends back off (doubling), so the
  // one that gets through comes seconds after the race ended. The server must still be there.
  auto s = server(1, 120);
  const std::vector<uint8_t> end = net::encode(net::End{});
  LossyRelay relay(port, 0.0, 0.0, {{end.begin(), end.begin() + net::kHeaderBytes}, 1.6});
  auto player = client("player", {}, "127.0.0.1:" + std::to_string(relay.port()));
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err();
  ASSERT_EQ(player->wait(kDeadline), 0) << player->err();
  EXPECT_GT(relay.blackedOut(), 0);
  EXPECT_EQ(countOf(player->err(), "the server ended the session"), 1) << player->err();
  EXPECT_EQ(hashes(report("player")), hashes(report("server")));
}

TEST_F(NetRace, BadPacketsAreDroppedWithOneLineAndTheServerGoesOn) {
  auto s = server(1, 120);
  ASSERT_TRUE(s->waitForLog("waiting for", kDeadline));
  {
    net::Host raw = net::Host::client();
    const net::PeerId peer = raw.connect(net::Endpoint{"127.0.0.1", port});
    bool connected = false;
    for (int i = 0; i < 300 && !connected; ++i)
      if (auto e = raw.service(10); e && e->kind == net::HostEvent::Kind::Connected) connected = true;
    ASSERT_TRUE(connected);
    std::vector<uint8_t> wrongVersion = net::encode(net::Hello{1, 2, true});
    wrongVersion[4] = 9;
    const std::vector<uint8_t> hello = net::encode(net::Hello{1, 2, true});
    const std::vector<std::vector<uint8_t>> bad = {
        {1, 2, 3},                                                 // not a Crumple packet
        wrongVersion,                                              // another version
        std::vector<uint8_t>(hello.begin(), hello.end() - 3),      // truncated
        std::vector<uint8_t>(net::kMaxPacketBytes + 4000, 0x43),   // oversized
        net::encode(net::Input{}),                                 // Input before Hello
        net::encode(net::End{3, std::nullopt}),                    // a server's message
    };
    for (const auto& packet : bad) raw.send(peer, net::kReliableChannel, packet, true);
    for (int i = 0; i < 50; ++i) raw.service(10);  // deliver them
    ASSERT_TRUE(s->waitForLog("a server takes only Hello and Input", 10.0)) << s->err();
    raw.disconnect(peer);
    for (int i = 0; i < 30; ++i) raw.service(10);
  }
  auto c = client("c");
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err();
  ASSERT_EQ(c->wait(kDeadline), 0) << c->err();
  const std::string log = s->err();
  EXPECT_EQ(countOf(log, "dropped a packet"), 6) << log;
  EXPECT_EQ(countOf(log, "wrong protocol version 9"), 1) << log;
  EXPECT_EQ(countOf(log, "oversized packet"), 1) << log;
  EXPECT_EQ(countOf(log, "truncated Hello"), 1) << log;
  EXPECT_EQ(report("server")["net"]["dropped_packets"], 6);
  EXPECT_EQ(hashes(report("c")), hashes(report("server")));
}

TEST_F(NetRace, AClientWithNoServerRetriesForTenSecondsThenExits2WithOneLine) {
  const auto begin = Clock::now();
  auto c = client("c");
  EXPECT_EQ(c->wait(30.0), 2);
  const double took = std::chrono::duration<double>(Clock::now() - begin).count();
  EXPECT_GE(took, 10.0);
  EXPECT_LT(took, 20.0);
  const std::string err = c->err();
  EXPECT_EQ(countOf(err, "\n"), 1) << err;
  EXPECT_NE(err.find("no server answered within 10 s"), std::string::npos) << err;
}

TEST_F(NetRace, AClientWhoseServerVanishesTimesOutWithOneLine) {
  auto s = server(1, 6000);
  auto c = client("c");
  ASSERT_TRUE(c->waitForLog("driving car", kDeadline)) << c->err();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  s->killNow();
  const auto killedAt = Clock::now();
  EXPECT_EQ(c->wait(30.0), 1);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - killedAt).count(), 12.0);
  EXPECT_NE(c->err().find("the server stopped answering"), std::string::npos) << c->err();
}

TEST_F(NetRace, AServerNobodyJoinsGivesUpAfterWait) {
  auto s = start("server", {"--serve", address, "--clients", "2", "--wait", "1"});
  EXPECT_EQ(s->wait(30.0), 1);
  EXPECT_NE(s->err().find("--wait: 0 of 2 players joined within 1 s"), std::string::npos) << s->err();
}

TEST_F(NetRace, BadNetworkOptionsExit2WithOneLine) {
  const std::vector<std::vector<std::string>> bad = {
      {"--serve", "127.0.0.1"},         {"--serve", "127.0.0.1:70000"}, {"--join", "nohost:"},
      {"--serve", address, "--clients", "9"}, {"--clients", "2"},      {"--join", address, "--scenario", "pileup"},
      {"--serve", address, "--join", address}, {"--join", address, "--wait", "3"},
      {"--serve", "203.0.113.7:4000", "--headless"},  // not this machine's address: it cannot be bound
      {"--join", "nohost.invalid:4000", "--headless"},  // a name that resolves to nothing
  };
  int i = 0;
  for (const auto& args : bad) {
    Process p(dir, "bad" + std::to_string(i++), args);
    EXPECT_EQ(p.wait(20.0), 2) << args[0] << ' ' << args[1];
    EXPECT_EQ(countOf(p.err(), "\n"), 1) << p.err();
    EXPECT_EQ(p.err().rfind("crumple: --", 0), 0u) << p.err();
  }
}

// crumple-server: no window or sound; races back to back, a line per join, leave, start and end,
// and a table of the races at the end.
TEST_F(NetRace, TheDedicatedServerServesRacesBackToBackAndPrintsTheirTable) {
  Process s(dir, "server", {"--serve", address, "--clients", "1", "--scenario", "pileup", "--frames", "120", "--races", "2",
                            "--wait", "30", "--report", (dir / "server.json").string()},
            CRUMPLE_SERVER_EXE);
  auto first = client("first");
  ASSERT_EQ(first->wait(kDeadline), 0) << first->err() << s.err();
  auto second = client("second");
  ASSERT_EQ(second->wait(kDeadline), 0) << second->err() << s.err();
  ASSERT_EQ(s.wait(kDeadline), 0) << s.err();
  const std::string log = s.err();
  EXPECT_EQ(countOf(log, "crumple-server: race "), 2) << log;
  EXPECT_EQ(countOf(log, "the race starts (pileup, 8 cars, 1 player(s))"), 2) << log;
  EXPECT_EQ(countOf(log, "the race ended after 240 steps"), 2) << log;
  EXPECT_EQ(countOf(log, " drives car 0 "), 2) << log;
  // The table: a header and a line per race.
  const std::string table = s.out();
  EXPECT_EQ(countOf(table, "\n"), 3) << table;
  EXPECT_EQ(countOf(table, " pileup "), 2) << table;
  // The report is the last race's, and the player of that race drew the server's bodies.
  const json rs = report("server"), r2 = report("second");
  EXPECT_EQ(hashes(r2), hashes(rs));
  ASSERT_EQ(rs["net"]["clients"].size(), 1u);
  EXPECT_GT(rs["net"]["clients"][0]["kbit_per_s"].get<double>(), 10.0);
  EXPECT_EQ(rs["net"]["clients"][0]["car"], 0);
  // The client says who drives every car, not only its own.
  EXPECT_EQ(r2["cars"][0]["driver"], "me");
  for (size_t i = 1; i < r2["cars"].size(); ++i) EXPECT_EQ(r2["cars"][i]["driver"], "ai") << i;
}

// A player that joins during a race watches it to the end (every body the server's), then joins the
// next race by itself and drives in it.
TEST_F(NetRace, AWatcherOfARaceDrivesInTheNextOne) {
  // 60 s races: the watcher joins 2 s in, after the first crush, with room for its own start-up
  // (3 s under the sanitizers on an idle machine; over 20 s beside other sanitized tests, loading
  // eight cars). A wait that spans a race has the race's length on top of the deadline.
  const double raceDeadline = kDeadline + 60.0;
  Process s(dir, "server", {"--serve", address, "--clients", "1", "--scenario", "pileup", "--frames", "3600", "--races", "2",
                            "--wait", "30", "--report", (dir / "server.json").string()},
            CRUMPLE_SERVER_EXE);
  auto first = client("first");
  ASSERT_TRUE(s.waitForLog("the race starts", kDeadline)) << s.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  auto watcher = client("watcher");
  ASSERT_TRUE(watcher->waitForLog("watching it", kDeadline)) << watcher->err() << s.err();
  ASSERT_EQ(first->wait(raceDeadline), 0) << first->err() << s.err();
  // Each process writes its report of race 1 before the next race can start: the server before it
  // listens again, the watcher before it joins again.
  ASSERT_TRUE(s.waitForCount("waiting for", 2, raceDeadline)) << s.err();
  ASSERT_TRUE(watcher->waitForLog("joining the next race", kDeadline)) << watcher->err();
  const json watched = report("watcher"), served = report("server");
  EXPECT_EQ(hashes(watched), hashes(served));
  EXPECT_EQ(hashes(report("first")), hashes(served));
  EXPECT_TRUE(watched["net"]["car"].is_null());
  EXPECT_EQ(watched["net"]["watching"], true);
  for (const json& car : watched["cars"]) EXPECT_NE(car["driver"], "me");
  ASSERT_EQ(served["net"]["clients"].size(), 2u) << served["net"].dump();
  EXPECT_EQ(served["net"]["clients"][0]["car"], 0);
  EXPECT_EQ(served["net"]["clients"][0]["watching"], false);
  EXPECT_TRUE(served["net"]["clients"][1]["car"].is_null());
  EXPECT_EQ(served["net"]["clients"][1]["watching"], true);
  int dented = 0;
  for (const json& car : served["cars"]) dented += car["max_displacement"].get<double>() > 0.01 ? 1 : 0;
  EXPECT_GE(dented, 2);
  // Race 2: the watcher drives car 0 to the end.
  ASSERT_EQ(watcher->wait(raceDeadline), 0) << watcher->err() << s.err();
  ASSERT_EQ(s.wait(raceDeadline), 0) << s.err();
  const json drove = report("watcher"), race2 = report("server");
  EXPECT_EQ(hashes(drove), hashes(race2));
  EXPECT_NE(hashes(drove), hashes(watched));
  EXPECT_EQ(drove["net"]["car"], 0);
  EXPECT_EQ(drove["net"]["watching"], false);
  EXPECT_EQ(drove["cars"][0]["driver"], "me");
  EXPECT_EQ(race2["cars"][0]["driver"], "remote");
  EXPECT_EQ(countOf(s.err(), "the race ended after 7200 steps"), 2) << s.err();
}

// Every scenario crumple --help lists, served with --warp naive and joined by a headless player:
// every process exits 0 with the server's bodies, and the player draws them as the server does
// (its report says so). A server with --no-deform has its players draw no dent either.
TEST_F(NetRace, EveryScenarioIsServedAndJoinedAndThePlayerDrawsAsTheServer) {
  Process help(dir, "help", {"--help"});
  ASSERT_EQ(help.wait(20.0), 0);
  const std::string usage = help.out();
  const size_t at = usage.find("--scenario ");
  ASSERT_NE(at, std::string::npos) << usage;
  std::vector<std::string> scenarios;
  std::istringstream list(usage.substr(at + 11, usage.find(' ', at + 11) - at - 11));
  for (std::string name; std::getline(list, name, '|');) scenarios.push_back(name);
  ASSERT_GE(scenarios.size(), 10u) << usage;
  struct Run {
    std::string name;
    std::vector<std::string> drawing;
    std::unique_ptr<Process> server, player;
  };
  std::vector<Run> runs;
  for (const std::string& scenario : scenarios) runs.push_back({scenario, {"--warp", "naive"}, nullptr, nullptr});
  runs.push_back({"pileup", {"--no-deform"}, nullptr, nullptr});
  // All at once (each is mostly waiting for real time); a player starts once its server listens.
  std::vector<uint16_t> ports;
  for (size_t i = 0; i < runs.size(); ++i) {
    uint16_t port = freePort();
    while (std::find(ports.begin(), ports.end(), port) != ports.end()) port = freePort();
    ports.push_back(port);
    std::vector<std::string> args{"--serve", "127.0.0.1:" + std::to_string(port), "--clients", "1", "--scenario", runs[i].name,
                                  "--frames", "300", "--wait", "60"};
    args.insert(args.end(), runs[i].drawing.begin(), runs[i].drawing.end());
    runs[i].server = start("server" + std::to_string(i), args);
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    ASSERT_TRUE(runs[i].server->waitForLog("waiting for", kDeadline)) << runs[i].name << '\n' << runs[i].server->err();
    runs[i].player = client("player" + std::to_string(i), {}, "127.0.0.1:" + std::to_string(ports[i]));
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& run = runs[i];
    EXPECT_EQ(run.server->wait(kDeadline), 0) << run.name << '\n' << run.server->err();
    EXPECT_EQ(run.player->wait(kDeadline), 0) << run.name << '\n' << run.player->err();
    const json rs = report("server" + std::to_string(i)), rp = report("player" + std::to_string(i));
    ASSERT_FALSE(rs.is_null() || rp.is_null()) << run.name;
    EXPECT_EQ(hashes(rp), hashes(rs)) << run.name;
    const bool naive = run.drawing[0] == "--warp";
    for (const json* r : {&rs, &rp}) {
      EXPECT_EQ((*r)["scenario"], run.name);
      EXPECT_EQ((*r)["deform"]["warp"], naive ? "naive" : "indexed") << run.name;
      EXPECT_EQ((*r)["deform"]["mode"], "smooth") << run.name;
      EXPECT_EQ((*r)["deform"]["enabled"], naive) << run.name;
    }
    if (!naive) {
      for (const json& car : rp["cars"]) EXPECT_EQ(car["max_displacement"], 0.0) << run.name;
    }
  }
}

// Every run's report has one writer: a network race reports the bodies' levels of detail as a
// local run of the same scenario does, on the server and on the player.
TEST_F(NetRace, ANetworkReportHasTheLevelsOfDetailOfALocalRun) {
  ASSERT_EQ(start("local", {"--scenario", "headon", "--frames", "10"})->wait(kDeadline), 0);
  const auto s = start("server", {"--serve", address, "--clients", "1", "--frames", "120", "--scenario", "headon", "--wait", "30"});
  ASSERT_TRUE(s->waitForLog("waiting for", kDeadline)) << s->err();
  const auto p = client("player");
  ASSERT_EQ(s->wait(kDeadline), 0) << s->err() << p->err();
  ASSERT_EQ(p->wait(kDeadline), 0) << p->err();
  const json lr = report("local");
  ASSERT_GE(lr["lod"]["levels"].get<int>(), 2) << lr["lod"];
  for (const json& r : {report("server"), report("player")}) {
    EXPECT_EQ(r["lod"]["levels"], lr["lod"]["levels"]);
    EXPECT_EQ(r["lod"]["vertices"], lr["lod"]["vertices"]);
    EXPECT_EQ(r["lod"]["frames"].size(), lr["lod"]["vertices"].size());
    EXPECT_EQ(r["cars"].size(), lr["cars"].size());
  }
}

TEST_F(NetRace, SigtermEndsTheDedicatedServerWithExit0AndItsTable) {
  Process s(dir, "server", {"--serve", address, "--clients", "1"}, CRUMPLE_SERVER_EXE);
  ASSERT_TRUE(s.waitForLog("waiting for 1 player(s)", kDeadline)) << s.err();
  s.signal(SIGTERM);
  EXPECT_EQ(s.wait(10.0), 0) << s.err();
  EXPECT_NE(s.err().find("crumple-server: stopped"), std::string::npos) << s.err();
  EXPECT_EQ(s.out().rfind("race ", 0), 0u) << s.out();
}

TEST_F(NetRace, BadDedicatedServerOptionsExit2WithOneLine) {
  const std::vector<std::vector<std::string>> bad = {
      {"--clients", "1"}, {"--serve", address, "--races", "0"}, {"--serve", address, "--join", address},
      {"--serve", address, "--screenshot", "x.png"}, {"--serve", address, "--scenario", "moon"}, {"--serve", address, "--races"},
      {"--serve", address, "--warp", "fast"}, {"--serve", address, "--mode", "paper"},
  };
  int i = 0;
  for (const auto& args : bad) {
    Process p(dir, "bad" + std::to_string(i++), args, CRUMPLE_SERVER_EXE);
    EXPECT_EQ(p.wait(20.0), 2) << args[0] << ' ' << args[1];
    EXPECT_EQ(countOf(p.err(), "\n"), 1) << p.err();
    EXPECT_EQ(p.err().rfind("crumple-server: --", 0), 0u) << p.err();
  }
}

// An ENet CONNECT as a client's first datagram carries it: a 2-byte header (no peer yet, no sent
// time) and the 48-byte command, big-endian.
std::vector<uint8_t> connectDatagram(uint32_t connectId) {
  std::vector<uint8_t> d;
  auto u8 = [&](uint32_t v) { d.push_back(uint8_t(v)); };
  auto u16 = [&](uint32_t v) { u8(v >> 8), u8(v); };
  auto u32 = [&](uint32_t v) { u16(v >> 16), u16(v); };
  u16(0x0FFF);        // peer id: none yet
  u8(0x80 | 2);       // CONNECT, to be acknowledged
  u8(0xFF);           // the connection's own channel
  u16(1);             // reliable sequence number
  u16(0);             // outgoing peer id
  u8(0xFF), u8(0xFF); // session ids: the server's choice
  for (uint32_t v : {1400u, 32768u, 2u, 0u, 0u, 5000u, 2u, 2u, connectId, 0u}) u32(v);  // mtu, window, channels, ..., data
  return d;
}

class UdpSocket {
 public:
  UdpSocket() : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {}
  ~UdpSocket() { close(fd_); }
  void sendTo(uint16_t port, std::span<const uint8_t> datagram) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(port);
    sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }

 private:
  int fd_;
};

// Seconds until a raw client that says hello hears from the game (a Welcome, or "another car
// model" since it draws none): the connection got through.
double secondsToBeAnswered(uint16_t port) {
  const auto begin = Clock::now();
  std::ostringstream log;
  net::ClientSettings settings;
  settings.connectSeconds = 8.0;
  try {
    net::Client raw(net::Endpoint{"127.0.0.1", port}, net::Hello{1, 2, true}, settings, log);
  } catch (const net::ConnectError& e) {
    if (std::string(e.what()).find("another car model") == std::string::npos) return 1e9;
  }
  return std::chrono::duration<double>(Clock::now() - begin).count();
}

TEST_F(NetRace, AFloodOfConnectDatagramsKeepsNoPlayerOut) {
  Process s(dir, "server", {"--serve", address, "--clients", "1", "--scenario", "pileup", "--frames", "120", "--races", "1",
                            "--wait", "30", "--report", (dir / "server.json").string()},
            CRUMPLE_SERVER_EXE);
  ASSERT_TRUE(s.waitForLog("waiting for 1 player(s)", kDeadline)) << s.err();
  // Twelve from one socket, then one from each of twelve more: more than a server has players.
  UdpSocket one;
  for (uint32_t i = 0; i < 12; ++i) one.sendTo(port, connectDatagram(0x1000 + i));
  std::vector<std::unique_ptr<UdpSocket>> many;
  for (uint32_t i = 0; i < 12; ++i) {
    many.push_back(std::make_unique<UdpSocket>());
    many.back()->sendTo(port, connectDatagram(0x2000 + i));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double answered = secondsToBeAnswered(port);
  EXPECT_LE(answered, 3.0) << s.err();
  std::printf("a player was answered %.2f s after the flood\n", answered);
  // A connection that never says hello is dropped after 2 s.
  {
    net::Host silent = net::Host::client();
    silent.connect(net::Endpoint{"127.0.0.1", port});
    std::optional<double> droppedAfter;
    const auto begin = Clock::now();
    while (!droppedAfter && Clock::now() - begin < std::chrono::seconds(6))
      if (auto e = silent.service(10); e && e->kind == net::HostEvent::Kind::Disconnected)
        droppedAfter = std::chrono::duration<double>(Clock::now() - begin).count();
    ASSERT_TRUE(droppedAfter);
    EXPECT_GT(*droppedAfter, 1.5);
    EXPECT_LT(*droppedAfter, 4.0);
  }
  // And a real player still races, start to end.
  auto player = client("player");
  ASSERT_EQ(player->wait(kDeadline), 0) << player->err() << s.err();
  ASSERT_EQ(s.wait(kDeadline), 0) << s.err();
  const json rs = report("server");
  EXPECT_EQ(hashes(report("player")), hashes(rs));
  EXPECT_GE(rs["net"]["refused_connections"].get<int>(), 24) << s.err();
}

std::string soakPlayer(int race, int player) {
  std::ostringstream name;
  name << "r" << race << "p" << player;
  return name.str();
}

// A soak: races back to back on one dedicated server, 1-4 players a race joining at random moments,
// some leaving early (seeded). A player that comes in during a race watches it and drives in the
// next. Every report a player writes at the end of a race (one that stays to the end) has the
// bodies of a race the server served, and the server's memory is as flat from the second race to
// the last. CRUMPLE_NET_SOAK_RACES races (3 by default, for CI; the full soak is 20).
TEST_F(NetRace, ASoakOfRacesKeepsTheBodiesEqualAndTheMemoryFlat) {
  const char* given = std::getenv("CRUMPLE_NET_SOAK_RACES");
  const int races = std::max(2, given ? std::atoi(given) : 3);
  // 5 s races: the players of a race join within its first seconds, starting up included.
  Process s(dir, "server", {"--serve", address, "--clients", "1", "--scenario", "pileup", "--frames", "300", "--wait", "30",
                            "--report", (dir / "server.json").string()},
            CRUMPLE_SERVER_EXE);
  std::mt19937 random(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct SoakPlayer {
    std::string name;
    std::unique_ptr<Process> process;
    bool leaves = false;
    int reports = 0;  // races it has written its report for and joined the next
    bool done = false;
  };
  std::vector<SoakPlayer> players;
  std::vector<std::vector<std::string>> served;  // each race's bodies, from the server's report
  std::vector<std::pair<std::string, std::vector<std::string>>> drawn;  // (player, bodies) per race it ended
  std::vector<long> rssAfter;  // kB, once each race's successor has built its bodies: the same moment every race
  // Watches every process for a while: the server's report as it listens for the next race, a
  // player's as it joins the next race (a watcher) or exits.
  auto watch = [&](double seconds) {
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    do {
      if (countOf(s.err(), "waiting for") > int(served.size()) + 1) {
        served.push_back(hashes(report("server")));
        rssAfter.push_back(s.rssKb());
      }
      for (SoakPlayer& p : players) {
        if (p.done) continue;
        if (countOf(p.process->err(), "joining the next race") > p.reports) {
          ++p.reports;
          drawn.push_back({p.name, hashes(report(p.name))});
        } else if (p.process->exited()) {
          p.done = true;
          EXPECT_EQ(p.process->wait(0.0), 0) << p.name << '\n' << p.process->err();
          if (!p.leaves) drawn.push_back({p.name, hashes(report(p.name))});  // one that left reports its part of a race
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (Clock::now() < until);
  };
  ASSERT_TRUE(s.waitForCount("waiting for", 1, kDeadline)) << s.err();
  const auto deadline = Clock::now() + std::chrono::duration<double>(kDeadline * races);
  for (int race = 1; race <= races; ++race) {
    while (int(served.size()) < race - 1 && Clock::now() < deadline) watch(0.02);
    const int newcomers = 1 + int(random() % 4);
    for (int i = 0; i < newcomers; ++i) {
      if (i > 0) watch(0.6 * unit(random));
      const bool leaves = i > 0 && unit(random) < 0.25;
      std::vector<std::string> more;
      if (leaves) more = {"--frames", std::to_string(30 + random() % 120)};
      players.push_back({soakPlayer(race, i), client(soakPlayer(race, i), more), leaves});
    }
  }
  while (int(served.size()) < races && Clock::now() < deadline) watch(0.02);
  ASSERT_GE(int(served.size()), races) << s.err();
  s.signal(SIGINT);
  EXPECT_EQ(s.wait(kDeadline), 0) << s.err();
  watch(0.1);
  EXPECT_GE(countOf(s.out(), " pileup "), races) << s.out();
  EXPECT_GE(int(drawn.size()), races);
  for (const auto& [name, bodies] : drawn) EXPECT_NE(std::find(served.begin(), served.end(), bodies), served.end()) << name;
  const double growth = double(rssAfter.back() - rssAfter[1]) / double(rssAfter[1]);
  std::printf("%d races, %zu race reports of players; server RSS after race 2: %ld kB, after race %zu: %ld kB (%+.1f %%)\n", races,
              drawn.size(), rssAfter[1], rssAfter.size(), rssAfter.back(), 100.0 * growth);
  EXPECT_LT(growth, 0.10);
}

}  // namespace
