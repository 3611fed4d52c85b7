// What the game keeps between runs: settings and records round-trip through their files, bad files are
// refused naming the file and the field, and the XDG variables decide where they live.
#include "crumple/app/user_settings.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using namespace crumple::app;

class SettingsFiles : public ::testing::Test {
 protected:
  std::string write(const std::string& text) const {
    const std::string path = (dir / "settings.json").string();
    std::ofstream(path) << text;
    return path;
  }
  crumple::testing_support::TempDir temp{"crumple-settings"};
  const fs::path& dir = temp.path();
};

TEST_F(SettingsFiles, SettingsRoundTrip) {
  UserSettings s;
  s.keys = defaultKeyBindings();
  s.width = 1600;
  s.height = 900;
  s.fullscreen = true;
  s.volume = 0.3f;
  s.keys["accelerate"] = {"I"};
  s.keys["pause"] = {"F12", "Tab"};
  s.menu = {"pileup", "/cars/mine.glb", "green", 5, 7, "hard"};
  const std::string path = (dir / "sub" / "settings.json").string();  // the folder is made
  saveSettings(s, path);
  const UserSettings back = loadSettings(path);
  EXPECT_EQ(back.width, 1600);
  EXPECT_EQ(back.height, 900);
  EXPECT_TRUE(back.fullscreen);
  EXPECT_FLOAT_EQ(back.volume, 0.3f);
  EXPECT_EQ(back.keys, s.keys);
  EXPECT_EQ(back.menu.mode, "pileup");
  EXPECT_EQ(back.menu.car, "/cars/mine.glb");
  EXPECT_EQ(back.menu.colour, "green");
  EXPECT_EQ(back.menu.opponents, 5);
  EXPECT_EQ(back.menu.laps, 7);
  EXPECT_EQ(back.menu.difficulty, "hard");
}

TEST_F(SettingsFiles, MissingFileGivesDefaultsAndPartialFileKeepsTheRest) {
  const UserSettings none = loadSettings((dir / "none.json").string());
  EXPECT_EQ(none.width, 1280);
  EXPECT_EQ(none.keys, defaultKeyBindings());
  const UserSettings some = loadSettings(write(R"({"volume": 0.5, "keys": {"brake": ["B"]}})"));
  EXPECT_FLOAT_EQ(some.volume, 0.5f);
  EXPECT_EQ(some.keys.at("brake"), std::vector<std::string>{"B"});
  EXPECT_EQ(some.keys.at("accelerate"), (std::vector<std::string>{"Up", "W"})) << "unnamed actions keep their defaults";
  EXPECT_EQ(some.height, 720);
}

TEST_F(SettingsFiles, BadSettingsAreRefusedNamingFileAndField) {
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {"[1, 2]", "not a JSON object"},
           {"{\"width\": 10}", "width"},
           {"{\"width\": \"wide\"}", "width"},
           {"{\"volume\": -0.1}", "volume"},
           {"{\"fullscreen\": 1}", "fullscreen"},
           {"{\"colour\": \"red\"}", "colour"},
           {"{\"keys\": {\"fly\": [\"F\"]}}", "fly"},
           {"{\"keys\": {\"brake\": []}}", "keys.brake"},
           {"{\"keys\": {\"brake\": [\"Hyper\"]}}", "Hyper"},
           {"{\"menu\": {\"laps\": 0}}", "menu.laps"},
           {"{\"width\": 4294968296}", "width"},  // would wrap to 1000 as a 32-bit int
           {"{\"width\": 1280.5}", "width"},
           {"{\"height\": -4294966576}", "height"},
           {"{\"menu\": {\"opponents\": 4294967299}}", "menu.opponents"},
           {"{\"menu\": {\"colour\": \"ultraviolet\"}}", "menu.colour"},
           {"{\"menu\": {\"mode\": \"demolition\"}}", "menu.mode"},
           {"{\"menu\": {\"difficulty\": \"insane\"}}", "menu.difficulty"},
           {"{\"menu\": {\"car\": \"a\\nb.glb\"}}", "menu.car"},
           {"{\"keys\": {\"brake\": [\"B\\u001b[2J\"]}}", "\\x1b[2J"}}) {
    const std::string path = write(text);
    try {
      loadSettings(path);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(field), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    }
  }
}

TEST_F(SettingsFiles, RecordsKeepTheBestLapPerTrack) {
  Records r;
  EXPECT_TRUE(r.offerLap("circuit", 61.5));
  EXPECT_FALSE(r.offerLap("circuit", 62.0));
  EXPECT_TRUE(r.offerLap("circuit", 59.25));
  EXPECT_FALSE(r.offerLap("circuit", 0.0)) << "no lap yet";
  EXPECT_TRUE(r.offerLap("oval", 30.0));
  const std::string path = (dir / "records.json").string();
  saveRecords(r, path);
  const Records back = loadRecords(path);
  EXPECT_EQ(back.bestLap("circuit"), 59.25);
  EXPECT_EQ(back.bestLap("oval"), 30.0);
  EXPECT_FALSE(back.bestLap("moon").has_value());
}

TEST_F(SettingsFiles, XdgVariablesDecideTheFolders) {
  setenv("XDG_CONFIG_HOME", "/tmp/xdg-config", 1);
  setenv("XDG_DATA_HOME", "/tmp/xdg-data", 1);
  EXPECT_EQ(settingsPath(), "/tmp/xdg-config/crumple/settings.json");
  EXPECT_EQ(recordsPath(), "/tmp/xdg-data/crumple/records.json");
  EXPECT_EQ(userCarsDir(), "/tmp/xdg-data/crumple/cars");
  // Unset or relative (invalid by the spec): under $HOME.
  unsetenv("XDG_CONFIG_HOME");
  setenv("XDG_DATA_HOME", "relative/data", 1);
  setenv("HOME", "/home/player", 1);
  EXPECT_EQ(settingsPath(), "/home/player/.config/crumple/settings.json");
  EXPECT_EQ(recordsPath(), "/home/player/.local/share/crumple/records.json");
  unsetenv("XDG_DATA_HOME");
}

}  // namespace
