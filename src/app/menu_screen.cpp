// The start menu: what to play (a race or a crash test), with which car and colour, against how many
// and how good opponents, over how many laps; and the volume.
#include "crumple/render/renderer.hpp"
#include "loop.hpp"
#include "screens.hpp"
#include "crumple/app/visuals.hpp"
#include "crumple/vocab.hpp"

#include <cmath>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace crumple::app {

namespace {

namespace fs = std::filesystem;

// The scenarios the player drives, then the crash tests the player watches (vocab::menuPlace).
std::vector<std::string> menuModes() {
  std::vector<std::string> modes;
  for (vocab::MenuPlace place : {vocab::MenuPlace::Drive, vocab::MenuPlace::Watch})
    for (vocab::ScenarioKind kind : vocab::kScenarioNames.all())
      if (vocab::menuPlace(kind) == place) modes.emplace_back(vocab::kScenarioNames[kind]);
  return modes;
}

const std::vector<std::string> kModes = menuModes();
const std::vector<std::string> kDifficulties = {"easy", "normal", "hard"};

// The built-in bodies (media/), then the player's own .glb/.gltf in the user cars folder, by name.
std::vector<std::string> carChoices() {
  std::vector<std::string> cars;
  auto add = [&](const fs::path& dir) {
    std::error_code ec;
    std::vector<std::string> found;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
      const std::string ext = entry.path().extension().string();
      if (entry.is_regular_file(ec) && (ext == ".glb" || ext == ".gltf")) found.push_back(entry.path().string());
    }
    std::sort(found.begin(), found.end());
    cars.insert(cars.end(), found.begin(), found.end());
  };
  add(fs::path(defaultCarPath()).parent_path());
  add(userCarsDir());
  if (cars.empty()) cars.push_back(defaultCarPath());
  return cars;
}

// The path with the home folder as ~, as the player would write it.
std::string homeShortened(const std::string& path) {
  const char* home = std::getenv("HOME");
  const std::string prefix = home && home[0] ? std::string(home) + "/" : "";
  return !prefix.empty() && path.rfind(prefix, 0) == 0 ? "~/" + path.substr(prefix.size()) : path;
}

// Index of value in choices, or 0.
size_t indexOf(const std::vector<std::string>& choices, const std::string& value) {
  const auto it = std::find(choices.begin(), choices.end(), value);
  return it == choices.end() ? 0 : size_t(it - choices.begin());
}

std::string stepChoice(const std::vector<std::string>& choices, const std::string& value, int by) {
  const int n = int(choices.size());
  return choices[size_t((int(indexOf(choices, value)) + by + n) % n)];
}

class MenuScreen : public Screen {
 public:
  explicit MenuScreen(Loop& loop) : loop_(loop), cars_(carChoices()), liveries_(game::liveryNames()) {
    MenuChoices& c = loop_.settings().menu;
    if (c.car.empty() || std::find(cars_.begin(), cars_.end(), c.car) == cars_.end()) c.car = defaultCarPath();
    rebuildScene();
  }

  void rebuildScene() override {
    render::Window* window = loop_.window();
    if (!window) return;
    renderer_.reset();  // one Ogre root at a time
    renderer_.emplace(*window, render::RendererSettings{});
  }

  void frame(Loop& loop, const FrameInput& input, double) override {
    for (const MenuKey key : input.menuKeys) {
      cursor_.move(key, kItems);
      if (key == MenuKey::Left || key == MenuKey::Right) change(key == MenuKey::Left ? -1 : 1);
      if (key == MenuKey::Back || (key == MenuKey::Select && cursor_.selected == kQuit)) loop.quit();
      if (key == MenuKey::Select && cursor_.selected != kQuit) start(loop);  // Enter on any choice starts
    }
  }

  void draw(double) override {
    render::HudContent hud;
    hud.menu = menu();
    renderer_->setHud(hud);
    renderer_->renderFrame();
  }

  render::Renderer* renderer() override { return renderer_ ? &*renderer_ : nullptr; }

 private:
  enum Item { kMode, kCar, kColour, kOpponents, kLaps, kAi, kVolume, kStart, kQuit, kItems };

  void change(int by) {
    MenuChoices& c = loop_.settings().menu;
    switch (cursor_.selected) {
      case kMode: c.mode = stepChoice(kModes, c.mode, by); break;
      case kCar: c.car = stepChoice(cars_, c.car, by); break;
      case kColour: c.colour = stepChoice(liveries_, c.colour, by); break;
      case kOpponents: c.opponents = std::clamp(c.opponents + by, 0, game::kMaxOpponents); break;
      case kLaps: c.laps = std::clamp(c.laps + by, 1, 20); break;
      case kAi: c.difficulty = stepChoice(kDifficulties, c.difficulty, by); break;
      case kVolume: {
        UserSettings& s = loop_.settings();
        s.volume = std::clamp(std::round(s.volume * 10.0f + float(by)) / 10.0f, 0.0f, 1.0f);
        if (audio::Mixer* mixer = loop_.mixer()) mixer->setVolume(s.volume);
        break;
      }
      default: break;
    }
    error_.clear();
  }

  // The race the choices describe, on the command line's other options (deformation, camera, ...).
  void start(Loop& loop) {
    const MenuChoices& c = loop.settings().menu;
    Options options = loop.options();
    options.scenario.kind = game::parseScenarioKind(c.mode).value_or(game::ScenarioKind::Race);
    if (!options.speedGiven) options.scenario.speed = game::defaultSpeed(options.scenario.kind);
    // Crash tests drive themselves; the player drives in a race and a derby.
    const bool drives = vocab::menuPlace(options.scenario.kind) == vocab::MenuPlace::Drive;
    options.scenarioGiven = !drives;
    options.scenario.opponents = drives ? std::max(1, c.opponents) : -1;
    options.scenario.laps = c.laps;
    options.scenario.aiSkill = parseDifficulty(c.difficulty).value_or(1.0);
    options.carPath = c.car;
    options.colour = c.colour;
    options.camera.reset();
    try {
      loop.replaceAll(raceScreen(loop, options));
    } catch (const model::ModelError& e) {  // a user's car that does not load: say so, stay here
      error_ = e.what();
    }
  }

  render::HudContent::Menu menu() const {
    const MenuChoices& c = loop_.settings().menu;
    const std::optional<game::ScenarioKind> kind = game::parseScenarioKind(c.mode);
    const bool race = kind == game::ScenarioKind::Race;
    const bool drives = kind && vocab::menuPlace(*kind) == vocab::MenuPlace::Drive;
    auto value = [](const std::string& label, const std::string& v) { return label + "   < " + v + " >"; };
    const bool builtIn = fs::path(c.car).parent_path() == fs::path(defaultCarPath()).parent_path();
    render::HudContent::Menu m;
    m.title = "CRUMPLE";
    m.items = {value("Mode", drives ? c.mode : c.mode + " crash test"),
               value("Car", fs::path(c.car).stem().string() + (builtIn ? "" : " (yours)")),
               value("Colour", c.colour),
               value("Opponents", drives ? std::to_string(c.opponents) : "-"),
               value("Laps", race ? std::to_string(c.laps) : "-"),
               value("AI", drives ? c.difficulty : "-"),
               value("Volume", std::to_string(int(std::lround(loop_.settings().volume * 100.0f))) + "%"),
               "Start",
               "Quit"};
    m.selected = cursor_.selected;
    const std::optional<double> best = loop_.records().bestLap(kTrackName);
    const std::optional<double> bestDerby = loop_.records().bestDerbyScore;
    m.footer = "Best lap on the circuit: " + formatLapTime(best.value_or(0.0)) + "   Best derby score: " +
               (bestDerby ? std::to_string(long(std::lround(*bestDerby))) : std::string("-")) + "\n" +
               "Up/Down choose   Left/Right change   Enter start   Esc quit\n" + "Your cars: " + homeShortened(userCarsDir());
    if (!error_.empty()) m.footer = error_ + "\n" + m.footer;
    return m;
  }

  Loop& loop_;
  std::vector<std::string> cars_;
  std::vector<std::string> liveries_;
  std::optional<render::Renderer> renderer_;
  MenuCursor cursor_;
  std::string error_;
};

}  // namespace

ScreenFactory menuScreen(Loop& loop) {
  return [&loop] { return std::make_unique<MenuScreen>(loop); };
}

}  // namespace crumple::app
