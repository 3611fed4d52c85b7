#include "crumple/net/protocol.hpp"

#include "crumple/physics/glass.hpp"
#include "crumple/physics/parts.hpp"
#include "crumple/vocab.hpp"

#include <glm/gtc/quaternion.hpp>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace crumple::net {

namespace {

// Quantisation steps (see the header).
constexpr double kPositionStep = 0.001;  // m
constexpr double kVelocityStep = 0.01;   // m/s
constexpr double kSteerStep = 1e-4;      // rad
constexpr int kRotationBits = 10;
constexpr double kRotationRange = 0.70710678118654752;  // the three smaller components lie in ±1/√2
constexpr size_t kCarSnapshotBytes = 12 + 4 + 4 * (6 + 4) + 6 + 1 + 2 + 2;
constexpr size_t kWheelDamageBytes = 3 * 4 + 1;  // toe, camber, setback, detached
constexpr size_t kZoneBytes = (physics::kCrushBins + 4) * 4;
constexpr size_t kStrokeBytes = 1 + 7 * 4;  // zone, from, to, width
// car, revision, the zones sent (a bit each) and each of them, wheels, engine loss, the parts that
// are off and those hanging (a bit each), the panes cracked and broken (a bit each), scraped area,
// the scrape strokes (a count and each of them)
constexpr size_t damageEntryBytes(uint8_t zones, int strokes) {
  return 1 + 4 + 1 + size_t(std::popcount(zones)) * kZoneBytes + 4 * kWheelDamageBytes + 4 + 2 + 2 + 1 + 1 + 8 + 1 +
         size_t(strokes) * kStrokeBytes;
}
constexpr double kMaxStrokeWidth = 10.0;  // m; physics draws strokes under a third of a metre wide
static_assert(physics::kPanes <= 8, "a Damage entry carries the panes in a byte");
constexpr uint32_t kAllParts = (1u << physics::kPartKinds) - 1;
constexpr double kMaxScrapedArea = 1e6;  // m²; a car's whole skin is under 30
constexpr double kMaxWheelAngle = 3.2;  // rad; physics bends a wheel far less
constexpr double kMaxCrush = 50.0;       // m; physics never crushes past a zone's depth and its cabin
constexpr double kMaxCoordinate = 1000.0;  // m, any car-local span
// Welcome's drawing byte
constexpr uint8_t kDrawDeform = 1;
constexpr uint8_t kDrawNaive = 2;

struct Malformed {
  std::string reason;
};

class Writer {
 public:
  explicit Writer(MessageType type) {
    u32(kMagic);
    u16(kProtocolVersion);
    u8(uint8_t(type));
  }
  void u8(uint8_t v) { bytes_.push_back(v); }
  void u16(uint16_t v) { little(v, 2); }
  void u32(uint32_t v) { little(v, 4); }
  void u64(uint64_t v) { little(v, 8); }
  void i16(int16_t v) { u16(uint16_t(v)); }
  void i32(int32_t v) { u32(uint32_t(v)); }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  void raw(std::span<const uint8_t> data) { bytes_.insert(bytes_.end(), data.begin(), data.end()); }
  std::vector<uint8_t> take() { return std::move(bytes_); }

 private:
  void little(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(uint8_t(v >> (8 * i)));
  }
  std::vector<uint8_t> bytes_;
};

class Reader {
 public:
  Reader(std::span<const uint8_t> data, const char* what) : data_(data), what_(what) {}
  uint8_t u8() { return uint8_t(little(1)); }
  uint16_t u16() { return uint16_t(little(2)); }
  uint32_t u32() { return uint32_t(little(4)); }
  uint64_t u64() { return little(8); }
  int16_t i16() { return int16_t(u16()); }
  int32_t i32() { return int32_t(u32()); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  std::span<const uint8_t> raw(size_t n) {
    need(n);
    const auto out = data_.subspan(at_, n);
    at_ += n;
    return out;
  }
  size_t left() const { return data_.size() - at_; }
  // The whole packet must have been read: trailing bytes are as wrong as missing ones.
  void finish() const {
    if (at_ != data_.size()) throw Malformed{std::to_string(data_.size() - at_) + " stray bytes after " + what_};
  }
  const char* what() const { return what_; }

 private:
  void need(size_t n) const {
    if (data_.size() - at_ < n) throw Malformed{std::string("truncated ") + what_};
  }
  uint64_t little(int n) {
    need(size_t(n));
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= uint64_t(data_[at_ + size_t(i)]) << (8 * i);
    at_ += size_t(n);
    return v;
  }
  std::span<const uint8_t> data_;
  size_t at_ = 0;
  const char* what_;
};

template <typename Int>
Int quantise(double value, double step) {
  const double q = std::round(value / step);
  return Int(std::clamp(q, double(std::numeric_limits<Int>::min()), double(std::numeric_limits<Int>::max())));
}

// "Smallest three": drop the largest component (its sign made positive), send the other three.
uint32_t packRotation(glm::dquat q) {
  q = glm::normalize(q);
  const double c[4] = {q.w, q.x, q.y, q.z};
  int largest = 0;
  for (int i = 1; i < 4; ++i)
    if (std::abs(c[i]) > std::abs(c[largest])) largest = i;
  const double sign = c[largest] < 0.0 ? -1.0 : 1.0;
  constexpr int kMax = (1 << kRotationBits) - 1;
  uint32_t packed = uint32_t(largest);
  int shift = 2;
  for (int i = 0; i < 4; ++i) {
    if (i == largest) continue;
    const double unit = (c[i] * sign / kRotationRange + 1.0) * 0.5;  // 0..1
    packed |= uint32_t(std::clamp(int(std::lround(unit * kMax)), 0, kMax)) << shift;
    shift += kRotationBits;
  }
  return packed;
}

glm::dquat unpackRotation(uint32_t packed) {
  constexpr int kMax = (1 << kRotationBits) - 1;
  const int largest = int(packed & 3u);
  double c[4] = {};
  double sum = 0.0;
  int shift = 2;
  for (int i = 0; i < 4; ++i) {
    if (i == largest) continue;
    c[i] = (double((packed >> shift) & uint32_t(kMax)) / kMax * 2.0 - 1.0) * kRotationRange;
    sum += c[i] * c[i];
    shift += kRotationBits;
  }
  c[largest] = std::sqrt(std::max(0.0, 1.0 - sum));
  return glm::normalize(glm::dquat(c[0], c[1], c[2], c[3]));
}

void writeCar(Writer& w, const CarSnapshot& car) {
  for (int i = 0; i < 3; ++i) w.i32(quantise<int32_t>(car.chassis.position[i], kPositionStep));
  w.u32(packRotation(car.chassis.rotation));
  for (const physics::Pose& wheel : car.wheels) {
    for (int i = 0; i < 3; ++i) w.i16(quantise<int16_t>(wheel.position[i], kPositionStep));
    w.u32(packRotation(wheel.rotation));
  }
  for (int i = 0; i < 3; ++i) w.i16(quantise<int16_t>(car.velocity[i], kVelocityStep));
  w.u8(uint8_t(int8_t(std::clamp(car.gear, -1, 20))));
  w.u16(quantise<uint16_t>(car.rpm, 1.0));
  w.i16(quantise<int16_t>(car.steerAngle, kSteerStep));
}

CarSnapshot readCar(Reader& r) {
  CarSnapshot car;
  for (int i = 0; i < 3; ++i) car.chassis.position[i] = r.i32() * kPositionStep;
  car.chassis.rotation = unpackRotation(r.u32());
  for (physics::Pose& wheel : car.wheels) {
    for (int i = 0; i < 3; ++i) wheel.position[i] = r.i16() * kPositionStep;
    wheel.rotation = unpackRotation(r.u32());
  }
  for (int i = 0; i < 3; ++i) car.velocity[i] = r.i16() * kVelocityStep;
  car.gear = int8_t(r.u8());
  if (car.gear < -1 || car.gear == 0 || car.gear > 20) throw Malformed{"gear out of range in Snapshot"};
  car.rpm = r.u16();
  car.steerAngle = r.i16() * kSteerStep;
  return car;
}

void writeZone(Writer& w, const physics::ZoneCrush& zone) {
  for (double depth : zone.depth) w.f32(float(depth));
  for (double v : {zone.spanLow, zone.spanHigh, zone.hitLow, zone.hitHigh}) w.f32(float(v));
}

double finiteWithin(Reader& r, double limit, const char* field) {
  const float v = r.f32();
  if (!std::isfinite(v) || std::abs(v) > limit) throw Malformed{std::string(field) + " out of range in Damage"};
  return double(v);
}

void writeRunningGear(Writer& w, const physics::DamageState& state) {
  for (const physics::WheelDamage& wheel : state.wheels) {
    for (double v : {wheel.toe, wheel.camber, wheel.setback}) w.f32(float(v));
    w.u8(wheel.detached ? 1 : 0);
  }
  w.f32(float(state.engineLoss));
  w.u16(uint16_t(state.detachedPartMask));
  w.u16(uint16_t(state.hangingPartMask));
  w.u8(uint8_t(state.crackedPanes));
  w.u8(uint8_t(state.brokenPanes));
  // As physics has it: the area only grows and is reported, and nothing draws it from floats.
  w.f64(state.scrapedArea);
  // The strokes are drawn from floats, as the crush is.
  // The count as given (a receiver refuses one past the bound); no more strokes than a car holds.
  w.u8(uint8_t(state.strokeCount));
  for (int i = 0; i < std::min(state.strokeCount, physics::kMaxScrapeStrokes); ++i) {
    const physics::ScrapeStroke& stroke = state.strokes[size_t(i)];
    w.u8(uint8_t(stroke.zone));
    for (double v : stroke.from) w.f32(float(v));
    for (double v : stroke.to) w.f32(float(v));
    w.f32(float(stroke.width));
  }
}

// The scrape strokes of a Damage entry: a count within the car's bound, each on a zone, with
// coordinates within a car's reach and a positive width.
void readStrokes(Reader& r, physics::DamageState& state) {
  const uint8_t count = r.u8();
  if (count > physics::kMaxScrapeStrokes) throw Malformed{"scrape stroke count out of range in Damage"};
  state.strokeCount = count;
  for (int i = 0; i < count; ++i) {
    physics::ScrapeStroke& stroke = state.strokes[size_t(i)];
    const uint8_t zone = r.u8();
    if (zone >= physics::kZones) throw Malformed{"unknown scrape stroke zone in Damage"};
    stroke.zone = physics::Zone(zone);
    for (double& v : stroke.from) v = finiteWithin(r, kMaxCoordinate, "scrape stroke");
    for (double& v : stroke.to) v = finiteWithin(r, kMaxCoordinate, "scrape stroke");
    stroke.width = finiteWithin(r, kMaxStrokeWidth, "scrape stroke width");
    if (!(stroke.width > 0.0)) throw Malformed{"scrape stroke width out of range in Damage"};
  }
}

// A byte that must be 0 or 1.
bool readFlag(Reader& r, const char* name) {
  const uint8_t v = r.u8();
  if (v > 1) throw Malformed{std::string("bad ") + name + " flag in " + r.what()};
  return v == 1;
}

void readRunningGear(Reader& r, physics::DamageState& state) {
  for (physics::WheelDamage& wheel : state.wheels) {
    wheel.toe = finiteWithin(r, kMaxWheelAngle, "wheel toe");
    wheel.camber = finiteWithin(r, kMaxWheelAngle, "wheel camber");
    wheel.setback = finiteWithin(r, kMaxCrush, "wheel setback");
    wheel.detached = readFlag(r, "wheel detached");
  }
  state.engineLoss = finiteWithin(r, 1.0, "engine loss");
  if (state.engineLoss < 0.0) throw Malformed{"negative engine loss in Damage"};
  state.detachedPartMask = r.u16();
  if (state.detachedPartMask & ~kAllParts) throw Malformed{"unknown part bits in Damage"};
  state.detachedParts = std::popcount(state.detachedPartMask);
  state.hangingPartMask = r.u16();
  if (state.hangingPartMask & ~kAllParts) throw Malformed{"unknown hanging part bits in Damage"};
  if (state.hangingPartMask & state.detachedPartMask) throw Malformed{"a part both hanging and off in Damage"};
  state.crackedPanes = r.u8();
  state.brokenPanes = r.u8();
  if (state.brokenPanes & ~state.crackedPanes) throw Malformed{"a broken pane not cracked in Damage"};
  state.scrapedArea = r.f64();
  if (!std::isfinite(state.scrapedArea) || state.scrapedArea < 0.0 || state.scrapedArea > kMaxScrapedArea)
    throw Malformed{"scraped area out of range in Damage"};
  readStrokes(r, state);
}

physics::ZoneCrush readZone(Reader& r) {
  physics::ZoneCrush zone;
  for (double& depth : zone.depth) {
    depth = finiteWithin(r, kMaxCrush, "crush depth");
    if (depth < 0.0) throw Malformed{"negative crush depth in Damage"};
  }
  zone.spanLow = finiteWithin(r, kMaxCoordinate, "span");
  zone.spanHigh = finiteWithin(r, kMaxCoordinate, "span");
  zone.hitLow = finiteWithin(r, kMaxCoordinate, "hit range");
  zone.hitHigh = finiteWithin(r, kMaxCoordinate, "hit range");
  return zone;
}

// zlib at its fastest: the raw size, then the deflated bytes of `raw` (a message's payload).
void writePacked(Writer& w, const std::vector<uint8_t>& raw) {
  uLongf packedSize = compressBound(uLong(raw.size()));
  std::vector<uint8_t> packed(packedSize);
  if (compress2(packed.data(), &packedSize, raw.data(), uLong(raw.size()), Z_BEST_SPEED) != Z_OK) packedSize = 0;
  packed.resize(packedSize);
  w.u32(uint32_t(raw.size()));
  w.raw(packed);
}

// The payload writePacked wrote, which must inflate to between minSize and maxSize bytes and end
// the message.
std::vector<uint8_t> readPacked(Reader& r, size_t minSize, size_t maxSize) {
  const uint32_t rawSize = r.u32();
  if (rawSize < minSize || rawSize > maxSize)
    throw Malformed{std::string("inflated size does not match the car count in ") + r.what()};
  const std::span<const uint8_t> packed = r.raw(r.left());
  std::vector<uint8_t> raw(rawSize);
  uLongf inflated = rawSize;
  uLong consumed = uLong(packed.size());
  if (uncompress2(raw.data(), &inflated, packed.data(), &consumed) != Z_OK || inflated != rawSize)
    throw Malformed{std::string("corrupt compressed data in ") + r.what()};
  if (consumed != packed.size()) throw Malformed{std::to_string(packed.size() - consumed) + " stray bytes after " + r.what()};
  return raw;
}

// A payload written into a Writer of its own, without the header.
std::vector<uint8_t> payloadOf(Writer& w) {
  std::vector<uint8_t> raw = w.take();
  raw.erase(raw.begin(), raw.begin() + kHeaderBytes);
  return raw;
}

std::vector<uint8_t> encodeDamage(const Damage& d) {
  Writer entries(MessageType::Damage);  // only its payload is used: the header is cut off below
  for (const DamageEntry& e : d.cars) {
    entries.u8(uint8_t(e.car));
    entries.u32(e.state.revision);
    entries.u8(e.zones);
    for (int z = 0; z < physics::kZones; ++z)
      if (e.zones >> z & 1u) writeZone(entries, e.state.zones[size_t(z)]);
    writeRunningGear(entries, e.state);
  }
  Writer w(MessageType::Damage);
  w.u32(d.sequence);
  w.u32(d.step);
  w.u8(d.full ? 1 : 0);
  w.u8(uint8_t(d.cars.size()));
  writePacked(w, payloadOf(entries));
  return w.take();
}

Damage decodeDamage(Reader& r) {
  Damage d;
  d.sequence = r.u32();
  d.step = r.u32();
  d.full = readFlag(r, "full");
  const size_t count = r.u8();
  if (count == 0 || count > size_t(kMaxCars)) throw Malformed{"car count out of range in Damage"};
  const std::vector<uint8_t> raw = readPacked(r, count * damageEntryBytes(0, 0), count * damageEntryBytes(kAllZones, physics::kMaxScrapeStrokes));
  Reader entries(raw, "Damage");
  std::array<bool, kMaxCars> seen{};
  for (size_t i = 0; i < count; ++i) {
    DamageEntry e;
    e.car = entries.u8();
    if (e.car >= kMaxCars || seen[size_t(e.car)]) throw Malformed{"car index out of range or repeated in Damage"};
    seen[size_t(e.car)] = true;
    e.state.revision = entries.u32();
    e.zones = entries.u8();
    if (e.zones & ~kAllZones) throw Malformed{"unknown zone bits in Damage"};
    if (d.full && e.zones != kAllZones) throw Malformed{"a full Damage without every zone"};
    for (int z = 0; z < physics::kZones; ++z)
      if (e.zones >> z & 1u) e.state.zones[size_t(z)] = readZone(entries);
    readRunningGear(entries, e.state);
    d.cars.push_back(e);
  }
  entries.finish();
  return d;
}

std::vector<uint8_t> encodeOne(const Hello& m) {
  Writer w(MessageType::Hello);
  w.u64(m.meshHash);
  w.u32(m.vertices);
  w.u8(m.unattended ? 1 : 0);
  return w.take();
}
std::vector<uint8_t> encodeOne(const Welcome& m) {
  Writer w(MessageType::Welcome);
  w.u8(uint8_t(m.car));
  w.u8(uint8_t(m.cars));
  w.u8(uint8_t(m.scenario));
  w.f64(m.speed);
  w.f64(m.overlap);
  w.u16(uint16_t(m.laps));
  w.u32(m.seed);
  w.f64(m.stepHz);
  w.u32(m.snapshotSteps);
  w.u8(uint8_t((m.deform ? kDrawDeform : 0) | (m.naiveWarp ? kDrawNaive : 0)));
  return w.take();
}
std::vector<uint8_t> encodeOne(const Input& m) {
  Writer w(MessageType::Input);
  w.u32(m.sequence);
  w.u8(quantise<uint8_t>(std::clamp(m.input.throttle, 0.0, 1.0), 1.0 / 255.0));
  w.u8(quantise<uint8_t>(std::clamp(m.input.brake, 0.0, 1.0), 1.0 / 255.0));
  w.u8(uint8_t(quantise<int8_t>(std::clamp(m.input.steer, -1.0, 1.0), 1.0 / 127.0)));
  w.u8(uint8_t((m.input.handbrake ? 1 : 0) | (m.reset ? 2 : 0)));
  return w.take();
}
std::vector<uint8_t> encodeOne(const Snapshot& m) {
  Writer w(MessageType::Snapshot);
  w.u32(m.step);
  w.u8(uint8_t(m.cars.size()));
  w.u32(m.remoteCars);
  Writer cars(MessageType::Snapshot);  // only its payload is used
  for (const CarSnapshot& car : m.cars) writeCar(cars, car);
  writePacked(w, payloadOf(cars));
  return w.take();
}
std::vector<uint8_t> encodeOne(const Damage& m) { return encodeDamage(m); }
std::vector<uint8_t> encodeOne(const End& m) {
  Writer w(MessageType::End);
  w.u32(m.step);
  w.u8(m.derby ? 1 : 0);
  if (!m.derby) return w.take();
  const game::DerbyResult& d = *m.derby;
  w.i32(d.winner);
  w.f64(d.duration);
  w.u8(uint8_t(d.order.size()));
  for (const int car : d.order) w.u8(uint8_t(car));
  w.u8(uint8_t(d.cars.size()));
  for (const game::DerbyCar& c : d.cars) {
    w.u8(c.wrecked ? 1 : 0);
    w.f64(c.wreckedAt);
    w.f64(c.damageDealt);
    w.f64(c.survived);
    w.f64(c.score);
  }
  return w.take();
}

Hello decodeHello(Reader& r) {
  Hello m;
  m.meshHash = r.u64();
  m.vertices = r.u32();
  m.unattended = readFlag(r, "unattended");
  return m;
}

Welcome decodeWelcome(Reader& r) {
  Welcome m;
  m.car = r.u8();
  m.cars = r.u8();
  if (m.cars < 1 || m.cars > kMaxCars || (m.car >= m.cars && m.car != kWatching)) throw Malformed{"car out of range in Welcome"};
  const uint8_t kind = r.u8();
  // Any scenario the vocabulary names: a scenario's number is its index there.
  if (!vocab::kScenarioNames.holds(kind)) throw Malformed{"unknown scenario " + std::to_string(kind) + " in Welcome"};
  m.scenario = game::ScenarioKind(kind);
  m.speed = r.f64();
  m.overlap = r.f64();
  m.laps = r.u16();
  m.seed = r.u32();
  m.stepHz = r.f64();
  m.snapshotSteps = r.u32();
  const uint8_t drawing = r.u8();
  if (drawing & ~(kDrawDeform | kDrawNaive)) throw Malformed{"unknown drawing bits in Welcome"};
  m.deform = drawing & kDrawDeform;
  m.naiveWarp = drawing & kDrawNaive;
  if (!(m.speed >= 0.0 && m.speed <= 200.0) || !(m.overlap >= 0.0 && m.overlap <= 1.0) || m.laps < 1 ||
      !(m.stepHz >= 10.0 && m.stepHz <= 10000.0) || m.snapshotSteps < 1 || m.snapshotSteps > 10000)
    throw Malformed{"setting out of range in Welcome"};
  return m;
}

Input decodeInput(Reader& r) {
  Input m;
  m.sequence = r.u32();
  m.input.throttle = r.u8() / 255.0;
  m.input.brake = r.u8() / 255.0;
  m.input.steer = std::clamp(int8_t(r.u8()) / 127.0, -1.0, 1.0);
  const uint8_t flags = r.u8();
  if (flags > 3) throw Malformed{"unknown flags in Input"};
  m.input.handbrake = flags & 1;
  m.reset = flags & 2;
  return m;
}

Snapshot decodeSnapshot(Reader& r) {
  Snapshot m;
  m.step = r.u32();
  const size_t cars = r.u8();
  if (cars < 1 || cars > size_t(kMaxCars)) throw Malformed{"car count out of range in Snapshot"};
  m.remoteCars = r.u32();
  if (m.remoteCars >> cars) throw Malformed{"remote car beyond the grid in Snapshot"};
  const std::vector<uint8_t> raw = readPacked(r, cars * kCarSnapshotBytes, cars * kCarSnapshotBytes);
  Reader carReader(raw, "Snapshot");
  for (size_t i = 0; i < cars; ++i) m.cars.push_back(readCar(carReader));
  return m;
}

game::DerbyResult decodeDerby(Reader& r) {
  game::DerbyResult d;
  d.winner = r.i32();
  d.duration = r.f64();
  const size_t wrecked = r.u8();
  for (size_t i = 0; i < wrecked; ++i) d.order.push_back(r.u8());
  const size_t cars = r.u8();
  if (cars > size_t(kMaxCars) || wrecked > cars || d.winner < -1 || d.winner >= int(cars) || !std::isfinite(d.duration))
    throw Malformed{"derby out of range in End"};
  for (const int car : d.order)
    if (car >= int(cars)) throw Malformed{"derby out of range in End"};
  for (size_t i = 0; i < cars; ++i) {
    game::DerbyCar c;
    c.wrecked = readFlag(r, "wrecked");
    c.wreckedAt = r.f64();
    c.damageDealt = r.f64();
    c.survived = r.f64();
    c.score = r.f64();
    d.cars.push_back(c);
  }
  return d;
}

End decodeEnd(Reader& r) {
  End m;
  m.step = r.u32();
  if (readFlag(r, "derby")) m.derby = decodeDerby(r);
  return m;
}

Message decodeBody(MessageType type, Reader& r) {
  switch (type) {
    case MessageType::Hello: return decodeHello(r);
    case MessageType::Welcome: return decodeWelcome(r);
    case MessageType::Input: return decodeInput(r);
    case MessageType::Snapshot: return decodeSnapshot(r);
    case MessageType::Damage: return decodeDamage(r);
    case MessageType::End: return decodeEnd(r);
  }
  throw Malformed{"unknown message type " + std::to_string(int(type))};
}

const char* typeName(uint8_t type) {
  static const char* const kNames[] = {"?", "Hello", "Welcome", "Input", "Snapshot", "Damage", "End"};
  return type >= 1 && type <= 6 ? kNames[type] : "packet";
}

}  // namespace

std::vector<uint8_t> encode(const Message& message) {
  return std::visit([](const auto& m) { return encodeOne(m); }, message);
}

Decoded decode(std::span<const uint8_t> packet) {
  Decoded out;
  try {
    if (packet.size() > kMaxPacketBytes) throw Malformed{"oversized packet of " + std::to_string(packet.size()) + " bytes"};
    Reader header(packet, "header");
    if (header.u32() != kMagic) throw Malformed{"not a Crumple packet"};
    const uint16_t version = header.u16();
    if (version != kProtocolVersion)
      throw Malformed{"wrong protocol version " + std::to_string(version) + " (expected " + std::to_string(kProtocolVersion) + ")"};
    const uint8_t type = header.u8();
    if (type < uint8_t(MessageType::Hello) || type > uint8_t(MessageType::End))
      throw Malformed{"unknown message type " + std::to_string(type)};
    Reader body(packet.subspan(kHeaderBytes), typeName(type));
    Message message = decodeBody(MessageType(type), body);
    body.finish();
    out.message = std::move(message);
  } catch (const Malformed& e) {
    out.error = e.reason;
  }
  return out;
}

namespace {

// Out of line: GCC 12's SLP vectoriser, inlining this into roundedForWire at -O2 and above, left the
// last stroke's ends partly unrounded.
[[gnu::noinline]] void roundStroke(physics::ScrapeStroke& stroke) {
  for (double& v : stroke.from) v = double(float(v));
  for (double& v : stroke.to) v = double(float(v));
  stroke.width = double(float(stroke.width));
}

}  // namespace

physics::DamageState roundedForWire(const physics::DamageState& state) {
  physics::DamageState out = state;
  for (physics::ZoneCrush& zone : out.zones) {
    for (double& depth : zone.depth) depth = double(float(depth));
    for (double* v : {&zone.spanLow, &zone.spanHigh, &zone.hitLow, &zone.hitHigh}) *v = double(float(*v));
  }
  for (physics::WheelDamage& wheel : out.wheels)
    for (double* v : {&wheel.toe, &wheel.camber, &wheel.setback}) *v = double(float(*v));
  out.engineLoss = double(float(out.engineLoss));
  for (physics::ScrapeStroke& stroke : out.strokes) roundStroke(stroke);
  return out;
}

CarSnapshot snapshotOf(const physics::VehicleState& state) {
  CarSnapshot car;
  car.chassis = state.chassis;
  const glm::dquat toLocal = glm::inverse(state.chassis.rotation);
  for (size_t w = 0; w < car.wheels.size(); ++w) {
    car.wheels[w].position = toLocal * (state.wheels[w].position - state.chassis.position);
    car.wheels[w].rotation = toLocal * state.wheels[w].rotation;
  }
  car.velocity = state.velocity;
  car.gear = state.gear;
  car.rpm = state.rpm;
  car.steerAngle = state.steerAngle;
  return car;
}

physics::VehicleState vehicleStateOf(const CarSnapshot& car) {
  physics::VehicleState state;
  state.chassis = car.chassis;
  for (size_t w = 0; w < car.wheels.size(); ++w) {
    state.wheels[w].position = car.chassis.position + car.chassis.rotation * car.wheels[w].position;
    state.wheels[w].rotation = car.chassis.rotation * car.wheels[w].rotation;
  }
  state.velocity = car.velocity;
  state.speed = glm::dot(car.velocity, car.chassis.rotation * glm::dvec3(0.0, 0.0, 1.0));
  state.gear = car.gear;
  state.rpm = car.rpm;
  state.steerAngle = car.steerAngle;
  return state;
}

CarSnapshot interpolate(const CarSnapshot& a, const CarSnapshot& b, double t) {
  auto pose = [t](const physics::Pose& p, const physics::Pose& q) {
    return physics::Pose{p.position + (q.position - p.position) * t, glm::slerp(p.rotation, q.rotation, t)};
  };
  CarSnapshot out = t < 0.5 ? a : b;  // gear: the nearer one's
  out.chassis = pose(a.chassis, b.chassis);
  for (size_t w = 0; w < out.wheels.size(); ++w) out.wheels[w] = pose(a.wheels[w], b.wheels[w]);
  out.velocity = a.velocity + (b.velocity - a.velocity) * t;
  out.rpm = a.rpm + (b.rpm - a.rpm) * t;
  out.steerAngle = a.steerAngle + (b.steerAngle - a.steerAngle) * t;
  return out;
}

}  // namespace crumple::net
