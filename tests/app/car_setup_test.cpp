// Physics settings follow from any fitted body: every size a car may have (car_fit.hpp's
// kMinFittedSize..kMaxFittedSize), with or without its own wheels, gives settings physics takes,
// and the car stands on its wheels and drives off.
#include "crumple/app/car_setup.hpp"
#include "crumple/model/car_fit.hpp"
#include "crumple/physics/world.hpp"
#include "export_cars.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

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
