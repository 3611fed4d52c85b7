// Physics settings follow from any fitted body: every size a car may have (car_fit.hpp's
// kMinFittedSize..kMaxFittedSize), with or without its own wheels, gives settings physics takes,
// and the car stands on its wheels and drives off.
#include "crumple/app/car_setup.hpp"
#include "crumple/model/car_fit.hpp"
#include "crumple/model/inner_shell.hpp"
#include "crumple/physics/world.hpp"
#include "export_cars.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace {

namespace fs = std::filesystem;
using namespace crumple;

// Fitted at `length` (as --car-length gives it; none: as the model says), set up and driven 2 s at
// full throttle: it must stay on the ground and move forward.
void expectDrives(const fs::path& path, std::optional<double> length = std::nullopt) {
  model::CarModel car = model::loadCarModel(path.string());
  model::FitSettings fitSettings;
  fitSettings.length = length;
  const model::CarFit fit = model::fitCar(car, fitSettings);
  const physics::VehicleSettings settings = app::vehicleSettingsFor(fit, physics::VehicleSettings{});
  physics::World world(physics::WorldSettings{});
  int index = -1;
  ASSERT_NO_THROW(index = world.addCar(settings, {0.0, 0.0, 0.0}, 0.0)) << "body " << fit.bodySize.x << " x "
                                                                        << fit.bodySize.y << " x " << fit.bodySize.z;
  world.setInput(index, {1.0, 0.0, 0.0, false});
  for (int step = 0; step < 240; ++step) world.step();
  const physics::VehicleState state = world.car(index);
  EXPECT_GT(state.chassis.position.z, 1.0) << "drove forward";
  EXPECT_GT(state.chassis.position.y, 0.0) << "above the ground";
  EXPECT_EQ(world.nanResets(), 0);
}

class CarSetup : public ::testing::Test {
 protected:
  testing_support::TempDir temp{"crumple-car-setup"};
  const fs::path& dir = temp.path();
};

TEST_F(CarSetup, EveryBoxOfACarsSizeDrives) {
  const glm::dvec3 lo = model::kMinFittedSize, hi = model::kMaxFittedSize;
  int n = 0;
  // Just inside each limit: the fitted box follows the bulk of the mesh, a little inside its bounds.
  const glm::dvec3 low = 1.02 * lo, high = 0.98 * hi;
  for (const double w : {low.x, high.x}) {
    for (const double h : {low.y, high.y}) {
      for (const double l : {low.z, high.z}) {
        if (w > l) continue;  // a body wider than long is fitted facing its longer side
        const fs::path box = dir / ("box" + std::to_string(n++) + ".glb");
        ASSERT_TRUE(tools::writeBoxCar(glm::vec3(float(w), float(h), float(l)), box.string()));
        SCOPED_TRACE(std::to_string(w) + " x " + std::to_string(h) + " x " + std::to_string(l));
        expectDrives(box, l);
      }
    }
  }
  ASSERT_TRUE(tools::writeBoxCar({1.68f, 1.26f, 4.2f}, (dir / "plain.glb").string()));
  expectDrives(dir / "plain.glb");
}

TEST_F(CarSetup, EveryExportedCarDrives) {
  for (const tools::ExportCar& car : tools::exportCars()) {
    SCOPED_TRACE(car.name);
    const fs::path path = dir / (std::string(car.name) + ".glb");
    ASSERT_TRUE(tools::writeExportCar(car.kind, path.string()));
    expectDrives(path);
  }
}

}  // namespace

namespace {

// Users' exports, shells with nothing inside, get a closed inner surface just inside their skin;
// the generated cars, which have an engine bay and an inner floor, do not. The physics is fitted
// before it is added, so it is the same either way.
TEST_F(CarSetup, ShellsWithNothingInsideGetAnInnerSurface) {
  for (const tools::ExportCar& car : tools::exportCars()) {
    SCOPED_TRACE(car.name);
    const fs::path path = dir / (std::string(car.name) + ".glb");
    ASSERT_TRUE(tools::writeExportCar(car.kind, path.string()));
    model::CarModel loaded = model::loadCarModel(path.string());
    const model::CarFit fit = model::fitCar(loaded, {});
    const app::PreparedCar prepared = app::prepareCar(path.string(), {});
    const auto shell = std::find_if(prepared.model.parts.begin(), prepared.model.parts.end(),
                                    [](const model::ModelPart& p) { return p.material == model::kInnerShellMaterial; });
    if (model::hasInterior(loaded)) {
      ADD_FAILURE() << "no export names an engine bay or a floor";
      EXPECT_EQ(shell, prepared.model.parts.end()) << "it has its own insides";
      continue;
    }
    ASSERT_NE(shell, prepared.model.parts.end()) << "no inner surface";
    EXPECT_EQ(prepared.model.mesh.positions.size(), loaded.mesh.positions.size() + 40 * 32 + 2);
    EXPECT_EQ(shell->indexCount, 3u * (2 * 39 * 32 + 2 * 32)) << "a tube of rings and two bulkheads across it";
    EXPECT_EQ(prepared.fit.lowerBody.halfExtents, fit.lowerBody.halfExtents) << "physics fitted without it";
    // Inside the body's bounds, and every triangle faces inwards (towards the tube's axis).
    glm::vec3 low(INFINITY), high(-INFINITY);
    for (const glm::vec3& p : loaded.mesh.positions) low = glm::min(low, p), high = glm::max(high, p);
    for (uint32_t i = shell->firstIndex; i < shell->firstIndex + shell->indexCount; i += 3) {
      const glm::vec3 &a = prepared.model.mesh.positions[prepared.model.mesh.indices[i]],
                      &b = prepared.model.mesh.positions[prepared.model.mesh.indices[i + 1]],
                      &c = prepared.model.mesh.positions[prepared.model.mesh.indices[i + 2]];
      for (const glm::vec3& p : {a, b, c}) ASSERT_TRUE(glm::all(glm::greaterThan(p, low)) && glm::all(glm::lessThan(p, high)));
      const glm::vec3 centre = (a + b + c) / 3.0f, normal = glm::cross(b - a, c - a);
      // On the sides (off the top, bottom and caps), it faces across towards the middle.
      if (std::abs(centre.x) > 0.3f && std::abs(normal.x) > 0.5f * glm::length(normal))
        ASSERT_LT(normal.x * centre.x, 0.0f) << "faces outwards at " << i;
    }
  }
  for (const char* name : {"car", "sedan", "pickup"}) {
    const std::string path = std::string(CRUMPLE_MEDIA_DIR) + "/" + name + ".glb";
    model::CarModel generated = model::loadCarModel(path);
    model::fitCar(generated, {});
    EXPECT_TRUE(model::hasInterior(generated)) << name;
    EXPECT_EQ(model::addInnerShell(generated), 0u) << name << " has its own engine bay and floor";
  }
}

}  // namespace

namespace {

// The first hit of a ray from `from` along `direction` on each triangle of the model, nearest
// first, with the material of the part it belongs to.
std::vector<std::pair<float, std::string>> hitsAlong(const model::CarModel& car, const glm::vec3& from, const glm::vec3& direction) {
  std::vector<std::pair<float, std::string>> hits;
  for (const model::ModelPart& part : car.parts)
    for (uint32_t i = part.firstIndex; i + 2 < part.firstIndex + part.indexCount; i += 3) {
      const glm::vec3 &a = car.mesh.positions[car.mesh.indices[i]], &b = car.mesh.positions[car.mesh.indices[i + 1]],
                      &c = car.mesh.positions[car.mesh.indices[i + 2]];
      const glm::vec3 e1 = b - a, e2 = c - a, p = glm::cross(direction, e2);
      const float det = glm::dot(e1, p);
      if (std::abs(det) < 1e-12f) continue;
      const glm::vec3 t0 = from - a;
      const float u = glm::dot(t0, p) / det, v = glm::dot(direction, glm::cross(t0, e1)) / det;
      const float t = glm::dot(e2, glm::cross(t0, e1)) / det;
      if (u >= 0.0f && v >= 0.0f && u + v <= 1.0f && t > 0.0f) hits.emplace_back(t, part.material);
    }
  std::sort(hits.begin(), hits.end());
  return hits;
}

// The detailed export has real window openings, as modellers leave them for separate panes: a ray
// through the middle of a side window meets the pane, then the cabin's inside (a seat or the far
// pane), not painted bodywork behind the glass.
TEST_F(CarSetup, TheDetailedExportHasWindowOpenings) {
  const fs::path path = dir / "detailed.glb";
  ASSERT_TRUE(tools::writeExportCar(tools::ExportKind::Detailed, path.string()));
  model::CarModel car = model::loadCarModel(path.string());
  model::fitCar(car, {});
  glm::vec3 pane(0.0f);
  int count = 0;
  for (const model::ModelPart& part : car.parts) {
    if (part.node.find("Window_Left") == std::string::npos) continue;
    for (uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i, ++count) pane += car.mesh.positions[car.mesh.indices[i]];
  }
  ASSERT_GT(count, 0);
  pane /= float(count);
  const glm::vec3 side = pane.x > 0.0f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(-1.0f, 0.0f, 0.0f);
  const auto hits = hitsAlong(car, pane + 2.0f * side, -side);
  ASSERT_GE(hits.size(), 2u);
  EXPECT_EQ(hits.front().second, "Window_Glass") << "the pane first";
  for (size_t i = 1; i < hits.size() && hits[i].first < 2.0f + 2.0f * std::abs(pane.x); ++i)
    EXPECT_NE(hits[i].second, "Body_Paint") << "behind the pane, at " << hits[i].first - 2.0f << " m: no bodywork";
}

}  // namespace
