#pragma once
// The set of vertices changed since the renderer last asked, as a bitmap plus the list of its
// non-zero words: marking is O(1), taking is O(changed words), never O(vertex count).
#include "crumple/warp/warp.hpp"

#include <cstdint>
#include <vector>

namespace crumple::warp::detail {

class DirtyVertexSet {
 public:
  DirtyVertexSet() = default;
  explicit DirtyVertexSet(size_t vertexCount);

  void mark(uint32_t vertex) {
    uint64_t& word = words_[vertex >> 6];
    if (word == 0) touchedWords_.push_back(vertex >> 6);
    word |= uint64_t(1) << (vertex & 63);
  }
  void markAll() { all_ = true; }

  // Sorted runs, merged across gaps of at most maxGap unmarked vertices; clears the set.
  std::vector<VertexRange> take(uint32_t maxGap);

 private:
  size_t vertexCount_ = 0;
  bool all_ = false;
  std::vector<uint64_t> words_;
  std::vector<uint32_t> touchedWords_;
};

}  // namespace crumple::warp::detail
