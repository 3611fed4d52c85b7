// Drawing physics' crush on a body: where each vertex goes is a pure function of its rest position
// and the crush state (crushedPosition; see CrushLook in warp.hpp for the shape of the map).
#include "crush.hpp"

#include "crumple/warp/folds.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>

namespace crumple::warp::detail {
namespace {

// A face of the car in terms of the car-local axes (0 = x, 1 = y, 2 = z).
struct FaceFrame {
  int axis;     // the face's outward axis
  float sign;   // +1: the face at the positive end of that axis
  int lateral;  // the axis crush samples run along
  int across;   // the axis the hits' range is measured on
};
constexpr FaceFrame kFrames[kCrushFaces] = {
    {2, +1.0f, 0, 1},  // front: +z; samples across the width, hits by height
    {2, -1.0f, 0, 1},  // rear
    {0, +1.0f, 2, 1},  // left: +x; samples along the length
    {0, -1.0f, 2, 1},  // right
    {1, +1.0f, 2, 0},  // roof: +y; samples along the length, hits across the width
};

// Where a lateral coordinate u falls among a face's samples: sample i sits at x = i, and
// sampleDepth reads samples floor(x) - 1 to floor(x) + 2 (indices clamped to the samples). Drawing
// and culling both map through it, so they agree on which samples a position reads.
struct SampleMap {
  float spanLow = 0.0f;
  float perMetre = 0.0f;  // 0: no span, or one too narrow for floats; every position reads sample 0

  SampleMap() = default;
  explicit SampleMap(const FaceCrush& f) : spanLow(f.spanLow) {
    const float span = f.spanHigh - f.spanLow, perMetre24 = float(kCrushSamples) / span;
    if (span > 0.0f && std::isfinite(perMetre24)) perMetre = perMetre24;
  }
  bool spans() const { return perMetre > 0.0f; }
  // In [0, kCrushSamples - 1] (beyond, the profile is flat); non-decreasing in u; never NaN when
  // spans() (u and spanLow are finite).
  float at(float u) const { return std::clamp((u - spanLow) * perMetre - 0.5f, 0.0f, float(kCrushSamples - 1)); }
};

// A uniform cubic B-spline through the samples, flat beyond the first and last: smooth across the
// face (a profile with kinks at the samples opens sliver triangles of a flat panel into spikes), and
// a weighted mean of four samples, so never deeper than the deepest nor negative.
float sampleDepth(const FaceCrush& f, const SampleMap& map, float u) {
  if (!map.spans()) return f.depth[0];
  const float x = map.at(u);
  const int i = std::min(int(x), kCrushSamples - 2);
  const float s = x - float(i), s2 = s * s, s3 = s2 * s;
  const float before = f.depth[std::max(i - 1, 0)], after = f.depth[std::min(i + 2, kCrushSamples - 1)];
  return ((1.0f - s) * (1.0f - s) * (1.0f - s) * before + (3.0f * s3 - 6.0f * s2 + 4.0f) * f.depth[i] +
          (-3.0f * s3 + 3.0f * s2 + 3.0f * s + 1.0f) * f.depth[i + 1] + s3 * after) *
         (1.0f / 6.0f);
}

float deepest(const FaceCrush& f) { return *std::max_element(std::begin(f.depth), std::end(f.depth)); }

// The deepest sample that sampleDepth reads anywhere in [low, high] of the lateral axis: x is
// non-decreasing in u, so those are the samples from floor(x(low)) - 1 to floor(x(high)) + 2; one
// more on each side in case a compiler rounds two evaluations of x differently (a fused multiply-add).
float deepestBetween(const FaceCrush& f, const SampleMap& map, float low, float high) {
  if (!map.spans()) return f.depth[0];
  const auto clamped = [](float i) { return int(std::clamp(i, 0.0f, float(kCrushSamples - 1))); };
  const int first = clamped(std::floor(map.at(low)) - 2.0f), last = clamped(std::floor(map.at(high)) + 3.0f);
  return *std::max_element(f.depth + first, f.depth + last + 1);
}

// Farthest behind the face a vertex can be and still move under this crush, with a margin for
// rounding: a vertex's crush (interpolated, weighted) can exceed the deepest sample by an ulp, and
// its band with it. Then skipping what lies beyond the reach never changes a position, so the
// position does not depend on the reach, and a redraw may keep what is the same in both states.
float reachOf(float c, const CrushLook& look) {
  return c > 0.0f ? (c + look.band + look.bandPerCrush * c) * 1.0001f : 0.0f;
}

// Across, how far beyond the hits' range (plus margin) a crush fades out.
float falloffWidth(float crush, const CrushLook& look) { return look.acrossFalloff + look.acrossFalloffPerCrush * crush; }

// The across range outside which acrossWeight is 0 for every crush up to c, a millimetre wider
// for rounding; empty without hits or crush.
struct AcrossRange {
  float low = INFINITY, high = -INFINITY;

  AcrossRange(const FaceCrush& f, float c, const CrushLook& look) {
    if (f.hitLow > f.hitHigh || !(c > 0.0f)) return;
    const float widest = look.acrossMargin + falloffWidth(c, look) + 1e-3f;
    low = f.hitLow - widest, high = f.hitHigh + widest;
  }
  AcrossRange& operator|=(const AcrossRange& o) {
    low = std::min(low, o.low), high = std::max(high, o.high);
    return *this;
  }
  bool contains(float w) const { return w > low && w < high; }
  bool empty() const { return !(low < high); }
};

// 1 across the hits' range (plus margin), fading to 0 beyond it.
float acrossWeight(const FaceCrush& f, float w, float crush, const CrushLook& look) {
  if (f.hitLow > f.hitHigh) return 0.0f;
  const float outside = std::max({f.hitLow - look.acrossMargin - w, w - f.hitHigh - look.acrossMargin, 0.0f});
  if (!(outside > 0.0f)) return 1.0f;  // what the fade gives at 0, without its division
  return smoothstep01(1.0f - outside / falloffWidth(crush, look));
}

// The part of a face that draws the same in two crush states of it, so that a redraw can leave it
// alone: rest positions whose depth sample and weight across are the same in both. Crush changes a
// few samples per contact (4-9 of 24 in the arena pile-up), so most of what lies within reach of a
// crushed face is where it was.
struct SameCrush {
  SampleMap map;                                        // the same in both states where it matters
  float changedLow = INFINITY, changedHigh = -INFINITY;  // range of map.at(u) whose depth may differ
  // Across, acrossWeight's distance outside the hits is the same in both states (or zero in both)
  // where each edge of the hits is the same or both lie beyond it.
  bool lowSame, highSame, comparable;  // comparable: the same hits, or hits in both
  float lowBound = INFINITY, highBound = -INFINITY;

  SameCrush(const FaceCrush& a, const FaceCrush& b, const CrushLook& look)
      : map(a),
        lowSame(a.hitLow == b.hitLow),
        highSame(a.hitHigh == b.hitHigh),
        comparable((lowSame && highSame) || (a.hitLow <= a.hitHigh && b.hitLow <= b.hitHigh)) {
    int first = kCrushSamples, last = -1;
    for (int i = 0; i < kCrushSamples; ++i)
      if (a.depth[i] != b.depth[i]) first = std::min(first, i), last = i;
    if (a.spanLow != b.spanLow || a.spanHigh != b.spanHigh || !map.spans()) {
      changedLow = -INFINITY, changedHigh = INFINITY;
    } else if (last >= 0) {
      // Sample i is read where i - 2 <= x < i + 2, the end samples beyond too (sampleDepth); one
      // sample more on each side as in deepestBetween.
      changedLow = first == 0 ? -INFINITY : float(first) - 3.0f;
      changedHigh = last == kCrushSamples - 1 ? INFINITY : float(last) + 3.0f;
    }
    // A millimetre inside the edges, for rounding.
    lowBound = std::max(a.hitLow, b.hitLow) - look.acrossMargin + 1e-3f;
    highBound = std::min(a.hitHigh, b.hitHigh) + look.acrossMargin - 1e-3f;
  }

  bool covers(float u, float w) const {
    const float x = map.at(u);
    if (!(x < changedLow || x > changedHigh)) return false;
    return comparable && (lowSame || w >= lowBound) && (highSame || w <= highBound);
  }
  // Everything in [low, high] of the lateral axis (x is non-decreasing in u).
  bool coversStrip(float low, float high) const {
    return lowSame && highSame && (map.at(high) < changedLow || map.at(low) > changedHigh);
  }
};

bool finiteState(const CrushState& state) {
  for (const FaceCrush& f : state.faces) {
    for (float d : f.depth)
      if (!std::isfinite(d) || d < 0.0f) return false;
    if (!std::isfinite(f.spanLow) || !std::isfinite(f.spanHigh) || !std::isfinite(f.hitLow) || !std::isfinite(f.hitHigh))
      return false;
  }
  return true;
}

// The bumper beams: a front or rear face bends as a beam around what it hits instead of being
// pushed in flat with a step at the contact's edge. Beside the crushed samples it comes back out in
// a smooth curve over kBeamBend (a sample's crush times 1 - smoothstep of its distance over that),
// never deeper than the crush beside it; under an even crush (a wall) it stays flat. What is drawn
// and what a redraw culls both read these samples.
constexpr float kBeamBend = 0.7f;  // m

FaceCrush beamCrush(const FaceCrush& f) {
  FaceCrush beam = f;
  const float perSample = (f.spanHigh - f.spanLow) / float(kCrushSamples) / kBeamBend;  // of the bend, per sample apart
  if (!(perSample > 0.0f) || !std::isfinite(perSample)) return beam;
  for (int i = 0; i < kCrushSamples; ++i)
    for (int j = 0; j < kCrushSamples; ++j)
      beam.depth[i] = std::max(beam.depth[i], f.depth[j] * (1.0f - smoothstep01(float(std::abs(i - j)) * perSample)));
  return beam;
}

// The state as drawn: physics' crush with the front and rear faces bent as beams.
CrushState drawnState(const CrushState& state) {
  CrushState drawn = state;
  for (CrushFace face : {CrushFace::Front, CrushFace::Rear}) drawn.faces[int(face)] = beamCrush(state.faces[int(face)]);
  return drawn;
}

// What drawing one face of a crush state needs of it, worked out before the first vertex.
struct FaceDrawing {
  float reach = 0.0f;  // farthest `length` (crushedPosition) of the face; 0: uncrushed
  SampleMap map;
  // The samples with the first repeated before them and the last twice after: the four that
  // sampleDepth reads at interval i (indices clamped to the samples) are padded[i .. i + 3], one
  // unaligned load.
  alignas(16) float padded[kCrushSamples + 4] = {};

  FaceDrawing() = default;
  FaceDrawing(const FaceCrush& f, const CrushLook& look) : reach(reachOf(deepest(f), look)), map(f) {
    padded[0] = f.depth[0];
    std::copy(std::begin(f.depth), std::end(f.depth), padded + 1);
    padded[kCrushSamples + 1] = padded[kCrushSamples + 2] = padded[kCrushSamples + 3] = f.depth[kCrushSamples - 1];
  }
};

// How far in the squeeze moves material t of the way from the face (0, in by all of the crush) to
// the band's end (1, where it was): linearly, a little steeper than 1 - t, then easing out to 0 with
// no kink over the band's last kSqueezeEase. A kink there (the linear profile meets the still
// material behind) bends a long thin triangle that straddles it into a spike: the detailed export's
// tyres and underside had 4x their area at 50 m/s. The steepest squeeze, kSqueezeSlope * c / length,
// stays under 1 (length > 1.4 c), so material behind the face never passes what is ahead of it.
constexpr float kSqueezeEase = 0.4f;
constexpr float kSqueezeSlope = 1.0f / (1.0f - 0.5f * kSqueezeEase);
constexpr float kSqueezeCurve = 0.5f * kSqueezeSlope / kSqueezeEase;
float squeezeProfile(float t) {
  const float r = 1.0f - t;
  return r > kSqueezeEase ? 1.0f - kSqueezeSlope * t : kSqueezeCurve * (r * r);
}

// What one face's crush does to a vertex, added to p (see crushedPosition). A template on the face:
// its axes are then constants, so the vertex's coordinates stay in registers (indexed by a
// variable, a glm::vec3 goes through memory), and the faces are unrolled.
template <int f>
void crushByFace(glm::vec3& p, const glm::vec3& rest, uint32_t group, const FaceCrush& crush,
                 const FaceTable& table, const FaceDrawing& drawing, const CrushLook& look) {
  constexpr FaceFrame frame = kFrames[f];
  const float behind = table.extent - frame.sign * rest[frame.axis];
  if (!(behind < drawing.reach)) return;
  const float full = sampleDepth(crush, drawing.map, rest[frame.lateral]);
  if (!(full > 0.0f)) return;
  const float c = full * acrossWeight(crush, rest[frame.across], full, look);
  const float length = c + look.band + look.bandPerCrush * c;
  if (!(c > 0.0f) || behind >= length) return;
  const float perLength = 1.0f / length;
  const float t = behind * perLength;  // the vertex's share of the squeezed depth
  p[frame.axis] -= frame.sign * c * squeezeProfile(t);
  p += table.fold[group] * foldRise(c * perLength, t);
}

// Where the crush puts a vertex. For each crushed face: the vertex lies `behind` metres behind the
// face; the material within `length` of the face is squeezed so the face moves in by the crush c,
// linearly less with depth, zero at `length`; the squeezed length comes out as folds (see
// FoldField), as high as the squeeze needs. Most faces cost one comparison, against the reach.
glm::vec3 crushedPosition(const glm::vec3& rest, uint32_t group, const CrushState& state,
                          const CrushTables& tables, const FaceDrawing (&drawing)[kCrushFaces],
                          const CrushLook& look) {
  glm::vec3 p = rest;
  [&]<int... f>(std::integer_sequence<int, f...>) {
    (crushByFace<f>(p, rest, group, state.faces[f], tables[size_t(f)], drawing[f], look), ...);
  }(std::make_integer_sequence<int, kCrushFaces>());
  return p;
}

// crushedPosition for four groups at once, lane by lane the same IEEE operations in the same
// order (SSE2 has no fused multiply-add to round differently), so every lane's result is the scalar
// one bit for bit: the brute-force peer keeps the scalar code, and the tests compare the two.
// A lane that a face does not move keeps its position (a blend, where the scalar code returns).
struct FourPositions {
  __m128 axis[3];  // x, y, z of the four
};

__m128 select(__m128 mask, __m128 yes, __m128 no) { return _mm_or_ps(_mm_and_ps(mask, yes), _mm_andnot_ps(mask, no)); }
__m128 clampPs(__m128 v, float low, float high) { return _mm_min_ps(splat(high), _mm_max_ps(splat(low), v)); }
// smoothstep01, as t * t * (3 - 2 t) after the clamp (std::clamp's low and high tests, as min/max
// with the bound first: the same value for every input, -0 included).
__m128 smoothstep4(__m128 t) {
  t = clampPs(t, 0.0f, 1.0f);
  return _mm_mul_ps(_mm_mul_ps(t, t), _mm_sub_ps(splat(3.0f), _mm_mul_ps(splat(2.0f), t)));
}

// sampleDepth of four lateral coordinates: each lane's four samples in one load from the padded
// samples, transposed into before, at, next and after; the spline as there.
[[gnu::always_inline]] inline __m128 sampleDepth4(const FaceCrush& f, const FaceDrawing& drawing, __m128 u) {
  const SampleMap& map = drawing.map;
  if (!map.spans()) return splat(f.depth[0]);
  const __m128 x = clampPs(_mm_sub_ps(_mm_mul_ps(_mm_sub_ps(u, splat(map.spanLow)), splat(map.perMetre)), splat(0.5f)), 0.0f,
                           float(kCrushSamples - 1));
  const __m128 floorX = _mm_min_ps(_mm_cvtepi32_ps(_mm_cvttps_epi32(x)), splat(float(kCrushSamples - 2)));
  const __m128i index = _mm_cvttps_epi32(floorX);
  const float* padded = drawing.padded;
  __m128 before = _mm_loadu_ps(padded + _mm_cvtsi128_si32(index));
  __m128 at = _mm_loadu_ps(padded + _mm_cvtsi128_si32(_mm_shuffle_epi32(index, _MM_SHUFFLE(1, 1, 1, 1))));
  __m128 next = _mm_loadu_ps(padded + _mm_cvtsi128_si32(_mm_shuffle_epi32(index, _MM_SHUFFLE(2, 2, 2, 2))));
  __m128 after = _mm_loadu_ps(padded + _mm_cvtsi128_si32(_mm_shuffle_epi32(index, _MM_SHUFFLE(3, 3, 3, 3))));
  _MM_TRANSPOSE4_PS(before, at, next, after);
  const __m128 s = _mm_sub_ps(x, floorX), s2 = _mm_mul_ps(s, s), s3 = _mm_mul_ps(s2, s), r = _mm_sub_ps(splat(1.0f), s);
  const __m128 a = _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(r, r), r), before);
  const __m128 b = _mm_mul_ps(_mm_add_ps(_mm_sub_ps(_mm_mul_ps(splat(3.0f), s3), _mm_mul_ps(splat(6.0f), s2)), splat(4.0f)), at);
  const __m128 c = _mm_mul_ps(
      _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(splat(-3.0f), s3), _mm_mul_ps(splat(3.0f), s2)), _mm_mul_ps(splat(3.0f), s)), splat(1.0f)),
      next);
  const __m128 d = _mm_mul_ps(s3, after);
  return _mm_mul_ps(_mm_add_ps(_mm_add_ps(_mm_add_ps(a, b), c), d), splat(1.0f / 6.0f));
}

// squeezeProfile of four, each lane's branch chosen as there.
__m128 squeezeProfile4(__m128 t) {
  const __m128 r = _mm_sub_ps(splat(1.0f), t);
  const __m128 linear = _mm_sub_ps(splat(1.0f), _mm_mul_ps(splat(kSqueezeSlope), t));
  const __m128 eased = _mm_mul_ps(splat(kSqueezeCurve), _mm_mul_ps(r, r));
  return select(_mm_cmpgt_ps(r, splat(kSqueezeEase)), linear, eased);
}

// acrossWeight of four, for a face with hits.
__m128 acrossWeight4(const FaceCrush& f, __m128 w, __m128 crush, const CrushLook& look) {
  const __m128 below = _mm_sub_ps(splat(f.hitLow - look.acrossMargin), w);
  const __m128 above = _mm_sub_ps(_mm_sub_ps(w, splat(f.hitHigh)), splat(look.acrossMargin));
  const __m128 outside = _mm_max_ps(_mm_max_ps(below, above), _mm_setzero_ps());
  const __m128 width = _mm_add_ps(splat(look.acrossFalloff), _mm_mul_ps(splat(look.acrossFalloffPerCrush), crush));
  const __m128 faded = smoothstep4(_mm_sub_ps(splat(1.0f), _mm_div_ps(outside, width)));
  return select(_mm_cmpgt_ps(outside, _mm_setzero_ps()), faded, splat(1.0f));
}

// crushByFace of four groups (positions p, rest positions rest).
template <int f>
void crushByFace4(FourPositions& p, const FourPositions& rest, const uint32_t (&group)[4], const FaceCrush& crush,
                  const FaceTable& table, const FaceDrawing& drawing, const CrushLook& look) {
  constexpr FaceFrame frame = kFrames[f];
  if (crush.hitLow > crush.hitHigh) return;  // acrossWeight 0: nothing of this face moves
  const __m128 behind = _mm_sub_ps(splat(table.extent), _mm_mul_ps(splat(frame.sign), rest.axis[frame.axis]));
  __m128 active = _mm_cmplt_ps(behind, splat(drawing.reach));
  if (_mm_movemask_ps(active) == 0) return;
  const __m128 full = sampleDepth4(crush, drawing, rest.axis[frame.lateral]);
  active = _mm_and_ps(active, _mm_cmpgt_ps(full, _mm_setzero_ps()));
  if (_mm_movemask_ps(active) == 0) return;
  const __m128 c = _mm_mul_ps(full, acrossWeight4(crush, rest.axis[frame.across], full, look));
  const __m128 length = _mm_add_ps(_mm_add_ps(c, splat(look.band)), _mm_mul_ps(splat(look.bandPerCrush), c));
  active = _mm_and_ps(active, _mm_and_ps(_mm_cmpgt_ps(c, _mm_setzero_ps()), _mm_cmplt_ps(behind, length)));
  if (_mm_movemask_ps(active) == 0) return;
  const __m128 perLength = _mm_div_ps(splat(1.0f), length);
  const __m128 t = _mm_mul_ps(behind, perLength);
  __m128 moved[3] = {p.axis[0], p.axis[1], p.axis[2]};
  moved[frame.axis] = _mm_sub_ps(moved[frame.axis], _mm_mul_ps(_mm_mul_ps(splat(frame.sign), c), squeezeProfile4(t)));
  const __m128 q = _mm_mul_ps(c, perLength);
  const __m128 fade = _mm_mul_ps(smoothstep4(_mm_mul_ps(_mm_sub_ps(splat(1.0f), t), splat(1.0f / 0.3f))), smoothstep4(_mm_mul_ps(t, splat(5.0f))));
  const __m128 rise = _mm_mul_ps(_mm_sqrt_ps(_mm_mul_ps(q, _mm_sub_ps(splat(2.0f), q))), fade);
  // The four folds in one load each (the table has a spare vec3 for the last), transposed.
  const std::span<const glm::vec3> fold = table.fold;
  __m128 foldAxis[4] = {load3(fold[group[0]]), load3(fold[group[1]]), load3(fold[group[2]]), load3(fold[group[3]])};
  _MM_TRANSPOSE4_PS(foldAxis[0], foldAxis[1], foldAxis[2], foldAxis[3]);
  for (int a = 0; a < 3; ++a) p.axis[a] = select(active, _mm_add_ps(moved[a], _mm_mul_ps(foldAxis[a], rise)), p.axis[a]);
}

// Where the crush puts four groups (rest: their rest positions, lane 3 of each ignored).
[[gnu::always_inline]] inline void crushedPositions4(__m128 (&position)[4], const uint32_t (&group)[4], const CrushState& state, const CrushTables& tables,
                       const FaceDrawing (&drawing)[kCrushFaces], const CrushLook& look) {
  __m128 rows[4] = {position[0], position[1], position[2], position[3]};
  _MM_TRANSPOSE4_PS(rows[0], rows[1], rows[2], rows[3]);
  const FourPositions rest{{rows[0], rows[1], rows[2]}};
  FourPositions p = rest;
  [&]<int... f>(std::integer_sequence<int, f...>) {
    (crushByFace4<f>(p, rest, group, state.faces[f], tables[size_t(f)], drawing[f], look), ...);
  }(std::make_integer_sequence<int, kCrushFaces>());
  __m128 moved[4] = {p.axis[0], p.axis[1], p.axis[2], _mm_setzero_ps()};
  _MM_TRANSPOSE4_PS(moved[0], moved[1], moved[2], moved[3]);
  for (int lane = 0; lane < 4; ++lane) position[lane] = zeroLane3(moved[lane]);
}

// Which entries of a strip a redraw visits: those within reach, across the hits and not the same
// in both states, up to the first entry beyond `end`.
struct StripTest {
  float end, reach;
  AcrossRange across;
  const SameCrush& same;

  bool visits(float behind, float lateral, float across) const {
    return behind < reach && this->across.contains(across) && !same.covers(lateral, across);
  }
  // The same for four entries, a lane each, by the same IEEE operations (SampleMap::at's clamp
  // as clampPs), so the same entries test true.
  int visits4(__m128 behind, __m128 lateral, __m128 w) const {
    __m128 take = _mm_and_ps(_mm_cmplt_ps(behind, splat(reach)), _mm_and_ps(_mm_cmpgt_ps(w, splat(across.low)), _mm_cmplt_ps(w, splat(across.high))));
    if (same.comparable) {
      const SampleMap& map = same.map;
      const __m128 x = clampPs(_mm_sub_ps(_mm_mul_ps(_mm_sub_ps(lateral, splat(map.spanLow)), splat(map.perMetre)), splat(0.5f)), 0.0f,
                               float(kCrushSamples - 1));
      __m128 covered = _mm_or_ps(_mm_cmplt_ps(x, splat(same.changedLow)), _mm_cmpgt_ps(x, splat(same.changedHigh)));
      if (!same.lowSame) covered = _mm_and_ps(covered, _mm_cmpge_ps(w, splat(same.lowBound)));
      if (!same.highSame) covered = _mm_and_ps(covered, _mm_cmple_ps(w, splat(same.highBound)));
      take = _mm_andnot_ps(covered, take);
    }
    return _mm_movemask_ps(take);
  }
};

// Calls visit(group) for the entries [first, last) of a face's table that the test takes, four
// at a time: the table's arrays are per entry, so four entries are one load of each.
template <class Visit>
[[gnu::always_inline]] inline void visitStrip(const FaceTable& table, uint32_t first, uint32_t last, const StripTest& test,
                                              const Visit& visit) {
  const float *behind = table.behind.data(), *lateral = table.lateral.data(), *across = table.across.data();
  const uint32_t* group = table.group.data();
  uint32_t i = first;
  for (; i + 4 <= last; i += 4) {
    const __m128 b = _mm_loadu_ps(behind + i);
    int take = test.visits4(b, _mm_loadu_ps(lateral + i), _mm_loadu_ps(across + i));
    const int beyond = _mm_movemask_ps(_mm_cmpge_ps(b, splat(test.end)));
    if (beyond != 0) take &= (1 << std::countr_zero(unsigned(beyond))) - 1;  // the entries before the first beyond
    for (; take != 0; take &= take - 1) visit(group[i + uint32_t(std::countr_zero(unsigned(take)))]);
    if (beyond != 0) return;
  }
  for (; i < last; ++i) {
    if (behind[i] >= test.end) return;
    if (test.visits(behind[i], lateral[i], across[i])) visit(group[i]);
  }
}

}  // namespace

CrushDrawer::CrushDrawer(const BodyCore& body, const CrushLook& look) : look_(look) {
  const Bounds& restBounds = body.restBounds;
  const std::span<const glm::vec3> restPositions = body.restPositions;
  const Topology& topology = body.topology;
  const uint32_t groups = topology.groupCount();
  auto tables = std::make_shared<CrushTables>();
  for (int f = 0; f < kCrushFaces; ++f) {
    const FaceFrame& frame = kFrames[f];
    FaceTable& table = (*tables)[size_t(f)];
    table.extent = -INFINITY;
    for (uint32_t g = 0; g < groups; ++g)
      table.extent = std::max(table.extent, frame.sign * restPositions[topology.representative[g]][frame.axis]);

    // Strips of equal width over the rest bounds, each in slices of depth behind the face, each
    // slice in group order: filled by counting, with key strip * slices + slice.
    const float low = restBounds.min[frame.lateral], width = (restBounds.max[frame.lateral] - low) / float(kCrushStrips);
    const float depth = restBounds.max[frame.axis] - restBounds.min[frame.axis];
    table.sliceDepth = std::max(kCrushSliceDepth, depth / float(kCrushMaxSlices));
    // Clamped before it is converted: x may be infinite (a strip width that underflows) or NaN (a
    // flat body, or an extent that overflows); NaN goes to bin 0.
    const auto bin = [](float x, int bins) { return x > 0.0f ? int(std::min(x, float(bins - 1))) : 0; };
    const int slices = bin(depth / table.sliceDepth, kCrushMaxSlices) + 1;
    std::vector<uint32_t> key(groups);
    std::vector<uint32_t> cursor(size_t(kCrushStrips) * size_t(slices) + 1, 0);  // per key: where its next entry goes
    for (uint32_t g = 0; g < groups; ++g) {
      const glm::vec3& rest = restPositions[topology.representative[g]];
      const float behind = table.extent - frame.sign * rest[frame.axis];
      key[g] = uint32_t(bin((rest[frame.lateral] - low) / width, kCrushStrips) * slices + bin(behind / table.sliceDepth, slices));
      ++cursor[key[g] + 1];
    }
    for (size_t k = 1; k < cursor.size(); ++k) cursor[k] += cursor[k - 1];
    table.stripStart.resize(kCrushStrips + 1);
    for (int s = 0; s <= kCrushStrips; ++s) table.stripStart[size_t(s)] = cursor[size_t(s) * size_t(slices)];
    table.group.resize(groups);
    for (uint32_t g = 0; g < groups; ++g) table.group[cursor[key[g]]++] = g;

    table.behind.resize(groups);
    table.lateral.resize(groups);
    table.across.resize(groups);
    table.stripLow.assign(kCrushStrips, INFINITY);
    table.stripHigh.assign(kCrushStrips, -INFINITY);
    for (int s = 0; s < kCrushStrips; ++s) {
      for (uint32_t i = table.stripStart[size_t(s)]; i < table.stripStart[size_t(s) + 1]; ++i) {
        const uint32_t g = table.group[i];
        const glm::vec3& rest = restPositions[topology.representative[g]];
        table.behind[i] = table.extent - frame.sign * rest[frame.axis];
        table.lateral[i] = rest[frame.lateral];
        table.across[i] = rest[frame.across];
        table.stripLow[size_t(s)] = std::min(table.stripLow[size_t(s)], table.lateral[i]);
        table.stripHigh[size_t(s)] = std::max(table.stripHigh[size_t(s)], table.lateral[i]);
      }
    }
    std::vector<glm::vec3> entryRest(groups);
    for (uint32_t i = 0; i < groups; ++i) entryRest[i] = restPositions[topology.representative[table.group[i]]];
    const FoldField folds({frame.axis, frame.lateral, frame.across}, f, entryRest, table.behind, look_);
    table.fold.resize(size_t(groups) + 1);  // a spare vec3 for load3
    for (uint32_t i = 0; i < groups; ++i) table.fold[table.group[i]] = folds.at(entryRest[i], table.behind[i]);
  }
  tables_ = std::move(tables);
}

// Calls visit(group) for the groups within reach of a face whose crush changed since shown_: the
// old crush's reach too, since what it moved and the new one may not must go back. Strip by strip,
// each against the reach of the samples it reads (a contact deepens a few of them), slice by slice
// of depth until beyond the reach, each slice in group order, so the table is read sequentially.
// A group may be visited from two faces.
template <class Visit>
void CrushDrawer::visitChanged(const CrushState& state, const Visit& visit) const {
  const CrushTables& tables = *tables_;
  for (int f = 0; f < kCrushFaces; ++f) {
    const FaceCrush &current = state.faces[f], &shown = shown_.faces[f];
    if (std::memcmp(&current, &shown, sizeof(FaceCrush)) == 0) continue;
    const SameCrush same(current, shown, look_);
    const SampleMap mapNow(current), mapShown(shown);
    const FaceTable& table = tables[size_t(f)];
    for (int s = 0; s < kCrushStrips; ++s) {
      const float low = table.stripLow[size_t(s)], high = table.stripHigh[size_t(s)];
      if (!(low <= high) || same.coversStrip(low, high)) continue;  // empty, or the same
      const float deepestNow = deepestBetween(current, mapNow, low, high);
      const float deepestShown = deepestBetween(shown, mapShown, low, high);
      const float stripReach = std::max(reachOf(deepestNow, look_), reachOf(deepestShown, look_));
      AcrossRange across(current, deepestNow, look_);
      across |= AcrossRange(shown, deepestShown, look_);
      if (!(stripReach > 0.0f) || across.empty()) continue;  // nothing here moves in either state
      // Deeper slices follow: an entry two slices beyond the reach ends the strip (one slice
      // would do, the second is for the rounding of the slicing).
      const float end = stripReach + 2.0f * table.sliceDepth;
      visitStrip(table, table.stripStart[size_t(s)], table.stripStart[size_t(s) + 1], {end, stripReach, across, same}, visit);
    }
  }
}

template <bool everyGroup>
ImpactOutcome CrushDrawer::draw(BodyCore& body, const CrushState& physicsState) {
  if (!finiteState(physicsState)) {
    ++body.rejected;
    return {ImpactStatus::Rejected, 0};
  }
  const CrushState state = drawnState(physicsState);  // shown_ keeps it, so a redraw compares like with like
  FaceDrawing drawing[kCrushFaces];
  for (int f = 0; f < kCrushFaces; ++f) drawing[f] = FaceDrawing(state.faces[f], look_);
  body.beginChange();
  DentTally tally(body.bounds, body.displacementBound);
  GroupMover mover(body);
  const std::span<const glm::vec3> p = body.positions, rest = body.restPositions;
  const std::span<const uint32_t> representative = body.topology.representative;
  const CrushTables& tables = *tables_;
  const CrushLook& look = look_;
  const auto visit = [&](uint32_t group) {
    const uint32_t r = representative[group];
    const __m128 target = vector3(crushedPosition(rest[r], group, state, tables, drawing, look));
    if (!equal3(target, load3(p[r]))) mover.move(group, r, target, tally);
  };
  tally.anyInside = true;
  if constexpr (everyGroup) {
    for (uint32_t g = 0; g < body.topology.groupCount(); ++g) visit(g);
  } else {
    // Marked first, then visited in group order: in the order of the tables (strip by strip) the
    // groups' positions, folds, adjacency and triangles are read scattered, each a cache miss;
    // in group order they are runs of memory (the vertices are in Morton order), and a group that
    // two faces reach is visited once.
    const std::span<uint64_t> bits = body.visitBits;
    visitChanged(state, [bits](uint32_t group) { bits[group >> 6] |= uint64_t(1) << (group & 63); });
    // Four at a time: the last batch repeats its last group in the lanes it does not fill.
    uint32_t batch[4];
    int filled = 0;
    const auto drawBatch = [&](int lanes) {
      for (int lane = lanes; lane < 4; ++lane) batch[lane] = batch[lanes - 1];
      __m128 target[4];
      for (int lane = 0; lane < 4; ++lane) target[lane] = load3(rest[representative[batch[lane]]]);
      crushedPositions4(target, batch, state, tables, drawing, look);
      for (int lane = 0; lane < lanes; ++lane) {
        const uint32_t r = representative[batch[lane]];
        if (!equal3(target[lane], load3(p[r]))) mover.move(batch[lane], r, target[lane], tally);
      }
    };
    for (size_t w = 0; w < bits.size(); ++w) {
      for (uint64_t word = bits[w]; word != 0; word &= word - 1) {
        batch[filled++] = uint32_t(w * 64 + size_t(std::countr_zero(word)));
        if (filled == 4) {
          drawBatch(4);
          filled = 0;
        }
      }
      bits[w] = 0;
    }
    if (filled > 0) drawBatch(filled);
  }
  mover.store(body);
  shown_ = state;
  return body.finish(tally);
}

template ImpactOutcome CrushDrawer::draw<false>(BodyCore&, const CrushState&);
template ImpactOutcome CrushDrawer::draw<true>(BodyCore&, const CrushState&);

}  // namespace crumple::warp::detail
