#include "grid.hpp"

#include <glm/common.hpp>
#include <glm/vec3.hpp>

namespace crumple::warp::detail {

UniformGrid::UniformGrid(std::span<const glm::vec3> points, glm::vec3 cellSize, size_t maxCells,
                         std::span<const uint32_t> ids) {
  if (points.empty()) return;
  origin_ = top_ = points[0];
  for (const glm::vec3& p : points) {
    origin_ = glm::min(origin_, p);
    top_ = glm::max(top_, p);
  }
  const glm::vec3 extent = top_ - origin_;
  const auto cellsFor = [&](glm::vec3 size, glm::ivec3& dims) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) {
      dims[a] = int(std::min(double(extent[a] / size[a]), 1e9)) + 1;
      total *= dims[a];
    }
    return total;
  };
  // Enlarging by the cube root of the excess usually lands under maxCells at once; the loop covers
  // axes that the +1 cell of rounding keeps above it.
  for (double total = cellsFor(cellSize, dims_); total > double(maxCells); total = cellsFor(cellSize, dims_))
    cellSize *= float(std::max(std::cbrt(total / double(maxCells)), 1.01));
  inverseCell_ = 1.0f / cellSize;

  const size_t cells = size_t(dims_.x) * dims_.y * dims_.z;
  std::vector<uint32_t> cellOfPoint(points.size());
  cellStart_.assign(cells + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const glm::ivec3 c = cellOf(points[i]);
    cellOfPoint[i] = uint32_t((size_t(c.z) * dims_.y + size_t(c.y)) * dims_.x + size_t(c.x));
    ++cellStart_[cellOfPoint[i] + 1];
  }
  for (size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  items_.resize(points.size());
  std::vector<uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (size_t i = 0; i < points.size(); ++i) items_[fill[cellOfPoint[i]]++] = ids[i];
}

}  // namespace crumple::warp::detail
