#pragma once
// Private to the render module: the wear a car body shows, as a colour per vertex that the body's
// painted and black-plastic materials take for their ambient and diffuse colour.
//
// Crush is read from the drawn displacement (how far each vertex is from its rest position and how
// far its normal turned), so it follows the body exactly as drawn: crushed paint dulls and darkens
// with light primer where a fold bends the panel hard, crushed black plastic whitens (the crazing
// of bent polymer), and paint under a scrape mark is bare steel. Nothing here feeds back: the
// colours are drawn, never read by physics.
#include "crumple/render/renderer.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace crumple::render {

// What a body surface does when it is crushed or scraped.
enum class WearKind : uint8_t {
  None,     // glass, lamps, chrome, light trim: drawn as they are
  Paint,    // creases, dulls; scraped to bare steel
  Plastic,  // dark plastic (grille, liners, bumper trim): whitens where bent; scuffed grey
};

// The rest pose a model's bodies wear from, shared by every car of that model.
struct WearSurface {
  std::vector<glm::vec3> restPositions;
  std::vector<glm::vec3> restNormals;
  std::vector<WearKind> kind;     // per vertex
  std::vector<uint16_t> look;     // per vertex, the index of its material in the car's colour table
};

// The share (0..1) of a vertex's paint a scrape mark takes to bare steel, from its rest position
// and normal: inside the mark's track across its face, near the face's outer skin and facing out,
// with fine streaks along the track as a scraping edge leaves them.
float scrapeCover(const ScrapeMark& mark, const glm::vec3& rest, const glm::vec3& restNormal);

class BodyWear {
 public:
  // baseColours: the diffuse colour of each material (WearSurface::look indexes it).
  BodyWear(std::shared_ptr<const WearSurface> surface, std::vector<glm::vec4> baseColours);

  // Recomputes the colours of [first, first + count) from where the body is drawn now.
  void redraw(uint32_t first, uint32_t count, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
  // Takes the car's scrape marks; returns the vertex runs whose colour changed (none when the marks
  // are the ones it has).
  std::vector<warp::VertexRange> setScrapes(std::span<const ScrapeMark> marks);
  // RGBA8, one per vertex: what the colour vertex source holds.
  std::span<const uint32_t> colours() const { return colours_; }

 private:
  uint32_t colourOf(uint32_t vertex) const;

  // Axis-aligned bounds of rest positions.
  struct Box {
    glm::vec3 low{INFINITY}, high{-INFINITY};  // empty
  };
  // Vertices are in Morton order of their rest positions, so a run of them is a compact patch of the
  // body: setScrapes skips the runs whose bounds miss the marks' reach.
  static constexpr uint32_t kScrapeBlock = 64;

  std::shared_ptr<const WearSurface> surface_;
  std::vector<glm::vec4> baseColours_;
  std::vector<uint8_t> crush_;   // 0..255: how far the vertex moved, as a share of a deep dent
  std::vector<uint8_t> crease_;  // 0..255: how far its normal turned
  std::vector<uint8_t> scrape_;  // 0..255: bare steel
  std::vector<uint32_t> colours_;
  std::vector<ScrapeMark> marks_;
  std::vector<Box> blocks_;  // per kScrapeBlock vertices, their rest bounds
  Box reach_;                // the marks' reach: outside it every vertex's scrape is 0
};

}  // namespace crumple::render
