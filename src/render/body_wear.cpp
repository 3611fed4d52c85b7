#include "body_wear.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>

namespace crumple::render {

namespace {

// A face of the body (physics' zone order): the way out of it, and its axes along and across.
struct FaceAxes {
  glm::vec3 out, along, across;
};

FaceAxes faceAxes(int face) {
  switch (face) {
    case 0: return {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};   // front
    case 1: return {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}};  // rear
    case 2: return {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}};   // left (+x)
    case 3: return {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}};  // right
    default: return {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};  // roof
  }
}

float smoothStep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// 0..1, the same for every point of one 1 cm band across a track.
float streak(float across) {
  uint32_t h = uint32_t(int32_t(std::floor(across / 0.01f))) * 0x9e3779b1u;
  h ^= h >> 15;
  h *= 0x85ebca77u;
  h ^= h >> 13;
  return float(h & 0xffffu) / 65535.0f;
}

// How deep under the face's skin (m) a scrape still reaches: the body's collision box, where the
// contact lies, stands a little off the curved skin the vertices draw.
constexpr float kSkinDepth = 0.25f;
constexpr float kFacingOut = 0.2f;  // the least cosine between a scraped vertex's normal and the face's way out

// Displacement (m) and normal turn (1 - cos) over which crush and creases build up.
constexpr float kDentStart = 0.01f, kDentFull = 0.12f;
constexpr float kCreaseStart = 0.10f, kCreaseFull = 0.45f;

const glm::vec3 kPrimer{0.72f, 0.71f, 0.68f};      // under cracked paint
const glm::vec3 kBareSteel{0.70f, 0.71f, 0.73f};   // scraped to the metal
const glm::vec3 kWhitened{0.46f, 0.46f, 0.45f};    // bent black plastic
const glm::vec3 kWhiteCrease{0.64f, 0.64f, 0.62f};  // and where it folds hardest
const glm::vec3 kScuffed{0.50f, 0.50f, 0.50f};     // plastic scraped along a wall

// std::lround(share * 255) of a share clamped to [0, 1] (NaN to 0), inline: for x in [0, 255]
// the fraction x - trunc(x) is exact, so rounding half away from zero is this comparison, where
// lround is a call into libm (six of them a vertex made most of a redraw's colour time).
uint32_t byteOf(float share) {
  const float x = std::clamp(share, 0.0f, 1.0f) * 255.0f;
  if (!(x > 0.0f)) return 0;
  const uint32_t whole = uint32_t(x);
  return whole + uint32_t(x - float(whole) >= 0.5f);
}

uint8_t quantise(float share) { return uint8_t(byteOf(share)); }

uint32_t packed(const glm::vec4& c) { return byteOf(c.r) | byteOf(c.g) << 8 | byteOf(c.b) << 16 | byteOf(c.a) << 24; }

}  // namespace

float scrapeCover(const ScrapeMark& mark, const glm::vec3& rest, const glm::vec3& restNormal) {
  const FaceAxes axes = faceAxes(mark.face);
  if (glm::dot(restNormal, axes.out) < kFacingOut) return 0.0f;
  const glm::vec2 p(glm::dot(rest, axes.along), glm::dot(rest, axes.across));
  const glm::vec2 a(glm::dot(mark.from, axes.along), glm::dot(mark.from, axes.across));
  const glm::vec2 b(glm::dot(mark.to, axes.along), glm::dot(mark.to, axes.across));
  const glm::vec2 track = b - a;
  const float length2 = glm::dot(track, track);
  const float t = length2 > 0.0f ? std::clamp(glm::dot(p - a, track) / length2, 0.0f, 1.0f) : 0.0f;
  const float half = 0.5f * mark.width;
  const float distance = glm::length(p - (a + track * t));
  if (!(distance < half)) return 0.0f;
  const float skin = glm::mix(glm::dot(mark.from, axes.out), glm::dot(mark.to, axes.out), t);
  if (glm::dot(rest, axes.out) < skin - kSkinDepth) return 0.0f;
  // Streaks run along the track: bands across it, each scraped to its own depth.
  const glm::vec2 normal = length2 > 0.0f ? glm::vec2(-track.y, track.x) / std::sqrt(length2) : glm::vec2(0.0f, 1.0f);
  const float across = glm::dot(p - a, normal);
  return smoothStep(half, 0.7f * half, distance) * (0.7f + 0.3f * streak(across));
}

BodyWear::BodyWear(std::shared_ptr<const WearSurface> surface, std::vector<glm::vec4> baseColours)
    : surface_(std::move(surface)), baseColours_(std::move(baseColours)) {
  const size_t n = surface_->restPositions.size();
  crush_.assign(n, 0);
  crease_.assign(n, 0);
  scrape_.assign(n, 0);
  colours_.resize(n);
  for (uint32_t v = 0; v < n; ++v) colours_[v] = colourOf(v);
  const std::vector<glm::vec3>& rest = surface_->restPositions;
  for (size_t first = 0; first < n; first += kScrapeBlock) {
    Box box{rest[first], rest[first]};
    for (size_t v = first; v < std::min(n, first + kScrapeBlock); ++v) box = {glm::min(box.low, rest[v]), glm::max(box.high, rest[v])};
    blocks_.push_back(box);
  }
}

uint32_t BodyWear::colourOf(uint32_t v) const {
  const glm::vec4 base = baseColours_[surface_->look[v]];
  const float crush = crush_[v] / 255.0f, crease = crease_[v] / 255.0f * crush, scrape = scrape_[v] / 255.0f;
  glm::vec3 c(base);
  switch (surface_->kind[v]) {
    case WearKind::None: return packed(base);
    case WearKind::Paint:
      // The clear coat crazes and the folds shade each other: duller and darker; where a fold
      // bends the panel hard the paint cracks off to the primer.
      c = glm::mix(c, c * 0.62f, crush);
      c = glm::mix(c, kPrimer, 0.85f * crease);
      c = glm::mix(c, kBareSteel, scrape);
      break;
    case WearKind::Plastic:
      c = glm::mix(c, kWhitened, crush);
      c = glm::mix(c, kWhiteCrease, 0.7f * crease);
      c = glm::mix(c, kScuffed, scrape);
      break;
  }
  return packed(glm::vec4(c, base.a));
}

void BodyWear::redraw(uint32_t first, uint32_t count, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
  const WearSurface& s = *surface_;
  for (uint32_t v = first; v < first + count; ++v) {
    if (s.kind[v] == WearKind::None) continue;
    crush_[v] = quantise(smoothStep(kDentStart, kDentFull, glm::length(positions[v] - s.restPositions[v])));
    crease_[v] = quantise(smoothStep(kCreaseStart, kCreaseFull, 1.0f - glm::dot(normals[v], s.restNormals[v])));
    colours_[v] = colourOf(v);
  }
}

std::vector<warp::VertexRange> BodyWear::setScrapes(std::span<const ScrapeMark> marks) {
  std::vector<warp::VertexRange> runs;
  if (std::equal(marks.begin(), marks.end(), marks_.begin(), marks_.end())) return runs;
  marks_.assign(marks.begin(), marks.end());
  // Only vertices inside the marks' reach can be scraped: the rest keep 0, or lose an old mark's,
  // which only vertices inside the old marks' reach had. So a block of vertices outside both
  // reaches keeps its zeros, and only the blocks that meet either are tested, vertex by vertex.
  glm::vec3 low(INFINITY), high(-INFINITY);
  for (const ScrapeMark& m : marks_) {
    const glm::vec3 reach(0.5f * m.width + kSkinDepth);
    low = glm::min(low, glm::min(m.from, m.to) - reach);
    high = glm::max(high, glm::max(m.from, m.to) + reach);
  }
  const Box reach{low, high}, before = reach_;
  reach_ = reach;
  const auto meets = [](const Box& a, const Box& b) {
    return glm::all(glm::lessThanEqual(a.low, b.high)) && glm::all(glm::lessThanEqual(b.low, a.high));
  };
  const WearSurface& s = *surface_;
  for (uint32_t v = 0; v < scrape_.size(); ++v) {
    if (v % kScrapeBlock == 0) {
      const Box& block = blocks_[v / kScrapeBlock];
      if (!meets(block, reach) && !meets(block, before)) {
        v += kScrapeBlock - 1;
        continue;
      }
    }
    if (s.kind[v] == WearKind::None) continue;
    float cover = 0.0f;
    const glm::vec3& p = s.restPositions[v];
    if (glm::all(glm::greaterThanEqual(p, low)) && glm::all(glm::lessThanEqual(p, high)))
      for (const ScrapeMark& m : marks_) cover = std::max(cover, scrapeCover(m, p, s.restNormals[v]));
    const uint8_t q = quantise(cover);
    if (q == scrape_[v]) continue;
    scrape_[v] = q;
    colours_[v] = colourOf(v);
    if (!runs.empty() && v - (runs.back().first + runs.back().count) <= warp::kDirtyRangeMaxGap)
      runs.back().count = v + 1 - runs.back().first;
    else
      runs.push_back({v, 1});
  }
  return runs;
}

}  // namespace crumple::render
