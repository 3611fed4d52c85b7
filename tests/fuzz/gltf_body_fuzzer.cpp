// libFuzzer target for the glTF-to-body path of the game: bytes -> file -> model::loadCarModel ->
// fitCar -> reorderForLocality -> warp::DeformableBody -> one impact. docs/CONTRACT.md: bad
// input is a ModelError, never a crash, a hang or a NaN in the body.
#include "crumple/model/car_fit.hpp"
#include "crumple/warp/warp.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace {

// The loader reads files (and resolves .bin and image URIs relative to them), so each input is
// written to a file of this process; the magic bytes, not the name, tell .glb from .gltf.
const std::string& inputPath() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/crumple-fuzz-" + std::to_string(getpid()) + ".gltf";
  }();
  return path;
}

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "gltf_body_fuzzer: %s\n", what);
  std::abort();
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream file(inputPath(), std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!file) finding("cannot write the input file");
  }
  crumple::model::CarModel model;
  try {
    model = crumple::model::loadCarModel(inputPath());
  } catch (const crumple::model::ModelError&) {
    return 0;  // the contract's answer to a bad file
  }
  // What the game does with an accepted model (src/app/game.cpp): fit the car to it.
  try {
    crumple::model::fitCar(model, {});
  } catch (const crumple::model::ModelError&) {
    return 0;  // a body with nothing to fit (flat, a line) is refused as bad input too
  }
  crumple::warp::reorderForLocality(model.mesh);
  std::optional<crumple::warp::DeformableBody> body;
  try {
    body.emplace(model.mesh, crumple::warp::WarpSettings{});
  } catch (const std::invalid_argument& e) {
    // The loader promised a valid mesh: the game would report the warp module's message, which names
    // no file, and exit. That is a loader bug.
    std::fprintf(stderr, "gltf_body_fuzzer: loader accepted a mesh the body refuses: %s\n", e.what());
    std::abort();
  }
  const crumple::warp::Bounds bounds = body->bounds();
  const glm::vec3 centre = 0.5f * bounds.min + 0.5f * bounds.max;  // no overflow for huge coordinates
  // A frontal hit on the nose at the middle of the body's height: the path every crash takes.
  const crumple::warp::Impact impact{{centre.x, centre.y, bounds.max.z}, {0.0f, 0.0f, -1.0f}, 9000.0f};
  const crumple::warp::ImpactOutcome outcome = body->applyImpact(impact);
  if (outcome.status == crumple::warp::ImpactStatus::Rejected) finding("a finite impact was rejected");
  for (const glm::vec3& p : body->positions()) {
    if (!finite(p)) finding("non-finite position after an impact");
  }
  for (const glm::vec3& n : body->normals()) {
    if (!finite(n)) finding("non-finite normal after an impact");
  }
  // One paper dent moves a vertex by at most |T|.
  if (!(body->maxDisplacement() <= glm::length(crumple::warp::WarpSettings{}.tolerance) * 1.001f)) finding("dent deeper than |T|");
  return 0;
}
