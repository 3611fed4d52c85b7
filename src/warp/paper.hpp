#pragma once
// The paper's dent, one per reported contact point (see Mode::Paper in warp.hpp), on top of the
// body's core. Internal to the warp module.
#include "core.hpp"
#include "grid.hpp"

#include <glm/vec2.hpp>

#include <vector>

namespace crumple::warp::detail {

class PaperDent {
 public:
  PaperDent(const BodyCore& body, const WarpSettings& settings);

  // Indexed path, O(vertices it moves): candidates from the grid, each weld group displaced once
  // through its representative; the triangles whose normals change are found through the
  // adjacency of the moved groups.
  ImpactOutcome apply(BodyCore& body, const Impact& impact);
  // Reference path, O(vertices + triangles): every vertex through the displacement, then every
  // triangle checked for a moved corner. Bit for bit the indexed path's result.
  ImpactOutcome applyEveryVertex(BodyCore& body, const Impact& impact);

 private:
  struct Dent {
    glm::vec3 centre{0.0f};
    glm::vec3 direction{0.0f};  // unit
  };
  bool begin(BodyCore& body, const Impact& impact, Dent& dent, ImpactOutcome& early) const;
  std::span<const uint32_t> collectNearby(const BodyCore& body, const Dent& dent);
  template <bool anyAxis>
  ImpactOutcome dentIndexed(BodyCore& body, const Dent& dent);
  template <bool anyAxis>
  ImpactOutcome dentEveryVertex(BodyCore& body, const Dent& dent);

  glm::vec3 tolerance;
  float k;
  float minImpulse;
  bool anyAxis;
  UniformGrid grid;              // items: representative vertices, at their rest positions
  std::vector<glm::uvec2> runs;  // scratch: grid runs of one dent's candidates
};

}  // namespace crumple::warp::detail
