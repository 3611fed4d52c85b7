#include "crumple/model/sidecar.hpp"

#include "crumple/files/bounded_read.hpp"
#include "crumple/vocab.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace crumple::model {
namespace {

using nlohmann::json;

class SidecarReader {
 public:
  explicit SidecarReader(std::string path) : path_(std::move(path)) {}

  FitSettings read() {
    const json doc = parse();
    if (!doc.is_object()) fail("(top level)", "expected a JSON object");
    FitSettings settings;
    for (const auto& [key, value] : doc.items()) {
      if (key == "forward") {
        if (!value.is_string()) fail(key, "expected one of \"+x\", \"-x\", \"+z\", \"-z\"");
        settings.forward = parseAxis(value.get<std::string>());
        if (!settings.forward) fail(key, "expected one of \"+x\", \"-x\", \"+z\", \"-z\", got \"" + value.get<std::string>() + "\"");
      } else if (key == "length") {
        settings.length = positive(key, value, kMinCarLengthOption, kMaxCarLengthOption);
      } else if (key == "mass") {
        settings.mass = positive(key, value, kMinCarMass, kMaxCarMass);
      } else if (key == "wheels") {
        settings.wheelNodes = wheelNames(value);
      } else if (key == "stiffness") {
        settings.zoneStiffness = stiffness(value);
      } else {
        fail(key, "unknown field (known: forward, length, mass, wheels, stiffness)");
      }
    }
    return settings;
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    // A field name or value quoted from the file may hold control characters: the message stays one line.
    throw ModelError(files::escapeControl(path_ + ": " + field + ": " + reason));
  }

  json parse() const {
    std::string text;
    try {
      text = files::readTextBounded(path_, kMaxSidecarBytes, "sidecar");
    } catch (const files::FileError& e) {
      throw ModelError(e.what());
    }
    try {
      return json::parse(text);
    } catch (const json::exception& e) {
      // A parse error, or a number too large for a double (1e309): nlohmann's message is one line.
      fail("(file)", std::string("not valid JSON: ") + e.what());
    }
  }

  double positive(const std::string& field, const json& value, double lo, double hi) const {
    if (!value.is_number()) fail(field, "expected a number");
    const double v = value.get<double>();
    if (!std::isfinite(v) || v <= 0.0) fail(field, "must be positive, got " + value.dump());
    if (v < lo || v > hi) {
      std::ostringstream reason;
      reason << "must be between " << lo << " and " << hi << ", got " << value.dump();
      fail(field, reason.str());
    }
    return v;
  }

  // A list of node names, or an object naming each corner's node.
  std::vector<std::string> wheelNames(const json& value) const {
    std::vector<std::string> names;
    const auto take = [&](const std::string& field, const json& name) {
      if (!name.is_string() || name.get<std::string>().empty()) fail(field, "expected a node name");
      names.push_back(name.get<std::string>());
    };
    if (value.is_array()) {
      for (size_t i = 0; i < value.size(); ++i) take("wheels[" + std::to_string(i) + "]", value[i]);
    } else if (value.is_object()) {
      for (const auto& [corner, name] : value.items()) {
        if (!vocab::kWheelCorners.find(corner)) fail("wheels." + corner, "unknown corner (known: " + vocab::kWheelCorners.joined(", ") + ")");
        take("wheels." + corner, name);
      }
    } else {
      fail("wheels", "expected a list of node names or an object of " + vocab::kWheelCorners.joined(", "));
    }
    if (names.empty()) fail("wheels", "names no node");
    return names;
  }

  std::array<double, vocab::kZones> stiffness(const json& value) const {
    if (!value.is_object()) fail("stiffness", "expected an object of " + vocab::kZoneNames.joined(", ") + " in N/m");
    std::array<double, vocab::kZones> zones{};
    for (vocab::Zone zone : vocab::kZoneNames.all()) {
      const char* name = vocab::kZoneNames[zone];
      const std::string field = std::string("stiffness.") + name;
      if (!value.contains(name)) fail(field, "missing (every zone needs a stiffness, N/m)");
      zones[size_t(zone)] = positive(field, value[name], kMinZoneStiffness, kMaxZoneStiffness);
    }
    for (const auto& [zone, unused] : value.items()) {
      if (!vocab::kZoneNames.find(zone)) fail("stiffness." + zone, "unknown zone (known: " + vocab::kZoneNames.joined(", ") + ")");
    }
    return zones;
  }

  std::string path_;
};

}  // namespace

std::string sidecarPath(const std::string& modelPath) {
  return std::filesystem::path(modelPath).replace_extension(".car.json").string();
}

FitSettings readSidecar(const std::string& modelPath) {
  const std::string path = sidecarPath(modelPath);
  if (!files::pathExists(path)) return {};
  return SidecarReader(path).read();
}

}  // namespace crumple::model
