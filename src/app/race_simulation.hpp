#pragma once
// Private to app: one race or crash test as physics runs it, with no window: the session, the cars'
// deformable bodies, the replay it records or plays back, and the last seconds kept for the instant
// replay. What it changes in the bodies goes out through a BodyOutlet (a window's vertex buffers).
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/options.hpp"
#include "crumple/app/replay.hpp"
#include "crumple/app/report.hpp"
#include "crumple/game/session.hpp"
#include "frame_profile.hpp"
#include "race_history.hpp"
#include "drawn_race.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace crumple::app {

// A player action that changes physics, naming the car it acts on.
struct CarAction {
  ReplayAction::Kind kind = ReplayAction::ResetCar;
  int car = 0;
};

// Where the bodies' changes go: a window's vertex buffers; headless, nowhere.
class BodyOutlet {
 public:
  virtual ~BodyOutlet() = default;
  // Takes every body's changed vertex ranges and writes them out.
  virtual void uploadChanged(CarBodies& bodies) = 0;
  // A body changed all over (a repair): written out whole, its changed ranges taken.
  virtual void uploadWhole(int car, warp::DeformableBody& body) = 0;
};

// The replay a race records (--record) or plays back (--replay).
class ReplayTrack {
 public:
  explicit ReplayTrack(std::shared_ptr<const Replay> playback) : playback_(std::move(playback)) {}
  void startRecording(Replay setUp) { recording_ = std::move(setUp); }
  const Replay* playback() const { return playback_.get(); }
  // Before world step `step`: the input the player's car takes (`live` unless played back), after
  // the played-back actions of that step are performed.
  physics::VehicleInput inputAt(uint64_t step, const physics::VehicleInput& live, const std::function<void(const ReplayAction&)>& perform);
  void record(uint64_t step, const CarAction& action);
  // dt cut so that the playback never runs past the last recorded step.
  double limit(double dt, uint64_t steps, double stepSeconds) const;
  bool done(uint64_t steps) const { return playback_ && steps >= playback_->inputs.size(); }
  // Writes the recording, if any, with the run's outcome.
  void finish(long frames, const std::string& stateHash, const std::string& path);

 private:
  std::shared_ptr<const Replay> playback_;  // null when the player (or the AI) drives
  size_t nextAction_ = 0;
  std::optional<Replay> recording_;
};

// What one frame of simulated time did.
struct SimulatedFrame {
  double dt = 0.0;  // the simulated time, s (a playback's last frame may be short)
  std::vector<physics::ImpactEvent> impacts;
};

class RaceSimulation : public DrawnRace {
 public:
  // options: the race's set-up; playback: the replay to play, or null. Throws std::invalid_argument
  // for settings the session or the warp refuse, and for a --follow or replay beyond the cars.
  // car: the player's (car 0); field: the bodies the other cars take in turn (empty: the player's).
  RaceSimulation(const Options& options, std::shared_ptr<const PreparedCar> car, const std::vector<std::shared_ptr<const PreparedCar>>& field,
                 std::shared_ptr<const Replay> playback);

  void setOutlet(BodyOutlet* outlet) { outlet_ = outlet; }
  // dt seconds of physics with the player's input as set, and the dents they made.
  SimulatedFrame advance(double dt, FrameProfile& profile);
  void setPlayerInput(const physics::VehicleInput& input) { playerInput_ = input; }
  // The player's keys drive car playerCar() (not the AI, not a replay).
  bool playerDrives() const { return session_.playerControl() && !replay_.playback(); }
  // Recorded, unless a replay plays (its actions come from the file).
  void apply(const CarAction& action);
  void toggleDeform() { deformEnabled_ = !deformEnabled_; }
  bool deformEnabled() const { return deformEnabled_; }
  bool deforming() const override { return deformEnabled_; }
  std::string hudNote() const override { return playing() ? "\nREPLAY" : ""; }
  // Waits for the crush redraws advance() started, and writes them out.
  void settleBodies();
  // The bodies as the damage of a past moment draws them (instant replay), and back to now.
  void showMoment(const RaceMoment& moment);
  void restore();
  // The bodies as physics left them: the last frames' crush is still due or in flight.
  void drawFinalDamage();

  const Options& options() const { return options_; }
  const game::Session& session() const override { return session_; }
  const CarBodies& bodies() const override { return bodies_; }
  const PreparedCar& preparedCar(int car) const override { return *cars_[size_t(car)]; }
  BodyDrawing drawing() const override { return drawingOf(options_); }
  CarFacts carFacts(int car) const override;
  const std::vector<std::shared_ptr<const PreparedCar>>& cars() const { return cars_; }
  const RaceHistory& history() const { return history_; }
  int playerCar() const { return session_.playerCar(); }
  bool playing() const { return replay_.playback() != nullptr; }
  bool playbackDone() const { return replay_.done(session_.world().stepCount()); }
  // Writes the recording (--record) of the `frames` frames shown.
  void leave(long frames);

 private:
  void beforeStep();
  void perform(ReplayAction::Kind kind, int car);
  void deform(const std::vector<physics::ImpactEvent>& impacts);
  void uploadChanged();

  Options options_;
  game::Session session_;
  std::vector<std::shared_ptr<const PreparedCar>> cars_;  // each car's body, model and fit
  CarBodies bodies_;
  std::vector<long> impactsPerCar_;
  physics::VehicleInput playerInput_;
  ReplayTrack replay_;
  RaceHistory history_;
  bool deformEnabled_ = true;
  BodyOutlet* outlet_ = nullptr;  // null: the changes go nowhere (taken all the same)
};

}  // namespace crumple::app
