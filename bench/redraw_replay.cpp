// The crush redraws of one headless run, replayed on one thread: a figure of the redraws' own CPU
// cost that the load of a shared machine does not move (run it under `taskset -c N`).
//
//   redraw_replay [--repeat N] [--split] -- <crumple options>
//
// The run (e.g. `--headless --scenario arena --car media/car_hi.glb --seed 1 --frames 600`) is
// simulated in this process first, and every car's damage state recorded after each frame. The
// redraws are then those the game's headless schedule draws (CarBodies::beginDrawDamage: a crush
// that changed in frame F is drawn in frame F + 1 as physics left it then; the last states at the
// end), applied to fresh copies of the body on this thread, each followed by takeDirtyRanges. The
// whole sequence is replayed N times (default 5); each frame's CPU time is the least of the N.
// Prints the redraws, the vertices they moved, the summed least CPU, the worst and the sixth
// worst frame (the p99 of 600), ns per moved vertex, and each car's final body hash, which equals
// the game's `cars[].body_hash` for the same run.
// --split also replays the sequence once through applyCrushBruteForce (the naive peer, every vertex
// recomputed), prints its CPU and whether its bodies hash the same.
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/car_setup.hpp"
#include "crumple/app/options.hpp"

#include "../src/app/frame_profile.hpp"
#include "../src/app/race_simulation.hpp"

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace {

using namespace crumple;

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

struct Redraw {
  int car;
  warp::CrushState state;
};
using Frame = std::vector<Redraw>;

// The game's headless schedule over the damage recorded after each frame (see the top).
std::vector<Frame> schedule(const std::vector<std::vector<physics::DamageState>>& damage) {
  const size_t cars = damage.empty() ? 0 : damage[0].size();
  std::vector<uint32_t> drawn(cars, 0);
  std::vector<long> changedAt(cars, -1);
  std::vector<Frame> frames;
  for (size_t f = 0; f < damage.size(); ++f) {
    Frame frame;
    for (size_t car = 0; car < cars; ++car) {
      const physics::DamageState& d = damage[f][car];
      if (d.revision == drawn[car]) continue;
      if (changedAt[car] < 0) changedAt[car] = long(f);
      if (changedAt[car] == long(f)) continue;
      drawn[car] = d.revision;
      changedAt[car] = -1;
      frame.push_back({int(car), app::toWarpCrush(d)});
    }
    frames.push_back(std::move(frame));
  }
  Frame last;  // the run's end draws what is still due
  for (size_t car = 0; car < cars && !damage.empty(); ++car)
    if (damage.back()[car].revision != drawn[car]) last.push_back({int(car), app::toWarpCrush(damage.back()[car])});
  frames.push_back(std::move(last));
  return frames;
}

struct Pass {
  std::vector<double> frameMs;
  long moved = 0;
  long redraws = 0;
  std::vector<uint64_t> hashes;
};

Pass replay(const warp::DeformableBody& pristine, size_t cars, const std::vector<Frame>& frames, bool bruteForce) {
  std::vector<warp::DeformableBody> bodies(cars, pristine);
  Pass pass;
  for (const Frame& frame : frames) {
    const double start = threadCpuMs();
    for (const Redraw& r : frame) {
      warp::DeformableBody& body = bodies[size_t(r.car)];
      const warp::ImpactOutcome outcome = bruteForce ? body.applyCrushBruteForce(r.state) : body.applyCrush(r.state);
      body.takeDirtyRanges();
      pass.moved += outcome.verticesMoved;
      ++pass.redraws;
    }
    pass.frameMs.push_back(threadCpuMs() - start);
  }
  for (const warp::DeformableBody& body : bodies) pass.hashes.push_back(app::bodyHash(body));
  return pass;
}

int run(int argc, char** argv) {
  int repeat = 5;
  bool split = false;
  int i = 1;
  for (; i < argc && std::strcmp(argv[i], "--") != 0; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--split") == 0) split = true;
    else {
      std::fprintf(stderr, "redraw_replay: unknown option '%s' (usage: redraw_replay [--repeat N] [--split] -- <crumple options>)\n", argv[i]);
      return 2;
    }
  }
  const app::ParseResult parsed = app::parseOptions({argv + std::min(i + 1, argc), argv + argc});
  if (!parsed.error.empty() || !parsed.options.headless || parsed.options.frames < 0) {
    std::fprintf(stderr, "redraw_replay: %s\n", parsed.error.empty() ? "needs --headless and --frames" : parsed.error.c_str());
    return 2;
  }
  const app::Options& options = parsed.options;
  auto car = std::make_shared<const app::PreparedCar>(app::prepareCar(options.carPath, options.car));
  app::Options physicsOnly = options;
  physicsOnly.deform = false;  // the bodies are drawn below; physics is the same without them
  app::RaceSimulation simulation(physicsOnly, car, {}, nullptr);
  app::FrameProfile profile;
  std::vector<std::vector<physics::DamageState>> damage;
  const physics::World& world = simulation.session().world();
  for (long f = 0; f < options.frames; ++f) {
    simulation.advance(1.0 / 60.0, profile);
    simulation.settleBodies();
    damage.emplace_back();
    for (int c = 0; c < world.carCount(); ++c) damage.back().push_back(world.damage(c));
  }
  const size_t cars = size_t(world.carCount());
  const std::vector<Frame> frames = schedule(damage);
  const warp::DeformableBody pristine(car->model.mesh, options.warp);

  std::vector<double> least;
  Pass pass;
  for (int r = 0; r < repeat; ++r) {
    pass = replay(pristine, cars, frames, false);
    if (least.empty()) least = pass.frameMs;
    for (size_t f = 0; f < least.size(); ++f) least[f] = std::min(least[f], pass.frameMs[f]);
  }
  std::vector<double> sorted = least;
  std::sort(sorted.rbegin(), sorted.rend());
  double total = 0.0;
  for (double ms : least) total += ms;
  std::printf("redraws %ld  moved %ld  cpu_ms %.2f  worst %.3f  sixth %.3f  ns_per_moved %.1f\n", pass.redraws, pass.moved, total,
              sorted[0], sorted[std::min<size_t>(5, sorted.size() - 1)], 1e6 * total / double(std::max(1L, pass.moved)));
  for (size_t c = 0; c < cars; ++c) std::printf("car %zu body_hash %s\n", c, app::hexHash(pass.hashes[c]).c_str());
  if (split) {
    const Pass brute = replay(pristine, cars, frames, true);
    double bruteTotal = 0.0;
    for (double ms : brute.frameMs) bruteTotal += ms;
    std::printf("brute_force cpu_ms %.2f  hashes %s\n", bruteTotal, brute.hashes == pass.hashes ? "equal" : "DIFFER");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "redraw_replay: %s\n", e.what());
    return 1;
  }
}
