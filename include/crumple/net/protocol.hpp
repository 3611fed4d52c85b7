#pragma once
// Crumple's network messages: what a server and its clients say to each other, as bytes.
//
// Every packet starts with the same 7-byte header: magic "CRMP", protocol version (u16), message
// type (u8); then the message's fields, little-endian. Decoding is strict: a packet that is too
// short, too long, of an unknown type or another version, or that carries a value out of range is
// refused with a reason, never half-applied. Channels (ENet): inputs and snapshots go unreliable
// on kUnreliableChannel (newer replaces older, a lost one is not resent); the session's set-up,
// every damage change and the end go reliable and in order on kReliableChannel.
//
// Quantisation (what a snapshot costs, 67 bytes a car before zlib): chassis position in mm (int32), velocity in
// cm/s (int16), rotations as "smallest three" quaternions in 32 bits (2 bits for the dropped
// component, 10 bits for each other one: ≤ 0.002 per component), wheel centres in the chassis frame
// in mm (int16), steering in 1e-4 rad, rpm in whole rpm. Damage travels exactly as the warp draws it:
// every sample and range as float32, with each wheel's toe, camber, setback and whether it is off,
// the engine loss, the parts lost and hanging, the windows and lamps cracked and broken (the warp turns
// physics' doubles into floats, so a client that has the floats draws bit-identical bodies) and the
// scraped area as a double and the scrape strokes (each its zone, its ends and width as float32, as
// they are drawn), zlib-compressed; only the zones whose crush changed.
//
// Units: metres, seconds, radians, server steps (1/120 s each by default).
#include "crumple/game/session.hpp"
#include "crumple/physics/world.hpp"
#include "crumple/vocab.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace crumple::net {

inline constexpr uint32_t kMagic = 0x504d5243;  // "CRMP" little-endian
inline constexpr uint16_t kProtocolVersion = 7;  // 7: Damage carries the scrape strokes
inline constexpr size_t kHeaderBytes = 7;
// Larger packets are dropped before decoding: the largest real one (every car's damage at once,
// uncompressed, with every scrape stroke) is under 14 KiB.
inline constexpr size_t kMaxPacketBytes = 16384;
inline constexpr int kMaxCars = game::kMaxOpponents + 1;
static_assert(kMaxCars <= 32, "Snapshot::remoteCars has a bit per car");
inline constexpr int kMaxPlayers = 8;
inline constexpr uint8_t kReliableChannel = 0;
inline constexpr uint8_t kUnreliableChannel = 1;
inline constexpr size_t kChannels = 2;

enum class MessageType : uint8_t { Hello = 1, Welcome = 2, Input = 3, Snapshot = 4, Damage = 5, End = 6 };

// Client -> server, reliable, first thing after connecting: which car model it draws, so a client
// whose bodies could never match the server's is told so at once instead of drifting silently.
struct Hello {
  uint64_t meshHash = 0;   // bodyHash of the rest pose (app::CarBodies)
  uint32_t vertices = 0;
  // No one at the wheel (a headless client): its input is its own driver's, and the server puts the
  // car back on its wheels when it lies on its side or roof, as it does the AI's (no one presses R).
  bool unattended = false;
};

// Server -> client, reliable: the scenario (so the client builds the same scenery and names), how
// the bodies are drawn (so every process draws them alike and reports the same) and the car the
// client drives.
// Welcome::car of a client that joined a race in progress on a server that serves races back to
// back: it watches this race (no car) and takes a car at the next.
inline constexpr int kWatching = 255;
struct Welcome {
  int car = 0;                   // the client's car, 0..cars-1, or kWatching
  int cars = 1;
  game::ScenarioKind scenario = game::ScenarioKind::Race;
  double speed = 30.0;           // m/s, as ScenarioSettings
  double overlap = 0.5;
  int laps = 3;
  uint32_t seed = 1;
  double stepHz = 120.0;
  uint32_t snapshotSteps = 6;    // server steps between snapshots
  bool deform = true;            // false: the server's --no-deform, no dent is drawn anywhere
  bool naiveWarp = false;        // the server's --warp naive: every vertex tested, whole bodies uploaded
};

// Client -> server, unreliable, every frame; the server keeps the newest by sequence number.
struct Input {
  uint32_t sequence = 0;
  physics::VehicleInput input;   // throttle, brake 0..1 in 1/255; steer -1..1 in 1/127
  bool reset = false;            // put my car back on the track (the R key)
};

// One car as a snapshot carries it; wheel poses are in the chassis frame.
struct CarSnapshot {
  physics::Pose chassis;
  std::array<physics::Pose, vocab::kWheels> wheels;  // chassis-local
  glm::dvec3 velocity{0.0};             // m/s, world
  int gear = 1;
  double rpm = 0.0;
  double steerAngle = 0.0;              // rad
};

// Server -> client, unreliable, every snapshotSteps steps.
struct Snapshot {
  uint32_t step = 0;                    // server steps since the start
  std::vector<CarSnapshot> cars;        // every car, in the server's order
  uint32_t remoteCars = 0;              // bit c set: a player drives car c (the report's `driver`)
};

// Server -> client, reliable: the damage of the cars whose crush changed (or, to a client that
// joins late, of every car), numbered so the client can tell one went missing.
inline constexpr uint8_t kAllZones = (1u << physics::kZones) - 1;
struct DamageEntry {
  int car = 0;
  physics::DamageState state;           // the floats physics' doubles round to, and the revision
  // Bit z set: zone z's crush travels; the others did not change since the car's last entry, and
  // the receiver keeps its own (a crash crushes one or two zones: the rest would be resent as is).
  uint8_t zones = kAllZones;
};
struct Damage {
  uint32_t sequence = 0;                // 1, 2, ... per server; a late join's full state carries the current one
  uint32_t step = 0;                    // server step at which these states were reached
  bool full = false;                    // every car's state (a late join), not only the changed ones
  std::vector<DamageEntry> cars;
};

// Server -> client, reliable: the session is over after `step` steps.
struct End {
  uint32_t step = 0;
  std::optional<game::DerbyResult> derby;  // a derby's outcome, the same for every process
};

using Message = std::variant<Hello, Welcome, Input, Snapshot, Damage, End>;

std::vector<uint8_t> encode(const Message& message);

// The message, or why the packet was refused (one short phrase: "wrong protocol version 7",
// "truncated Snapshot", ...).
struct Decoded {
  std::variant<std::monostate, Message> message;
  std::string error;
  bool ok() const { return error.empty(); }
};
Decoded decode(std::span<const uint8_t> packet);

// A damage state as it crosses the network: every double rounded to float (what the warp draws).
physics::DamageState roundedForWire(const physics::DamageState& state);

// Snapshot of one car from physics state, and back to a VehicleState with world wheel poses.
CarSnapshot snapshotOf(const physics::VehicleState& state);
physics::VehicleState vehicleStateOf(const CarSnapshot& car);
// `a` at t = 0 to `b` at t = 1: positions and velocities linear, rotations slerped.
CarSnapshot interpolate(const CarSnapshot& a, const CarSnapshot& b, double t);

}  // namespace crumple::net
