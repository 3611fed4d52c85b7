#include "crumple/app/user_settings.hpp"

#include "crumple/game/session.hpp"

#include "player_input.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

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

[[noreturn]] void bad(const std::string& path, const std::string& reason) { throw std::runtime_error(path + ": " + reason); }

// The file's JSON object, or nullopt when there is no file.
std::optional<json> readObject(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::ifstream in(path);
  if (!in) bad(path, "cannot read");
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) bad(path, "not a JSON object");
  return j;
}

void writeObject(const json& j, const std::string& path) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  // Written beside and renamed, so a crash mid-write never leaves half a file.
  const std::string temporary = path + ".tmp";
  std::ofstream out(temporary, std::ios::trunc);
  out << j.dump(2) << '\n';
  out.close();
  if (!out) bad(path, "cannot write");
  fs::rename(temporary, path, ec);
  if (ec) bad(path, "cannot write: " + ec.message());
}

template <typename T>
T number(const std::string& path, const json& j, const char* name, T lo, T hi) {
  if (!j.is_number()) bad(path, std::string(name) + ": expected a number");
  const T value = j.get<T>();
  if (!(value >= lo && value <= hi)) bad(path, std::string(name) + ": out of range");
  return value;
}

std::string text(const std::string& path, const json& j, const char* name) {
  if (!j.is_string()) bad(path, std::string(name) + ": expected a string");
  return j.get<std::string>();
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
        if (!s.keys.contains(action)) bad(path, "keys: unknown action '" + action + "'");
        if (!keys.is_array() || keys.empty()) bad(path, "keys." + action + ": expected a list of key names");
        std::vector<std::string> names;
        for (const json& key : keys) {
          const std::string keyName = text(path, key, "keys");
          if (keyCode(keyName) < 0) bad(path, "keys." + action + ": unknown key '" + keyName + "'");
          names.push_back(keyName);
        }
        s.keys[action] = names;
      }
    } else if (name == "menu") {
      if (!value.is_object()) bad(path, "menu: expected an object");
      for (const auto& [field, v] : value.items()) {
        if (field == "mode") s.menu.mode = text(path, v, "menu.mode");
        else if (field == "car") s.menu.car = text(path, v, "menu.car");
        else if (field == "colour") s.menu.colour = text(path, v, "menu.colour");
        else if (field == "opponents") s.menu.opponents = number(path, v, "menu.opponents", 0, game::kMaxOpponents);
        else if (field == "laps") s.menu.laps = number(path, v, "menu.laps", 1, 100);
        else if (field == "difficulty") s.menu.difficulty = text(path, v, "menu.difficulty");
        else bad(path, "menu: unknown field '" + field + "'");
      }
    } else {
      bad(path, "unknown field '" + name + "'");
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
