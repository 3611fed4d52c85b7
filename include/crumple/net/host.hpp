#pragma once
// ENet, owned: the library's initialisation and one host (a server bound to an address, or a
// client), its peers seen by number. Nothing of ENet leaks out of this header but the channels'
// meaning (protocol.hpp).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace crumple::net {

// HOST:PORT from the command line.
struct Endpoint {
  std::string host;   // a name or a dotted IPv4 address
  uint16_t port = 0;  // 1..65535
};

// The endpoint, or an empty optional with `error` saying what is wrong ("expected HOST:PORT ...").
std::optional<Endpoint> parseEndpoint(const std::string& text, std::string& error);

struct NetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Timeouts {
  // ms: ENet drops a peer that has not acknowledged reliable data for timeoutMax (or for timeoutMin
  // after enough attempts), and pings an idle one, so a vanished peer is noticed on both sides.
  uint32_t timeoutMin = 2000;
  uint32_t timeoutMax = 5000;
};

using PeerId = uint32_t;

// Events a server or a player handles per poll at most, so that a flood of packets cannot keep the
// simulation from stepping.
inline constexpr int kEventsPerPoll = 256;

// A server's defence against connections that never become players: a flood of ENet CONNECT
// datagrams would otherwise hold every peer slot half-open for ENet's 30 s timeout.
struct ConnectionGuard {
  // A peer the owner has not admitted (the game's hello) this long after its first datagram is
  // dropped: half-open ones silently, connected ones with a Disconnected event.
  double handshakeSeconds = 2.0;
  // New connections one IP address may start: a burst of this many, then this many per second.
  // Only one at a time may be half-open from one IP and port, so a flood from one socket costs the
  // address one attempt and a player on the same machine (another port) still gets in.
  double attemptBurst = 8.0;
  double attemptsPerSecond = 4.0;
};

struct HostEvent {
  enum class Kind { Connected, Disconnected, Received };
  Kind kind = Kind::Received;
  PeerId peer = 0;
  uint8_t channel = 0;
  std::vector<uint8_t> data;  // Received: the packet
  uint32_t reason = 0;        // Disconnected: what the other side gave (a DisconnectReason), 0 for a timeout
};

// Why a peer ends the connection; a timeout gives None.
enum class DisconnectReason : uint32_t { None = 0, Ended = 1, Full = 2, OtherCar = 3, Left = 4 };

class Host {
 public:
  // A server on `at` for up to `maxPeers` peers. Throws NetError (the address cannot be bound).
  static Host listen(const Endpoint& at, size_t maxPeers, const Timeouts& timeouts = {}, const ConnectionGuard& guard = {});
  // A client host with one outgoing peer slot.
  static Host client(const Timeouts& timeouts = {});

  Host(Host&&) noexcept;
  Host& operator=(Host&&) noexcept;
  ~Host();

  // Starts connecting; the Connected event says when it worked. Throws NetError (unknown host name).
  PeerId connect(const Endpoint& to);
  // Waits up to timeoutMs for one event (0: only what has arrived); sends what is queued.
  std::optional<HostEvent> service(uint32_t timeoutMs);
  void send(PeerId peer, uint8_t channel, std::span<const uint8_t> data, bool reliable);
  void flush();
  // Graceful: after what is queued has been delivered, the peer gets a Disconnected event. The
  // peer has the whole timeoutMax for that: the last message (an End) is worth waiting for.
  void disconnect(PeerId peer, DisconnectReason reason = DisconnectReason::None);
  std::string address(PeerId peer) const;
  // ENet's smoothed round trip to a peer, s (0 for no such peer).
  double roundTripSeconds(PeerId peer) const;
  // A server's peer has completed the game's hello: the ConnectionGuard leaves it alone from now on.
  void admit(PeerId peer);
  // Connections the ConnectionGuard dropped or refused.
  int refusedConnections() const;

  // Bytes of UDP payload (ENet's headers, acknowledgements and retransmissions included) since the
  // host was made.
  uint64_t receivedBytes() const;
  uint64_t sentBytes() const;

 private:
  struct Impl;
  explicit Host(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace crumple::net
