#pragma once
// Replay files (--record / --replay): what makes a run, so that playing it back gives the same physics
// and the same dents. The file format is in docs/CONTRACT.md ("Replay files").
#include "crumple/physics/world.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace crumple::app {

// A player action that changes physics, applied before the physics step `step` (0-based).
struct ReplayAction {
  enum Kind : uint8_t { ResetCar = 1, Repair = 2 };
  uint64_t step = 0;
  Kind kind = ResetCar;
  uint8_t car = 0;
};

struct Replay {
  // The set-up (README's option names): scenario and its settings, the car and the deformation.
  std::string scenario = "race";
  double speed = 30.0;                 // m/s
  double overlap = 0.5;
  double angle = 15.0;  // swipe: degrees to the wall
  int opponents = -1;                  // -1: the scenario's default
  int laps = 3;
  uint32_t seed = 1;
  std::string difficulty = "normal";
  std::string carPath;
  std::string carHash;                 // carContentHash of the model (and sidecar) it was recorded with
  std::string carForward;              // "" or +x|-x|+z|-z
  double carLength = 0.0;              // m; 0: not given
  bool deform = true;
  std::string mode = "smooth";
  std::array<double, 3> tolerance{0.10, 0.40, 0.15};
  double k = 0.7;
  bool playerControl = false;          // the player (not the AI) drove the player's car
  int playerCar = 0;
  long frames = 0;                     // drawn frames of the recorded run (--frames of the replay)
  std::string stateHash;               // the recorded run's final physics state
  // Every physics step's player input (also when the AI drove: then they are unused), and actions.
  std::vector<physics::VehicleInput> inputs;
  std::vector<ReplayAction> actions;
};

// Throws std::runtime_error naming the path when it cannot be written.
void writeReplay(const Replay& replay, const std::string& path);
// Validates strictly: magic and version, every size against the file's, the checksum, the set-up's
// fields and every input's range. Throws std::runtime_error "<path>: <reason>" (one line).
Replay readReplay(const std::string& path);

// FNV-1a 64 of the model file's bytes and, when it has one, its sidecar's, as hex. Throws
// std::runtime_error naming the file when it cannot be read.
std::string carContentHash(const std::string& modelPath);

}  // namespace crumple::app
