// Files the fuzzer (scripts/fuzz) found, in tests/data/fuzz/: each goes through the path of
// tests/fuzz/gltf_body_fuzzer.cpp — loader, fitCar, warp body, one impact — and must end in a
// ModelError or in a sound body, never in a crash, a NaN or an exception the game does not expect.
#include "crumple/model/car_fit.hpp"
#include "crumple/warp/warp.hpp"
#include "finite.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace crumple {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> fuzzFindings() {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(CRUMPLE_TEST_DATA_DIR "/fuzz")) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// "" when the file is refused cleanly or gives a sound body, else what went wrong.
std::string problemWith(const fs::path& file) {
  crumple::model::CarModel model;
  try {
    model = crumple::model::loadCarModel(file.string());
  } catch (const crumple::model::ModelError& e) {
    const std::string message = e.what();
    if (message.rfind(file.string() + ": ", 0) != 0) return "message does not start with the path: " + message;
    if (message.find('\n') != std::string::npos) return "message is not one line: " + message;
    return "";
  }
  try {
    crumple::model::fitCar(model, {});  // as the game does
  } catch (const crumple::model::ModelError& e) {
    const std::string message = e.what();
    if (message.rfind(file.string() + ": ", 0) != 0) return "fit message does not start with the path: " + message;
    return "";
  }
  warp::reorderForLocality(model.mesh);
  try {
    warp::DeformableBody body(model.mesh, warp::WarpSettings{});
    const warp::Bounds b = body.bounds();
    const glm::vec3 centre = 0.5f * b.min + 0.5f * b.max;
    if (body.applyImpact({{centre.x, centre.y, b.max.z}, {0.0f, 0.0f, -1.0f}, 9000.0f}).status ==
        warp::ImpactStatus::Rejected) {
      return "a finite impact was rejected";
    }
    for (size_t v = 0; v < body.vertexCount(); ++v) {
      if (!finite(body.positions()[v]) || !finite(body.normals()[v])) return "vertex " + std::to_string(v) + " not finite";
    }
  } catch (const std::invalid_argument& e) {
    return std::string("the loader accepted a mesh the warp body refuses: ") + e.what();
  }
  return "";
}

TEST(FuzzFindings, EachIsRefusedOrLoadsIntoASoundBody) {
  const std::vector<fs::path> files = fuzzFindings();
  ASSERT_FALSE(files.empty()) << "no files in " CRUMPLE_TEST_DATA_DIR "/fuzz";
  for (const fs::path& file : files) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(problemWith(file), "") << file;
    // The fuzzer's timeout is 10 s; a regression of a hang must show here, well inside ctest's.
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0) << file;
  }
}

}  // namespace
}  // namespace crumple
