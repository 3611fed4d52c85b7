#include "crumple/model/lod.hpp"

#include <meshoptimizer.h>

#include <algorithm>

namespace crumple::model {

uint32_t usedVertexCount(std::span<const uint32_t> indices, size_t vertexCount) {
  std::vector<uint8_t> used(vertexCount, 0);
  uint32_t count = 0;
  for (uint32_t i : indices) {
    count += !used[i];
    used[i] = 1;
  }
  return count;
}

std::vector<LodLevel> makeLodLevels(const warp::SurfaceMesh& mesh, std::span<const ModelPart> parts) {
  std::vector<LodLevel> levels;
  const float* positions = &mesh.positions.data()->x;
  const size_t vertexCount = mesh.positions.size();
  uint32_t previous = usedVertexCount(mesh.indices, vertexCount);
  const float scale = meshopt_simplifyScale(positions, vertexCount, sizeof(glm::vec3));  // m per unit of error
  // Error bound relative to the body's size (meshoptimizer's unit): 1 % of a 4.2 m car is 4 cm.
  // The renderer takes a level where its error (LodLevel::error) shows as less than a pixel.
  constexpr float kMaxError[] = {0.004f, 0.01f};
  for (size_t l = 0; l < std::size(kLodTriangleShares); ++l) {
    // Each level simplifies the one before it, not the full body: the simplifier's time grows with
    // what it reads, and the full body is most of a car's loading time. The errors add up.
    const LodLevel* finer = levels.empty() ? nullptr : &levels.back();
    LodLevel level;
    level.parts.assign(parts.begin(), parts.end());
    level.error = finer ? finer->error : 0.0f;
    float stepError = 0.0f;
    std::vector<uint32_t> simplified;
    for (size_t p = 0; p < level.parts.size(); ++p) {
      ModelPart& part = level.parts[p];
      const ModelPart& from = finer ? finer->parts[p] : part;
      const std::span<const uint32_t> source((finer ? finer->indices : mesh.indices).data() + from.firstIndex, from.indexCount);
      simplified.resize(source.size());
      const size_t target = size_t(float(part.indexCount / 3) * kLodTriangleShares[l]) * 3;
      float error = 0.0f;
      const size_t count = meshopt_simplify(simplified.data(), source.data(), source.size(), positions, vertexCount,
                                            sizeof(glm::vec3), std::max<size_t>(target, 3), kMaxError[l], meshopt_SimplifyLockBorder,
                                            &error);
      stepError = std::max(stepError, error * scale);
      part.firstIndex = uint32_t(level.indices.size());
      part.indexCount = uint32_t(count);
      level.indices.insert(level.indices.end(), simplified.begin(), simplified.begin() + ptrdiff_t(count));
    }
    level.error += stepError;
    level.vertices = usedVertexCount(level.indices, vertexCount);
    if (level.vertices * 10 > previous * 9) break;  // coarser still would not save more
    previous = level.vertices;
    levels.push_back(std::move(level));
  }
  return levels;
}

}  // namespace crumple::model
