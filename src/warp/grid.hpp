#pragma once
// Uniform grid over a fixed point set (the rest pose), answering "which points may lie in this box".
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace crumple::warp::detail {

// Dense grid, cells stored x-fastest, items of each cell in input order (counting sort), so the
// items of one row of cells are one contiguous span: a query walks spans (rows), not cells.
// Built once; the points never move inside the grid (queries pad their boxes instead).
class UniformGrid {
 public:
  UniformGrid() = default;

  // Item i is ids[i], at points[i]. cellSize per axis, > 0. When the box of the points would need
  // more than maxCells cells, cells are enlarged uniformly: a tiny tolerance on a big mesh must not
  // allocate gigabytes.
  UniformGrid(std::span<const glm::vec3> points, glm::vec3 cellSize, size_t maxCells,
              std::span<const uint32_t> ids);

  // Calls visit(item) for every item whose cell overlaps [lo, hi]: a superset of the items inside,
  // each once. Any finite box is safe, including boxes far outside the grid.
  template <class Visit>
  void forEachInBox(glm::vec3 lo, glm::vec3 hi, Visit&& visit) const {
    if (items_.empty()) return;
    for (int a = 0; a < 3; ++a)
      if (hi[a] < origin_[a] || lo[a] > top_[a]) return;
    const glm::ivec3 first = cellOf(lo);
    const glm::ivec3 last = cellOf(hi);
    for (int z = first.z; z <= last.z; ++z) {
      for (int y = first.y; y <= last.y; ++y) {
        const size_t row = (size_t(z) * dims_.y + size_t(y)) * dims_.x;
        const uint32_t end = cellStart_[row + last.x + 1];
        for (uint32_t i = cellStart_[row + first.x]; i < end; ++i) visit(items_[i]);
      }
    }
  }

 private:
  // Clamped in float before the integer conversion, so huge coordinates cannot overflow.
  glm::ivec3 cellOf(glm::vec3 p) const {
    glm::ivec3 c;
    for (int a = 0; a < 3; ++a) {
      const float f = std::floor((p[a] - origin_[a]) * inverseCell_[a]);
      c[a] = int(std::clamp(f, 0.0f, float(dims_[a] - 1)));
    }
    return c;
  }

  glm::vec3 origin_{0.0f};
  glm::vec3 top_{0.0f};
  glm::vec3 inverseCell_{1.0f};
  glm::ivec3 dims_{1};
  std::vector<uint32_t> cellStart_;  // dims.x * dims.y * dims.z + 1 offsets into items_
  std::vector<uint32_t> items_;
};

}  // namespace crumple::warp::detail
