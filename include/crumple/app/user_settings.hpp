#pragma once
// What the game keeps between runs: the player's settings in $XDG_CONFIG_HOME/crumple/settings.json
// and the best laps in $XDG_DATA_HOME/crumple/records.json (formats: docs/CONTRACT.md).
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace crumple::app {

// The choices the start menu offers; the last ones are kept so the menu opens where the player left it.
struct MenuChoices {
  std::string mode = "race";         // race, or a crash test: headon|pileup|wall|tbone|rear
  std::string car;                   // a model path; empty: the default body
  std::string colour = "red";        // a livery name (game::liveryNames)
  int opponents = 3;
  int laps = 3;
  std::string difficulty = "normal"; // easy|normal|hard
};

struct UserSettings {
  int width = 1280;                  // pixels, the windowed size
  int height = 720;
  bool fullscreen = false;           // F11
  float volume = 0.8f;               // master gain 0..1
  // Action name -> key names (GLFW's, e.g. "Up", "W", "Space", "F1"); see defaultKeyBindings().
  std::map<std::string, std::vector<std::string>> keys;
  MenuChoices menu;
};

// Every bindable action with its default keys.
std::map<std::string, std::vector<std::string>> defaultKeyBindings();

// The folders, following the XDG base directory spec ($HOME/.config and $HOME/.local/share when unset).
std::string configDir();
std::string dataDir();
std::string settingsPath();
std::string recordsPath();
// Where users put their own cars (.glb / .gltf): $XDG_DATA_HOME/crumple/cars.
std::string userCarsDir();

// Defaults when the file does not exist. Throws std::runtime_error "<path>: <reason>" for a malformed
// file, an unknown field, a value out of range or an unknown key name.
UserSettings loadSettings(const std::string& path);
// Creates the folder. Throws std::runtime_error naming the path when it cannot be written.
void saveSettings(const UserSettings& settings, const std::string& path);

// Best lap time per track, seconds.
struct Records {
  std::map<std::string, double> bestLaps;
  // Keeps the lap if it beats the record (or there is none); true when it did.
  bool offerLap(const std::string& track, double seconds);
  std::optional<double> bestLap(const std::string& track) const;
  std::optional<double> bestDerbyScore;  // the player's best derby score
  // Keeps the score if it beats the record (or there is none); true when it did.
  bool offerDerbyScore(double score);
};
Records loadRecords(const std::string& path);
void saveRecords(const Records& records, const std::string& path);

}  // namespace crumple::app
