// Replay files: what is written is read back field for field, and each kind of damage is refused
// with one line naming the file.
#include "crumple/app/replay.hpp"
#include "crumple/game/session.hpp"
#include "replay_bytes.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using namespace crumple::app;
using namespace crumple::testing_support;

class ReplayFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    replay.scenario = "tbone";
    replay.speed = 22.5;
    replay.seed = 99;
    replay.carPath = "/cars/x.glb";
    replay.carHash = "0123456789abcdef";
    replay.carForward = "-x";
    replay.carLength = 4.4;
    replay.playerControl = true;
    replay.frames = 3;
    replay.stateHash = "feedfacefeedface";
    for (int i = 0; i < 6; ++i) replay.inputs.push_back({0.1 * i, 0.05 * i, -0.2 * i, i % 2 == 1});
    replay.actions = {{2, ReplayAction::ResetCar, 0}, {5, ReplayAction::Repair, 1}};
  }
  // readReplay's message for the file, or "" when it reads.
  std::string refusal(const std::string& path) const {
    try {
      readReplay(path);
      return "";
    } catch (const std::runtime_error& e) {
      return e.what();
    }
  }

  crumple::testing_support::TempDir temp{"crumple-replay"};
  const fs::path& dir = temp.path();
  Replay replay;
};

TEST_F(ReplayFiles, WhatIsWrittenIsReadBack) {
  const std::string path = (dir / "a.replay").string();
  writeReplay(replay, path);
  const Replay back = readReplay(path);
  EXPECT_EQ(back.scenario, "tbone");
  EXPECT_EQ(back.speed, 22.5);
  EXPECT_EQ(back.seed, 99u);
  EXPECT_EQ(back.carPath, "/cars/x.glb");
  EXPECT_EQ(back.carHash, "0123456789abcdef");
  EXPECT_EQ(back.carForward, "-x");
  EXPECT_EQ(back.carLength, 4.4);
  EXPECT_TRUE(back.playerControl);
  EXPECT_EQ(back.frames, 3);
  EXPECT_EQ(back.stateHash, "feedfacefeedface");
  ASSERT_EQ(back.inputs.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(back.inputs[i].throttle, replay.inputs[i].throttle);  // bit for bit: physics replays them
    EXPECT_EQ(back.inputs[i].steer, replay.inputs[i].steer);
    EXPECT_EQ(back.inputs[i].handbrake, replay.inputs[i].handbrake);
  }
  ASSERT_EQ(back.actions.size(), 2u);
  EXPECT_EQ(back.actions[1].step, 5u);
  EXPECT_EQ(back.actions[1].kind, ReplayAction::Repair);
  EXPECT_EQ(back.actions[1].car, 1);
}

TEST_F(ReplayFiles, DamageIsRefusedWithOneLineNamingTheFile) {
  const std::string path = (dir / "good.replay").string();
  writeReplay(replay, path);
  std::stringstream content;
  content << std::ifstream(path, std::ios::binary).rdbuf();
  const std::string bytes = content.str();
  // magic 8 + version 4 + set-up size 4 + set-up + step count 8 + 6 steps of 25 + action count 4 +
  // 2 actions of 10 + checksum 8.
  uint32_t setUp = 0;
  std::memcpy(&setUp, bytes.data() + 12, 4);
  EXPECT_EQ(bytes.size(), 8 + 4 + 4 + setUp + 8 + 6 * 25 + 4 + 2 * 10 + 8);
  auto damaged = [&](const std::string& content) {
    const std::string p = (dir / "bad.replay").string();
    std::ofstream(p, std::ios::binary | std::ios::trunc) << content;
    return refusal(p);
  };
  for (size_t cut : {size_t(0), size_t(5), size_t(20), bytes.size() - 9, bytes.size() - 1}) {
    const std::string why = damaged(bytes.substr(0, cut));
    EXPECT_FALSE(why.empty()) << "a file cut at " << cut << " was read";
    EXPECT_EQ(why.rfind(dir.string(), 0), 0u) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  }
  for (size_t at : {size_t(20), size_t(16 + setUp + 3), bytes.size() - 30}) {
    std::string flipped = bytes;
    flipped[at] ^= 0x01;
    EXPECT_NE(damaged(flipped).find("checksum"), std::string::npos) << "byte " << at;
  }
  EXPECT_NE(damaged(bytes + "x").find("checksum"), std::string::npos) << "a byte too many";
}

TEST_F(ReplayFiles, ContentOutOfRangeIsRefusedEvenWithAGoodChecksum) {
  const std::string path = (dir / "r.replay").string();
  Replay bad = replay;
  bad.inputs[3].throttle = 1.5;
  writeReplay(bad, path);
  EXPECT_NE(refusal(path).find("input out of range"), std::string::npos);
  bad = replay;
  bad.inputs[1].steer = std::nan("");
  writeReplay(bad, path);
  EXPECT_NE(refusal(path).find("input out of range"), std::string::npos);
  bad = replay;
  bad.actions = {{5, ReplayAction::ResetCar, 0}, {2, ReplayAction::ResetCar, 0}};
  writeReplay(bad, path);
  EXPECT_NE(refusal(path).find("out of order"), std::string::npos);
  bad = replay;
  bad.actions = {{7, ReplayAction::ResetCar, 0}};
  writeReplay(bad, path);
  EXPECT_NE(refusal(path).find("past the last step"), std::string::npos);
  bad = replay;
  bad.frames = -1;
  writeReplay(bad, path);
  EXPECT_NE(refusal(path).find("out of range"), std::string::npos);
}

TEST_F(ReplayFiles, ASetUpOutOfTheCommandLinesRangesIsRefusedWithAGoodChecksum) {
  const std::string path = (dir / "good.replay").string();
  writeReplay(replay, path);
  std::stringstream content;
  content << std::ifstream(path, std::ios::binary).rdbuf();
  const std::string bytes = content.str();
  const std::string bad = (dir / "bad.replay").string();
  const auto refusalOf = [&](const std::string& file) {
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << file;
    return refusal(bad);
  };
  EXPECT_EQ(refusalOf(withSetUpField(bytes, "seed", 7)), "") << "the rewriting itself keeps a good file";
  const std::string kOneTooMany = std::to_string(crumple::game::kMaxOpponents + 1);
  for (const auto& [field, value] : std::vector<std::pair<std::string, std::string>>{
           {"opponents", "1099511627776"}, {"opponents", "3.7"}, {"opponents", kOneTooMany}, {"seed", "-1"},
           {"seed", "4294967296"}, {"tolerance", "[0.1, 1e30, 0.1]"}, {"car_length", "-1"}, {"car_length", "31"},
           {"speed", "1e300"}, {"speed", "-5"}, {"overlap", "2"}, {"laps", "0"}, {"k", "0"}, {"frames", "-1"},
           {"player_car", kOneTooMany}, {"tolerance", "[0.1, 0.1]"}}) {
    const std::string why = refusalOf(withSetUpField(bytes, field, nlohmann::json::parse(value)));
    EXPECT_NE(why.find(field), std::string::npos) << field << " = " << value << ": " << why;
    EXPECT_EQ(why.rfind(bad + ": ", 0), 0u) << "names the file: " << why;
  }
}

// A file that ends right after its step count, with a checksum that matches: the step count is
// the checksum's 8 bytes, and nothing is left for the steps.
TEST_F(ReplayFiles, AFileEndingAtItsStepCountIsTruncatedNotAnAllocation) {
  const std::string path = (dir / "good.replay").string();
  writeReplay(replay, path);
  std::stringstream content;
  content << std::ifstream(path, std::ios::binary).rdbuf();
  const uint32_t size = setUpSize(content.str());
  const std::string bad = (dir / "short.replay").string();
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << withChecksum(content.str().substr(0, 16 + size));
  const std::string why = refusal(bad);
  EXPECT_EQ(why.rfind(bad + ": ", 0), 0u) << why;
  EXPECT_NE(why.find("larger than the file holds"), std::string::npos) << why;
}

TEST_F(ReplayFiles, OnlyARegularFileIsRead) {
  fs::create_directory(dir / "folder.replay");
  EXPECT_NE(refusal((dir / "folder.replay").string()).find("is a directory"), std::string::npos);
  EXPECT_NE(refusal("/dev/zero").find("/dev/zero: the replay is a character device"), std::string::npos);
}

TEST_F(ReplayFiles, CarContentHashFollowsTheModelAndItsSidecar) {
  const fs::path model = dir / "car.glb";
  std::ofstream(model, std::ios::binary) << "model bytes";
  const std::string plain = carContentHash(model.string());
  EXPECT_EQ(plain, carContentHash(model.string()));
  std::ofstream(dir / "car.car.json") << R"({"length": 4.5})";
  const std::string withSidecar = carContentHash(model.string());
  EXPECT_NE(withSidecar, plain);
  std::ofstream(model, std::ios::binary | std::ios::app) << "!";
  EXPECT_NE(carContentHash(model.string()), withSidecar);
  EXPECT_THROW(carContentHash((dir / "none.glb").string()), std::runtime_error);
}

}  // namespace
