// libFuzzer target for the car sidecar (src/model/sidecar.cpp): any bytes as NAME.car.json are
// either refused with a one-line ModelError naming the sidecar, or give fit settings within the
// documented ranges (car_fit.hpp).
#include "crumple/model/sidecar.hpp"
#include "fuzz_input.hpp"

#include <cmath>

namespace {

constexpr const char* kTarget = "sidecar_fuzzer";

bool within(double value, double lo, double hi) { return std::isfinite(value) && value >= lo && value <= hi; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace model = crumple::model;
  const std::string& modelPath = crumple::fuzz::inputFile("car.glb");
  const std::string sidecar = model::sidecarPath(modelPath);
  const auto read = crumple::fuzz::readOrRefuse<model::ModelError>(kTarget, sidecar, data, size, [&] { return model::readSidecar(modelPath); });
  if (!read) return 0;
  const model::FitSettings& settings = *read;
  if (settings.length && !within(*settings.length, model::kMinCarLengthOption, model::kMaxCarLengthOption))
    crumple::fuzz::finding(kTarget, "a length out of range was read");
  if (settings.mass && !within(*settings.mass, model::kMinCarMass, model::kMaxCarMass))
    crumple::fuzz::finding(kTarget, "a mass out of range was read");
  if (settings.zoneStiffness) {
    for (const double k : *settings.zoneStiffness) {
      if (!within(k, model::kMinZoneStiffness, model::kMaxZoneStiffness)) crumple::fuzz::finding(kTarget, "a stiffness out of range was read");
    }
  }
  for (const std::string& name : settings.wheelNodes) {
    if (name.empty()) crumple::fuzz::finding(kTarget, "an empty wheel name was read");
  }
  return 0;
}
