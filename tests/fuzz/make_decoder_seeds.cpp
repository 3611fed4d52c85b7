// Writes the seed corpora of the decoders' fuzz targets from valid files made the way the game
// makes them: replays (writeReplay), sidecars and settings (the documented fields), network
// messages (encode). Usage: make_decoder_seeds DIR -> DIR/replay, DIR/sidecar, DIR/settings, DIR/net.
#include "crumple/app/replay.hpp"
#include "crumple/app/user_settings.hpp"
#include "crumple/net/protocol.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

void replays(const fs::path& dir) {
  crumple::app::Replay r;
  r.carPath = "media/car.glb";
  r.carHash = "0123456789abcdef";
  r.frames = 4;
  r.stateHash = "feedfacefeedface";
  crumple::app::writeReplay(r, (dir / "empty.replay").string());
  r.scenario = "headon";
  r.speed = 22.5;
  r.opponents = 1;
  r.carForward = "-x";
  r.carLength = 4.4;
  r.playerControl = true;
  for (int i = 0; i < 8; ++i) r.inputs.push_back({0.125 * i, 0.0625 * i, -0.25 * (i % 5), i % 2 == 1});
  r.actions = {{2, crumple::app::ReplayAction::ResetCar, 0}, {7, crumple::app::ReplayAction::Repair, 1}};
  crumple::app::writeReplay(r, (dir / "headon.replay").string());
}

void sidecars(const fs::path& dir) {
  writeText(dir / "forward.json", R"({"forward": "+x"})");
  writeText(dir / "all.json", R"({"forward": "-z", "length": 4.4, "mass": 1300, "wheels": ["wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"],
    "stiffness": {"front": 1e6, "rear": 8e5, "left": 3e5, "right": 3e5, "roof": 5e5}})");
  writeText(dir / "corners.json", R"({"wheels": {"front_left": "a", "front_right": "b", "rear_left": "c", "rear_right": "d"}})");
}

void settings(const fs::path& dir) {
  crumple::app::UserSettings s;
  s.keys = crumple::app::defaultKeyBindings();
  crumple::app::saveSettings(s, (dir / "defaults.json").string());
  s.width = 1920;
  s.height = 1080;
  s.fullscreen = true;
  s.volume = 0.25f;
  s.keys["pause"] = {"F12", "Tab"};
  s.menu = {"pileup", "/home/me/cars/mine.glb", "green", 5, 7, "hard"};
  crumple::app::saveSettings(s, (dir / "chosen.json").string());
}

void netMessages(const fs::path& dir) {
  namespace net = crumple::net;
  net::Snapshot snapshot;
  snapshot.step = 240;
  snapshot.cars.resize(2);
  snapshot.cars[1].velocity = {1.0, 0.0, 12.5};
  net::Damage damage;
  damage.sequence = 3;
  damage.step = 200;
  damage.cars.push_back({1, {}});
  net::Damage scraped = damage;  // a car with scrape strokes, so mutations reach their decoder
  scraped.cars[0].state.scrapedArea = 0.4;
  scraped.cars[0].state.strokes[0] = {crumple::physics::Zone::Left, {0.9, 0.45, -1.2}, {0.88, 0.5, 1.1}, 0.08};
  scraped.cars[0].state.strokes[1] = {crumple::physics::Zone::Front, {-0.7, 0.4, 2.1}, {-0.2, 0.42, 2.1}, 0.16};
  scraped.cars[0].state.strokeCount = 2;
  const std::vector<std::pair<std::string, net::Message>> messages = {
      {"hello", net::Hello{0x1234567890abcdefULL, 60000, true}},
      {"welcome", net::Welcome{}},
      {"input", net::Input{7, {0.5, 0.0, -0.25, false}, true}},
      {"snapshot", snapshot},
      {"damage", damage},
      {"damage_scraped", scraped},
      {"end", net::End{480}}};
  for (const auto& [name, message] : messages) {
    const std::vector<uint8_t> bytes = net::encode(message);
    std::ofstream(dir / (name + ".bin"), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_decoder_seeds DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  for (const char* kind : {"replay", "sidecar", "settings", "net"}) fs::create_directories(root / kind);
  replays(root / "replay");
  sidecars(root / "sidecar");
  settings(root / "settings");
  netMessages(root / "net");
  return 0;
}
