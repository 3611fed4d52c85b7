#include "crumple/warp/warp.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace crumple::warp {

namespace {

// Spreads the low 21 bits of v so that two zero bits separate each (the classic 3-D Morton step).
uint64_t spreadBits(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

template <class T>
void permute(std::vector<T>& values, const std::vector<uint32_t>& newToOld) {
  if (values.size() != newToOld.size()) return;
  std::vector<T> out(values.size());
  for (size_t i = 0; i < newToOld.size(); ++i) out[i] = values[newToOld[i]];
  values.swap(out);
}

}  // namespace

// A dent is a compact blob in space; along a Morton curve a blob is a few long runs of the index
// space, so the renderer uploads few, short ranges.
void reorderForLocality(SurfaceMesh& mesh) {
  const size_t n = mesh.positions.size();
  if (n == 0) return;
  glm::vec3 lo(0.0f), hi(0.0f);
  bool any = false;
  for (const glm::vec3& p : mesh.positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    lo = any ? glm::min(lo, p) : p;
    hi = any ? glm::max(hi, p) : p;
    any = true;
  }
  // One scale for all axes keeps cells cubic, so the curve does not favour the car's long axis.
  const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const float scale = extent > 0.0f ? float((1u << 21) - 1) / extent : 0.0f;
  std::vector<uint64_t> code(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 q = (mesh.positions[i] - lo) * scale;
    uint64_t c = 0;
    for (int a = 0; a < 3; ++a) {
      // Non-finite positions (rejected later by DeformableBody) get a defined code, not UB.
      const float f = std::isfinite(q[a]) ? std::clamp(q[a], 0.0f, float((1u << 21) - 1)) : 0.0f;
      c |= spreadBits(uint64_t(f)) << a;
    }
    code[i] = c;
  }
  std::vector<uint32_t> newToOld(n);
  std::iota(newToOld.begin(), newToOld.end(), 0u);
  // Stable: equal codes (welded duplicates among them) keep their relative order, side by side.
  std::stable_sort(newToOld.begin(), newToOld.end(),
                   [&](uint32_t a, uint32_t b) { return code[a] < code[b]; });
  std::vector<uint32_t> oldToNew(n);
  for (uint32_t i = 0; i < n; ++i) oldToNew[newToOld[i]] = i;

  permute(mesh.positions, newToOld);
  permute(mesh.normals, newToOld);
  permute(mesh.uvs, newToOld);
  for (uint32_t& index : mesh.indices)
    if (index < n) index = oldToNew[index];
}

}  // namespace crumple::warp
