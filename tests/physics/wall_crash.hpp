#pragma once
// What the physics tests share: stepping a world for a while, and car 0 driven into a wall.
#include "crumple/physics/parts.hpp"
#include "crumple/physics/world.hpp"

#include <cmath>
#include <numbers>

namespace crumple::physics {

inline constexpr double kPi = std::numbers::pi;

inline void run(World& w, double seconds) {
  for (long i = 0, n = std::lround(seconds / w.stepSeconds()); i < n; ++i) w.step();
}

// Car 0 drives into a wall whose face is at z = 20 m at `speed`, and lies there 1.5 s.
struct WallCrash {
  World world;
  explicit WallCrash(double speed, const VehicleSettings& car = {}, const WorldSettings& settings = {}) : world(settings) {
    world.addWall({{0.0, 0.75, 20.5}, {10.0, 0.75, 0.5}, 0.0});
    world.addCar(car, {0.0, 0.0, 20.0 - car.chassisHalfExtents.z - 5.0}, 0.0);
    run(world, 0.3);
    world.setCarSpeed(0, speed);
    run(world, 1.5);
  }
  const ZoneCrush& zone(Zone z) const { return world.damage(0).zone(z); }
  bool off(PartKind kind) const { return world.damage(0).detachedPartMask & partBit(kind); }
};

}  // namespace crumple::physics
