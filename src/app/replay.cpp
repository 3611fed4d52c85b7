#include "crumple/app/replay.hpp"

#include "crumple/app/set_up_ranges.hpp"
#include "crumple/files/atomic_output.hpp"
#include "crumple/files/bounded_read.hpp"
#include "crumple/model/sidecar.hpp"
#include "crumple/vocab.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace crumple::app {

namespace {

constexpr char kMagic[8] = {'C', 'R', 'U', 'M', 'P', 'L', 'E', 'R'};
constexpr uint32_t kVersion = 1;
constexpr size_t kStepBytes = 3 * 8 + 1;     // throttle, brake, steer (f64), handbrake (u8)
constexpr size_t kActionBytes = 8 + 1 + 1;   // step (u64), kind, car (u8)
constexpr uint32_t kMaxHeaderBytes = 1 << 16;
// 256 MiB: about 10 million steps, a day of driving at 120 steps a second.
constexpr size_t kMaxReplayBytes = size_t(256) << 20;

uint64_t fnv1a(const unsigned char* data, size_t size, uint64_t hash = 1469598103934665603ULL) {
  for (size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ULL;
  return hash;
}

// Little-endian writer and bounds-checked reader of the binary parts.
struct Bytes {
  std::vector<unsigned char> data;
  template <typename T>
  void put(T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));  // x86-64: already little-endian
    data.insert(data.end(), raw, raw + sizeof(T));
  }
};

class Reader {
 public:
  Reader(const std::vector<unsigned char>& data, const std::string& path) : data_(data), path_(files::escapeControl(path)) {}
  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    T value;
    std::memcpy(&value, &data_[at_], sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  void need(size_t bytes, const char* what) const {
    if (bytes > data_.size() - at_) fail(std::string("truncated (") + what + ")");
  }
  std::string text(size_t bytes, const char* what) {
    need(bytes, what);
    std::string s(reinterpret_cast<const char*>(&data_[at_]), bytes);
    at_ += bytes;
    return s;
  }
  size_t at() const { return at_; }
  size_t left() const { return data_.size() - at_; }
  [[noreturn]] void fail(const std::string& reason) const { throw std::runtime_error(path_ + ": " + reason); }

 private:
  const std::vector<unsigned char>& data_;
  std::string path_;
  size_t at_ = 0;
};

std::string fmt(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string hex(uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}


nlohmann::json header(const Replay& r) {
  return {{"scenario", r.scenario}, {"speed", r.speed},      {"overlap", r.overlap},     {"opponents", r.opponents},
          {"laps", r.laps},         {"seed", r.seed},        {"difficulty", r.difficulty}, {"car", r.carPath},
          {"car_hash", r.carHash},  {"car_forward", r.carForward}, {"car_length", r.carLength}, {"deform", r.deform},
          {"mode", r.mode},         {"tolerance", r.tolerance}, {"k", r.k},            {"player_control", r.playerControl},
          {"player_car", r.playerCar}, {"frames", r.frames}, {"state_hash", r.stateHash}, {"angle", r.angle}};
}

// Every field must be there with its type, and in the range the command line allows for it: a
// recorded set-up is held to the same rules as a typed one (set_up_ranges.hpp).
void fromHeader(const nlohmann::json& j, Replay& r, const Reader& in) {
  auto field = [&](const char* name) -> const nlohmann::json& {
    if (!j.contains(name)) in.fail(std::string("set-up lacks '") + name + "'");
    return j.at(name);
  };
  auto outOfRange = [&](const char* name, const std::string& range) {
    in.fail(std::string("set-up out of range: ") + name + " " + files::escapeControl(j.at(name).dump()) + " (allowed " + range + ")");
  };
  // Compared as a double before any conversion, so 2^40 or 3.7 cannot wrap or round into range.
  auto number = [&](const char* name, double lo, double hi) {
    const nlohmann::json& v = field(name);
    if (!v.is_number()) in.fail(std::string("set-up field '") + name + "' is not a number");
    const double value = v.get<double>();
    if (!(value >= lo && value <= hi)) outOfRange(name, fmt(lo) + " to " + fmt(hi));
    return value;
  };
  auto whole = [&](const char* name, long lo, long hi) {
    const nlohmann::json& v = field(name);
    if (!v.is_number_integer()) in.fail(std::string("set-up field '") + name + "' is not a whole number");
    const double value = v.get<double>();
    if (!(value >= double(lo) && value <= double(hi))) outOfRange(name, std::to_string(lo) + " to " + std::to_string(hi));
    return v.get<long>();
  };
  try {
    r.scenario = field("scenario").get<std::string>();
    r.speed = number("speed", ranges::kMinSpeed, ranges::kMaxSpeed);
    r.overlap = number("overlap", ranges::kMinOverlap, ranges::kMaxOverlap);
    // Optional: set-ups recorded before the swipe scenario have none, and need none.
    if (j.contains("angle")) r.angle = number("angle", ranges::kMinAngle, ranges::kMaxAngle);
    // -1: the scenario's own number of opponents (no --opponents given).
    r.opponents = int(field("opponents") == -1 ? -1 : whole("opponents", ranges::kMinOpponents, ranges::kMaxOpponents));
    r.laps = int(whole("laps", ranges::kMinLaps, ranges::kMaxLaps));
    r.seed = uint32_t(whole("seed", ranges::kMinSeed, ranges::kMaxSeed));
    r.difficulty = field("difficulty").get<std::string>();
    r.carPath = field("car").get<std::string>();
    r.carHash = field("car_hash").get<std::string>();
    r.carForward = field("car_forward").get<std::string>();
    // 0: no --car-length given.
    r.carLength = field("car_length") == 0 ? 0.0 : number("car_length", ranges::kMinCarLength, ranges::kMaxCarLength);
    r.deform = field("deform").get<bool>();
    r.mode = field("mode").get<std::string>();
    const nlohmann::json& tolerance = field("tolerance");
    if (!tolerance.is_array() || tolerance.size() != 3) in.fail("set-up field 'tolerance' is not three numbers");
    for (size_t i = 0; i < 3; ++i) {
      if (!tolerance[i].is_number()) in.fail("set-up field 'tolerance' is not three numbers");
      r.tolerance[i] = tolerance[i].get<double>();
      if (!(r.tolerance[i] >= ranges::kMinTolerance && r.tolerance[i] <= ranges::kMaxTolerance))
        outOfRange("tolerance", fmt(ranges::kMinTolerance) + " to " + fmt(ranges::kMaxTolerance) + " each");
    }
    r.k = number("k", ranges::kMinK, ranges::kMaxK);
    r.playerControl = field("player_control").get<bool>();
    r.playerCar = int(whole("player_car", 0, ranges::kMaxOpponents));
    r.frames = whole("frames", 0, ranges::kMaxFrames);
    r.stateHash = field("state_hash").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    in.fail("set-up field of the wrong type");
  }
  if (r.speed < 1.0 && r.scenario != vocab::kScenarioNames[vocab::ScenarioKind::Pull]) outOfRange("speed", "at least 1 m/s except in pull");
}
}  // namespace

void writeReplay(const Replay& replay, const std::string& path) {
  Bytes b;
  for (const char c : kMagic) b.put<char>(c);
  b.put<uint32_t>(kVersion);
  const std::string set = header(replay).dump();
  b.put<uint32_t>(uint32_t(set.size()));
  for (const char c : set) b.put<char>(c);
  b.put<uint64_t>(replay.inputs.size());
  for (const physics::VehicleInput& input : replay.inputs) {
    b.put<double>(input.throttle);
    b.put<double>(input.brake);
    b.put<double>(input.steer);
    b.put<uint8_t>(input.handbrake ? 1 : 0);
  }
  b.put<uint32_t>(uint32_t(replay.actions.size()));
  for (const ReplayAction& action : replay.actions) {
    b.put<uint64_t>(action.step);
    b.put<uint8_t>(action.kind);
    b.put<uint8_t>(action.car);
  }
  b.put<uint64_t>(fnv1a(b.data.data(), b.data.size()));
  files::writeFileAtomically(path, std::string(b.data.begin(), b.data.end()), "the replay");
}

Replay readReplay(const std::string& path) {
  const std::vector<unsigned char> data = files::readBounded(path, kMaxReplayBytes, "replay");
  Reader in(data, path);
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    in.fail("not a Crumple replay (bad magic)");
  in.text(sizeof kMagic, "magic");
  if (const uint32_t version = in.get<uint32_t>("version"); version != kVersion)
    in.fail("replay version " + std::to_string(version) + ", this game reads version " + std::to_string(kVersion));
  // The checksum first: a damaged file is named as such, not by whichever field the damage hit.
  if (data.size() < in.at() + 8) in.fail("truncated (checksum)");
  uint64_t stored;
  std::memcpy(&stored, &data[data.size() - 8], 8);
  if (fnv1a(data.data(), data.size() - 8) != stored) in.fail("checksum mismatch (damaged or truncated)");

  Replay r;
  const uint32_t headerBytes = in.get<uint32_t>("set-up size");
  if (headerBytes > kMaxHeaderBytes) in.fail("set-up of " + std::to_string(headerBytes) + " bytes (limit 65536)");
  const nlohmann::json set = nlohmann::json::parse(in.text(headerBytes, "set-up"), nullptr, false);
  if (set.is_discarded() || !set.is_object()) in.fail("set-up is not a JSON object");
  fromHeader(set, r, in);
  const uint64_t steps = in.get<uint64_t>("step count");
  if (in.left() < 8 || steps > (in.left() - 8) / kStepBytes) in.fail("step count " + std::to_string(steps) + " larger than the file holds");
  r.inputs.resize(size_t(steps));
  for (physics::VehicleInput& input : r.inputs) {
    input.throttle = in.get<double>("input");
    input.brake = in.get<double>("input");
    input.steer = in.get<double>("input");
    const uint8_t handbrake = in.get<uint8_t>("input");
    if (!(input.throttle >= 0.0 && input.throttle <= 1.0 && input.brake >= 0.0 && input.brake <= 1.0 &&
          input.steer >= -1.0 && input.steer <= 1.0 && handbrake <= 1))
      in.fail("input out of range");
    input.handbrake = handbrake == 1;
  }
  const uint32_t actions = in.get<uint32_t>("action count");
  if (in.left() != size_t(actions) * kActionBytes + 8) in.fail("action count does not match the file's size");
  uint64_t last = 0;
  for (uint32_t i = 0; i < actions; ++i) {
    ReplayAction a;
    a.step = in.get<uint64_t>("action");
    const uint8_t kind = in.get<uint8_t>("action");
    a.car = in.get<uint8_t>("action");
    if (kind != ReplayAction::ResetCar && kind != ReplayAction::Repair) in.fail("unknown action kind " + std::to_string(kind));
    if (a.step < last || a.step > steps) in.fail("action steps out of order or past the last step");
    a.kind = ReplayAction::Kind(kind);
    last = a.step;
    r.actions.push_back(a);
  }
  return r;
}

std::string carContentHash(const std::string& modelPath) {
  const std::vector<unsigned char> model = files::readBounded(modelPath, model::kMaxModelFileBytes, "car model");
  uint64_t hash = fnv1a(model.data(), model.size());
  const std::string sidecar = model::sidecarPath(modelPath);
  if (files::pathExists(sidecar)) {
    const std::vector<unsigned char> extra = files::readBounded(sidecar, model::kMaxSidecarBytes, "sidecar");
    hash = fnv1a(extra.data(), extra.size(), hash);
  }
  return hex(hash);
}

}  // namespace crumple::app
