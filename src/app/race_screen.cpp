#include "race_screen.hpp"

#include "loop.hpp"
#include "screens.hpp"

namespace crumple::app {

RaceScreen::RaceScreen(Loop& loop, const Options& options, std::shared_ptr<const PreparedCar> car,
                       const std::vector<std::shared_ptr<const PreparedCar>>& field, std::shared_ptr<const Replay> playback)
    : loop_(loop),
      simulation_(options, std::move(car), field, std::move(playback)),
      view_(loop, simulation_, simulation_.options(), profile_,
            "arrows/WASD drive  Space handbrake  R reset  F repair\nC camera  F1 deform  F3 contacts  Backspace replay  Esc/P pause") {
  simulation_.setOutlet(&view_);
  // The approach to a scripted crash, simulated and dented like any frame, but neither drawn nor timed.
  for (long frames = 0; frames < options.fastForward; ++frames) simulate(kFrameSeconds, nullptr);
}

void RaceScreen::frame(Loop& loop, const FrameInput& input, double dt) {
  for (const PlayerAction action : input.actions) handle(loop, action);
  const game::ControlState controls = input.device ? input.device->controls() : game::ControlState{};
  profile_.beginFrame(simulation_.bodies().stats());
  simulate(dt, input.device ? &controls : nullptr);
  const game::Session& session = simulation_.session();
  const game::Race* race = session.race();
  const game::Derby* derby = session.derby();
  const bool raceDone = race && session.playerControl() && race->cars()[size_t(playerCar())].finished;
  if (!resultsShown_ && (raceDone || (derby && derby->over() && renderer()))) {
    resultsShown_ = true;
    loop.push(resultsScreen(*this));
  }
}

void RaceScreen::handle(Loop& loop, PlayerAction action) {
  switch (action) {
    case PlayerAction::Pause: loop.push(pauseScreen(*this)); break;
    case PlayerAction::InstantReplay:
      if (!history().moments.empty()) loop.push(instantReplayScreen(*this));
      break;
    case PlayerAction::ResetCar: apply({ReplayAction::ResetCar, playerCar()}); break;
    case PlayerAction::Repair: apply({ReplayAction::Repair, playerCar()}); break;
    case PlayerAction::CycleCamera: view_.cycleCamera(); break;
    case PlayerAction::ToggleDeform: simulation_.toggleDeform(); break;
    case PlayerAction::ToggleContacts: view_.toggleContacts(); break;
    case PlayerAction::Fullscreen: break;  // the loop's
  }
}

void RaceScreen::simulate(double dt, const game::ControlState* controls) {
  if (controls && simulation_.playerDrives()) simulation_.setPlayerInput(mapper_.update(*controls, dt));
  view_.follow(simulation_.advance(dt, profile_));
  const game::Session& session = simulation_.session();
  const bool own = session.playerControl() && !simulation_.playing();
  if (const game::Race* race = session.race(); race && own) loop_.records().offerLap(kTrackName, race->cars()[size_t(playerCar())].bestLap);
  if (const game::Derby* derby = session.derby(); derby && derby->over() && own)
    loop_.records().offerDerbyScore(derby->cars()[size_t(playerCar())].score);
}

void RaceScreen::draw(double) { drawWith({}); }

void RaceScreen::drawWith(const render::HudContent::Menu& menu) {
  simulation_.settleBodies();
  view_.draw(menu);
}

void RaceScreen::drawMoment(const RaceMoment& moment, const render::CameraView& view, const std::string& banner) {
  simulation_.showMoment(moment);
  view_.drawMoment(moment, view, banner);
}

void RaceScreen::noteFrameTime(double ms, double swapMs, double cpuMs) {
  profile_.endFrame(ms, swapMs, cpuMs, simulation_.bodies().stats(), renderer() != nullptr);
}

bool RaceScreen::runOver() const {
  const game::Derby* derby = simulation_.session().derby();
  return simulation_.playbackDone() || (derby && derby->over() && !view_.windowed());
}

void RaceScreen::writeOutputs(double wallSeconds) {
  simulation_.drawFinalDamage();
  if (!options().reportPath.empty()) {
    RunReport r = raceReport(simulation_);
    profile_.fill(r, wallSeconds);
    view_.fill(r);
    writeReport(r, options().reportPath);
  }
  if (!options().frameTimesPath.empty()) profile_.writeCsv(options().frameTimesPath);
}

ScreenFactory raceScreen(Loop& loop, const Options& options, std::shared_ptr<const Replay> playback) {
  std::shared_ptr<const PreparedCar> car = loop.car(options.carPath, options.car);
  // A race's field shows every body style; the crash tests and the benchmark crash one body into itself.
  std::vector<std::shared_ptr<const PreparedCar>> field;
  if (options.scenario.kind == game::ScenarioKind::Race)
    for (const std::string& path : fieldCarPaths()) field.push_back(loop.car(path, {}));
  return [&loop, options, car, field, playback] { return std::make_unique<RaceScreen>(loop, options, car, field, playback); };
}

}  // namespace crumple::app
