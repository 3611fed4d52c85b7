// Micro-benchmarks of one paper's dent (--mode paper): the indexed path against the brute-force
// reference, on a car-like body of 10k .. 400k vertices; and of the crush drawer the game runs.
//
//   BM_WarpImpact/<path>/<N>              a 4.2 x 1.8 x 1.4 m body: more vertices = denser surface,
//                                         so a dent moves more vertices as N grows
//   BM_WarpImpactFixedDensity/<path>/<N>  the body scaled by sqrt(N / 50000): the vertex density of
//                                         the 50k body, so a dent moves the same vertices at every N
//                                         and only the cost of finding them can grow
//   BM_WarpImpactColdCache/<path>/100000  as BM_WarpImpact, with the L2 cache flushed before each dent
//   BM_WarpFloor/100000                   the floor of BM_WarpImpact/indexed/100000: reads and writes
//                                         the positions and normals that dent changes, through the
//                                         lists of their indices, with no search and no arithmetic
//                                         beyond a move; the dent's time over it is fps.json's
//                                         micro.floor_ratio
//   BM_WarpTimingOverhead                 PauseTiming + ResumeTiming alone: what the pause that keeps
//                                         repair() out of the figures adds to each timed iteration
//   BM_WarpCrush/<crush>/<path>/100000    the product's path: drawing physics' crush (applyCrush, or
//                                         applyCrushBruteForce for "brute"), normals included. <crush>:
//                                         front30_full, front80_full (0.3 / 0.8 m over the whole front),
//                                         front30_offset, front80_offset (the same on the left half),
//                                         grow5 (0.16, 0.32, ... 0.8 m over the whole front, five
//                                         redraws in a row, as a crash deepening frame by frame)
//
// Each timed iteration of BM_WarpImpact* is what a frame of --mode paper pays for one contact: applyImpact (normals
// included) and takeDirtyRanges; of BM_WarpCrush, what a frame pays to redraw one car whose crush
// grew (counter "redraws": the redraws per iteration; cpu_time / redraws is the cost of one). The
// body is repaired between iterations with the timer paused, so every iteration starts at rest.
#include "crumple/warp/warp.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>
#include <string>

namespace {

using namespace crumple::warp;

// The settings of --mode paper, whose dent BM_WarpImpact* and BM_WarpFloor time.
WarpSettings paperSettings() {
  WarpSettings s;
  s.mode = Mode::Paper;
  return s;
}

// Closed rounded box |x|^4 + |y|^4 + |z|^4 = 1 scaled to half extents 0.9 x 0.7 x 2.1 m (times
// scale), nose along +Z, about `vertices` vertices: a latitude-longitude sphere projected radially
// onto it, which keeps the vertex density nearly even (a car model's is, roughly). Like an exported
// model it has welded duplicates: a seam column (longitude 0 == 2 pi) and a pole vertex per column.
SurfaceMesh carBody(int vertices, float scale) {
  const int rows = std::max(4, int(std::sqrt(vertices / 2.5)));
  const int columns = std::max(8, vertices / (rows + 1) - 1);
  const glm::vec3 half = glm::vec3(0.9f, 0.7f, 2.1f) * scale;
  const float pi = std::numbers::pi_v<float>;
  SurfaceMesh mesh;
  for (int j = 0; j <= rows; ++j) {
    const float lat = -pi / 2 + pi * float(j) / float(rows);
    const bool pole = j == 0 || j == rows;
    for (int i = 0; i <= columns; ++i) {
      const float lon = 2 * pi * float(i % columns) / float(columns);
      const glm::vec3 s = pole ? glm::vec3(0.0f, j == 0 ? -1.0f : 1.0f, 0.0f)
                               : glm::vec3(std::cos(lat) * std::cos(lon), std::sin(lat), std::cos(lat) * std::sin(lon));
      const glm::vec3 s4 = s * s * s * s;
      mesh.positions.push_back(s / std::sqrt(std::sqrt(s4.x + s4.y + s4.z)) * half);
      mesh.uvs.push_back({float(i) / float(columns), float(j) / float(rows)});
    }
  }
  const auto at = [&](int i, int j) { return uint32_t(j * (columns + 1) + i); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i)
      mesh.indices.insert(mesh.indices.end(),
                          {at(i, j), at(i + 1, j + 1), at(i + 1, j), at(i, j), at(i, j + 1), at(i + 1, j + 1)});
  // As the loader does: Morton order once at load, normals from the geometry.
  reorderForLocality(mesh);
  return mesh;
}

// Touches more memory than the per-core L2 holds, so the next dent finds the body's arrays in L3
// at best: the first contact of a crash, after frames of rendering, rather than the follow-ups.
void evictCaches() {
  static std::vector<uint64_t> junk(size_t(16) << 20 >> 3);
  for (uint64_t& word : junk) word += 1;
  benchmark::ClobberMemory();
}

void warpImpact(benchmark::State& state, int vertices, bool indexed, bool fixedDensity, bool cold) {
  const float scale = fixedDensity ? std::sqrt(float(vertices) / 50000.0f) : 1.0f;
  DeformableBody body(carBody(vertices, scale), paperSettings());
  // A frontal hit on the nose, pushing it back into the car.
  const Impact impact{{0.0f, 0.0f, body.bounds().max.z}, {0.0f, 0.0f, -1.0f}, 8000.0f};
  ImpactOutcome outcome;
  std::vector<VertexRange> dirty;
  for (auto _ : state) {
    state.PauseTiming();
    body.repair();  // O(dented vertices), yet kept out of the figure
    body.takeDirtyRanges();
    if (cold) evictCaches();
    state.ResumeTiming();
    outcome = indexed ? body.applyImpact(impact) : body.applyImpactBruteForce(impact);
    dirty = body.takeDirtyRanges();
    benchmark::DoNotOptimize(dirty.data());
  }
  if (outcome.status != ImpactStatus::Applied) state.SkipWithError("the benchmark impact did not dent the body");
  size_t uploadedVertices = 0;
  for (const VertexRange& r : dirty) uploadedVertices += r.count;
  constexpr double kBytesPerVertex = 2 * sizeof(glm::vec3);  // position + normal, float3 each
  state.counters["vertices"] = double(body.vertexCount());
  state.counters["vertices_moved"] = double(outcome.verticesMoved);
  state.counters["upload_ranges"] = double(dirty.size());
  state.counters["upload_bytes"] = double(uploadedVertices) * kBytesPerVertex;
  state.counters["upload_fraction"] = double(uploadedVertices) / double(body.vertexCount());
}

// What the 100k frontal dent costs at the least: the same vertices' positions and the same
// normals read and written (each moved by a constant, so no store is dead), in the order of their
// indices, as the timer runs round BM_WarpImpact's dent (repair outside).
void warpFloor(benchmark::State& state) {
  DeformableBody body(carBody(100'000, 1.0f), paperSettings());
  const Impact impact{{0.0f, 0.0f, body.bounds().max.z}, {0.0f, 0.0f, -1.0f}, 8000.0f};
  const std::vector<glm::vec3> restNormals(body.normals().begin(), body.normals().end());
  body.applyImpact(impact);
  std::vector<uint32_t> moved, turned;
  for (uint32_t v = 0; v < body.vertexCount(); ++v) {
    if (body.positions()[v] != body.restPositions()[v]) moved.push_back(v);
    if (body.normals()[v] != restNormals[v]) turned.push_back(v);
  }
  if (moved.empty()) state.SkipWithError("the benchmark impact did not dent the body");
  std::vector<glm::vec3> positions(body.positions().begin(), body.positions().end());
  std::vector<glm::vec3> normals(body.normals().begin(), body.normals().end());
  glm::vec3 step(1e-6f);
  for (auto _ : state) {
    for (uint32_t v : moved) positions[v] += step;
    for (uint32_t v : turned) normals[v] += step;
    benchmark::DoNotOptimize(positions.data());
    benchmark::DoNotOptimize(normals.data());
    benchmark::ClobberMemory();
    step = -step;  // back and forth: the values stay where they are
  }
  state.counters["vertices_moved"] = double(moved.size());
  state.counters["normals_changed"] = double(turned.size());
}

// One crush case: the front face's depth per sample, for each successive redraw.
struct CrushCase {
  const char* name;
  std::vector<std::vector<float>> redraws;  // per redraw, kCrushSamples depths (m), across x from -0.9 to 0.9
};

std::vector<CrushCase> crushCases() {
  const auto flat = [](float depth, bool offset) {
    std::vector<float> d(kCrushSamples, depth);
    if (offset)  // the left half (+x) only: a 50 % offset crash
      for (int i = 0; i < kCrushSamples / 2; ++i) d[size_t(i)] = 0.0f;
    return d;
  };
  CrushCase grow{"grow5", {}};
  for (int step = 1; step <= 5; ++step) grow.redraws.push_back(flat(0.16f * float(step), false));
  return {{"front30_full", {flat(0.30f, false)}},
          {"front80_full", {flat(0.80f, false)}},
          {"front30_offset", {flat(0.30f, true)}},
          {"front80_offset", {flat(0.80f, true)}},
          grow};
}

void warpCrush(benchmark::State& state, const CrushCase& crushCase, bool indexed) {
  DeformableBody body(carBody(100'000, 1.0f), WarpSettings{});
  const Bounds rest = body.bounds();
  std::vector<CrushState> states;
  for (const std::vector<float>& depths : crushCase.redraws) {
    CrushState crush;
    FaceCrush& front = crush.faces[int(CrushFace::Front)];
    std::copy(depths.begin(), depths.end(), front.depth);
    front.spanLow = rest.min.x;
    front.spanHigh = rest.max.x;
    front.hitLow = -0.3f;  // m, the bumper and bonnet heights a car's front meets
    front.hitHigh = 0.3f;
    states.push_back(crush);
  }
  ImpactOutcome outcome;
  uint64_t moved = 0;
  std::vector<VertexRange> dirty;
  for (auto _ : state) {
    state.PauseTiming();
    body.repair();
    body.takeDirtyRanges();
    state.ResumeTiming();
    moved = 0;
    for (const CrushState& crush : states) {
      outcome = indexed ? body.applyCrush(crush) : body.applyCrushBruteForce(crush);
      moved += outcome.verticesMoved;
      dirty = body.takeDirtyRanges();
      benchmark::DoNotOptimize(dirty.data());
    }
  }
  if (outcome.status != ImpactStatus::Applied || moved == 0) state.SkipWithError("the benchmark crush did not move the body");
  state.counters["vertices"] = double(body.vertexCount());
  state.counters["redraws"] = double(states.size());
  state.counters["vertices_moved"] = double(moved) / double(states.size());  // per redraw
}

void timingOverhead(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    state.ResumeTiming();
  }
}

std::string name(const char* family, bool indexed, int vertices) {
  return std::string(family) + (indexed ? "/indexed/" : "/brute/") + std::to_string(vertices);
}

int registerAll() {
  benchmark::RegisterBenchmark("BM_WarpTimingOverhead", timingOverhead);
  benchmark::RegisterBenchmark("BM_WarpFloor/100000", warpFloor)->Unit(benchmark::kMicrosecond);
  for (const bool fixedDensity : {false, true}) {
    for (const bool indexed : {true, false}) {
      for (const int n : {10'000, 50'000, 100'000, 200'000, 400'000}) {
        benchmark::RegisterBenchmark(name(fixedDensity ? "BM_WarpImpactFixedDensity" : "BM_WarpImpact", indexed, n).c_str(),
                                     warpImpact, n, indexed, fixedDensity, false)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  // Each cold iteration rewrites 16 MiB untimed, so the run length is fixed by iterations here.
  for (const bool indexed : {true, false})
    benchmark::RegisterBenchmark(name("BM_WarpImpactColdCache", indexed, 100'000).c_str(), warpImpact, 100'000,
                                 indexed, false, true)
        ->Unit(benchmark::kMicrosecond)
        ->Iterations(300);
  static const std::vector<CrushCase> crushes = crushCases();
  for (const CrushCase& crushCase : crushes)
    for (const bool indexed : {true, false})
      benchmark::RegisterBenchmark((std::string("BM_WarpCrush/") + crushCase.name + (indexed ? "/indexed" : "/brute") + "/100000").c_str(),
                                   warpCrush, crushCase, indexed)
          ->Unit(benchmark::kMicrosecond);
  return 0;
}

[[maybe_unused]] const int registered = registerAll();

}  // namespace

BENCHMARK_MAIN();
