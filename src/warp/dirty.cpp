#include "dirty.hpp"

#include <algorithm>
#include <bit>
#include <span>

namespace crumple::warp::detail {

DirtyVertexSet::DirtyVertexSet(size_t vertexCount)
    : vertexCount_(vertexCount), words_((vertexCount + 63) / 64, 0), touchedWords_(words_.size() + 1) {}

std::vector<VertexRange> DirtyVertexSet::take(uint32_t maxGap) {
  std::vector<VertexRange> ranges;
  const std::span<uint32_t> touched(touchedWords_.data(), touchedCount_);
  touchedCount_ = 0;
  if (all_) {
    if (vertexCount_ > 0) ranges.push_back({0, uint32_t(vertexCount_)});
    for (uint32_t w : touched) words_[w] = 0;
    all_ = false;
    return ranges;
  }
  std::sort(touched.begin(), touched.end());
  uint32_t end = 0;  // one past the last vertex of ranges.back()
  for (uint32_t w : touched) {
    for (uint64_t bits = words_[w]; bits != 0;) {
      // Take the whole run of consecutive set bits at once.
      const int low = std::countr_zero(bits);
      const int length = std::countr_one(bits >> low);
      const uint32_t first = w * 64 + uint32_t(low);
      if (!ranges.empty() && first - end <= maxGap) {
        ranges.back().count = first + uint32_t(length) - ranges.back().first;
      } else {
        ranges.push_back({first, uint32_t(length)});
      }
      end = first + uint32_t(length);
      bits = length == 64 ? 0 : bits & ~(((uint64_t(1) << length) - 1) << low);
    }
    words_[w] = 0;
  }
  return ranges;
}

}  // namespace crumple::warp::detail
