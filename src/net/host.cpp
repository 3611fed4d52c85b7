#include "crumple/net/host.hpp"

#include "crumple/net/protocol.hpp"

#include <enet/enet.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>

namespace crumple::net {

namespace {

// enet_initialize once per process; enet_deinitialize is only socket bookkeeping on Linux, and
// the process ends soon after its last host anyway.
void initialiseEnet() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] { ok = enet_initialize() == 0; });
  if (!ok) throw NetError("ENet could not be initialised");
}

ENetAddress resolve(const Endpoint& endpoint) {
  ENetAddress address{};
  if (enet_address_set_host(&address, endpoint.host.c_str()) != 0) throw NetError("unknown host '" + endpoint.host + "'");
  address.port = endpoint.port;
  return address;
}

// ENet refuses (and never allocates for) packets beyond this; between kMaxPacketBytes and this
// they reach the decoder, which logs and drops them.
constexpr size_t kEnetPacketLimit = 4 * kMaxPacketBytes;

}  // namespace

std::optional<Endpoint> parseEndpoint(const std::string& text, std::string& error) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    error = "expected HOST:PORT, got '" + text + "'";
    return std::nullopt;
  }
  const std::string port = text.substr(colon + 1);
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(port.c_str(), &end, 10);
  if (end != port.c_str() + port.size() || errno == ERANGE || value < 1 || value > 65535) {
    error = "expected a port 1-65535 after ':', got '" + port + "'";
    return std::nullopt;
  }
  return Endpoint{text.substr(0, colon), uint16_t(value)};
}

namespace {

// Keeps a listening host's peer slots for players (ConnectionGuard). Connection attempts are judged
// as their datagram arrives (the intercept below), before ENet answers them: a peer refused after
// ENet's answer would believe itself connected and wait for a timeout.
class Gatekeeper {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Gatekeeper(const ConnectionGuard& guard) : guard_(guard) {}

  // A datagram has arrived on `host`: false to drop it, for a CONNECT from an address over its
  // rate, or from an IP and port that already has an unfinished connection.
  bool letIn(const ENetHost* host) {
    const std::optional<uint32_t> connectId = connectIdOf(host->receivedData, host->receivedDataLength);
    if (!connectId) return true;
    const ENetAddress& from = host->receivedAddress;
    for (size_t j = 0; j < host->peerCount; ++j) {
      const ENetPeer& peer = host->peers[j];
      if (peer.state == ENET_PEER_STATE_DISCONNECTED || peer.address.host != from.host || peer.address.port != from.port) continue;
      if (peer.connectID == *connectId) return true;  // a resend of an attempt ENet has: it ignores it itself
      if (!admitted(j, peer)) return refuse();
    }
    return takeAttempt(from.host, Clock::now()) ? true : refuse();
  }

  // After every enet_host_service: peers not admitted in time go. A dropped peer the owner knows of
  // (it had its Connected event) gets a Disconnected one.
  void sweep(ENetHost* host, std::deque<HostEvent>& synthetic) {
    const auto now = Clock::now();
    if (peers_.size() != host->peerCount) peers_.resize(host->peerCount);
    for (size_t i = 0; i < host->peerCount; ++i) {
      ENetPeer& peer = host->peers[i];
      Tracked& t = peers_[i];
      // A disconnected peer has gone; a zombie's Disconnected event is on its way.
      if (peer.state == ENET_PEER_STATE_DISCONNECTED || peer.state == ENET_PEER_STATE_ZOMBIE) {
        t.active = false;
        continue;
      }
      // ENet marks a peer connected as it hands out its Connected event.
      if (!t.active || t.connectID != peer.connectID) t = {peer.connectID, now, true, peer.state >= ENET_PEER_STATE_CONNECTED, false};
      if (!t.admitted && std::chrono::duration<double>(now - t.firstSeen).count() > guard_.handshakeSeconds) {
        refuse();
        drop(host, i, synthetic);
      }
    }
    std::erase_if(buckets_, [&](const auto& entry) { return entry.second.tokensAt(now, guard_) >= guard_.attemptBurst; });
  }
  void announced(PeerId id) {
    if (id < peers_.size()) peers_[id].announced = true;
  }
  void admit(PeerId id) {
    if (id < peers_.size()) peers_[id].admitted = true;
  }
  int refused() const { return refused_; }

 private:
  struct Tracked {
    uint32_t connectID = 0;
    Clock::time_point firstSeen;
    bool active = false;
    bool announced = false;  // the owner has had its Connected event
    bool admitted = false;
  };
  struct Bucket {
    double tokens = 0.0;
    Clock::time_point at;
    double tokensAt(Clock::time_point now, const ConnectionGuard& g) const {
      return std::min(g.attemptBurst, tokens + g.attemptsPerSecond * std::chrono::duration<double>(now - at).count());
    }
  };

  // The connect ID of a datagram that starts a connection: no peer in its header, and a CONNECT
  // command first (ENet's protocol.h; fields big-endian).
  static std::optional<uint32_t> connectIdOf(const uint8_t* data, size_t size) {
    if (size < 2) return std::nullopt;
    const uint16_t header = uint16_t(data[0] << 8 | data[1]);
    const uint16_t peerId = header & ~(ENET_PROTOCOL_HEADER_FLAG_MASK | ENET_PROTOCOL_HEADER_SESSION_MASK);
    const size_t headerBytes = header & ENET_PROTOCOL_HEADER_FLAG_SENT_TIME ? 4 : 2;
    constexpr size_t kConnectIdAt = 40;  // in ENetProtocolConnect
    if (peerId != ENET_PROTOCOL_MAXIMUM_PEER_ID || size < headerBytes + sizeof(ENetProtocolConnect)) return std::nullopt;
    const uint8_t* command = data + headerBytes;
    if ((command[0] & ENET_PROTOCOL_COMMAND_MASK) != ENET_PROTOCOL_COMMAND_CONNECT) return std::nullopt;
    const uint8_t* id = command + kConnectIdAt;
    return uint32_t(id[0]) << 24 | uint32_t(id[1]) << 16 | uint32_t(id[2]) << 8 | uint32_t(id[3]);
  }
  bool admitted(size_t index, const ENetPeer& peer) const {
    return index < peers_.size() && peers_[index].active && peers_[index].admitted && peers_[index].connectID == peer.connectID;
  }
  bool refuse() {
    ++refused_;
    return false;
  }
  bool takeAttempt(uint32_t address, Clock::time_point now) {
    auto [it, added] = buckets_.try_emplace(address, Bucket{guard_.attemptBurst, now});
    Bucket& bucket = it->second;
    bucket.tokens = bucket.tokensAt(now, guard_);
    bucket.at = now;
    if (bucket.tokens < 1.0) return false;
    bucket.tokens -= 1.0;
    return true;
  }
  void drop(ENetHost* host, size_t index, std::deque<HostEvent>& synthetic) {
    Tracked& t = peers_[index];
    t.active = false;
    if (t.announced) {
      enet_peer_disconnect_now(&host->peers[index], 0);
      HostEvent gone;
      gone.kind = HostEvent::Kind::Disconnected;
      gone.peer = PeerId(index);
      synthetic.push_back(gone);
    } else {
      enet_peer_reset(&host->peers[index]);
    }
  }

  ConnectionGuard guard_;
  std::vector<Tracked> peers_;
  std::map<uint32_t, Bucket> buckets_;  // by IPv4 address; an address whose bucket is full again is forgotten
  int refused_ = 0;
};

// The gate of the host being serviced on this thread: ENet's intercept callback has no user data.
thread_local Gatekeeper* servicedGate = nullptr;

int ENET_CALLBACK interceptConnects(ENetHost* host, ENetEvent*) { return servicedGate && !servicedGate->letIn(host) ? 1 : 0; }

}  // namespace

struct Host::Impl {
  ENetHost* host = nullptr;
  Timeouts timeouts;
  uint64_t received = 0, sent = 0;
  std::optional<Gatekeeper> gate;      // a listening host's
  std::deque<HostEvent> synthetic;     // Disconnected events for peers the gate dropped

  ~Impl() {
    if (!host) return;
    // Peers still connected hear of it now, instead of timing out seconds later (a player that
    // joins the next race of a server that has just served one, for instance).
    for (size_t i = 0; i < host->peerCount; ++i)
      if (host->peers[i].state == ENET_PEER_STATE_CONNECTED) enet_peer_disconnect_now(&host->peers[i], 0);
    enet_host_destroy(host);
  }
  ENetPeer* peer(PeerId id) const { return id < host->peerCount ? &host->peers[id] : nullptr; }
  void count() {
    received += host->totalReceivedData;
    sent += host->totalSentData;
    host->totalReceivedData = 0;
    host->totalSentData = 0;
  }
};

Host::Host(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Host::Host(Host&&) noexcept = default;
Host& Host::operator=(Host&&) noexcept = default;
Host::~Host() = default;

Host Host::listen(const Endpoint& at, size_t maxPeers, const Timeouts& timeouts, const ConnectionGuard& guard) {
  initialiseEnet();
  const ENetAddress address = resolve(at);
  auto impl = std::make_unique<Impl>();
  impl->timeouts = timeouts;
  impl->host = enet_host_create(&address, maxPeers, kChannels, 0, 0);
  if (!impl->host) throw NetError("cannot listen on " + at.host + ":" + std::to_string(at.port) + " (in use, or not this machine's address)");
  impl->host->maximumPacketSize = kEnetPacketLimit;
  impl->gate.emplace(guard);
  impl->host->intercept = interceptConnects;
  return Host(std::move(impl));
}

Host Host::client(const Timeouts& timeouts) {
  initialiseEnet();
  auto impl = std::make_unique<Impl>();
  impl->timeouts = timeouts;
  impl->host = enet_host_create(nullptr, 1, kChannels, 0, 0);
  if (!impl->host) throw NetError("cannot create a network host");
  impl->host->maximumPacketSize = kEnetPacketLimit;
  return Host(std::move(impl));
}

PeerId Host::connect(const Endpoint& to) {
  const ENetAddress address = resolve(to);
  ENetPeer* peer = enet_host_connect(impl_->host, &address, kChannels, 0);
  if (!peer) throw NetError("no free peer slot to connect");
  enet_peer_timeout(peer, 0, impl_->timeouts.timeoutMin, impl_->timeouts.timeoutMax);
  return PeerId(peer - impl_->host->peers);
}

std::optional<HostEvent> Host::service(uint32_t timeoutMs) {
  if (!impl_->synthetic.empty()) {
    HostEvent out = impl_->synthetic.front();
    impl_->synthetic.pop_front();
    return out;
  }
  ENetEvent event;
  servicedGate = impl_->gate ? &*impl_->gate : nullptr;
  const int got = enet_host_service(impl_->host, &event, timeoutMs);
  servicedGate = nullptr;
  impl_->count();
  if (got > 0 && impl_->gate && event.type == ENET_EVENT_TYPE_CONNECT) impl_->gate->announced(PeerId(event.peer - impl_->host->peers));
  if (impl_->gate) impl_->gate->sweep(impl_->host, impl_->synthetic);
  if (got <= 0) return std::nullopt;
  HostEvent out;
  out.peer = PeerId(event.peer - impl_->host->peers);
  switch (event.type) {
    case ENET_EVENT_TYPE_CONNECT:
      out.kind = HostEvent::Kind::Connected;
      enet_peer_timeout(event.peer, 0, impl_->timeouts.timeoutMin, impl_->timeouts.timeoutMax);
      break;
    case ENET_EVENT_TYPE_DISCONNECT:
      out.kind = HostEvent::Kind::Disconnected;
      out.reason = event.data;
      break;
    case ENET_EVENT_TYPE_RECEIVE:
      out.kind = HostEvent::Kind::Received;
      out.channel = event.channelID;
      out.data.assign(event.packet->data, event.packet->data + event.packet->dataLength);
      enet_packet_destroy(event.packet);
      break;
    case ENET_EVENT_TYPE_NONE: return std::nullopt;
  }
  return out;
}

void Host::send(PeerId id, uint8_t channel, std::span<const uint8_t> data, bool reliable) {
  ENetPeer* peer = impl_->peer(id);
  if (!peer || peer->state != ENET_PEER_STATE_CONNECTED) return;
  ENetPacket* packet = enet_packet_create(data.data(), data.size(), reliable ? ENET_PACKET_FLAG_RELIABLE : 0);
  if (packet && enet_peer_send(peer, channel, packet) != 0) enet_packet_destroy(packet);
}

void Host::flush() {
  enet_host_flush(impl_->host);
  impl_->count();
}

void Host::disconnect(PeerId id, DisconnectReason reason) {
  ENetPeer* peer = impl_->peer(id);
  if (!peer) return;
  // With timeoutMin, ENet gives up once a resend's backed-off wait reaches its limit: on a lossy
  // link that can be two seconds after the last message, which nothing follows to carry it.
  enet_peer_timeout(peer, 0, impl_->timeouts.timeoutMax, impl_->timeouts.timeoutMax);
  enet_peer_disconnect_later(peer, uint32_t(reason));
}

double Host::roundTripSeconds(PeerId id) const {
  const ENetPeer* peer = impl_->peer(id);
  return peer ? double(peer->roundTripTime) / 1000.0 : 0.0;
}

std::string Host::address(PeerId id) const {
  const ENetPeer* peer = impl_->peer(id);
  if (!peer) return "?";
  char name[64] = "?";
  enet_address_get_host_ip(&peer->address, name, sizeof name);
  return std::string(name) + ":" + std::to_string(peer->address.port);
}

void Host::admit(PeerId peer) {
  if (impl_->gate) impl_->gate->admit(peer);
}

int Host::refusedConnections() const { return impl_->gate ? impl_->gate->refused() : 0; }

uint64_t Host::receivedBytes() const { return impl_->received + impl_->host->totalReceivedData; }
uint64_t Host::sentBytes() const { return impl_->sent + impl_->host->totalSentData; }

}  // namespace crumple::net
