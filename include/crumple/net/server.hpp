#pragma once
// The authoritative side of a network race: the server runs the game::Session; players join,
// take a car each (the first one no player holds), send inputs; the server sends every player
// snapshots (unreliable) and every change of any car's damage state (reliable, numbered). A player
// that leaves or times out hands its car back to the AI. A packet that does not decode is dropped
// with one line on the log stream, and the server goes on.
#include "crumple/game/session.hpp"
#include "crumple/net/host.hpp"
#include "crumple/net/protocol.hpp"

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace crumple::net {

// Server steps between snapshots for a grid of `cars`: 20 Hz at 120 Hz up to 12 cars, 15 Hz beyond,
// so a player's share stays under 160 kbit/s with 16 cars (a snapshot is 67 bytes a car before zlib).
inline uint32_t snapshotStepsFor(int cars) { return cars <= 12 ? 6 : 8; }

// Snapshots between updates of a scraped area alone: about twice a second. Nothing draws the area
// (players report it, and End brings the last one), and in a pile-up every car scrapes every step:
// sent with every snapshot, it was a Damage entry a car 15 times a second (a quarter of a 16-car
// pile-up's traffic).
inline constexpr uint32_t kScrapeSnapshots = 8;

struct ServerSettings {
  uint32_t snapshotSteps = 6;  // server steps between snapshots (snapshotStepsFor; bandwidth, README)
  Timeouts timeouts;
  ConnectionGuard guard;
  std::string logPrefix = "crumple: server: ";
  // A client that joins after the start watches the race (Welcome::car kWatching) instead of taking
  // a car: for a server with a next race to give it one in.
  bool lateJoinersWatch = false;
  // How the bodies are drawn here, told to every player (Welcome) so that each draws them alike.
  bool deform = true;
  bool naiveWarp = false;
};

// ENet peer slots: more than players, so connections that never become players (half-open, or
// waiting for their hello) cannot take every slot before the ConnectionGuard drops them, and one
// player too many is told "full" instead of never answered.
inline constexpr size_t kPeerSlots = 4 * size_t(kMaxPlayers);

// What one player was sent: the game's messages, without ENet's framing, acknowledgements or resends.
struct PlayerTraffic {
  int car = 0;
  std::string address;
  uint64_t sentBytes = 0;
  double seconds = 0.0;        // from its welcome to its leaving (or now)
};

// What a server's traffic came to (the report's `net` object).
struct ServerStats {
  int joins = 0;               // players welcomed, late ones included
  int lateJoins = 0;           // welcomed after the start
  int watchers = 0;            // welcomed after the start to watch (ServerSettings::lateJoinersWatch)
  int disconnects = 0;         // players that left or timed out
  int droppedPackets = 0;      // refused by the decoder, or of a kind a server does not take
  uint32_t damageSequence = 0; // Damage messages numbered so far
  uint64_t sentBytes = 0, receivedBytes = 0;
  int refusedConnections = 0;  // dropped by the ConnectionGuard (half-open, no hello in time, over the rate)
  std::vector<PlayerTraffic> players;  // every player welcomed, in order
};

class Server {
 public:
  // Listens on `at` (throws NetError). `mesh` is the server's own Hello: players whose car model
  // differs are refused, since their bodies could never match. `log` gets one line per event.
  Server(game::Session& session, const Endpoint& at, const Hello& mesh, const ServerSettings& settings, std::ostream& log);

  // Handles what arrives within timeoutMs: joins, inputs, leaves, bad packets.
  void poll(uint32_t timeoutMs);
  int players() const;
  // Players that have sent their first Input: their bodies are built and they can draw the race.
  int readyPlayers() const;
  // Marks the start: players welcomed from now on are late joins.
  void start() { started_ = true; }

  // After every session step: the damage changes (reliable) and, every snapshotSteps, a snapshot.
  void publish();
  // Tells every player the session is over and waits until each has it and has gone, or ENet has
  // given up on it (the timeouts' timeoutMax).
  void end();

  // A remote player drives the car now (false: the AI, or the local player).
  bool remote(int car) const;
  ServerStats stats() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Player {
    PeerId peer = 0;
    int car = -1;                // -1: connected, no Hello yet; kWatching: welcomed to watch
    uint32_t lastInput = 0;      // newest Input sequence applied
    size_t traffic = 0;          // its entry in traffic_ (once welcomed)
  };
  struct TrafficLog {
    PlayerTraffic sent;
    Clock::time_point from;
    bool left = false;
  };
  void onReceive(PeerId peer, std::span<const uint8_t> data);
  void welcome(Player& player, const Hello& hello);
  void leave(PeerId peer, const char* how);
  Player* player(PeerId peer);
  void sendTo(PeerId peer, const Message& message, bool reliable);
  void sendBytes(const Player& player, uint8_t channel, std::span<const uint8_t> bytes, bool reliable);
  void dropPacket(PeerId peer, const std::string& why);
  // The Damage message of the cars with a new revision, and with withScrapes of those whose scraped
  // area alone grew (it grows a little every step of a slide, with no revision: it rides along with
  // every kScrapeSnapshots-th snapshot and the End); empty when none changed. Updates sent_ and the
  // sequence number.
  std::vector<uint8_t> encodeDamageChanges(bool withScrapes);

  game::Session& session_;
  Host host_;
  Hello mesh_;
  ServerSettings settings_;
  std::ostream& log_;
  std::vector<Player> players_;
  // Per car, the damage state last sent: what every player has drawn, and what a late joiner gets.
  // Not the world's current state: physics widens a zone's hit range without a new revision when
  // no crush bin deepens, and a body is redrawn only on a new revision, so the current state can
  // differ from the one every body shows.
  std::vector<physics::DamageState> sent_;
  bool started_ = false;
  uint32_t publishedStep_ = 0;
  ServerStats stats_;
  std::vector<TrafficLog> traffic_;
};

}  // namespace crumple::net
