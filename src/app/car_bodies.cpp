#include "crumple/app/car_bodies.hpp"

#include "crumple/physics/glass.hpp"

#include "frame_clock.hpp"
#include "worker_pool.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <thread>

namespace crumple::app {

CarBodies::CarBodies(const warp::SurfaceMesh& mesh, int cars, const warp::WarpSettings& settings)
    : CarBodies(std::vector<const warp::SurfaceMesh*>(size_t(cars), &mesh), settings) {}

CarBodies::CarBodies(const std::vector<const warp::SurfaceMesh*>& meshes, const warp::WarpSettings& settings) {
  bodies_.reserve(meshes.size());  // no reallocation: copies below are taken from bodies_ itself
  for (size_t car = 0; car < meshes.size(); ++car) {
    // Cars of one model copy the first body built from it (they start at rest alike): building
    // each again took most of the load time of a 12-car field of 260k-vertex bodies.
    const size_t first = size_t(std::find(meshes.begin(), meshes.begin() + ptrdiff_t(car), meshes[car]) - meshes.begin());
    if (first < car) bodies_.push_back(bodies_[first]);
    else bodies_.emplace_back(*meshes[car], settings);
  }
  drawnRevision_.assign(meshes.size(), 0);
  changedAt_.assign(meshes.size(), -1);
  // All CPUs but the caller's: more threads than CPUs would only take turns.
  if (const int cpus = int(std::thread::hardware_concurrency()); cpus > 1) pool_ = std::make_unique<WorkerPool>(cpus - 1);
}

warp::Impact toWarpImpact(const physics::ImpactEvent& event) {
  warp::Impact impact;
  impact.point = glm::vec3(event.localPoint);
  impact.direction = glm::vec3(event.localNormal);
  impact.impulse = float(event.impulse);
  return impact;
}

void CarBodies::apply(const std::vector<physics::ImpactEvent>& impacts, bool bruteForce) {
  const auto start = std::chrono::steady_clock::now();
  for (const physics::ImpactEvent& event : impacts) {
    if (event.car < 0 || event.car >= count()) continue;
    warp::DeformableBody& target = bodies_[size_t(event.car)];
    const warp::Impact impact = toWarpImpact(event);
    count(bruteForce ? target.applyImpactBruteForce(impact) : target.applyImpact(impact));
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  stats_.cpuMs += ms;
  stats_.wallMs += ms;
  stats_.spanMs += ms;
}

warp::CrushState toWarpCrush(const physics::DamageState& damage) {
  warp::CrushState state;
  for (int z = 0; z < physics::kZones; ++z) {
    const physics::ZoneCrush& from = damage.zones[size_t(z)];
    warp::FaceCrush& to = state.faces[z];
    for (int i = 0; i < physics::kCrushBins; ++i) to.depth[i] = float(from.depth[size_t(i)]);
    to.spanLow = float(from.spanLow);
    to.spanHigh = float(from.spanHigh);
    to.hitLow = float(from.hitLow);
    to.hitHigh = float(from.hitHigh);
  }
  return state;
}

// A helper pays here only when there are two bodies to share (the caller waits for the rest anyway).
void CarBodies::drawDamage(const physics::World& world, bool bruteForce) {
  const ScopedMs callerTime(stats_.wallMs);
  startRedraws(world, bruteForce, 2, false);
  settleRedraws();
}

void CarBodies::beginDrawDamage(const physics::World& world, bool bruteForce) {
  const ScopedMs callerTime(stats_.wallMs);
  startRedraws(world, bruteForce, 1, true);
}

void CarBodies::finishDrawDamage() {
  if (!batch_) return;
  const ScopedMs callerTime(stats_.wallMs);
  settleRedraws();
}

// The bodies share nothing, so the helper and the caller can each take the next undrawn one. They
// are counted afterwards in car order: the stats and the bodies are the same whichever thread drew
// what, and whether the helper had drawn any before the caller came to help.
void CarBodies::startRedraws(const physics::World& world, bool bruteForce, size_t helperFrom, bool waitAFrame) {
  ++frame_;
  settleRedraws();
  auto batch = std::make_unique<RedrawBatch>();
  batch->start = std::chrono::steady_clock::now();
  batch->bruteForce = bruteForce;
  for (int car = 0; car < count() && car < world.carCount(); ++car)
    if (std::optional<Redraw> r = takeIfChanged(car, world.damage(car), waitAFrame)) batch->due.push_back(*r);
  if (batch->due.empty()) return;
  if (batch->due.size() >= helperFrom && pool_) {
    pool_->run([&b = *batch, this] { drawFrom(b); }, sched_getcpu());
    batch->helped = true;
  }
  batch_ = std::move(batch);
}

void CarBodies::settleRedraws() {
  if (!batch_) return;
  RedrawBatch& batch = *batch_;
  drawFrom(batch);
  if (batch.helped) stats_.helperCpuMs += pool_->wait();
  for (const Redraw& r : batch.due) record(r);
  auto done = batch.start;
  for (const Redraw& r : batch.due) done = std::max(done, r.done);
  stats_.spanMs += std::chrono::duration<double, std::milli>(done - batch.start).count();
  batch_.reset();
}

CarBodies::~CarBodies() { settleRedraws(); }

void CarBodies::drawFrom(RedrawBatch& batch) {
  for (size_t i = batch.next++; i < batch.due.size(); i = batch.next++) redraw(batch.due[i], batch.bruteForce);
}

void CarBodies::drawDamage(int car, const physics::DamageState& damage, bool bruteForce) {
  if (car < 0 || car >= count()) return;
  finishDrawDamage();  // a redraw in flight may be this car's
  std::optional<Redraw> r = takeIfChanged(car, damage, false);
  if (!r) return;
  redraw(*r, bruteForce);
  record(*r);
  stats_.wallMs += r->ms;
  stats_.spanMs += r->ms;
}

std::optional<CarBodies::Redraw> CarBodies::takeIfChanged(int car, const physics::DamageState& damage, bool waitAFrame) {
  if (damage.revision == drawnRevision_[size_t(car)]) return std::nullopt;
  long& changedAt = changedAt_[size_t(car)];
  if (changedAt < 0) changedAt = frame_;
  if (waitAFrame && changedAt == frame_) return std::nullopt;
  drawnRevision_[size_t(car)] = damage.revision;
  Redraw r{car, toWarpCrush(damage), {}, 0.0, 0.0, changedAt, {}};
  changedAt = -1;
  return r;
}

void CarBodies::redraw(Redraw& r, bool bruteForce) {
  const auto start = std::chrono::steady_clock::now();
  const double cpuStart = threadCpuMs();
  warp::DeformableBody& body = bodies_[size_t(r.car)];
  r.outcome = bruteForce ? body.applyCrushBruteForce(r.state) : body.applyCrush(r.state);
  r.cpuMs = threadCpuMs() - cpuStart;
  r.done = std::chrono::steady_clock::now();
  r.ms = std::chrono::duration<double, std::milli>(r.done - start).count();
}

void CarBodies::record(const Redraw& r) {
  if (r.outcome.status != warp::ImpactStatus::Applied || r.outcome.verticesMoved > 0) count(r.outcome);
  stats_.cpuMs += r.ms;
  stats_.redrawCpuMs += r.cpuMs;
  stats_.lagFramesMax = std::max(stats_.lagFramesMax, int(frame_ - r.changedAt));
}

void CarBodies::count(const warp::ImpactOutcome& outcome) {
  if (outcome.status == warp::ImpactStatus::Applied) {
    ++stats_.impacts;
    stats_.verticesMoved += outcome.verticesMoved;
  } else if (outcome.status == warp::ImpactStatus::Rejected) {
    ++stats_.rejected;
  }
}

void CarBodies::repair(int car) {
  finishDrawDamage();  // a redraw in flight may be this car's
  bodies_[size_t(car)].repair();
}

uint64_t bodyHash(const warp::DeformableBody& body) {
  uint64_t hash = 1469598103934665603ull;
  for (const glm::vec3& p : body.positions()) {
    unsigned char bytes[sizeof p];
    std::memcpy(bytes, &p, sizeof p);
    for (unsigned char b : bytes) hash = (hash ^ b) * 1099511628211ull;
  }
  return hash;
}

CarReport bodyReport(const warp::DeformableBody& body, const model::CarFit& fit, const physics::DamageState& damage) {
  CarReport c;
  c.vertices = long(body.vertexCount());
  c.verticesLoaded = long(fit.verticesLoaded);
  c.modelWheels = fit.modelWheels;
  c.bodySize = fit.bodySize;
  c.maxDisplacement = body.maxDisplacement();
  c.dentCentroid = glm::dvec3(body.dentCentroid());
  for (int zone = 0; zone < physics::kZones; ++zone) c.crush[size_t(zone)] = damage.zones[size_t(zone)].deepest();
  c.engineLoss = damage.engineLoss;
  for (size_t w = 0; w < c.wheels.size(); ++w)
    c.wheels[w] = {glm::degrees(damage.wheels[w].toe), glm::degrees(damage.wheels[w].camber), damage.wheels[w].detached};
  c.detachedParts = damage.detachedParts;
  for (int kind = 0; kind < physics::kPartKinds; ++kind)
    if (damage.detachedPartMask & physics::partBit(physics::PartKind(kind))) c.partsOff.push_back(physics::partName(physics::PartKind(kind)));
  for (int kind = 0; kind < physics::kPartKinds; ++kind)
    if (damage.hangingPartMask & physics::partBit(physics::PartKind(kind)))
      c.hangingParts.push_back(physics::partName(physics::PartKind(kind)));
  for (int pane = 0; pane < physics::kPanes; ++pane)
    if (damage.brokenPanes & physics::paneBit(physics::Pane(pane))) c.broken.push_back(physics::paneName(physics::Pane(pane)));
  c.scrapedM2 = damage.scrapedArea;
  const auto point = [](const std::array<double, 3>& p) { return glm::dvec3(p[0], p[1], p[2]); };
  for (int i = 0; i < damage.strokeCount; ++i) {
    const physics::ScrapeStroke& s = damage.strokes[size_t(i)];
    c.scrapeStrokes.push_back({physics::zoneName(s.zone), point(s.from), point(s.to), s.width});
  }
  c.bodyHash = hexHash(bodyHash(body));
  return c;
}

std::string hexHash(uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace crumple::app
