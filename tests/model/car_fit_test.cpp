// Fitting users' cars: the export-like cars of tools/export_cars.hpp (other axes, units, their own
// wheels, seats and windows, mirrored halves, low-poly), the sidecar file and edge refinement.
#include "car_shape.hpp"
#include "crumple/model/car_fit.hpp"
#include "crumple/model/sidecar.hpp"
#include "export_cars.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace crumple;

class CarFitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() / ("crumple_car_fit_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const tools::ExportCar& car, const std::string& extension = ".glb") const {
    const std::string path = (dir_ / (std::string(car.name) + extension)).string();
    EXPECT_TRUE(tools::writeExportCar(car.kind, path)) << path;
    return path;
  }

  fs::path dir_;
};

// What each kind must come out as: the file axis its front faces and why that was found.
struct Expected {
  model::Axis forward;
  const char* from;
  double length;  // m, after scaling
};
const std::map<tools::ExportKind, Expected> kExpected{
    {tools::ExportKind::FacingPlusX, {model::Axis::PlusX, "names", 4.3}},
    {tools::ExportKind::Centimetres, {model::Axis::PlusZ, "names", 4.2}},
    {tools::ExportKind::LowPoly, {model::Axis::PlusZ, "glTF convention", 4.2}},
    {tools::ExportKind::Detailed, {model::Axis::MinusX, "names", 4.2}},
    {tools::ExportKind::Mirrored, {model::Axis::PlusZ, "names", 4.3}},
};

TEST_F(CarFitTest, EveryExportIsTurnedScaledAndKeepsItsOwnWheels) {
  for (const tools::ExportCar& car : tools::exportCars()) {
    if (car.kind == tools::ExportKind::LowFlat) continue;  // not a sedan's proportions: its own test
    SCOPED_TRACE(car.name);
    model::CarModel m = model::loadCarModel(write(car));
    const model::CarFit fit = model::fitCar(m, {});
    const Expected& expected = kExpected.at(car.kind);
    EXPECT_EQ(fit.forward, expected.forward) << model::axisName(fit.forward);
    EXPECT_EQ(fit.forwardFrom, expected.from);
    // Longer than wide, a real car's length, the box from the mesh (the sedans are 1.78 m wide,
    // 1.12 m from sill to roof, 4.3 m long, in the design frame).
    EXPECT_GT(fit.bodySize.z, 1.5 * fit.bodySize.x);
    EXPECT_NEAR(fit.bodySize.z, expected.length, 0.02);
    EXPECT_NEAR(fit.bodySize.x / fit.bodySize.z, 1.78 / 4.3, 0.01);
    EXPECT_NEAR(fit.bodySize.y / fit.bodySize.z, 1.12 / 4.3, 0.01);
    // The lower box stops at the belt line; the greenhouse above it is the cabin box.
    EXPECT_NEAR(2.0 * fit.lowerBody.halfExtents.y / fit.bodySize.z, 0.55 / 4.3, 0.02);
    EXPECT_GT(fit.cabin.halfExtents.y, 0.2);
    EXPECT_LT(fit.cabin.halfExtents.z, 0.8 * fit.lowerBody.halfExtents.z);
    // Its own four wheels, at the corners they are named for, on the ground under the body.
    EXPECT_EQ(fit.modelWheels, 4);
    ASSERT_EQ(m.wheels.size(), 4u);
    const double k = fit.bodySize.z / 4.3;  // design metres to fitted metres
    for (size_t w = 0; w < 4; ++w) {
      const model::FittedWheel& wheel = fit.wheels[w];
      EXPECT_NEAR(std::abs(wheel.centre.x), 0.80 * k, 0.02) << "wheel " << w;
      EXPECT_EQ(wheel.centre.x > 0.0, w % 2 == 0) << "wheel " << w << ": left wheels at +x";
      EXPECT_NEAR(wheel.centre.z, (w < 2 ? 1.35 : -1.30) * k, 0.02) << "wheel " << w;
      EXPECT_NEAR(wheel.radius, 0.31 * k, 0.01) << "wheel " << w;
      EXPECT_NEAR(wheel.centre.y - wheel.radius, fit.groundY, 1e-6);
      EXPECT_FALSE(m.wheels[w].mesh.positions.empty());
    }
    EXPECT_NEAR(-fit.groundY - fit.lowerBody.halfExtents.y, 0.30 * k, 0.03) << "sill height above the ground";
    // No wheel left in the body: nothing of it below the sills.
    for (const glm::vec3& p : m.mesh.positions) ASSERT_GT(p.y, -fit.lowerBody.halfExtents.y - 0.01);
    EXPECT_EQ(fit.vertices, m.mesh.positions.size());
    EXPECT_GT(fit.mass, 900.0);
    EXPECT_LT(fit.mass, 1500.0);
  }
}

TEST_F(CarFitTest, CoarseBodiesAreRefinedFineOnesKeepTheirVertices) {
  const tools::ExportCar lowPoly{tools::ExportKind::LowPoly, "low_poly"};
  model::CarModel coarse = model::loadCarModel(write(lowPoly));
  const model::CarFit fit = model::fitCar(coarse, {});
  EXPECT_LT(fit.verticesLoaded, 260u) << "a low-poly car of about 200 vertices";
  EXPECT_GT(fit.vertices, 20 * fit.verticesLoaded);
  model::FitSettings settings;
  for (size_t t = 0; t < coarse.mesh.indices.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const glm::vec3 a = coarse.mesh.positions[coarse.mesh.indices[t + size_t(e)]];
      const glm::vec3 b = coarse.mesh.positions[coarse.mesh.indices[t + size_t((e + 1) % 3)]];
      ASSERT_LE(glm::distance(a, b), settings.refineEdge + 1e-4);
    }
  }
  // The media car is fine already: nothing of it is split but a few long edges of its end caps.
  model::CarModel media;
  for (const tools::CarNode& node : tools::makeCar(tools::BodyStyle::Hatchback, 3000).nodes)
    if (node.name == "body") media.mesh = node.primitives.at(0).mesh;
  ASSERT_FALSE(media.mesh.indices.empty());
  media.parts.push_back({0, uint32_t(media.mesh.indices.size())});
  const size_t before = media.mesh.positions.size();
  model::refineLongEdges(media.mesh, media.parts, 1.0, 1'000'000);
  EXPECT_EQ(media.mesh.positions.size(), before);
}

TEST(Refine, SplitsSeamsAlikeKeepsUvsAndTheBudget) {
  // Two triangles of a 1 m square whose diagonal is a UV seam (duplicated vertices 1/4 and 2/5).
  warp::SurfaceMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}};
  mesh.normals.assign(6, glm::vec3(0, 0, 1));
  mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5f, 0}, {0.5f, 1}};
  mesh.indices = {0, 1, 2, 0, 5, 3};
  std::vector<model::ModelPart> parts{{0, 3}, {3, 3}};
  model::refineLongEdges(mesh, parts, 0.3, 10'000);
  EXPECT_EQ(parts[0].firstIndex, 0u);
  EXPECT_EQ(parts[1].firstIndex, parts[0].indexCount);
  EXPECT_EQ(parts[0].indexCount + parts[1].indexCount, mesh.indices.size());
  // Every midpoint: its UV between its ends' UVs, its normal unit.
  for (size_t v = 6; v < mesh.positions.size(); ++v) {
    EXPECT_NEAR(glm::length(mesh.normals[v]), 1.0f, 1e-5f);
    EXPECT_GE(mesh.uvs[v].x, 0.0f);
    EXPECT_LE(mesh.uvs[v].x, 1.0f);
  }
  // The seam (the diagonal, points with x == y) has the same points on both sides.
  std::vector<glm::vec3> seamA, seamB;
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    const glm::vec3 p = mesh.positions[mesh.indices[i]];
    if (p.x != p.y) continue;
    (i < parts[0].indexCount ? seamA : seamB).push_back(p);
  }
  const auto sorted = [](std::vector<glm::vec3> v) {
    std::sort(v.begin(), v.end(), [](const glm::vec3& a, const glm::vec3& b) { return a.x < b.x; });
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  EXPECT_EQ(sorted(seamA), sorted(seamB));
  EXPECT_GT(sorted(seamA).size(), 4u);
  // A budget stops refinement short.
  warp::SurfaceMesh small;
  small.positions = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
  small.normals.assign(3, glm::vec3(0, 0, 1));
  small.indices = {0, 1, 2};
  std::vector<model::ModelPart> one{{0, 3}};
  model::refineLongEdges(small, one, 0.01, 500);
  EXPECT_LE(small.positions.size(), 500u);
  EXPECT_GT(small.positions.size(), 100u);
}

TEST_F(CarFitTest, OptionsAndSidecarOverrideForwardLengthAndMass) {
  const tools::ExportCar car{tools::ExportKind::FacingPlusX, "facing_plus_x"};
  const std::string path = write(car);
  model::FitSettings settings;
  settings.forward = model::Axis::MinusX;  // backwards: the front is now the old rear
  settings.length = 5.0;
  settings.mass = 1500.0;
  model::CarModel m = model::loadCarModel(path);
  const model::CarFit fit = model::fitCar(m, settings);
  EXPECT_EQ(fit.forwardFrom, "option");
  EXPECT_NEAR(fit.bodySize.z, 5.0, 1e-3);
  EXPECT_DOUBLE_EQ(fit.mass, 1500.0);
  // Turned round: the rear axle (1.30 m behind the middle) is the front one now.
  EXPECT_NEAR(fit.wheels[0].centre.z, 1.30 * 5.0 / 4.3, 0.02);
  EXPECT_NEAR(fit.wheels[2].centre.z, -1.35 * 5.0 / 4.3, 0.02);

  std::ofstream(model::sidecarPath(path))
      << R"({"forward": "-x", "length": 4.0, "mass": 900, "wheels": {"front_left": "WheelLF", "front_right": "WheelRF",)"
      << R"( "rear_left": "WheelLB", "rear_right": "WheelRB"}, "stiffness": {"front": 1e6, "rear": 8e5, "left": 5e5, "right": 5e5, "roof": 3e6}})";
  const model::FitSettings fromFile = model::readSidecar(path);
  ASSERT_TRUE(fromFile.forward && fromFile.length && fromFile.mass && fromFile.zoneStiffness);
  EXPECT_EQ(*fromFile.forward, model::Axis::MinusX);
  EXPECT_EQ(fromFile.wheelNodes.size(), 4u);
  EXPECT_DOUBLE_EQ((*fromFile.zoneStiffness)[4], 3e6);
  model::CarModel again = model::loadCarModel(path);
  const model::CarFit sidecarFit = model::fitCar(again, fromFile);
  EXPECT_NEAR(sidecarFit.bodySize.z, 4.0, 1e-3);
  EXPECT_EQ(sidecarFit.modelWheels, 4);
  ASSERT_TRUE(sidecarFit.zoneStiffness);
  EXPECT_DOUBLE_EQ((*sidecarFit.zoneStiffness)[0], 1e6);
}

TEST_F(CarFitTest, BadSidecarsAreOneLineNamingTheFileAndField) {
  const tools::ExportCar car{tools::ExportKind::Mirrored, "mirrored"};
  const std::string path = write(car);
  const std::string sidecar = model::sidecarPath(path);
  const std::vector<std::pair<std::string, std::string>> cases{
      {R"({"forward": "up"})", "forward"},
      {R"({"forward": 3})", "forward"},
      {R"({"length": -4})", "length"},
      {R"({"length": "long"})", "length"},
      {R"({"mass": 0})", "mass"},
      {R"({"wheels": {"front_middle": "WheelLF"}})", "wheels.front_middle"},
      {R"({"wheels": [1, 2]})", "wheels[0]"},
      {R"({"stiffness": {"front": 1e6}})", "stiffness.rear"},
      {R"({"colour": "red"})", "colour"},
      {R"({"forward": "+x",)", "not valid JSON"},
      {R"([1, 2])", "JSON object"},
  };
  for (const auto& [text, field] : cases) {
    std::ofstream(sidecar) << text;
    try {
      model::readSidecar(path);
      ADD_FAILURE() << text << " was accepted";
    } catch (const model::ModelError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(sidecar + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(field), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  // A wheel node the model does not have is found out at fitting.
  std::ofstream(sidecar) << R"({"wheels": ["NoSuchWheel"]})";
  model::CarModel m = model::loadCarModel(path);
  EXPECT_THROW(model::fitCar(m, model::readSidecar(path)), model::ModelError);
}

TEST(ParseAxis, KnowsTheFourHorizontalAxes) {
  EXPECT_EQ(model::parseAxis("+x"), model::Axis::PlusX);
  EXPECT_EQ(model::parseAxis("-x"), model::Axis::MinusX);
  EXPECT_EQ(model::parseAxis("+z"), model::Axis::PlusZ);
  EXPECT_EQ(model::parseAxis("-z"), model::Axis::MinusZ);
  EXPECT_FALSE(model::parseAxis("+y"));
  EXPECT_FALSE(model::parseAxis(""));
  EXPECT_FALSE(model::parseAxis("x")) << "the sign is required";
  EXPECT_FALSE(model::parseAxis("z"));
}

}  // namespace
