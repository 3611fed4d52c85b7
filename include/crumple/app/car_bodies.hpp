#pragma once
// Carries physics to the cars' deformable bodies: in smooth mode each car's crush (physics state)
// is drawn whenever it changed; in paper mode each impact event dents as the paper says, one per
// contact point.
#include "crumple/app/report.hpp"
#include "crumple/model/car_fit.hpp"
#include "crumple/physics/world.hpp"
#include "crumple/warp/warp.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace crumple::app {

struct DeformStats {
  long impacts = 0;          // impacts (paper mode) or crush redraws (smooth mode) that moved vertices
  long verticesMoved = 0;    // summed over those impacts
  long rejected = 0;         // impacts refused for non-finite data
  double cpuMs = 0.0;        // warp + normals (+ upload, added by the caller), summed over threads
  double wallMs = 0.0;       // the caller's wall-clock time on that work: drawing, or waiting for the helper
  double spanMs = 0.0;       // from handing the redraws over to the last body drawn (whatever the caller did meanwhile)
  double helperCpuMs = 0.0;  // CPU time of the helper threads that redraw beside the caller
  double redrawCpuMs = 0.0;  // CPU time of the redraws themselves, on whichever thread drew them
  int lagFramesMax = 0;      // most frames (beginDrawDamage / drawDamage calls) from a crush change to its drawing
};

class WorkerPool;

class CarBodies {
 public:
  // One body per car, each a copy of the same (already reordered) mesh.
  CarBodies(const warp::SurfaceMesh& mesh, int cars, const warp::WarpSettings& settings);
  // One body per car from that car's mesh.
  CarBodies(const std::vector<const warp::SurfaceMesh*>& meshes, const warp::WarpSettings& settings);

  // Paper mode: dents the hit cars. bruteForce: test every vertex (the naive benchmark peer).
  void apply(const std::vector<physics::ImpactEvent>& impacts, bool bruteForce);
  // Smooth mode: redraws every car whose crush changed since the last call. bruteForce: recompute
  // every vertex.
  void drawDamage(const physics::World& world, bool bruteForce);
  // The same in two halves, so that the redraws run while the caller does other work (the game
  // presents its previous frame, or steps the next one): begin finishes the redraws still in
  // flight, hands the due ones to the helper threads and returns; finish draws what the helpers
  // have not started, waits for them and counts. No body may be touched in between but through the
  // calls below, which finish first. Each drawDamage / beginDrawDamage call is a frame. A crush
  // that changed in this frame is drawn by the next begin, as that frame's physics left it: a crash
  // changes a car in frames in a row, and two changes then cost one redraw (drawDamage draws every
  // change at once).
  void beginDrawDamage(const physics::World& world, bool bruteForce);
  void finishDrawDamage();
  // The same for one car whose damage came from elsewhere (a network snapshot, a replay).
  void drawDamage(int car, const physics::DamageState& damage, bool bruteForce);
  void repair(int car);

  CarBodies(CarBodies&&) = delete;
  ~CarBodies();

  int count() const { return int(bodies_.size()); }
  warp::DeformableBody& body(int car) { return bodies_[size_t(car)]; }
  const warp::DeformableBody& body(int car) const { return bodies_[size_t(car)]; }
  DeformStats& stats() { return stats_; }
  const DeformStats& stats() const { return stats_; }

 private:
  struct Redraw {
    int car = 0;
    warp::CrushState state;
    warp::ImpactOutcome outcome;
    double ms = 0.0;     // the redraw's own time, on whichever thread drew it
    double cpuMs = 0.0;  // and that thread's CPU time on it
    long changedAt = 0;  // the frame its crush first changed since the last redraw
    std::chrono::steady_clock::time_point done;
  };
  // One frame's redraws, shared by the threads that draw them: each takes the next undrawn one.
  struct RedrawBatch {
    std::vector<Redraw> due;
    bool bruteForce = false;
    std::atomic<size_t> next{0};
    std::chrono::steady_clock::time_point start;
    bool helped = false;  // handed to the pool
  };
  // The redraw car's damage asks for, marked as drawn; none if that revision is drawn already, or
  // with waitAFrame if it changed in this frame (it is due in the next).
  std::optional<Redraw> takeIfChanged(int car, const physics::DamageState& damage, bool waitAFrame);
  // Takes the due redraws; the helpers start on them when there are at least helperFrom.
  void startRedraws(const physics::World& world, bool bruteForce, size_t helperFrom, bool waitAFrame);
  // Draws what the helper has not started, waits for it and counts (finishDrawDamage, untimed).
  void settleRedraws();
  void redraw(Redraw& r, bool bruteForce);
  void drawFrom(RedrawBatch& batch);
  void record(const Redraw& r);
  void count(const warp::ImpactOutcome& outcome);

  std::vector<warp::DeformableBody> bodies_;
  std::vector<uint32_t> drawnRevision_;  // per car, physics::DamageState::revision last drawn
  long frame_ = 0;                       // drawDamage / beginDrawDamage calls so far
  std::vector<long> changedAt_;          // per car, the frame its undrawn change was first seen; -1: none
  std::unique_ptr<WorkerPool> pool_;     // null on one CPU
  DeformStats stats_;
  std::unique_ptr<RedrawBatch> batch_;  // between beginDrawDamage and finishDrawDamage
};

// FNV-1a (64 bit) over the raw bytes of a body's vertex positions: equal exactly when two bodies are
// bit-identical, which is what a network client's bodies must be to the server's.
uint64_t bodyHash(const warp::DeformableBody& body);
std::string hexHash(uint64_t hash);

// The report's fields of one car that its drawn body, its fit and its damage state give (the rest —
// name, impacts, place, race — the caller knows).
CarReport bodyReport(const warp::DeformableBody& body, const model::CarFit& fit, const physics::DamageState& damage);

// The warp module's view of an impact event: car-local point, push direction and impulse.
warp::Impact toWarpImpact(const physics::ImpactEvent& event);
// The warp module's view of a car's crush: the same zones, samples and ranges, in float.
warp::CrushState toWarpCrush(const physics::DamageState& damage);

}  // namespace crumple::app
