#pragma once
// Drawing physics' crush on a body (see CrushLook in warp.hpp), on top of the body's core: every
// vertex goes where the crush state puts its rest position, and a redraw recomputes only what a
// change of the state can move. Internal to the warp module.
#include "core.hpp"

#include <array>
#include <memory>
#include <vector>

namespace crumple::warp::detail {

// Strips per face, over the rest bounds: four per crush sample where physics' span is the body's
// width (it is, for a fitted car), so that a strip's reach is that of the few samples it reads,
// and a contact's change of 4-9 samples leaves most strips alone.
inline constexpr int kCrushStrips = 4 * kCrushSamples;
// Slices of a strip by depth behind the face, so that a redraw stops at the reach: 5 cm (a few
// rows of a dense mesh, still in memory order within), at most 1024 of them.
inline constexpr float kCrushSliceDepth = 0.05f;  // m
inline constexpr int kCrushMaxSlices = 1024;

// For drawing crush, per face, from the rest pose alone: built with a body and shared by its
// copies (a 260k-vertex body's tables are ~35 MB: 28 bytes per group and face). The groups are
// listed in strips across the face's lateral axis, each strip in slices of depth, each slice in
// group order, so that a redraw reads only the strips whose crush changed, to the reach of the
// samples each strip reads, in memory order.
struct FaceTable {
  float extent = 0.0f;           // m, outermost rest coordinate along the face's outward axis
  std::vector<glm::vec3> fold;   // per group: its fold at full squeeze (FoldField::at); one spare for load3
  float sliceDepth = kCrushSliceDepth;      // m
  std::vector<uint32_t> stripStart;         // strip s is entries [stripStart[s], stripStart[s + 1])
  std::vector<float> stripLow, stripHigh;   // m, lateral range of each strip's entries
  std::vector<uint32_t> group;              // per entry
  std::vector<float> behind;                // m, per entry: depth of the group's rest position behind the face
  std::vector<float> lateral, across;       // m, per entry: its rest coordinates on the face's axes
};
using CrushTables = std::array<FaceTable, kCrushFaces>;

class CrushDrawer {
 public:
  // Builds the tables with the body, not when a face first crushes: the folds of a 260k-vertex
  // body cost ~20 ms a face (they would stall the frame a crash begins in), and the arrays are
  // paged in at load, not then.
  CrushDrawer(const BodyCore& body, const CrushLook& look);

  // everyGroup: recompute every vertex (the naive peer), else only what the change can move.
  template <bool everyGroup>
  ImpactOutcome draw(BodyCore& body, const CrushState& state);
  // The body went back to rest: nothing of any crush is shown.
  void reset() { shown_ = {}; }

 private:
  // Inlined into draw(), so that what visit captures (the tally above all) stays in registers.
  template <class Visit>
  [[gnu::always_inline]] inline void visitChanged(const CrushState& state, const Visit& visit) const;

  CrushLook look_;
  std::shared_ptr<const CrushTables> tables_;
  CrushState shown_{};  // what the body's positions show now
};

}  // namespace crumple::warp::detail
