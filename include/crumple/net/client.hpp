#pragma once
// A player's side of a network race: connects (retrying for a while), learns its car and the
// scenario, sends its inputs, keeps the server's snapshots to interpolate between, and collects
// the damage states in the server's order.
#include "crumple/net/host.hpp"
#include "crumple/net/protocol.hpp"

#include <chrono>
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <optional>
#include <vector>

namespace crumple::net {

struct ClientSettings {
  double connectSeconds = 10.0;     // s of retrying before giving up
  // Snapshot intervals (Welcome::snapshotSteps) the drawn state trails the newest snapshot: with
  // two, one lost snapshot still leaves two to interpolate between.
  double interpolationIntervals = 2.0;
  Timeouts timeouts;
};

// The server could not be reached in connectSeconds, or refused this client (full, another car
// model): one line, exit status 2.
struct ConnectError : NetError {
  using NetError::NetError;
};

// A damage update as received, with the server step it belongs to.
struct ReceivedDamage {
  uint32_t step = 0;
  bool full = false;  // part of the full state a client gets when it joins
  DamageEntry entry;
};

struct ClientStats {
  uint64_t receivedBytes = 0, sentBytes = 0;
  long snapshots = 0;          // snapshots kept (newer than the newest before)
  long staleSnapshots = 0;     // arrived after a newer one (reordered), not used
  long damageMessages = 0;
  long sequenceGaps = 0;       // damage messages whose number was not the next one (never on ENet's reliable channel)
  int droppedPackets = 0;
  uint32_t damageSequence = 0; // the last damage message's number
  double seconds = 0.0;        // since the first snapshot (the race's start), 0 before it
};

class Client {
 public:
  // Connects to `server` and says hello; returns once welcomed. Throws ConnectError. The server
  // starts the race once every player it waits for has sent its first Input (sendInput), so send one
  // as soon as the race can be drawn, and one every frame from then on.
  Client(const Endpoint& server, const Hello& mine, const ClientSettings& settings, std::ostream& log);

  const Welcome& welcome() const { return welcome_; }
  // Handles what arrives within timeoutMs.
  void poll(uint32_t timeoutMs);
  void sendInput(Input input);
  // Leaves the race (the server's AI takes the car over), waiting up to `seconds` for the server
  // to acknowledge.
  void leave(double seconds);
  // The server said the session is over; or it vanished (timed out, or dropped us).
  bool ended() const { return ended_; }
  // A derby's outcome, as the server's End told it; empty before the end and in other scenarios.
  const std::optional<game::DerbyResult>& derby() const { return derby_; }
  bool lost() const { return lost_; }

  // The server step being drawn now: the newest snapshot's step, advanced by the time since it
  // arrived, less the interpolation delay. Negative before the first snapshot.
  double drawStep() const;
  // The newest snapshot's step advanced by the time since it arrived (the server's "now").
  double serverStep() const;
  // The step the server will be at when an input sent now reaches it: serverStep() (which trails
  // the server by the way here) plus the round trip.
  double arrivalStep() const;
  // Every car at server step `step`, between the two snapshots around it (the nearest one beyond
  // their range). Empty before the first snapshot.
  std::vector<CarSnapshot> carsAt(double step) const;
  // The newest snapshot (nullptr before the first).
  const Snapshot* newest() const { return snapshots_.empty() ? nullptr : &snapshots_.back(); }
  // The newest snapshot's Snapshot::remoteCars (0 before the first).
  uint32_t remoteCars() const { return snapshots_.empty() ? 0 : snapshots_.back().remoteCars; }
  // Damage updates received since the last call, in the server's order.
  std::vector<ReceivedDamage> takeDamage();
  ClientStats stats() const;

 private:
  using Clock = std::chrono::steady_clock;
  void onReceive(std::span<const uint8_t> data);

  Host host_;
  ClientSettings settings_;
  std::ostream& log_;
  PeerId server_ = 0;
  Welcome welcome_;
  bool welcomed_ = false;
  std::deque<Snapshot> snapshots_;  // by step, oldest first
  Clock::time_point newestArrival_;
  std::optional<Clock::time_point> firstSnapshotAt_;
  std::vector<ReceivedDamage> damage_;
  std::vector<physics::DamageState> received_;  // per car, every zone as the entries so far made it
  uint32_t damageSequence_ = 0;     // the last one applied
  uint32_t inputSequence_ = 0;
  bool ended_ = false;
  std::optional<game::DerbyResult> derby_;
  bool lost_ = false;
  ClientStats stats_;
};

}  // namespace crumple::net
