#include "textures.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace crumple::render {
namespace {

// Integer hash to [0, 1): deterministic, so every run draws the same pictures.
float hash(int x, int y, int seed) {
  uint32_t h = uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u ^ uint32_t(seed) * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return float(h & 0xffffffu) / float(0x1000000);
}

// Value noise on a lattice of `period` cells that wraps (tileable pictures).
float valueNoise(glm::vec2 p, int period, int seed) {
  const glm::vec2 cell = glm::floor(p);
  const glm::vec2 f = p - cell;
  const glm::vec2 u = f * f * (3.0f - 2.0f * f);
  const auto at = [&](int dx, int dy) {
    const int x = ((int(cell.x) + dx) % period + period) % period, y = ((int(cell.y) + dy) % period + period) % period;
    return hash(x, y, seed);
  };
  return glm::mix(glm::mix(at(0, 0), at(1, 0), u.x), glm::mix(at(0, 1), at(1, 1), u.x), u.y);
}

// Four octaves, 0..1; p in units of the base lattice.
float fbm(glm::vec2 p, int period, int seed) {
  float sum = 0.0f, weight = 0.5f;
  for (int octave = 0; octave < 4; ++octave) {
    sum += weight * valueNoise(p, period, seed + octave);
    p *= 2.0f;
    period *= 2;
    weight *= 0.5f;
  }
  return sum / 0.9375f;
}

uint8_t byte(float v) { return uint8_t(glm::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

void put(Image& image, int x, int y, const glm::vec3& colour, float alpha = 1.0f) {
  uint8_t* texel = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
  texel[0] = byte(colour.r);
  texel[1] = byte(colour.g);
  texel[2] = byte(colour.b);
  texel[3] = byte(alpha);
}

Image blank(int size) { return {size, size, std::vector<uint8_t>(size_t(size) * size_t(size) * 4, 0)}; }

// A crack from a to b (texture units 0..1) of the given width (texels) and strength, raised into
// the alpha of the texels it covers (the strongest crack over a texel wins).
void drawCrack(Image& image, glm::vec2 a, glm::vec2 b, float width, float strength) {
  const float size = float(image.width);
  a *= size, b *= size;
  const glm::vec2 lo = glm::floor(glm::min(a, b) - width - 1.0f), hi = glm::ceil(glm::max(a, b) + width + 1.0f);
  const glm::vec2 along = b - a;
  const float length2 = std::max(glm::dot(along, along), 1e-6f);
  for (int y = std::max(0, int(lo.y)); y < std::min(image.height, int(hi.y)); ++y)
    for (int x = std::max(0, int(lo.x)); x < std::min(image.width, int(hi.x)); ++x) {
      const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
      const float t = glm::clamp(glm::dot(p - a, along) / length2, 0.0f, 1.0f);
      const float distance = glm::length(p - (a + t * along));
      const float alpha = strength * glm::clamp(1.0f - (distance - 0.5f * width) / 1.0f, 0.0f, 1.0f);
      uint8_t& texel = image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4 + 3];
      texel = std::max(texel, byte(alpha));
    }
}


}  // namespace

Image grassTexture(int size) {
  Image image = blank(size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const glm::vec2 p = glm::vec2(x, y) / float(size);
      const float patches = fbm(p * 4.0f, 4, 11);    // mown stripes and worn patches, metres across
      const float blades = hash(x, y, 12);           // single-texel speckle: blades
      const float shade = 0.36f + 0.22f * patches + 0.12f * (blades - 0.5f);
      put(image, x, y, glm::vec3(shade * (1.0f + 0.25f * (patches - 0.5f)), shade * 1.05f, shade * 0.85f));
    }
  return image;
}

Image asphaltTexture(int size) {
  Image image = blank(size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const glm::vec2 p = glm::vec2(x, y) / float(size);
      const float stains = fbm(p * 4.0f, 4, 21);
      const float grain = hash(x, y, 22);
      const float stone = grain > 0.93f ? 0.12f : 0.0f;  // light aggregate
      const float shade = 0.44f + 0.10f * (stains - 0.5f) + 0.08f * (grain - 0.5f) + stone;
      put(image, x, y, glm::vec3(shade, shade, shade * 1.02f));
    }
  return image;
}

Image treeTexture(int size) {
  Image image = blank(size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const glm::vec2 p((x + 0.5f) / size - 0.5f, 1.0f - (y + 0.5f) / size);  // x centred, y up from the base
      // Trunk: the lower quarter, tapering.
      if (p.y < 0.32f && std::abs(p.x) < 0.035f + 0.02f * (0.32f - p.y)) {
        put(image, x, y, glm::vec3(0.30f, 0.22f, 0.14f) * (0.8f + 0.4f * hash(x, y, 31)));
        continue;
      }
      // Crown: a lumpy ellipse; leaves darker underneath and towards the edge.
      const glm::vec2 c = (p - glm::vec2(0.0f, 0.62f)) / glm::vec2(0.44f, 0.36f);
      const float lumps = fbm(p * 6.0f, 64, 32);
      const float r = glm::length(c);
      if (r < 0.78f + 0.32f * lumps) {
        const float light = 0.55f + 0.35f * (p.y - 0.3f) + 0.35f * (lumps - 0.5f) - 0.25f * r * r;
        put(image, x, y, glm::vec3(0.16f, 0.30f, 0.10f) * (0.6f + light) * (0.85f + 0.3f * hash(x, y, 33)));
      }
    }
  return image;
}

Image crackTexture(int size) {
  Image image = blank(size);
  for (size_t i = 0; i < image.rgba.size(); i += 4) image.rgba[i] = image.rgba[i + 1] = image.rgba[i + 2] = 255;
  constexpr int kRays = 13, kSteps = 14;
  const glm::vec2 centre(0.5f);
  // Each ray wanders off its angle as it runs out; where it is at each step is kept for the rings.
  std::array<std::array<glm::vec2, kSteps + 1>, kRays> rays;
  for (int r = 0; r < kRays; ++r) {
    float angle = glm::two_pi<float>() * (float(r) + 0.7f * hash(r, 0, 51)) / float(kRays);
    const float reach = 0.30f + 0.19f * hash(r, 1, 51);
    rays[size_t(r)][0] = centre;
    for (int s = 1; s <= kSteps; ++s) {
      angle += 0.22f * (hash(r, s, 52) - 0.5f);
      const float radius = reach * float(s) / float(kSteps);
      rays[size_t(r)][size_t(s)] = centre + radius * glm::vec2(std::cos(angle), std::sin(angle));
      const float strength = 0.95f - 0.45f * float(s) / float(kSteps);
      drawCrack(image, rays[size_t(r)][size_t(s - 1)], rays[size_t(r)][size_t(s)], 1.4f - 0.6f * float(s) / float(kSteps), strength);
    }
  }
  // Rings: chords between neighbouring rays at a few distances out, some of them missing.
  for (int ring : {2, 4, 7, 10})
    for (int r = 0; r < kRays; ++r) {
      if (hash(r, ring, 53) < 0.25f) continue;
      const int step = std::min(kSteps, ring + int(2.0f * hash(r, ring, 54)));
      drawCrack(image, rays[size_t(r)][size_t(step)], rays[size_t((r + 1) % kRays)][size_t(ring)], 1.0f, 0.75f - 0.035f * float(ring));
    }
  // Crushed glass at the point of impact: frosted white, thinning out.
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float r = glm::length(glm::vec2(float(x) + 0.5f, float(y) + 0.5f) / float(size) - centre);
      const float frost = 0.9f * glm::smoothstep(0.05f, 0.012f, r) * (0.6f + 0.4f * hash(x, y, 55));
      uint8_t& alpha = image.rgba[(size_t(y) * size_t(size) + size_t(x)) * 4 + 3];
      alpha = std::max(alpha, byte(frost));
    }
  return image;
}

Image deadLampTexture(int size) {
  Image image = blank(size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float r = glm::length(glm::vec2(float(x) + 0.5f, float(y) + 0.5f) / float(size) - glm::vec2(0.5f));
      // The bowl's dull chrome, lighter towards its rim with a ring where it steps, the empty bulb
      // socket dark in its middle; round it the housing's black plastic (dark grey, not black, so
      // its shapes show in shade).
      const float bowl = glm::smoothstep(0.36f, 0.33f, r);
      const float step = 0.06f * glm::smoothstep(0.02f, 0.0f, std::abs(r - 0.22f));
      const float socket = glm::smoothstep(0.05f, 0.07f, r);
      const float shade = glm::mix(0.20f, (0.30f + 0.30f * r + step) * (0.55f + 0.45f * socket), bowl) + 0.03f * (hash(x, y, 56) - 0.5f);
      put(image, x, y, glm::vec3(shade, shade, shade * 1.04f));
    }
  return image;
}

glm::vec3 environmentColour(const glm::vec3& d) {
  const glm::vec3 horizon(0.80f, 0.86f, 0.92f), zenith(0.30f, 0.50f, 0.84f);
  const float azimuth = std::atan2(d.z, d.x) / glm::two_pi<float>() + 0.5f;  // 0..1 round the horizon
  // Tree line: a dark band a few degrees high, its top ragged.
  const float treeTop = 0.015f + 0.035f * fbm(glm::vec2(azimuth * 48.0f, 0.0f), 48, 41);
  if (d.y >= 0.0f && d.y < treeTop) return glm::vec3(0.16f, 0.22f, 0.13f) * (0.8f + 0.4f * (d.y / treeTop));
  if (d.y >= 0.0f) {
    glm::vec3 sky = glm::mix(horizon, zenith, std::pow(d.y, 0.6f));
    // Clouds: noise on a flat layer above, thinning towards the horizon.
    const glm::vec2 layer = glm::vec2(d.x, d.z) / (d.y + 0.2f);
    const float cloud = glm::smoothstep(0.52f, 0.72f, fbm(layer * 1.5f + glm::vec2(40.0f), 1024, 42)) *
                        glm::smoothstep(0.04f, 0.25f, d.y);
    return glm::mix(sky, glm::vec3(0.96f, 0.96f, 0.97f), cloud * 0.85f);
  }
  // Fields: light near the horizon (haze), darker straight down.
  return glm::mix(glm::vec3(0.42f, 0.48f, 0.36f), glm::vec3(0.20f, 0.24f, 0.16f), std::pow(-d.y, 0.5f));
}

std::array<Image, 6> environmentFaces(int size) {
  std::array<Image, 6> faces;
  for (int face = 0; face < 6; ++face) {
    faces[size_t(face)] = blank(size);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const float s = 2.0f * (x + 0.5f) / size - 1.0f, t = 2.0f * (y + 0.5f) / size - 1.0f;
        // GL's cube map face orientation (OpenGL 4.6 §8.13, table 8.19).
        const glm::vec3 directions[6] = {{1.0f, -t, -s}, {-1.0f, -t, s}, {s, 1.0f, t},
                                         {s, -1.0f, -t}, {s, -t, 1.0f},  {-s, -t, -1.0f}};
        put(faces[size_t(face)], x, y, environmentColour(glm::normalize(directions[face])));
      }
  }
  return faces;
}

}  // namespace crumple::render
