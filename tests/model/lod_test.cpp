// Levels of detail of a body: simplified copies on the body's own vertices, part by part.
#include "car_shape.hpp"
#include "crumple/model/lod.hpp"

#include <gtest/gtest.h>

namespace crumple {
namespace {

model::ModelPart partOf(uint32_t firstIndex, uint32_t indexCount) {
  model::ModelPart part;
  part.firstIndex = firstIndex;
  part.indexCount = indexCount;
  return part;
}

// The generated hatchback's nodes as one body, one part per primitive, as the loader makes it.
model::CarModel generatedCar(int vertices) {
  model::CarModel car;
  for (const tools::CarNode& node : tools::makeCar(tools::BodyStyle::Hatchback, vertices).nodes) {
    for (const auto& primitive : node.primitives) {
      const uint32_t base = uint32_t(car.mesh.positions.size()), first = uint32_t(car.mesh.indices.size());
      car.mesh.positions.insert(car.mesh.positions.end(), primitive.mesh.positions.begin(), primitive.mesh.positions.end());
      for (uint32_t i : primitive.mesh.indices) car.mesh.indices.push_back(base + i);
      car.parts.push_back(partOf(first, uint32_t(primitive.mesh.indices.size())));
    }
  }
  return car;
}

TEST(Lod, LevelsAreCoarserCopiesOfEveryPartOnTheBodysVertices) {
  const model::CarModel car = generatedCar(20000);
  const std::vector<model::LodLevel> levels = model::makeLodLevels(car.mesh, car.parts);
  ASSERT_GE(levels.size(), 2u) << "a 20k-vertex body simplifies twice";
  uint32_t previous = model::usedVertexCount(car.mesh.indices, car.mesh.positions.size());
  float previousError = 0.0f;
  for (const model::LodLevel& level : levels) {
    EXPECT_LT(level.vertices * 10, previous * 9) << "each level saves a tenth at least";
    EXPECT_EQ(level.vertices, model::usedVertexCount(level.indices, car.mesh.positions.size()));
    EXPECT_GE(level.error, previousError);
    EXPECT_LT(level.error, 0.1f) << "m: a level stays within centimetres of the body";
    ASSERT_EQ(level.parts.size(), car.parts.size());
    ASSERT_EQ(level.indices.size() % 3, 0u);
    for (uint32_t i : level.indices) ASSERT_LT(i, car.mesh.positions.size());
    for (size_t p = 0; p < car.parts.size(); ++p) {
      const model::ModelPart& part = level.parts[p];
      ASSERT_LE(size_t(part.firstIndex) + part.indexCount, level.indices.size()) << "part " << p;
      EXPECT_EQ(part.indexCount % 3, 0u) << "part " << p;
      EXPECT_LE(part.indexCount, car.parts[p].indexCount) << "part " << p;
      // A part keeps to its own vertices: its material and its piece stay its own.
      const std::span<const uint32_t> source(car.mesh.indices.data() + car.parts[p].firstIndex, car.parts[p].indexCount);
      std::vector<bool> own(car.mesh.positions.size(), false);
      for (uint32_t v : source) own[v] = true;
      for (uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i)
        ASSERT_TRUE(own[level.indices[i]]) << "part " << p << " index " << i;
    }
    previous = level.vertices;
    previousError = level.error;
  }
}

TEST(Lod, ASmallBodyHasNoLevelThatSavesNothing) {
  model::CarModel box;
  box.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  box.mesh.indices = {0, 1, 2, 0, 2, 3};
  box.parts.push_back(partOf(0, 6));
  EXPECT_TRUE(model::makeLodLevels(box.mesh, box.parts).empty());
}

}  // namespace
}  // namespace crumple
