#include "crumple/net/server.hpp"

#include <chrono>
#include <ostream>

namespace crumple::net {

namespace {

// The zones of `now` whose crush differs from `before` (DamageEntry::zones).
uint8_t changedZones(const physics::DamageState& before, const physics::DamageState& now) {
  uint8_t zones = 0;
  for (int z = 0; z < physics::kZones; ++z) {
    const physics::ZoneCrush &a = before.zones[size_t(z)], &b = now.zones[size_t(z)];
    if (a.depth != b.depth || a.spanLow != b.spanLow || a.spanHigh != b.spanHigh || a.hitLow != b.hitLow || a.hitHigh != b.hitHigh)
      zones |= uint8_t(1u << z);
  }
  return zones;
}
}  // namespace

Server::Server(game::Session& session, const Endpoint& at, const Hello& mesh, const ServerSettings& settings, std::ostream& log)
    : session_(session), host_(Host::listen(at, kPeerSlots, settings.timeouts, settings.guard)), mesh_(mesh), settings_(settings),
      log_(log) {
  for (int car = 0; car < session_.carCount(); ++car) sent_.push_back(roundedForWire(session_.world().damage(car)));
}

void Server::poll(uint32_t timeoutMs) {
  for (int handled = 0; handled < kEventsPerPoll; ++handled) {
    std::optional<HostEvent> event = host_.service(handled == 0 ? timeoutMs : 0);
    if (!event) return;
    switch (event->kind) {
      case HostEvent::Kind::Connected: players_.push_back({event->peer, -1, 0}); break;
      case HostEvent::Kind::Disconnected: leave(event->peer, event->reason == 0 ? "timed out" : "left"); break;
      case HostEvent::Kind::Received: onReceive(event->peer, event->data); break;
    }
  }
}

int Server::players() const {
  int n = 0;
  for (const Player& p : players_) n += p.car >= 0 && p.car != kWatching ? 1 : 0;
  return n;
}

int Server::readyPlayers() const {
  int n = 0;
  for (const Player& p : players_) n += p.car >= 0 && p.car != kWatching && p.lastInput > 0 ? 1 : 0;
  return n;
}

Server::Player* Server::player(PeerId peer) {
  for (Player& p : players_)
    if (p.peer == peer) return &p;
  return nullptr;
}

void Server::dropPacket(PeerId peer, const std::string& why) {
  ++stats_.droppedPackets;
  log_ << settings_.logPrefix << "dropped a packet from " << host_.address(peer) << ": " << why << '\n';
}

void Server::onReceive(PeerId peer, std::span<const uint8_t> data) {
  Player* from = player(peer);
  if (!from) return;
  const Decoded decoded = decode(data);
  if (!decoded.ok()) return dropPacket(peer, decoded.error);
  const Message& message = std::get<Message>(decoded.message);
  if (const Hello* hello = std::get_if<Hello>(&message)) {
    if (from->car >= 0) return dropPacket(peer, "a second Hello");
    return welcome(*from, *hello);
  }
  const Input* input = std::get_if<Input>(&message);
  if (!input) return dropPacket(peer, "a server takes only Hello and Input");
  if (from->car < 0) return dropPacket(peer, "Input before Hello");
  if (from->car == kWatching) return;  // alive, and drives nothing
  if (input->sequence <= from->lastInput) return;  // older than one already applied (reordered)
  from->lastInput = input->sequence;
  if (session_.humanDriven(from->car)) session_.setCarInput(from->car, input->input);
  if (input->reset) session_.resetCar(from->car);
}

void Server::welcome(Player& player, const Hello& hello) {
  if (hello.meshHash != mesh_.meshHash || hello.vertices != mesh_.vertices) {
    log_ << settings_.logPrefix << "refused " << host_.address(player.peer) << ": it draws another car model\n";
    host_.disconnect(player.peer, DisconnectReason::OtherCar);
    return;
  }
  int car = started_ && settings_.lateJoinersWatch ? kWatching : -1;
  for (int c = 0; c < session_.carCount() && car < 0; ++c)
    if (!remote(c)) car = c;
  if (car < 0 || players() >= kMaxPlayers) {
    log_ << settings_.logPrefix << "refused " << host_.address(player.peer) << ": every car has a player\n";
    host_.disconnect(player.peer, DisconnectReason::Full);
    return;
  }
  player.car = car;
  host_.admit(player.peer);
  player.traffic = traffic_.size();
  traffic_.push_back({{car, host_.address(player.peer), 0, 0.0}, Clock::now(), false});
  if (car == kWatching) {
    ++stats_.watchers;
    log_ << settings_.logPrefix << host_.address(player.peer) << " joined late: watches this race, drives in the next\n";
  } else {
    session_.setHumanDriven(car, true);
    session_.setUnattended(car, hello.unattended);
    ++stats_.joins;
    if (started_) ++stats_.lateJoins;
    log_ << settings_.logPrefix << host_.address(player.peer) << " drives car " << car << " (" << session_.carName(car) << ")"
         << (hello.unattended ? ", no one at the wheel" : "") << (started_ ? ", joined late" : "") << '\n';
  }
  const game::ScenarioSettings& s = session_.settings();
  Welcome w;
  w.car = car;
  w.cars = session_.carCount();
  w.scenario = s.kind;
  w.speed = s.speed;
  w.overlap = s.overlap;
  w.laps = s.laps;
  w.seed = s.seed;
  w.stepHz = 1.0 / session_.world().stepSeconds();
  w.snapshotSteps = settings_.snapshotSteps;
  w.deform = settings_.deform;
  w.naiveWarp = settings_.naiveWarp;
  sendTo(player.peer, w, true);
  // Everything the client's bodies need, compressed: from here on the numbered changes continue it.
  Damage full;
  full.sequence = stats_.damageSequence;
  full.step = uint32_t(session_.world().stepCount());
  full.full = true;
  for (int c = 0; c < session_.carCount(); ++c) full.cars.push_back({c, sent_[size_t(c)], kAllZones});
  sendTo(player.peer, full, true);
}

void Server::leave(PeerId peer, const char* how) {
  Player* p = player(peer);
  if (!p) return;
  if (p->car >= 0 && p->car != kWatching) {
    TrafficLog& t = traffic_[p->traffic];
    t.sent.seconds = std::chrono::duration<double>(Clock::now() - t.from).count();
    t.left = true;
    ++stats_.disconnects;
    session_.setHumanDriven(p->car, false);
    session_.setUnattended(p->car, false);
    log_ << settings_.logPrefix << "the player of car " << p->car << " " << how << "; the AI drives it\n";
  }
  std::erase_if(players_, [peer](const Player& q) { return q.peer == peer; });
}

void Server::sendTo(PeerId peer, const Message& message, bool reliable) {
  const std::vector<uint8_t> bytes = encode(message);
  if (const Player* p = player(peer); p && p->car >= 0) sendBytes(*p, reliable ? kReliableChannel : kUnreliableChannel, bytes, reliable);
}

void Server::sendBytes(const Player& p, uint8_t channel, std::span<const uint8_t> bytes, bool reliable) {
  traffic_[p.traffic].sent.sentBytes += bytes.size();
  host_.send(p.peer, channel, bytes, reliable);
}

std::vector<uint8_t> Server::encodeDamageChanges(bool withScrapes) {
  Damage changes;
  changes.step = uint32_t(session_.world().stepCount());
  for (int car = 0; car < session_.carCount(); ++car) {
    const physics::DamageState& state = session_.world().damage(car);
    const bool scraped = withScrapes && state.scrapedArea != sent_[size_t(car)].scrapedArea;
    if (state.revision == sent_[size_t(car)].revision && !scraped) continue;
    const physics::DamageState now = roundedForWire(state);
    changes.cars.push_back({car, now, changedZones(sent_[size_t(car)], now)});
    sent_[size_t(car)] = now;
  }
  if (changes.cars.empty()) return {};
  changes.sequence = ++stats_.damageSequence;
  return encode(changes);
}

void Server::publish() {
  const uint32_t step = uint32_t(session_.world().stepCount());
  if (step == publishedStep_) return;
  publishedStep_ = step;
  const bool snapshot = step % settings_.snapshotSteps == 0;
  const std::vector<uint8_t> damageBytes = encodeDamageChanges(step % (kScrapeSnapshots * settings_.snapshotSteps) == 0);
  if (damageBytes.empty() && !snapshot) return;
  std::vector<uint8_t> snapshotBytes;
  if (snapshot) {
    Snapshot s;
    s.step = step;
    for (int car = 0; car < session_.carCount(); ++car) {
      s.cars.push_back(snapshotOf(session_.world().car(car)));
      if (remote(car)) s.remoteCars |= 1u << car;
    }
    snapshotBytes = encode(s);
  }
  for (const Player& p : players_) {
    if (p.car < 0) continue;
    if (!damageBytes.empty()) sendBytes(p, kReliableChannel, damageBytes, true);
    if (!snapshotBytes.empty()) sendBytes(p, kUnreliableChannel, snapshotBytes, false);
  }
  host_.flush();
}

void Server::end() {
  // Paint scraped since the last snapshot: the players' reports end with the server's area.
  const std::vector<uint8_t> damageBytes = encodeDamageChanges(true);
  End end{uint32_t(session_.world().stepCount()), std::nullopt};
  if (const game::Derby* derby = session_.derby()) end.derby = derby->result();
  for (TrafficLog& t : traffic_) {
    if (t.left) continue;
    t.sent.seconds = std::chrono::duration<double>(Clock::now() - t.from).count();
    t.left = true;
  }
  for (const Player& p : players_) {
    if (p.car < 0) continue;
    if (!damageBytes.empty()) sendBytes(p, kReliableChannel, damageBytes, true);
    sendTo(p.peer, end, true);
    host_.disconnect(p.peer, DisconnectReason::Ended);
  }
  // The players acknowledge the End (queued before the disconnect) and then the disconnect itself;
  // ENet reports one it gave up on as Disconnected too, so the deadline is only a backstop.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(settings_.timeouts.timeoutMax + 1000);
  while (!players_.empty() && std::chrono::steady_clock::now() < deadline) {
    std::optional<HostEvent> event = host_.service(10);
    if (event && event->kind == HostEvent::Kind::Disconnected)
      std::erase_if(players_, [&](const Player& q) { return q.peer == event->peer; });
  }
}

bool Server::remote(int car) const {
  for (const Player& p : players_)
    if (p.car == car) return true;
  return false;
}

ServerStats Server::stats() const {
  ServerStats s = stats_;
  s.sentBytes = host_.sentBytes();
  s.receivedBytes = host_.receivedBytes();
  s.refusedConnections = host_.refusedConnections();
  for (const TrafficLog& t : traffic_) {
    s.players.push_back(t.sent);
    if (!t.left) s.players.back().seconds = std::chrono::duration<double>(Clock::now() - t.from).count();
  }
  return s;
}

}  // namespace crumple::net
