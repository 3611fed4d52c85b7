#pragma once
// The names every room shares: the scenarios, the crush zones, the body parts that tear off and the
// wheels. Each vocabulary is an enum and one table of its names, in the enum's order, defined here
// and nowhere else: the option parser and --help, the wire check, the menu, the replay check, the
// report, the sidecar reader and the generated cars all take their names and counts from these
// tables, so a scenario added here is parsed, listed, sent and offered without another change.
//
// The C++ standard library only, so that every room (the warp too) may include it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace crumple::vocab {

// The names of an enum's values, indexed by the value (the enums run from 0 without gaps).
template <class Kind, size_t N>
struct Names {
  std::array<const char*, N> spelled;

  static constexpr size_t size() { return N; }
  constexpr const char* operator[](Kind kind) const { return spelled[size_t(kind)]; }
  // Whether a number read from the wire or a file is one of the enum's values.
  static constexpr bool holds(uint64_t value) { return value < N; }
  constexpr std::optional<Kind> find(std::string_view name) const {
    for (size_t i = 0; i < N; ++i)
      if (name == spelled[i]) return Kind(i);
    return std::nullopt;
  }
  // Every value, in order.
  static constexpr std::array<Kind, N> all() {
    std::array<Kind, N> kinds{};
    for (size_t i = 0; i < N; ++i) kinds[i] = Kind(i);
    return kinds;
  }
  // The names joined, for usage lines and messages: "race|headon|...".
  std::string joined(std::string_view separator) const {
    std::string text;
    for (size_t i = 0; i < N; ++i) {
      if (i > 0) text += separator;
      text += spelled[i];
    }
    return text;
  }
};

// A table as long as the names written: no entry is left empty.
template <class Kind, class... Spelling>
constexpr Names<Kind, sizeof...(Spelling)> names(Spelling... spelling) {
  return {{spelling...}};
}

// ---- Scenarios ----------------------------------------------------------------------------------

enum class ScenarioKind {
  Race,    // the circuit, AI opponents, laps
  Headon,  // cars 0 and 1 drive into each other at `speed` closing speed
  Pileup,  // 8 cars (or opponents + 1) converge in a walled arena and keep ramming
  Wall,    // car 0 drives into a wall at `speed`
  Tbone,   // car 0 drives into the side of car 1 (standing across its path) at `speed`
  Rear,    // car 0 drives into the rear of car 1 (standing ahead of it) at `speed`
  Pull,    // car 0 clips a post with its front-left corner at `speed` (0: passes it), then drives
           // straight with the steering centred: does the damage pull it to one side?
  Arena,   // 12 cars (or opponents + 1) start on a spiral and ram the pile in the middle one by one
  Swipe,   // car 0 runs into a long wall at `angle` to it, its front-left corner first, and slides along
  Derby,   // a demolition derby: 8 cars (or opponents + 1) in a walled arena, the last one driving wins
};
// --scenario's values; --help lists them in this order. A scenario's number is its index (the wire
// carries it).
inline constexpr auto kScenarioNames =
    names<ScenarioKind>("race", "headon", "pileup", "wall", "tbone", "rear", "pull", "arena", "swipe", "derby");
static_assert(kScenarioNames.size() == size_t(ScenarioKind::Derby) + 1, "one name per scenario, in the enum's order");

// Where the start menu offers a scenario: the ones the player drives first, then the crash tests
// the player watches; a measurement that needs options the menu does not have, not at all.
enum class MenuPlace { Drive, Watch, None };
constexpr MenuPlace menuPlace(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::Race:
    case ScenarioKind::Derby: return MenuPlace::Drive;
    case ScenarioKind::Swipe: return MenuPlace::None;  // its --angle is not a menu choice
    case ScenarioKind::Headon:
    case ScenarioKind::Pileup:
    case ScenarioKind::Wall:
    case ScenarioKind::Tbone:
    case ScenarioKind::Rear:
    case ScenarioKind::Pull:
    case ScenarioKind::Arena: return MenuPlace::Watch;
  }
  return MenuPlace::None;
}

// ---- Crush zones --------------------------------------------------------------------------------

// The faces of a car that crush: physics keeps a crush profile per zone, the warp draws one per
// face, the wire and the report carry them in this order.
enum class Zone { Front, Rear, Left, Right, Roof };
inline constexpr auto kZoneNames = names<Zone>("front", "rear", "left", "right", "roof");
static_assert(kZoneNames.size() == size_t(Zone::Roof) + 1, "one name per zone, in the enum's order");
inline constexpr int kZones = int(kZoneNames.size());
inline constexpr int kCrushSamples = 24;  // samples of a zone's crush across its span

// ---- Body parts that tear off -------------------------------------------------------------------

enum class PartKind {
  FrontBumper,
  RearBumper,
  Bonnet,
  Boot,
  DoorFrontLeft,
  DoorFrontRight,
  DoorRearLeft,
  DoorRearRight,
  MirrorLeft,
  MirrorRight,
};
// The model node each kind is drawn by (a user's car names its nodes so, in any case).
inline constexpr auto kPartNames = names<PartKind>("front_bumper", "rear_bumper", "hood", "boot", "door_fl", "door_fr",
                                                   "door_rl", "door_rr", "mirror_l", "mirror_r");
static_assert(kPartNames.size() == size_t(PartKind::MirrorRight) + 1, "one name per part, in the enum's order");
inline constexpr int kPartKinds = int(kPartNames.size());

// ---- Wheels -------------------------------------------------------------------------------------

// Physics, the model, the wire and the report keep a car's wheels in this order.
enum class Wheel { FrontLeft, FrontRight, RearLeft, RearRight };
// The model node each wheel is (the generated cars name theirs so).
inline constexpr auto kWheelNames = names<Wheel>("wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr");
// The corners a sidecar file's "wheels" object may name.
inline constexpr auto kWheelCorners = names<Wheel>("front_left", "front_right", "rear_left", "rear_right");
static_assert(kWheelNames.size() == size_t(Wheel::RearRight) + 1 && kWheelCorners.size() == kWheelNames.size(),
              "one name per wheel, in the enum's order");
inline constexpr int kWheels = int(kWheelNames.size());

}  // namespace crumple::vocab
