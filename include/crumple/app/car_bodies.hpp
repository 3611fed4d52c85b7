#pragma once
// Carries physics to the cars' deformable bodies: in smooth mode each car's crush (physics state)
// is drawn whenever it changed; in paper mode each impact event dents as the paper says, one per
// contact point.
#include "crumple/app/report.hpp"
#include "crumple/model/car_fit.hpp"
#include "crumple/physics/world.hpp"
#include "crumple/warp/warp.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace crumple::app {

struct DeformStats {
  long impacts = 0;          // impacts (paper mode) or crush redraws (smooth mode) that moved vertices
  long verticesMoved = 0;    // summed over those impacts
  long rejected = 0;         // impacts refused for non-finite data
  double cpuMs = 0.0;        // warp + normals (+ upload, added by the caller), summed over threads
  double wallMs = 0.0;       // the same work's wall-clock time: a frame's redraws run on two threads
};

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
  // The same for one car whose damage came from elsewhere (a network snapshot, a replay).
  void drawDamage(int car, const physics::DamageState& damage, bool bruteForce);
  void repair(int car);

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
    double ms = 0.0;  // the redraw's own time, on whichever thread drew it
  };
  // The redraw car's damage asks for, marked as drawn; none if that revision is drawn already.
  std::optional<Redraw> takeIfChanged(int car, const physics::DamageState& damage);
  void redraw(Redraw& r, bool bruteForce);
  void record(const Redraw& r);
  void count(const warp::ImpactOutcome& outcome);

  std::vector<warp::DeformableBody> bodies_;
  std::vector<uint32_t> drawnRevision_;  // per car, physics::DamageState::revision last drawn
  DeformStats stats_;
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
