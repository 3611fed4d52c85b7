#include "crumple/app/user_settings.hpp"

#include "crumple/app/options.hpp"
#include "crumple/files/atomic_output.hpp"
#include "crumple/files/bounded_read.hpp"
#include "crumple/game/session.hpp"
#include "player_input.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

namespace crumple::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string xdgDir(const char* variable, const char* fallbackUnderHome) {
  // The spec: a relative path in the variable is invalid and is ignored.
  if (const char* value = std::getenv(variable); value && value[0] == '/') return std::string(value) + "/crumple";
  const char* home = std::getenv("HOME");
  return std::string(home && home[0] ? home : ".") + "/" + fallbackUnderHome + "/crumple";
}

constexpr size_t kMaxSettingsBytes = 1 << 20;

[[noreturn]] void bad(const std::string& path, const std::string& reason) {
  throw std::runtime_error(files::escapeControl(path) + ": " + reason);
}

// The file's JSON object, or nullopt when there is no file.
std::optional<json> readObject(const std::string& path) {
  if (!files::pathExists(path)) return std::nullopt;
  json j = json::parse(files::readTextBounded(path, kMaxSettingsBytes, "settings file"), nullptr, false);
  if (j.is_discarded() || !j.is_object()) bad(path, "not a JSON object");
  return j;
}

void writeObject(const json& j, const std::string& path) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  files::writeFileAtomically(path, j.dump(2) + "\n", "the settings");
}

// Checked as a double before it is converted: a width of 4294968296 must not wrap into range.
template <typename T>
T number(const std::string& path, const json& j, const char* name, T lo, T hi) {
  if (!j.is_number()) bad(path, std::string(name) + ": expected a number");
  if (std::is_integral_v<T> && !j.is_number_integer()) bad(path, std::string(name) + ": expected a whole number");
  const double value = j.get<double>();
  if (!(value >= double(lo) && value <= double(hi)))
    bad(path, std::string(name) + ": out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")");
  return std::is_integral_v<T> ? T(j.get<int64_t>()) : T(value);
}

std::string text(const std::string& path, const json& j, const char* name) {
  if (!j.is_string()) bad(path, std::string(name) + ": expected a string");
  return j.get<std::string>();
}

// A menu choice must be one the menu offers.
std::string choice(const std::string& path, const json& j, const char* name, bool (*known)(const std::string&)) {
  const std::string value = text(path, j, name);
  if (!known(value)) bad(path, std::string(name) + ": unknown value '" + files::escapeControl(value) + "'");
  return value;
}

bool knownMode(const std::string& v) { return game::parseScenarioKind(v).has_value(); }
bool knownColour(const std::string& v) { return game::liveryPaint(v).has_value(); }
bool knownDifficulty(const std::string& v) { return parseDifficulty(v).has_value(); }
// A model path: printable and of a length a file system takes.
bool plausibleCarPath(const std::string& v) {
  return v.size() <= 4096 && std::none_of(v.begin(), v.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

}  // namespace

std::map<std::string, std::vector<std::string>> defaultKeyBindings() {
  return {{"accelerate", {"Up", "W"}}, {"brake", {"Down", "S"}},  {"left", {"Left", "A"}},
          {"right", {"Right", "D"}},   {"handbrake", {"Space"}}, {"reset", {"R"}},
          {"repair", {"F"}},           {"camera", {"C"}},        {"pause", {"Escape", "P"}},
          {"replay", {"Backspace"}},   {"deform", {"F1"}},       {"contacts", {"F3"}}};
}

std::string configDir() { return xdgDir("XDG_CONFIG_HOME", ".config"); }
std::string dataDir() { return xdgDir("XDG_DATA_HOME", ".local/share"); }
std::string settingsPath() { return configDir() + "/settings.json"; }
std::string recordsPath() { return dataDir() + "/records.json"; }
std::string userCarsDir() { return dataDir() + "/cars"; }

UserSettings loadSettings(const std::string& path) {
  UserSettings s;
  s.keys = defaultKeyBindings();
  const std::optional<json> file = readObject(path);
  if (!file) return s;
  for (const auto& [name, value] : file->items()) {
    if (name == "width") s.width = number(path, value, "width", 320, 7680);
    else if (name == "height") s.height = number(path, value, "height", 240, 4320);
    else if (name == "fullscreen") {
      if (!value.is_boolean()) bad(path, "fullscreen: expected true or false");
      s.fullscreen = value.get<bool>();
    } else if (name == "volume") s.volume = number(path, value, "volume", 0.0f, 1.0f);
    else if (name == "keys") {
      if (!value.is_object()) bad(path, "keys: expected an object of action: [key names]");
      for (const auto& [action, keys] : value.items()) {
        if (!s.keys.contains(action)) bad(path, "keys: unknown action '" + files::escapeControl(action) + "'");
        if (!keys.is_array() || keys.empty()) bad(path, "keys." + action + ": expected a list of key names");
        std::vector<std::string> names;
        for (const json& key : keys) {
          const std::string keyName = text(path, key, "keys");
          if (keyCode(keyName) < 0) bad(path, "keys." + action + ": unknown key '" + files::escapeControl(keyName) + "'");
          names.push_back(keyName);
        }
        s.keys[action] = names;
      }
    } else if (name == "menu") {
      if (!value.is_object()) bad(path, "menu: expected an object");
      for (const auto& [field, v] : value.items()) {
        if (field == "mode") s.menu.mode = choice(path, v, "menu.mode", knownMode);
        else if (field == "car") s.menu.car = choice(path, v, "menu.car", plausibleCarPath);
        else if (field == "colour") s.menu.colour = choice(path, v, "menu.colour", knownColour);
        else if (field == "opponents") s.menu.opponents = number(path, v, "menu.opponents", 0, game::kMaxOpponents);
        else if (field == "laps") s.menu.laps = number(path, v, "menu.laps", 1, 100);
        else if (field == "difficulty") s.menu.difficulty = choice(path, v, "menu.difficulty", knownDifficulty);
        else bad(path, "menu: unknown field '" + files::escapeControl(field) + "'");
      }
    } else {
      bad(path, "unknown field '" + files::escapeControl(name) + "'");
    }
  }
  return s;
}

void saveSettings(const UserSettings& s, const std::string& path) {
  const MenuChoices& m = s.menu;
  writeObject({{"width", s.width},
               {"height", s.height},
               {"fullscreen", s.fullscreen},
               {"volume", s.volume},
               {"keys", s.keys},
               {"menu",
                {{"mode", m.mode}, {"car", m.car}, {"colour", m.colour}, {"opponents", m.opponents}, {"laps", m.laps},
                 {"difficulty", m.difficulty}}}},
              path);
}

bool Records::offerLap(const std::string& track, double seconds) {
  if (!(seconds > 0.0)) return false;
  const auto it = bestLaps.find(track);
  if (it != bestLaps.end() && it->second <= seconds) return false;
  bestLaps[track] = seconds;
  return true;
}

std::optional<double> Records::bestLap(const std::string& track) const {
  const auto it = bestLaps.find(track);
  if (it == bestLaps.end()) return std::nullopt;
  return it->second;
}

bool Records::offerDerbyScore(double score) {
  if (!(score > 0.0) || (bestDerbyScore && *bestDerbyScore >= score)) return false;
  bestDerbyScore = score;
  return true;
}

Records loadRecords(const std::string& path) {
  Records r;
  const std::optional<json> file = readObject(path);
  if (!file) return r;
  if (!file->contains("best_laps") || !file->at("best_laps").is_object()) bad(path, "best_laps: expected an object");
  for (const auto& [track, seconds] : file->at("best_laps").items())
    r.bestLaps[track] = number(path, seconds, "best_laps", 1e-3, 1e6);
  if (file->contains("best_derby_score")) r.bestDerbyScore = number(path, file->at("best_derby_score"), "best_derby_score", 0.0, 1e9);
  return r;
}

void saveRecords(const Records& records, const std::string& path) {
  json out = {{"best_laps", records.bestLaps}};
  if (records.bestDerbyScore) out["best_derby_score"] = *records.bestDerbyScore;
  writeObject(out, path);
}

}  // namespace crumple::app
