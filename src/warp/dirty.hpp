#pragma once
// The set of vertices changed since the renderer last asked, as a bitmap plus the list of its
// non-zero words: marking is O(1), taking is O(changed words), never O(vertex count).
#include "crumple/warp/warp.hpp"

#include <cstdint>
#include <vector>

namespace crumple::warp::detail {

class DirtyVertexSet {
 public:
  // Marks through raw pointers that a hot loop keeps in registers, committed once after the loop:
  // a member update per mark would make the compiler reload every array of that loop after it.
  // Branch-free: the word's index is stored on every mark and kept only when the word was empty
  // (the list has a spare slot for the store that is not kept).
  class Marker {
   public:
    void mark(uint32_t vertex) {
      uint64_t& word = words_[vertex >> 6];
      *touchedEnd_ = vertex >> 6;
      touchedEnd_ += word == 0;
      word |= uint64_t(1) << (vertex & 63);
    }

   private:
    friend class DirtyVertexSet;
    Marker(uint64_t* words, uint32_t* touchedEnd) : words_(words), touchedEnd_(touchedEnd) {}
    uint64_t* words_;
    uint32_t* touchedEnd_;
  };

  DirtyVertexSet() = default;
  explicit DirtyVertexSet(size_t vertexCount);

  Marker marker() { return {words_.data(), touchedWords_.data() + touchedCount_}; }
  void commit(const Marker& marker) { touchedCount_ = uint32_t(marker.touchedEnd_ - touchedWords_.data()); }

  void mark(uint32_t vertex) {
    Marker one = marker();
    one.mark(vertex);
    commit(one);
  }
  void markAll() { all_ = true; }

  // Sorted runs, merged across gaps of at most maxGap unmarked vertices; clears the set.
  std::vector<VertexRange> take(uint32_t maxGap);

 private:
  size_t vertexCount_ = 0;
  bool all_ = false;
  std::vector<uint64_t> words_;
  std::vector<uint32_t> touchedWords_;  // [0, touchedCount_): the non-zero words, in marking order
  uint32_t touchedCount_ = 0;
};

}  // namespace crumple::warp::detail
