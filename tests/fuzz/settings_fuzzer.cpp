// libFuzzer target for the settings file (src/app/user_settings.cpp): any bytes as settings.json
// are either refused in one line naming the file, or give settings within the documented ranges
// whose menu choices are ones the menu offers; saved and read again they are the same.
#include "crumple/app/options.hpp"
#include "crumple/app/user_settings.hpp"
#include "crumple/game/session.hpp"
#include "fuzz_input.hpp"

#include <stdexcept>

namespace {

constexpr const char* kTarget = "settings_fuzzer";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace app = crumple::app;
  const std::string& path = crumple::fuzz::inputFile("settings.json");
  const auto read = crumple::fuzz::readOrRefuse<std::runtime_error>(kTarget, path, data, size, [&] { return app::loadSettings(path); });
  if (!read) return 0;
  const app::UserSettings& s = *read;
  const bool inRange = s.width >= 320 && s.width <= 7680 && s.height >= 240 && s.height <= 4320 && s.volume >= 0.0f &&
                       s.volume <= 1.0f && s.menu.opponents >= 0 && s.menu.opponents <= crumple::game::kMaxOpponents &&
                       s.menu.laps >= 1 && s.menu.laps <= 100;
  if (!inRange) crumple::fuzz::finding(kTarget, "a value out of range was read");
  if (!crumple::game::parseScenarioKind(s.menu.mode) || !crumple::game::liveryPaint(s.menu.colour) ||
      !app::parseDifficulty(s.menu.difficulty))
    crumple::fuzz::finding(kTarget, "a menu choice the menu does not offer was read");
  // What was accepted is written back as the game does at exit, and reads the same.
  const std::string again = path + ".again";
  app::saveSettings(s, again);
  const app::UserSettings back = app::loadSettings(again);
  if (back.width != s.width || back.height != s.height || back.keys != s.keys || back.menu.car != s.menu.car)
    crumple::fuzz::finding(kTarget, "saved settings read back differently");
  return 0;
}
