#pragma once
// Crash damage as physics state: crush depth per zone of a car, computed from the energy of each
// impact with the linear-stiffness crash model used in crash reconstruction.
//
// The model: a zone of stiffness k (N/m) crushed by C metres holds the energy E = k·C²/2, so a
// full-width hit that stops a car of mass m from Δv crushes it by C = Δv·√(m/k). A zone ends where
// its crumple structure ends (zoneDepth); past that the cabin cell answers, cabinStiffnessFactor
// times as stiff (the force keeps growing from where the zone ended: a bilinear spring). A patch
// that covers a fraction f of the zone's span is f times as stiff (fewer rails and panels take the
// load), so a post or a corner crushes deeper than a wall.
//
// Plain data and pure functions, no ODE: the world calls them, tests call them directly.
// Units: metres, kilograms, seconds, joules, N/m. Car-local frame: +X left, +Y up, +Z forward.
#include "crumple/vocab.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace crumple::physics {

// The crush zones, their names and sample count: crumple/vocab.hpp.
using Zone = vocab::Zone;
inline constexpr int kZones = vocab::kZones;
inline constexpr int kCrushBins = vocab::kCrushSamples;  // samples of a zone's crush across its span

const char* zoneName(Zone zone);  // vocab::kZoneNames: "front", "rear", "left", "right", "roof"

struct CrashSettings {
  // N/m over the whole span of the zone. Front 1 MN/m: a 1.2 t car crushes ~0.5 m at Δv = 15 m/s,
  // as in frontal crash tests. Sides are softer (a door), so a side hit still crushes them.
  std::array<double, kZones> stiffness{1.0e6, 0.8e6, 0.3e6, 0.3e6, 0.5e6};
  // m, depth of each crumple zone: ~1 m at the front and rear, ~0.3 m from door skin to cabin, and
  // 0.3 m of roof above the heads.
  std::array<double, kZones> zoneDepth{1.0, 1.0, 0.3, 0.3, 0.3};
  double cabinStiffnessFactor = 10.0;  // the cabin cell past a zone is this many times stiffer
  // m/s of closing speed taken back elastically (bumper foam and springback): slower touches leave
  // no crush, so resting contact and nudges never creep into dents.
  double elasticSpeed = 1.0;
  double patchMargin = 0.15;           // m, the crush spreads this far beyond the contact points
  double minPatchFraction = 0.5;       // a patch loads at least this share of the span (beams spread it)
  // The crush tapers to zero beyond the patch over max(taperMin, taperPerCrush · crush): a slope the
  // panel can follow without tearing.
  double taperMin = 0.25;              // m
  double taperPerCrush = 0.8;

  // What crush does to the running gear. A wheel's mounting is bent by the crush that reaches it:
  // the end crush beyond the wheel's own clearance (the front or rear overhang less its radius)
  // plus the side crush over its arch. The bend turns into toe (the car pulls) and camber, and a
  // mounting bent past detachBend tears the wheel off.
  double toePerBend = 0.10;            // rad of toe per metre of bend (a 0.3 m bend: 1.7 degrees)
  double maxToe = 0.10;                // rad
  double camberPerBend = 0.20;         // rad of camber per metre of bend
  double maxCamber = 0.20;             // rad
  double detachBend = 0.60;            // m
  // The radiator and engine sit behind the front crumple zone: front crush past this costs power.
  double engineCrushStart = 0.25;      // m
  double engineLossPerCrush = 1.0;     // share of power lost per metre beyond it
  double maxEngineLoss = 0.9;          // a wrecked engine still limps
  double debrisLifetime = 12.0;        // s a torn-off wheel or part lies on the track before it is cleared
  // m/s a torn-off body part is flung at, on top of the car's velocity: up and along its zone
  // towards the less crushed end (where the crash leaves room), passing through the cars for
  // partClearTime, so that it falls clear of the wreck instead of staying wedged between two fronts.
  double partFlingSpeed = 5.0;
  double partClearTime = 0.5;          // s
};

// Throws std::invalid_argument naming the first field that makes no sense.
void validate(const CrashSettings& settings);

// One zone's crush. `depth` samples it at kCrushBins evenly spaced points from spanLow to spanHigh
// along the zone's lateral axis (x for front, rear; z for the sides and the roof).
struct ZoneCrush {
  std::array<double, kCrushBins> depth{};  // m, inward from the undamaged surface
  double spanLow = 0.0, spanHigh = 0.0;    // m, car-local
  // m, car-local height (x across the roof) range the hits covered; empty (low > high) before any.
  double hitLow = 1.0, hitHigh = -1.0;
  double deepest() const;
  // m, where along the lateral axis sample `bin` lies.
  double samplePosition(int bin) const { return spanLow + (spanHigh - spanLow) * (bin + 0.5) / kCrushBins; }
};

// What a crushed corner does to its wheel. Follows from the crush (a pure function of it) except
// `detached`, which is an event: once off, a wheel stays off until repair.
struct WheelDamage {
  double toe = 0.0;      // rad the wheel points away from straight ahead, + = to the left
  double camber = 0.0;   // rad the wheel's top leans, + = outwards
  double setback = 0.0;  // m the wheel is pushed back (front) or forward (rear) by the crush
  bool detached = false;
};

// A track of paint scraped to bare metal by a sliding contact, car-local: on one zone's face, from
// the contact's one end to its other as it slid (from has the lower lateral coordinate of the zone,
// x for front and rear, z for the sides and the roof), `width` across the face.
struct ScrapeStroke {
  Zone zone = Zone::Front;
  std::array<double, 3> from{};  // m, car-local
  std::array<double, 3> to{};
  double width = 0.0;            // m
  double length() const;
  bool operator==(const ScrapeStroke&) const = default;
};
// A car keeps its first strokes: a contact that slides on within reach of its stroke lengthens it,
// one that starts elsewhere adds one, and one more than this is scraped (its area counts) but not drawn.
inline constexpr int kMaxScrapeStrokes = 8;

struct DamageState {
  std::array<ZoneCrush, kZones> zones;
  std::array<WheelDamage, vocab::kWheels> wheels;  // front-left, front-right, rear-left, rear-right
  double engineLoss = 0.0;            // share of engine power lost, 0..1 (radiator, engine mounts)
  uint32_t detachedPartMask = 0;      // body parts torn off, a bit per PartKind (parts.hpp)
  int detachedParts = 0;              // how many: the bits set in detachedPartMask
  double scrapedArea = 0.0;           // m² of paint scraped to bare metal by sliding contacts
  // Where: the first strokeCount of them. Like the area they grow without a new revision (no body
  // is redrawn for them: the renderer's wear colours follow them on their own).
  std::array<ScrapeStroke, kMaxScrapeStrokes> strokes{};
  int strokeCount = 0;
  uint32_t hangingPartMask = 0;       // parts loose on their hinge, not yet torn off (a bit per PartKind)
  uint32_t crackedPanes = 0;          // windows and lamps cracked (or worse), a bit per Pane (glass.hpp)
  uint32_t brokenPanes = 0;           // shattered: the glass is gone, a lamp is dark
  uint32_t revision = 0;  // grows whenever any of it changes: a cheap "did anything change"
  const ZoneCrush& zone(Zone z) const { return zones[std::size_t(z)]; }
  ZoneCrush& zone(Zone z) { return zones[std::size_t(z)]; }
};

// An impact on one zone: where the contacts lay and the energy this car's zone must absorb.
struct CrushPatch {
  Zone zone = Zone::Front;
  double low = 0.0, high = 0.0;    // m, span of the contact points along the zone's lateral axis
  double hitLow = 0.0, hitHigh = 0.0;  // m, their span across (height; x for the roof)
};

// Mean crush over [low, high] of the zone's lateral axis; the nearest sample when no sample falls
// inside.
double meanCrush(const ZoneCrush& crush, double low, double high);

// The crush a patch starts from: the deepest bin inside it.
double patchCrush(const ZoneCrush& crush, const CrushPatch& patch);

// New crush of a bilinear spring (stiffness k up to `zoneDepth`, k·factor beyond, force continuous)
// that starts at `crush` and absorbs `energy` joules.
double crushAfter(double crush, double energy, double k, double zoneDepth, double factor);

// Absorbs `energy` J into the patch: its bins deepen to the crush the energy reaches, the bins
// beyond taper off. Returns true when any bin changed.
bool absorb(const CrashSettings& s, ZoneCrush& crush, const CrushPatch& patch, double energy);

// Splits `energy` J between two cars' patches in series (the softer one crushes more), in small
// portions so that a zone that bottoms out into its cabin cell hands the rest to the other car.
// Returns the energies for a and b.
std::array<double, 2> splitEnergy(const CrashSettings& sa, const ZoneCrush& a, const CrushPatch& pa,
                                  const CrashSettings& sb, const ZoneCrush& b, const CrushPatch& pb, double energy);

}  // namespace crumple::physics
