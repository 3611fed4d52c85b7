#pragma once
// Sheet-metal folds of a crushed face: how the length of panel that a crush squeezes comes out of
// the surface. What depends on the rest pose only (which fold a vertex sits on, how long and how
// high that fold is, which way it rises) is worked out once per body and face; drawing scales it by
// how hard the vertex's band is squeezed (foldRise). Deterministic: no state but the rest pose, the
// face and the look. Keyed to the rest depth, not the crushed one: neighbours that crush by
// different amounts (where the patch tapers off) still fold together instead of tearing apart.
//
// The folds follow the structure of a car (+Y up, front towards +Z):
//   - irregular in spacing (each fold's length is its own) and height (each its own relief, which
//     also varies along the fold), running diagonally and wandering across the face;
//   - on the front and rear faces, the top of the section (the bonnet, the boot lid) buckles up in
//     one large fold at its weak line, highest on the centre line (the bonnet peaks);
//   - the sides of the section (the wings) fold hardest just behind the wheel arch, found in the
//     rest pose (where the side skin's lowest point lifts over the wheel);
//   - no folds at the face itself (the bumper beam is pushed in as a smooth bend, by the crush
//     profile) nor inside the section (the engine bay, an inner floor): folds rise on the skin.
#include "crumple/warp/warp.hpp"

#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace crumple::warp {

inline float smoothstep01(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// A face in car-local axes (0 = x, 1 = y, 2 = z): the axis it crushes along and the two across it.
struct FoldAxes {
  int axis;     // the face's outward axis
  int lateral;  // across the face (x for front and rear)
  int across;   // the other one (y for front and rear)
};

// The rest-only fold of every vertex of one face.
class FoldField {
 public:
  // rest: the positions of the vertices that will be asked about; behind: each one's rest depth
  // behind the face (>= 0), in the same order. face: the CrushFace; front and rear get the bonnet's
  // and wings' weak lines. Seeded by face, so two faces do not fold alike.
  FoldField(const FoldAxes& axes, int face, std::span<const glm::vec3> rest, std::span<const float> behind,
            const CrushLook& look);

  // The vertex's fold: the direction it rises in (outward, across the face's axis) times its rise
  // in metres at full squeeze (foldRise = 1). A pure function of its arguments and the field.
  glm::vec3 at(const glm::vec3& rest, float behind) const;

  float weakLine() const { return weakLine_; }  // m behind the face: the bonnet's large fold
  float archEnd() const { return archEnd_; }    // m behind the face: the wheel arch's back edge

 private:
  struct Section {  // the body's cross-section across the axis at one depth
    float lateralLow, lateralHigh, acrossLow, acrossHigh;
  };
  Section sectionAt(float behind) const;
  // Rise of the irregular folds at (shifted) depth d, m at full squeeze.
  float irregular(float d, float lateral, uint32_t seed) const;

  FoldAxes axes_;
  int face_;
  CrushLook look_;
  float sliceDepth_ = 0.05f;
  std::vector<Section> sections_;  // per slice of depth, smoothed along the axis
  std::vector<float> foldStart_;   // m behind the face: where each irregular fold begins (ascending)
  float weakLine_ = 0.0f, archEnd_ = 0.0f;
  bool structural_ = false;  // front or rear: bonnet / boot lid and wings
};

// Share of a fold's full rise shown when the band it sits in is squeezed by q = crush / band length
// (in [0, 1)) at t = its share of the band's depth: the height at which a length of sheet fits in
// (1 - q) of it as a zigzag (s = 1 / (1 - q): sqrt(s^2 - 1) / s = sqrt(q (2 - q))); none at the
// very face (a bumper pushed flat) nor where the squeeze ends.
inline float foldRise(float q, float t) {
  const float fade = smoothstep01((1.0f - t) * (1.0f / 0.3f)) * smoothstep01(t * 5.0f);
  return std::sqrt(q * (2.0f - q)) * fade;
}

}  // namespace crumple::warp
