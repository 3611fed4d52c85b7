// Micro-benchmarks of the wear colours a window draws on a car body (src/render/body_wear.*), on
// media/car_hi.glb (260 063 vertices, every one worn as paint):
//
//   BM_WearScrapes   setScrapes with a scrape mark along the left side that grows by 1 cm each
//                    iteration, as a car sliding along a wall does frame after frame (the strokes grow
//                    without a new damage revision, so the renderer hands them over every frame)
//   BM_WearRedraw    redraw of the colours of the 20 000 vertices a crush moved (what an upload pays
//                    per redrawn vertex beside the position and normal copies); counter "vertices"
#include "crumple/app/car_setup.hpp"
#include "crumple/warp/warp.hpp"

#include "../src/render/body_wear.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

namespace {

using namespace crumple;

struct Body {
  std::shared_ptr<const render::WearSurface> surface;
  std::vector<glm::vec3> positions, normals;
};

const Body& body() {
  static const Body b = [] {
    const app::PreparedCar car = app::prepareCar(std::string(CRUMPLE_MEDIA_DIR) + "/car_hi.glb", {});
    const warp::DeformableBody rest(car.model.mesh, warp::WarpSettings{});
    auto surface = std::make_shared<render::WearSurface>();
    surface->restPositions = car.model.mesh.positions;
    surface->restNormals.assign(rest.normals().begin(), rest.normals().end());
    surface->kind.assign(surface->restPositions.size(), render::WearKind::Paint);
    surface->look.assign(surface->restPositions.size(), 0);
    Body out{surface, surface->restPositions, surface->restNormals};
    // A front crush: the 20 000 vertices nearest the front 8 cm in and their normals turned.
    for (size_t v = 0; v < out.positions.size(); ++v) {
      if (out.positions[v].z < 1.2f) continue;
      out.positions[v].z -= 0.08f;
      out.normals[v] = glm::normalize(out.normals[v] + glm::vec3(0.0f, 0.5f, 0.0f));
    }
    return out;
  }();
  return b;
}

void BM_WearScrapes(benchmark::State& state) {
  const Body& b = body();
  render::BodyWear wear(b.surface, {glm::vec4(0.8f, 0.1f, 0.1f, 1.0f)});
  float length = 0.2f;
  for (auto _ : state) {
    const render::ScrapeMark mark{2, {0.9f, 0.0f, 0.3f}, {0.9f, 0.0f, 0.3f + length}, 0.3f};
    benchmark::DoNotOptimize(wear.setScrapes({&mark, 1}));
    length = length < 1.5f ? length + 0.01f : 0.2f;
  }
}
BENCHMARK(BM_WearScrapes)->Unit(benchmark::kMicrosecond);

void BM_WearRedraw(benchmark::State& state) {
  const Body& b = body();
  render::BodyWear wear(b.surface, {glm::vec4(0.8f, 0.1f, 0.1f, 1.0f)});
  const uint32_t count = 20000, first = uint32_t(b.positions.size()) / 2;
  for (auto _ : state) {
    wear.redraw(first, count, b.positions, b.normals);
    benchmark::DoNotOptimize(wear.colours().data());
  }
  state.counters["vertices"] = count;
}
BENCHMARK(BM_WearRedraw)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
