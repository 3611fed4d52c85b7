// The wear colours' scrape marks, without a window: a body kept through a sequence of marks (grown,
// moved across the body, taken away) has the colours of a body given only the last marks, and the
// runs setScrapes returns carry every colour that changed.
#include "../../src/render/body_wear.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <memory>
#include <vector>

namespace crumple::render {
namespace {

// A 4 x 1.4 x 1.8 m box's surface sampled on a grid, vertex numbering in rows (not Morton order:
// the blocks setScrapes skips are then long thin strips, which the skipping must get right too).
std::shared_ptr<const WearSurface> boxSurface() {
  auto s = std::make_shared<WearSurface>();
  const glm::vec3 half(0.9f, 0.7f, 2.0f);
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (int i = 0; i <= 60; ++i) {
        for (int j = 0; j <= 60; ++j) {
          glm::vec3 p(0.0f), n(0.0f);
          p[axis] = sign * half[axis];
          p[a] = half[a] * (float(i) / 30.0f - 1.0f);
          p[b] = half[b] * (float(j) / 30.0f - 1.0f);
          n[axis] = sign;
          s->restPositions.push_back(p);
          s->restNormals.push_back(n);
          s->kind.push_back((i + j) % 7 == 0 ? WearKind::None : (i % 2 ? WearKind::Paint : WearKind::Plastic));
          s->look.push_back(uint16_t(j % 2));
        }
      }
    }
  }
  return s;
}

TEST(BodyWear, ScrapeMarksKeptThroughChangesColourAsTheLastMarksGivenAtOnce) {
  const std::shared_ptr<const WearSurface> surface = boxSurface();
  const std::vector<glm::vec4> colours = {glm::vec4(0.8f, 0.1f, 0.1f, 1.0f), glm::vec4(0.05f, 0.05f, 0.05f, 1.0f)};
  BodyWear kept(surface, colours);
  const std::vector<std::vector<ScrapeMark>> steps = {
      {{2, {0.9f, 0.0f, -1.5f}, {0.9f, 0.0f, -1.2f}, 0.3f}},                                   // left side, short
      {{2, {0.9f, 0.0f, -1.5f}, {0.9f, 0.1f, 0.4f}, 0.3f}},                                    // grown
      {{2, {0.9f, 0.0f, -1.5f}, {0.9f, 0.1f, 0.4f}, 0.3f}, {0, {-0.5f, 0.2f, 2.0f}, {0.5f, -0.2f, 2.0f}, 0.2f}},
      {{3, {-0.9f, 0.3f, 1.0f}, {-0.9f, -0.3f, 1.8f}, 0.4f}},                                  // only the right side
      {},                                                                                      // none
      {{4, {0.5f, 0.7f, -1.0f}, {-0.5f, 0.7f, 1.0f}, 0.5f}},                                   // the roof
  };
  size_t scrapedSomewhere = 0;
  for (size_t step = 0; step < steps.size(); ++step) {
    const std::vector<uint32_t> before(kept.colours().begin(), kept.colours().end());
    const std::vector<warp::VertexRange> runs = kept.setScrapes(steps[step]);
    std::vector<bool> inRun(before.size(), false);
    for (const warp::VertexRange& r : runs)
      for (uint32_t v = r.first; v < r.first + r.count; ++v) inRun[v] = true;
    BodyWear fresh(surface, colours);
    fresh.setScrapes(steps[step]);
    size_t scraped = 0;
    for (size_t v = 0; v < before.size(); ++v) {
      ASSERT_EQ(kept.colours()[v], fresh.colours()[v]) << "step " << step << ", vertex " << v;
      if (kept.colours()[v] != before[v]) {
        ASSERT_TRUE(inRun[v]) << "step " << step << ", vertex " << v << " changed outside the runs";
      }
      float cover = 0.0f;
      for (const ScrapeMark& m : steps[step]) cover = std::max(cover, scrapeCover(m, surface->restPositions[v], surface->restNormals[v]));
      scraped += cover > 0.01f && surface->kind[v] != WearKind::None;
    }
    if (steps[step].empty()) EXPECT_EQ(scraped, 0u);
    else EXPECT_GT(scraped, 20u) << "step " << step << ": the marks should scrape some of the box";
    scrapedSomewhere += scraped;
  }
  EXPECT_GT(scrapedSomewhere, 0u);
}

}  // namespace
}  // namespace crumple::render
