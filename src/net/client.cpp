#include "crumple/net/client.hpp"

#include <algorithm>
#include <ostream>

namespace crumple::net {

namespace {
constexpr size_t kSnapshotsKept = 16;  // 0.8 s at 20 Hz: far more than interpolation needs

}  // namespace

Client::Client(const Endpoint& server, const Hello& mine, const ClientSettings& settings, std::ostream& log)
    : host_(Host::client(settings.timeouts)), settings_(settings), log_(log) {
  using Seconds = std::chrono::duration<double>;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(Seconds(settings.connectSeconds));
  bool connected = false;
  // ENet's own connect attempt gives up after the peer timeout; until the deadline, try again.
  server_ = host_.connect(server);
  while (!welcomed_ && Clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    std::optional<HostEvent> event = host_.service(uint32_t(std::clamp<long long>(left, 1, 100)));
    if (!event) continue;
    switch (event->kind) {
      case HostEvent::Kind::Connected:
        connected = true;
        host_.send(server_, kReliableChannel, encode(mine), true);
        break;
      case HostEvent::Kind::Disconnected:
        if (event->reason == uint32_t(DisconnectReason::Full)) throw ConnectError("the server is full");
        if (event->reason == uint32_t(DisconnectReason::OtherCar))
          throw ConnectError("the server races another car model (give the same --car)");
        connected = false;
        server_ = host_.connect(server);
        break;
      case HostEvent::Kind::Received: onReceive(event->data); break;
    }
  }
  if (!welcomed_)
    throw ConnectError(std::string(connected ? "the server did not welcome us" : "no server answered") + " within " +
                       std::to_string(int(settings.connectSeconds)) + " s");
}

void Client::poll(uint32_t timeoutMs) {
  for (int handled = 0; handled < kEventsPerPoll; ++handled) {
    std::optional<HostEvent> event = host_.service(handled == 0 ? timeoutMs : 0);
    if (!event) return;
    if (event->kind == HostEvent::Kind::Received) onReceive(event->data);
    else if (event->kind == HostEvent::Kind::Disconnected && !ended_) lost_ = true;
  }
}

void Client::onReceive(std::span<const uint8_t> data) {
  const Decoded decoded = decode(data);
  if (!decoded.ok()) {
    ++stats_.droppedPackets;
    log_ << "crumple: client: dropped a packet from the server: " << decoded.error << '\n';
    return;
  }
  const Message& message = std::get<Message>(decoded.message);
  if (const Welcome* w = std::get_if<Welcome>(&message)) {
    welcome_ = *w;
    welcomed_ = true;
  } else if (const Snapshot* s = std::get_if<Snapshot>(&message)) {
    if (!welcomed_ || int(s->cars.size()) != welcome_.cars) {
      ++stats_.droppedPackets;
      log_ << "crumple: client: dropped a snapshot of " << s->cars.size() << " cars\n";
      return;
    }
    if (!snapshots_.empty() && s->step <= snapshots_.back().step) {
      ++stats_.staleSnapshots;
      return;
    }
    snapshots_.push_back(*s);
    newestArrival_ = Clock::now();
    if (!firstSnapshotAt_) firstSnapshotAt_ = newestArrival_;
    ++stats_.snapshots;
    while (snapshots_.size() > kSnapshotsKept) snapshots_.pop_front();
  } else if (const Damage* d = std::get_if<Damage>(&message)) {
    ++stats_.damageMessages;
    // A full state restarts the numbering; changes must follow one by one.
    if (!d->full && d->sequence != damageSequence_ + 1) {
      ++stats_.sequenceGaps;
      log_ << "crumple: client: damage message " << d->sequence << " after " << damageSequence_ << '\n';
    }
    damageSequence_ = d->sequence;
    received_.resize(size_t(welcome_.cars));
    for (DamageEntry e : d->cars) {
      if (e.car >= welcome_.cars) continue;
      // The zones not sent are as the car's last entry left them.
      physics::DamageState& last = received_[size_t(e.car)];
      for (int z = 0; z < physics::kZones; ++z)
        if (!(e.zones >> z & 1u)) e.state.zones[size_t(z)] = last.zones[size_t(z)];
      e.zones = kAllZones;
      last = e.state;
      damage_.push_back({d->step, d->full, e});
    }
  } else if (const End* end = std::get_if<End>(&message)) {
    ended_ = true;
    derby_ = end->derby;
  } else {
    ++stats_.droppedPackets;
    log_ << "crumple: client: dropped a packet a server does not send\n";
  }
}

void Client::sendInput(Input input) {
  input.sequence = ++inputSequence_;
  host_.send(server_, kUnreliableChannel, encode(input), false);
  host_.flush();
}

void Client::leave(double seconds) {
  host_.disconnect(server_, DisconnectReason::Left);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < deadline) {
    const std::optional<HostEvent> event = host_.service(10);
    if (event && event->kind == HostEvent::Kind::Disconnected) return;
  }
}

double Client::serverStep() const {
  if (snapshots_.empty()) return -1.0;
  const double since = std::chrono::duration<double>(Clock::now() - newestArrival_).count();
  return double(snapshots_.back().step) + since * welcome_.stepHz;
}

double Client::arrivalStep() const {
  if (snapshots_.empty()) return -1.0;
  return serverStep() + host_.roundTripSeconds(server_) * welcome_.stepHz;
}

double Client::drawStep() const {
  if (snapshots_.empty()) return -1.0;
  return serverStep() - settings_.interpolationIntervals * double(welcome_.snapshotSteps);
}

std::vector<CarSnapshot> Client::carsAt(double step) const {
  if (snapshots_.empty()) return {};
  if (step <= double(snapshots_.front().step)) return snapshots_.front().cars;
  for (size_t i = 1; i < snapshots_.size(); ++i) {
    const Snapshot& a = snapshots_[i - 1];
    const Snapshot& b = snapshots_[i];
    if (step > double(b.step)) continue;
    const double t = (step - double(a.step)) / double(b.step - a.step);
    std::vector<CarSnapshot> cars;
    for (size_t c = 0; c < a.cars.size(); ++c) cars.push_back(interpolate(a.cars[c], b.cars[c], t));
    return cars;
  }
  return snapshots_.back().cars;
}

std::vector<ReceivedDamage> Client::takeDamage() {
  std::vector<ReceivedDamage> out;
  out.swap(damage_);
  return out;
}

ClientStats Client::stats() const {
  ClientStats s = stats_;
  s.receivedBytes = host_.receivedBytes();
  s.sentBytes = host_.sentBytes();
  s.damageSequence = damageSequence_;
  s.seconds = firstSnapshotAt_ ? std::chrono::duration<double>(Clock::now() - *firstSnapshotAt_).count() : 0.0;
  return s;
}

}  // namespace crumple::net
