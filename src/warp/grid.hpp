#pragma once
// Uniform grid over a fixed point set (the rest pose), answering "which points may lie in this box".
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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

  // The items whose cell overlaps [lo, hi] (a superset of the items inside, each once), as runs of
  // items(), appended to runs as [first, end) pairs. Any finite box is safe, including boxes far
  // outside the grid. Runs rather than a callback per item: the caller's loop over them then holds
  // only its own values in registers.
  //
  // xSpan narrows the box row by row: xSpan(yLo, yHi, zLo, zHi) receives the extent in y and z of
  // the items of one row of cells (slightly padded; unbounded at the grid's faces, where cells
  // take in whatever lies beyond) and returns the x interval of that row worth visiting, as a
  // glm::vec2 (x > y: none), so a round neighbourhood skips the corners of its box.
  template <class XSpan>
  void collectRuns(glm::vec3 lo, glm::vec3 hi, XSpan&& xSpan, std::vector<glm::uvec2>& runs) const {
    if (items_.empty()) return;
    for (int a = 0; a < 3; ++a)
      if (hi[a] < origin_[a] || lo[a] > top_[a]) return;
    const glm::ivec3 first = cellOf(lo);
    const glm::ivec3 last = cellOf(hi);
    for (int z = first.z; z <= last.z; ++z) {
      const glm::vec2 zSpan = rowExtent(2, z);
      for (int y = first.y; y <= last.y; ++y) {
        const glm::vec2 ySpan = rowExtent(1, y);
        const glm::vec2 x = xSpan(ySpan.x, ySpan.y, zSpan.x, zSpan.y);
        if (x.x > x.y) continue;
        const int x0 = std::max(first.x, cellOf(0, x.x)), x1 = std::min(last.x, cellOf(0, x.y));
        const size_t row = (size_t(z) * dims_.y + size_t(y)) * dims_.x;
        if (x0 <= x1 && cellStart_[row + x0] < cellStart_[row + x1 + 1])
          runs.push_back({cellStart_[row + x0], cellStart_[row + x1 + 1]});
      }
    }
  }
  std::span<const uint32_t> items() const { return items_; }

 private:
  // Clamped in float before the integer conversion, so huge coordinates cannot overflow.
  int cellOf(int axis, float p) const {
    const float f = std::floor((p - origin_[axis]) * inverseCell_[axis]);
    return int(std::clamp(f, 0.0f, float(dims_[axis] - 1)));
  }
  glm::ivec3 cellOf(glm::vec3 p) const { return {cellOf(0, p.x), cellOf(1, p.y), cellOf(2, p.z)}; }

  // Where the items of cell index i along axis may lie: the cell padded by 1/1000 of a cell for the
  // rounding of cellOf, and open-ended at the first and last cell, which clamp.
  glm::vec2 rowExtent(int axis, int i) const {
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    const float size = 1.0f / inverseCell_[axis];
    return {i == 0 ? -kInfinity : origin_[axis] + (float(i) - 1e-3f) * size,
            i == dims_[axis] - 1 ? kInfinity : origin_[axis] + (float(i) + 1.001f) * size};
  }

  glm::vec3 origin_{0.0f};
  glm::vec3 top_{0.0f};
  glm::vec3 inverseCell_{1.0f};
  glm::ivec3 dims_{1};
  std::vector<uint32_t> cellStart_;  // dims.x * dims.y * dims.z + 1 offsets into items_
  std::vector<uint32_t> items_;
};

}  // namespace crumple::warp::detail
