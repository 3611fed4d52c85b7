#include "crumple/physics/damage.hpp"

#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::physics {
namespace {

double span(const ZoneCrush& c) { return std::max(1e-6, c.spanHigh - c.spanLow); }

// Share of the zone's span the patch loads, margins included.
double patchFraction(const CrashSettings& s, const ZoneCrush& c, const CrushPatch& p) {
  const double width = std::min(p.high, c.spanHigh) - std::max(p.low, c.spanLow) + 2.0 * s.patchMargin;
  return std::clamp(width / span(c), s.minPatchFraction, 1.0);
}

// Energy (J) a bilinear spring holds at crush x.
double storedEnergy(double x, double k, double depth, double factor) {
  if (x <= depth) return 0.5 * k * x * x;
  const double beyond = x - depth;
  return 0.5 * k * depth * depth + k * depth * beyond + 0.5 * k * factor * beyond * beyond;
}

}  // namespace

const char* zoneName(Zone zone) { return vocab::kZoneNames.holds(uint64_t(zone)) ? vocab::kZoneNames[zone] : "?"; }

void validate(const CrashSettings& s) {
  const Check require{"CrashSettings"};
  for (int z = 0; z < kZones; ++z) {
    require(std::isfinite(s.stiffness[size_t(z)]) && s.stiffness[size_t(z)] > 0.0, "stiffness must be > 0");
    require(std::isfinite(s.zoneDepth[size_t(z)]) && s.zoneDepth[size_t(z)] > 0.0, "zoneDepth must be > 0");
  }
  require(std::isfinite(s.cabinStiffnessFactor) && s.cabinStiffnessFactor >= 1.0, "cabinStiffnessFactor must be >= 1");
  require(std::isfinite(s.elasticSpeed) && s.elasticSpeed >= 0.0, "elasticSpeed must be >= 0");
  require(std::isfinite(s.patchMargin) && s.patchMargin >= 0.0, "patchMargin must be >= 0");
  require(std::isfinite(s.minPatchFraction) && s.minPatchFraction > 0.0 && s.minPatchFraction <= 1.0,
          "minPatchFraction must be in (0, 1]");
  require(std::isfinite(s.taperMin) && s.taperMin > 0.0, "taperMin must be > 0");
  require(std::isfinite(s.taperPerCrush) && s.taperPerCrush >= 0.0, "taperPerCrush must be >= 0");
  for (double v : {s.toePerBend, s.maxToe, s.camberPerBend, s.maxCamber, s.engineCrushStart, s.engineLossPerCrush})
    require(std::isfinite(v) && v >= 0.0, "toe, camber and engine loss settings must be >= 0");
  require(std::isfinite(s.detachBend) && s.detachBend > 0.0, "detachBend must be > 0");
  require(std::isfinite(s.maxEngineLoss) && s.maxEngineLoss >= 0.0 && s.maxEngineLoss <= 1.0, "maxEngineLoss must be in [0, 1]");
  require(std::isfinite(s.debrisLifetime) && s.debrisLifetime > 0.0, "debrisLifetime must be > 0");
  require(std::isfinite(s.partFlingSpeed) && s.partFlingSpeed >= 0.0, "partFlingSpeed must be >= 0");
  require(std::isfinite(s.partClearTime) && s.partClearTime >= 0.0, "partClearTime must be >= 0");
}

double ZoneCrush::deepest() const { return *std::max_element(depth.begin(), depth.end()); }

double ScrapeStroke::length() const {
  const double dx = to[0] - from[0], dy = to[1] - from[1], dz = to[2] - from[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double meanCrush(const ZoneCrush& c, double low, double high) {
  double sum = 0.0;
  int count = 0;
  int nearest = 0;
  double nearestGap = 1e300;
  for (int bin = 0; bin < kCrushBins; ++bin) {
    const double u = c.samplePosition(bin);
    if (u >= low && u <= high) {
      sum += c.depth[size_t(bin)];
      ++count;
    }
    const double gap = std::max(low - u, u - high);
    if (gap < nearestGap) {
      nearestGap = gap;
      nearest = bin;
    }
  }
  return count > 0 ? sum / count : c.depth[size_t(nearest)];
}

double patchCrush(const ZoneCrush& crush, const CrushPatch& patch) {
  double deepest = 0.0;
  for (int bin = 0; bin < kCrushBins; ++bin) {
    const double u = crush.samplePosition(bin);
    if (u >= patch.low && u <= patch.high) deepest = std::max(deepest, crush.depth[size_t(bin)]);
  }
  return deepest;
}

double crushAfter(double crush, double energy, double k, double zoneDepth, double factor) {
  if (!(energy > 0.0)) return crush;
  const double target = storedEnergy(crush, k, zoneDepth, factor) + energy;
  const double zoneEnergy = 0.5 * k * zoneDepth * zoneDepth;
  if (target <= zoneEnergy) return std::sqrt(2.0 * target / k);
  // Past the zone: k·d·x + k·f·x²/2 = target - zoneEnergy, for x beyond the zone's end.
  const double rest = target - zoneEnergy;
  const double a = 0.5 * k * factor, b = k * zoneDepth;
  return zoneDepth + (-b + std::sqrt(b * b + 4.0 * a * rest)) / (2.0 * a);
}

bool absorb(const CrashSettings& s, ZoneCrush& crush, const CrushPatch& patch, double energy) {
  if (!(energy > 0.0)) return false;
  const size_t z = size_t(patch.zone);
  const double k = s.stiffness[z] * patchFraction(s, crush, patch);
  const double reached = crushAfter(patchCrush(crush, patch), energy, k, s.zoneDepth[z], s.cabinStiffnessFactor);
  const double low = patch.low - s.patchMargin, high = patch.high + s.patchMargin;
  const double taper = std::max(s.taperMin, s.taperPerCrush * reached);
  bool changed = false;
  for (int bin = 0; bin < kCrushBins; ++bin) {
    const double u = crush.samplePosition(bin);
    const double outside = std::max({low - u, u - high, 0.0});
    // Smooth fall to zero across the taper (zero slope at both ends: no kink in the panel).
    const double t = std::clamp(1.0 - outside / taper, 0.0, 1.0);
    const double depth = reached * t * t * (3.0 - 2.0 * t);
    double& bin_depth = crush.depth[size_t(bin)];
    if (depth > bin_depth) {
      bin_depth = depth;
      changed = true;
    }
  }
  // The hits' range is drawn too (it decides how high the crush reaches): growing it is a change.
  const bool firstHit = crush.hitLow > crush.hitHigh;
  const double hitLow = firstHit ? patch.hitLow : std::min(crush.hitLow, patch.hitLow);
  const double hitHigh = firstHit ? patch.hitHigh : std::max(crush.hitHigh, patch.hitHigh);
  changed = changed || hitLow != crush.hitLow || hitHigh != crush.hitHigh;
  crush.hitLow = hitLow;
  crush.hitHigh = hitHigh;
  return changed;
}

std::array<double, 2> splitEnergy(const CrashSettings& sa, const ZoneCrush& a, const CrushPatch& pa,
                                  const CrashSettings& sb, const ZoneCrush& b, const CrushPatch& pb, double energy) {
  constexpr int kPortions = 16;
  const size_t za = size_t(pa.zone), zb = size_t(pb.zone);
  const double ka = sa.stiffness[za] * patchFraction(sa, a, pa);
  const double kb = sb.stiffness[zb] * patchFraction(sb, b, pb);
  double crushA = patchCrush(a, pa), crushB = patchCrush(b, pb);
  std::array<double, 2> shares{0.0, 0.0};
  for (int i = 0; i < kPortions; ++i) {
    // Springs in series carry one force; each takes energy in proportion to its compliance.
    const double tangentA = crushA < sa.zoneDepth[za] ? ka : ka * sa.cabinStiffnessFactor;
    const double tangentB = crushB < sb.zoneDepth[zb] ? kb : kb * sb.cabinStiffnessFactor;
    const double shareA = (1.0 / tangentA) / (1.0 / tangentA + 1.0 / tangentB);
    const double portion = energy / kPortions;
    shares[0] += portion * shareA;
    shares[1] += portion * (1.0 - shareA);
    crushA = crushAfter(crushA, portion * shareA, ka, sa.zoneDepth[za], sa.cabinStiffnessFactor);
    crushB = crushAfter(crushB, portion * (1.0 - shareA), kb, sb.zoneDepth[zb], sb.cabinStiffnessFactor);
  }
  return shares;
}

}  // namespace crumple::physics
