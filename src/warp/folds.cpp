#include "crumple/warp/folds.hpp"

#include <cstdint>
#include <numbers>

namespace crumple::warp {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// In [0, 1), the same on every platform.
float hash01(uint32_t x) {
  x *= 0x9E3779B1u;
  x ^= x >> 15;
  x *= 0x85EBCA77u;
  x ^= x >> 13;
  return float(x & 0xFFFFFFu) / float(1u << 24);
}
float hash01(uint32_t seed, int32_t i) { return hash01(uint32_t(i) * 0x27D4EB2Fu + seed * 0x165667B1u); }

// Smooth value noise in [0, 1). Repeats every 2^20 (fmod is exact, so x within that is unchanged),
// so that the cell of any finite x fits an int.
float valueNoise(float x, uint32_t seed) {
  x = std::fmod(x, 1048576.0f);
  const float cell = std::floor(x);
  const int32_t i = int32_t(cell);
  const float a = hash01(seed, i), b = hash01(seed, i + 1);
  return a + (b - a) * smoothstep01(x - cell);
}

// One fold of rest length `length` starting at `start`, its rise at full squeeze for the share
// `relief` of the geometric height (half the length). A squared sine, flat where it meets the next
// fold: a crease there (a kink in the surface) opens the thin triangles across it.
float hump(float d, float start, float length, float relief) {
  const float s = (d - start) / length;
  if (!(s > 0.0f && s < 1.0f)) return 0.0f;
  const float sine = std::sin(kPi * s);
  return relief * 0.5f * length * sine * sine;
}

// 1 inside [low, high], 0 beyond `edge` outside it, smooth between.
float window(float d, float low, float high, float edge) {
  return smoothstep01((d - low) / edge + 1.0f) * smoothstep01((high - d) / edge + 1.0f);
}

// Part of a body's length in which the front or rear wheel arch is searched (from that end).
constexpr float kArchSearch = 0.5f;
// Side skin: this far out of the body's half-width; an arch: its lowest point this share of the
// body's height above the lowest point of the body.
constexpr float kSideShare = 0.8f, kArchLift = 0.33f;
constexpr float kMinArch = 0.25f;  // m, shorter runs of lifted skin are not a wheel arch

}  // namespace

FoldField::FoldField(const FoldAxes& axes, int face, std::span<const glm::vec3> rest, std::span<const float> behind,
                     const CrushLook& look)
    : axes_(axes), face_(face), look_(look), structural_(face == int(CrushFace::Front) || face == int(CrushFace::Rear)) {
  if (rest.empty()) return;
  float depth = 0.0f, lateralLow = INFINITY, lateralHigh = -INFINITY, acrossLow = INFINITY, acrossHigh = -INFINITY;
  for (size_t i = 0; i < rest.size(); ++i) {
    if (std::isfinite(behind[i])) depth = std::max(depth, behind[i]);
    lateralLow = std::min(lateralLow, rest[i][axes.lateral]), lateralHigh = std::max(lateralHigh, rest[i][axes.lateral]);
    acrossLow = std::min(acrossLow, rest[i][axes.across]), acrossHigh = std::max(acrossHigh, rest[i][axes.across]);
  }
  constexpr int kMaxSlices = 1024;
  sliceDepth_ = std::max(0.05f, depth / float(kMaxSlices - 1));
  const int slices = std::min(kMaxSlices, int(depth / sliceDepth_) + 1);
  const auto sliceOf = [&](float b) { return b > 0.0f ? std::min(int(b / sliceDepth_), slices - 1) : 0; };

  // The section per slice, slices without vertices taking their neighbour's, then averaged over
  // +-0.2 m so that the way folds rise turns smoothly where the section changes (a windscreen's foot).
  std::vector<Section> raw(size_t(slices), Section{INFINITY, -INFINITY, INFINITY, -INFINITY});
  std::vector<float> sideLowest(size_t(slices), INFINITY);  // lowest point of the side skin per slice
  const float lateralMid = 0.5f * (lateralLow + lateralHigh), halfWidth = 0.5f * (lateralHigh - lateralLow);
  for (size_t i = 0; i < rest.size(); ++i) {
    Section& s = raw[size_t(sliceOf(behind[i]))];
    const float u = rest[i][axes.lateral], w = rest[i][axes.across];
    s = {std::min(s.lateralLow, u), std::max(s.lateralHigh, u), std::min(s.acrossLow, w), std::max(s.acrossHigh, w)};
    if (std::abs(u - lateralMid) > kSideShare * halfWidth) {
      float& lowest = sideLowest[size_t(sliceOf(behind[i]))];
      lowest = std::min(lowest, w);
    }
  }
  for (int pass = 0; pass < 2; ++pass) {  // forward, then backward for leading empty slices
    for (int k = 1; k < slices; ++k) {
      const int to = pass == 0 ? k : slices - 1 - k, from = pass == 0 ? k - 1 : slices - k;
      if (!(raw[size_t(to)].lateralLow <= raw[size_t(to)].lateralHigh)) raw[size_t(to)] = raw[size_t(from)];
    }
  }
  const int reach = std::max(1, int(0.2f / sliceDepth_));
  sections_.resize(size_t(slices));
  for (int k = 0; k < slices; ++k) {
    Section sum{0.0f, 0.0f, 0.0f, 0.0f};
    int n = 0;
    for (int j = std::max(0, k - reach); j <= std::min(slices - 1, k + reach); ++j, ++n) {
      sum.lateralLow += raw[size_t(j)].lateralLow, sum.lateralHigh += raw[size_t(j)].lateralHigh;
      sum.acrossLow += raw[size_t(j)].acrossLow, sum.acrossHigh += raw[size_t(j)].acrossHigh;
    }
    sections_[size_t(k)] = {sum.lateralLow / float(n), sum.lateralHigh / float(n), sum.acrossLow / float(n), sum.acrossHigh / float(n)};
  }

  // The wheel arch: the first run, from near the face, of slices whose side skin lifts clear of
  // the ground line; where none is found, where a compact car's is (front overhang and wheel).
  archEnd_ = 0.30f * depth;
  const float lifted = acrossLow + kArchLift * (acrossHigh - acrossLow);
  const int firstSlice = sliceOf(0.05f * depth), lastSlice = sliceOf(kArchSearch * depth);
  for (int k = firstSlice; k <= lastSlice; ++k) {
    if (!(sideLowest[size_t(k)] > lifted && sideLowest[size_t(k)] < INFINITY)) continue;
    int end = k;  // a gap of one slice (a sparse mesh) does not end the run
    while (end + 1 <= lastSlice && (sideLowest[size_t(end + 1)] > lifted || (end + 2 <= lastSlice && sideLowest[size_t(end + 2)] > lifted)))
      ++end;
    if (float(end - k + 1) * sliceDepth_ >= kMinArch) archEnd_ = float(end + 1) * sliceDepth_;
    break;
  }
  // Bonnets and boot lids are made to buckle ahead of the strut towers, well before the axle.
  weakLine_ = 0.4f * archEnd_;

  // The irregular folds, from ahead of the face (the wander below may move a vertex's place
  // forward) to beyond the far end: each its own length, long and short by turns (a large lobe, then
  // a tight crease), so that no run of them comes out evenly spaced. At most kMaxFolds (1.2 km of
  // body at the default wavelength): past them a body of any finite size stays unfolded.
  constexpr size_t kMaxFolds = 4096;
  const uint32_t seed = uint32_t(face) + 1u;
  for (float d = -0.6f; d < depth + 1.0f && foldStart_.size() < kMaxFolds;) {
    const int32_t k = int32_t(foldStart_.size());
    foldStart_.push_back(d);
    d += look.foldWavelength * (k % 2 ? 0.5f + 0.35f * hash01(seed, k) : 1.0f + 0.6f * hash01(seed, k));
  }
}

FoldField::Section FoldField::sectionAt(float behind) const {
  const float x = std::clamp(behind / sliceDepth_ - 0.5f, 0.0f, float(sections_.size() - 1));
  const size_t i = std::min(size_t(x), sections_.size() - 1), j = std::min(i + 1, sections_.size() - 1);
  const float s = x - float(i);
  const Section &a = sections_[i], &b = sections_[j];
  const auto mix = [s](float p, float q) { return p + (q - p) * s; };
  return {mix(a.lateralLow, b.lateralLow), mix(a.lateralHigh, b.lateralHigh), mix(a.acrossLow, b.acrossLow), mix(a.acrossHigh, b.acrossHigh)};
}

float FoldField::irregular(float d, float along, uint32_t seed) const {
  const auto next = std::upper_bound(foldStart_.begin(), foldStart_.end(), d);
  if (next == foldStart_.begin() || next == foldStart_.end()) return 0.0f;
  const int32_t k = int32_t(next - foldStart_.begin()) - 1;
  // The fold's own relief, which also swells and fades along it.
  const float relief = look_.foldRelief * (0.4f + 1.2f * hash01(seed + 97u, k)) *
                       (0.6f + 0.8f * valueNoise(along / look_.foldNoiseScale + 7.3f * float(k), seed + 31u));
  return hump(d, *(next - 1), *next - *(next - 1), relief);
}

glm::vec3 FoldField::at(const glm::vec3& rest, float behind) const {
  if (sections_.empty() || !std::isfinite(behind)) return glm::vec3(0.0f);
  const Section sec = sectionAt(behind);
  const float cl = 0.5f * (sec.lateralLow + sec.lateralHigh), hl = std::max(0.5f * (sec.lateralHigh - sec.lateralLow), 1e-2f);
  const float ca = 0.5f * (sec.acrossLow + sec.acrossHigh), ha = std::max(0.5f * (sec.acrossHigh - sec.acrossLow), 1e-2f);
  const float u = rest[axes_.lateral], w = rest[axes_.across];
  const float nl = std::clamp((u - cl) / hl, -1.5f, 1.5f), na = std::clamp((w - ca) / ha, -1.5f, 1.5f);
  // Outward: the normal of a rounded box (a superellipse of power 3) through the vertex, so the
  // top of the section rises up and its sides out, by position and not by the surface normal (at a
  // sharp edge two vertices a millimetre apart must not fold centimetres apart). Only the skin
  // folds: inside the section (an engine bay, an inner floor) nothing rises.
  const float al = std::abs(nl), aa = std::abs(na);
  const float rho = std::cbrt(al * al * al + aa * aa * aa);
  const float skin = smoothstep01((rho - 0.3f) / 0.7f);
  const float gl = nl * al / hl, ga = na * aa / ha, g = std::sqrt(gl * gl + ga * ga);
  if (!(skin > 0.0f) || !(g > 1e-6f)) return glm::vec3(0.0f);
  glm::vec3 direction(0.0f);
  direction[axes_.lateral] = gl / g;
  direction[axes_.across] = ga / g;

  // Where on the folds the vertex sits: its depth, moved so that creases run diagonally (a V about
  // the centre line, a slant with height) and wander, as buckles that start at different weak
  // points do.
  const uint32_t seed = uint32_t(face_) + 1u;
  const float scale = look_.foldNoiseScale;
  const float d = behind + 0.22f * std::abs(u - cl) + 0.06f * (w - ca) + 0.18f * (valueNoise(u / scale, seed) - 0.5f) +
                  0.06f * (valueNoise(w / scale, seed + 7u) - 0.5f);
  const float along = u + 0.5f * w;
  float rise = irregular(d, along, seed);
  if (structural_) {
    // A few large folds where the structure gives; the rest of the panel ripples less.
    rise *= 0.5f;
    const float wavelength = look_.foldWavelength;
    // The bonnet's (boot lid's) weak line: one large fold, highest on the centre line.
    const float bonnetLength = 1.6f * wavelength, bonnetStart = weakLine_ - 0.5f * bonnetLength;
    const float peak = 0.55f + 0.45f * std::max(0.0f, 1.0f - nl * nl);
    const float bonnet = hump(d, bonnetStart, bonnetLength, 0.4f * peak) +
                         (1.0f - window(d, bonnetStart, bonnetStart + bonnetLength, 0.05f)) * rise;
    // The wing's large fold just behind the wheel arch.
    const float wingLength = 1.3f * wavelength, wingStart = archEnd_ + 0.05f;
    const float wing = hump(d, wingStart, wingLength, 0.5f) + (1.0f - window(d, wingStart, wingStart + wingLength, 0.05f)) * rise;
    const float top = smoothstep01((direction[axes_.across] - 0.2f) / 0.7f);
    const float side = (1.0f - top) * smoothstep01((std::abs(direction[axes_.lateral]) - 0.2f) / 0.7f);
    rise = top * bonnet + side * wing + (1.0f - top - side) * 2.0f * rise;
  }
  return direction * (skin * rise);
}

}  // namespace crumple::warp
