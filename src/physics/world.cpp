#include "crumple/physics/world.hpp"

#include "checks.hpp"
#include "debris.hpp"
#include "ode_handles.hpp"
#include "ode_math.hpp"
#include "vehicle.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

namespace crumple::physics {

namespace ode {
namespace {
std::mutex libraryMutex;
int libraryUsers = 0;
}  // namespace

Library::Library() {
  const std::lock_guard lock(libraryMutex);
  if (libraryUsers++ == 0) dInitODE2(0);
  // Per-thread collision data; allocating again on a thread that has it is a no-op.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

Library::~Library() {
  const std::lock_guard lock(libraryMutex);
  if (--libraryUsers == 0) dCloseODE();
}
}  // namespace ode

namespace {

constexpr int kMaxContactsPerPair = 8;       // box-box gives at most 8
constexpr double kGlobalErp = 0.2;
constexpr double kGlobalCfm = 1e-6;          // a little softness keeps QuickStep well conditioned
// Deep penetrations (an 80 m/s crash moves 0.67 m per step) are pushed out at most this fast,
// so they resolve over a few steps instead of launching the cars.
constexpr double kMaxCorrectingVel = 3.0;    // m/s
constexpr double kContactSurfaceLayer = 0.005;  // m of allowed penetration: resting contacts do not jitter
// Bodywork against anything: painted steel on concrete or steel. No rebound: a crash is plastic,
// its energy goes into crush (see crushFromContacts), the cars do not bounce apart.
constexpr double kBodyFriction = 0.5;
constexpr double kBodyContactErp = 0.02;  // of the overlap corrected per step (the world's ERP is 0.2)
constexpr uint64_t kNever = std::numeric_limits<uint64_t>::max();

unsigned long categoryOf(dGeomID g) { return dGeomGetCategoryBits(g); }

glm::dvec3 pointVelocity(dGeomID g, const dReal* point) {
  dBodyID b = dGeomGetBody(g);
  if (!b) return glm::dvec3{0.0};
  dVector3 v;
  dBodyGetPointVel(b, point[0], point[1], point[2], v);
  return toGlm(v);
}

void validate(const WorldSettings& s) {
  const Check require{"WorldSettings"};
  require(std::isfinite(s.stepHz) && s.stepHz > 0.0, "stepHz must be > 0");
  require(std::isfinite(s.gravity), "gravity must be finite");
  require(s.solverIterations >= 1, "solverIterations must be >= 1");
  require(std::isfinite(s.minEventImpulse) && s.minEventImpulse >= 0.0, "minEventImpulse must be >= 0");
  require(std::isfinite(s.pairCooldown) && s.pairCooldown >= 0.0, "pairCooldown must be >= 0");
  require(s.maxDebris >= 0, "maxDebris must be >= 0");
}

double pedal(double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0; }

// A chassis contact of one car in the current step, before the impacts are filtered.
struct ImpactCandidate {
  int car;
  int other;            // other car, -1 for static geometry
  glm::dvec3 point;
  glm::dvec3 normal;    // into this car
  double closingSpeed;  // m/s along the normal, > 0 when approaching
  double reducedMass;   // kg
  double slideSpeed;    // m/s across the normal: the surfaces slide past each other
  double impulse = 0.0;
};

// The zone a push in this car-local direction (into the body) lands on; none for a push from below.
std::optional<Zone> zoneOfPush(const glm::dvec3& n) {
  const glm::dvec3 a = glm::abs(n);
  if (a.y >= a.x && a.y >= a.z) return n.y < 0.0 ? std::optional(Zone::Roof) : std::nullopt;
  if (a.z >= a.x) return n.z < 0.0 ? Zone::Front : Zone::Rear;
  return n.x < 0.0 ? Zone::Left : Zone::Right;  // pushed towards -x: hit on the left (+x) side
}

// Car-local coordinates along a zone's lateral axis and across it.
double lateralOf(Zone zone, const glm::dvec3& p) { return zone == Zone::Front || zone == Zone::Rear ? p.x : p.z; }
double acrossOf(Zone zone, const glm::dvec3& p) { return zone == Zone::Roof ? p.x : p.y; }
// p moved along the zone's lateral axis to `lateral`.
glm::dvec3 atLateral(Zone zone, glm::dvec3 p, double lateral) {
  (zone == Zone::Front || zone == Zone::Rear ? p.x : p.z) = lateral;
  return p;
}
glm::dvec3 toVec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> toArray(const glm::dvec3& p) { return {p.x, p.y, p.z}; }

// One car's side of a pair's contacts in a step, as the crush patch they load.
// One side of a pair's contacts in a step, weighted by closing speed: where and which way it pushes.
struct PairPush {
  glm::dvec3 pointSum{0.0};   // m·(m/s), world
  glm::dvec3 normalSum{0.0};  // into this car
  double weight = 0.0;        // m/s
};

struct PairSide {
  glm::dvec3 pushSum{0.0};  // car-local push directions, summed
  std::optional<Zone> zone;
  CrushPatch patch;
  bool seen = false;        // any point in this step
  bool placed = false;      // patch has its first point
};


}  // namespace

struct World::Impl {
  WorldSettings settings;
  double stepSeconds;
  uint64_t cooldownSteps;

  // Declaration order is destruction order reversed: cars (their bodies, geoms, joints) go
  // first, then the spaces with the static geometry they own, the contact group, the world,
  // and last the ODE library reference.
  ode::Library library;
  ode::World world{dWorldCreate()};
  ode::JointGroup contacts{dJointGroupCreate(0)};
  // Simple spaces: collision order depends only on insertion and movement order, never on
  // addresses or hashing. Static geometry lives in its own space so it is never tested
  // against itself.
  ode::Space carSpace{dSimpleSpaceCreate(nullptr)};
  ode::Space staticSpace{dSimpleSpaceCreate(nullptr)};
  std::vector<Vehicle> cars;
  DebrisPile debris;  // after the cars and spaces: its bodies and geoms go first

  uint64_t steps = 0;
  // QuickStep reorders constraints with ODE's global random generator; each World keeps its
  // own seed so one World's result does not depend on another World having stepped.
  unsigned long randomSeed = 0;
  int nanResets = 0;

  std::vector<ImpactEvent> impacts;         // found since the last takeImpacts()
  std::vector<ImpactCandidate> candidates;  // this step's chassis contacts
  // Indexed by pairKey(car, other): step of the pair's last report, and per-step scratch.
  std::vector<uint64_t> lastReport;
  std::vector<double> pairClosingSum;
  std::vector<char> pairReports;
  std::vector<PairSide> pairSides;
  std::vector<double> pairClosing;
  std::vector<double> pairSlide;  // per pair, fastest slide of this step (m/s)
  std::vector<PairPush> pairPush;
  std::vector<double> crushCaused;  // per car: J of crush its contacts put into other cars

  explicit Impl(const WorldSettings& s)
      : settings(s), stepSeconds(1.0 / s.stepHz), cooldownSteps(static_cast<uint64_t>(std::ceil(s.pairCooldown * s.stepHz - 1e-9))),
        debris(s.maxDebris) {
    dWorldID w = world.get();
    dWorldSetGravity(w, 0, -s.gravity, 0);
    dWorldSetERP(w, kGlobalErp);
    dWorldSetCFM(w, kGlobalCfm);
    dWorldSetQuickStepNumIterations(w, s.solverIterations);
    dWorldSetContactMaxCorrectingVel(w, kMaxCorrectingVel);
    dWorldSetContactSurfaceLayer(w, kContactSurfaceLayer);
    dWorldSetAutoDisableFlag(w, 0);  // sleeping bodies would make results depend on history

    dGeomID ground = dCreatePlane(staticSpace.get(), 0, 1, 0, 0);
    dGeomSetCategoryBits(ground, category::ground);
    dGeomSetCollideBits(ground, category::chassis | category::wheel | category::debris | category::flung);
    dGeomSetData(ground, geomTag(-1));
  }

  size_t pairKey(int car, int other) const { return static_cast<size_t>(car) * (cars.size() + 1) + static_cast<size_t>(other + 1); }

  Vehicle& checked(int car) {
    if (car < 0 || car >= static_cast<int>(cars.size())) throw std::out_of_range("crumple::physics::World: no car " + std::to_string(car));
    return cars[static_cast<size_t>(car)];
  }

  Pose restPose(const Vehicle& v, glm::dvec3 ground, double heading) const {
    const Check require{"World"};
    require(finite(ground) && std::isfinite(heading), "car position and heading must be finite");
    return {ground + glm::dvec3{0.0, v.spawnLift, 0.0}, glm::angleAxis(heading, glm::dvec3{0.0, 1.0, 0.0})};
  }

  int wheelIndex(const Vehicle& v, dGeomID g) const {
    for (int i = 0; i < kWheels; ++i)
      if (v.wheelGeoms[static_cast<size_t>(i)].get() == g) return i;
    return -1;
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) { static_cast<Impl*>(data)->collide(a, b); }

  void collide(dGeomID a, dGeomID b) {
    const int carA = carOfGeom(a);
    const int carB = carOfGeom(b);
    // A car's own wheels overlap its chassis by design; statics never meet. Torn-off pieces hit
    // their own car like anything else.
    const bool debris = categoryOf(a) == category::debris || categoryOf(b) == category::debris;
    if (carA == carB && !debris) return;
    std::array<dContactGeom, kMaxContactsPerPair> found;
    const int n = dCollide(a, b, kMaxContactsPerPair, found.data(), sizeof(dContactGeom));
    for (int i = 0; i < n; ++i) {
      dContact contact{};
      contact.geom = found[static_cast<size_t>(i)];
      setSurface(a, b, contact);
      dJointAttach(dJointCreateContact(world.get(), contacts.get(), &contact), dGeomGetBody(a), dGeomGetBody(b));
      noteImpact(a, b, contact.geom);
    }
  }

  // Tyre friction where a wheel touches the ground or the track (rubber on tarmac or concrete);
  // plain bodywork friction for everything else.
  void setSurface(dGeomID a, dGeomID b, dContact& contact) const {
    const int carA = carOfGeom(a);
    const int carB = carOfGeom(b);
    if (categoryOf(a) == category::wheel && carB < 0) {
      const Vehicle& v = cars[static_cast<size_t>(carA)];
      setTyreSurface(v, wheelIndex(v, a), stepSeconds, contact);
    } else if (categoryOf(b) == category::wheel && carA < 0) {
      const Vehicle& v = cars[static_cast<size_t>(carB)];
      setTyreSurface(v, wheelIndex(v, b), stepSeconds, contact);
    } else {
      // Overlap is pushed out slowly: in a crash the crush shrinks the blocks by the overlap anyway
      // (next step), and pushing it out fast would throw the cars apart (a rebound that is not there).
      contact.surface.mode = dContactApprox1 | dContactSoftERP;
      contact.surface.mu = kBodyFriction;
      contact.surface.soft_erp = kBodyContactErp;
    }
  }

  // Chassis against another car (its chassis or a wheel) or a wall: a candidate impact for each
  // chassis involved. ODE's normal points into geom a (the direction a is pushed).
  void noteImpact(dGeomID a, dGeomID b, const dContactGeom& c) {
    if (categoryOf(a) == category::ground || categoryOf(b) == category::ground) return;
    if (categoryOf(a) == category::debris || categoryOf(b) == category::debris) return;  // a loose wheel dents nothing
    const bool chassisA = categoryOf(a) == category::chassis;
    const bool chassisB = categoryOf(b) == category::chassis;
    if (!chassisA && !chassisB) return;
    const int carA = carOfGeom(a);
    const int carB = carOfGeom(b);
    const glm::dvec3 normal = toGlm(c.normal);
    const glm::dvec3 relative = pointVelocity(b, c.pos) - pointVelocity(a, c.pos);
    const double closing = glm::dot(relative, normal);
    const double slide = glm::length(relative - closing * normal);
    // Perfectly inelastic impulse of the pair; static geometry has infinite mass.
    const double massA = carA >= 0 ? cars[static_cast<size_t>(carA)].totalMass : 0.0;
    const double massB = carB >= 0 ? cars[static_cast<size_t>(carB)].totalMass : 0.0;
    const double reduced = carA < 0 ? massB : carB < 0 ? massA : massA * massB / (massA + massB);
    const glm::dvec3 point = toGlm(c.pos);
    if (chassisA) candidates.push_back({carA, carB, point, normal, closing, reduced, slide});
    if (chassisB) candidates.push_back({carB, carA, point, -normal, closing, reduced, slide});
  }

  // kg, the car's mass as its contact with a wall feels it along the push: less than its mass when
  // the push does not point through the centre of mass, since part of it turns the car instead
  // (crash reconstruction's effective mass of an eccentric impact), so a corner clipped at a glance
  // crushes by what its normal speed really brings. At the closing-weighted centre of the contact
  // points, so a full-width hit is central however the collider spread its points. Known limit:
  // car-to-car hits keep the two cars' reduced mass (the scripted crashes and the benchmark's pile
  // were measured with it).
  double effectiveMass(int car, const PairPush& push) const {
    const glm::dvec3 centre = push.pointSum / push.weight, normal = glm::normalize(push.normalSum);
    return 1.0 / inverseMassAlong(cars[size_t(car)], centre, normal);
  }

  // 1/kg: how readily the car's point moves along the normal under a push there, its mass and its
  // chassis' turning together (n·(1/m + (r×n)·I⁻¹·(r×n))): the effective mass of crash reconstruction's
  // eccentric impacts, so a corner clipped at a glance crushes as the energy it really takes.
  static double inverseMassAlong(const Vehicle& v, const glm::dvec3& point, const glm::dvec3& normal) {
    dBodyID chassis = v.chassis.get();
    const glm::dvec3 lever = glm::cross(point - toGlm(dBodyGetPosition(chassis)), normal);
    dVector3 local;
    dBodyVectorFromWorld(chassis, lever.x, lever.y, lever.z, local);
    dMass mass;
    dBodyGetMass(chassis, &mass);
    const glm::dmat3 inertia(mass.I[0], mass.I[4], mass.I[8], mass.I[1], mass.I[5], mass.I[9], mass.I[2], mass.I[6], mass.I[10]);
    const glm::dvec3 w(local[0], local[1], local[2]);
    return 1.0 / v.totalMass + glm::dot(w, glm::inverse(inertia) * w);
  }

  // Every chassis contact of this step, pair by pair: the pair's closing kinetic energy (beyond the
  // elastic part) goes into crush, split between two cars by their zones' compliance, all of it
  // into the car's zone against a wall. Runs on every step's contacts, not only on reported impacts,
  // so the crush does not depend on the events' cooldown.
  void crushFromContacts() {
    const size_t pairs = cars.size() * (cars.size() + 1);
    pairSides.assign(pairs, PairSide{});
    pairClosing.assign(pairs, 0.0);
    pairPush.assign(pairs, PairPush{});
    scrapeFromContacts(pairs);
    for (const ImpactCandidate& c : candidates) {
      PairSide& side = pairSides[pairKey(c.car, c.other)];
      side.seen = true;
      // Weighted by closing speed: faces that only slide past each other (a block's flank grazing
      // the next block in an offset crash) push nothing and do not decide the zone.
      side.pushSum += std::max(0.0, c.closingSpeed) * worldToLocalVector(cars[size_t(c.car)], c.normal);
      if (c.closingSpeed > 0.0) {
        PairPush& push = pairPush[pairKey(c.car, c.other)];
        push.pointSum += c.closingSpeed * c.point;
        push.normalSum += c.closingSpeed * c.normal;
        push.weight += c.closingSpeed;
      }
      pairClosing[pairKey(c.car, c.other)] = std::max(pairClosing[pairKey(c.car, c.other)], c.closingSpeed);
    }
    for (PairSide& side : pairSides)
      if (side.seen && glm::length(side.pushSum) > 0.0) side.zone = zoneOfPush(side.pushSum), side.patch.zone = side.zone.value_or(Zone::Front);
    for (const ImpactCandidate& c : candidates) {
      PairSide& side = pairSides[pairKey(c.car, c.other)];
      if (!side.zone || !(c.closingSpeed > 0.0)) continue;
      if (zoneOfPush(worldToLocalVector(cars[size_t(c.car)], c.normal)) != side.zone) continue;  // a grazing flank
      const glm::dvec3 p = worldToLocalPoint(cars[size_t(c.car)], c.point);
      const double u = lateralOf(*side.zone, p), w = acrossOf(*side.zone, p);
      CrushPatch& patch = side.patch;
      if (!side.placed) patch.low = patch.high = u, patch.hitLow = patch.hitHigh = w, side.placed = true;
      patch.low = std::min(patch.low, u), patch.high = std::max(patch.high, u);
      patch.hitLow = std::min(patch.hitLow, w), patch.hitHigh = std::max(patch.hitHigh, w);
    }
    for (int car = 0; car < int(cars.size()); ++car) {
      for (int other = -1; other < int(cars.size()); ++other) {
        if (other >= 0 && other <= car) continue;  // each pair of cars once, from its lower index
        const size_t key = pairKey(car, other);
        const size_t back = other >= 0 ? pairKey(other, car) : key;
        const PairSide& mine = pairSides[key];
        const PairSide& theirs = pairSides[back];
        const bool mineHit = mine.placed, theirsHit = other >= 0 && theirs.placed;
        if (!mineHit && !theirsHit) continue;
        Vehicle& a = cars[size_t(car)];
        const double closing = std::max(pairClosing[key], other >= 0 ? pairClosing[back] : 0.0);
        const double reduced = other < 0 ? effectiveMass(car, pairPush[key])
                                         : a.totalMass * cars[size_t(other)].totalMass / (a.totalMass + cars[size_t(other)].totalMass);
        double elastic = a.settings.crash.elasticSpeed;
        if (other >= 0) elastic = std::max(elastic, cars[size_t(other)].settings.crash.elasticSpeed);
        if (!(closing > elastic)) continue;
        const double energy = 0.5 * reduced * (closing * closing - elastic * elastic);
        if (mineHit && theirsHit) {
          Vehicle& b = cars[size_t(other)];
          const auto [ea, eb] = splitEnergy(a.settings.crash, a.damage.zone(mine.patch.zone), mine.patch, b.settings.crash,
                                            b.damage.zone(theirs.patch.zone), theirs.patch, energy);
          crush(a, mine.patch, ea);
          crush(b, theirs.patch, eb);
          crushCaused[size_t(other)] += ea;
          crushCaused[size_t(car)] += eb;
        } else if (mineHit) {
          crush(a, mine.patch, energy);
          if (other >= 0) crushCaused[size_t(other)] += energy;
        } else {
          crush(cars[size_t(other)], theirs.patch, energy);
          crushCaused[size_t(car)] += energy;
        }
      }
    }
  }

  static constexpr double kScrapeBand = 0.08;     // m, height of the scraped strip
  static constexpr double kMaxStrokeWidth = 0.30;  // m: contacts spread wider are a crush, not a scrape
  static constexpr double kStrokeReach = 1.0;      // m along the face a slide may jump and still draw its stroke on
  static constexpr double kMinStrokeLength = 0.5;  // m

  // Bodywork sliding along a wall or another car scrapes its paint off: a band of kScrapeBand along
  // the track the contact slides, once per pair and step (however many points the collider found),
  // drawn on the car as a stroke where the contacts lie.
  void scrapeFromContacts(size_t pairs) {
    constexpr double kMinSlide = 0.5;  // m/s: slower is rubbing, not scraping
    pairSlide.assign(pairs, 0.0);
    for (const ImpactCandidate& c : candidates) {
      double& slide = pairSlide[pairKey(c.car, c.other)];
      slide = std::max(slide, c.slideSpeed);
    }
    for (size_t car = 0; car < cars.size(); ++car)
      for (int other = -1; other < int(cars.size()); ++other) {
        if (const double slide = pairSlide[pairKey(int(car), other)]; slide > kMinSlide) {
          cars[car].damage.scrapedArea += kScrapeBand * slide * stepSeconds;
          strokeFromContacts(int(car), other);
        }
      }
  }

  // This step's contacts of a sliding pair on the car, on the face of the zone the first of them
  // pushes: a track along the face through their mean height, over their extent along it (at
  // least kMinStrokeLength: the collider's points sit on the box's edges, the skin's contact patch
  // is wider), lengthening a stroke of that face within reach or starting one.
  void strokeFromContacts(int car, int other) {
    Vehicle& v = cars[size_t(car)];
    std::optional<Zone> zone;
    double low = INFINITY, high = -INFINITY, acrossLow = INFINITY, acrossHigh = -INFINITY;
    glm::dvec3 sum(0.0);
    int count = 0;
    for (const ImpactCandidate& c : candidates) {
      if (c.car != car || c.other != other) continue;
      const std::optional<Zone> pushed = zoneOfPush(worldToLocalVector(v, c.normal));
      if (!pushed || (zone && *pushed != *zone)) continue;
      zone = pushed;
      const glm::dvec3 p = worldToLocalPoint(v, c.point);
      low = std::min(low, lateralOf(*zone, p)), high = std::max(high, lateralOf(*zone, p));
      acrossLow = std::min(acrossLow, acrossOf(*zone, p)), acrossHigh = std::max(acrossHigh, acrossOf(*zone, p));
      sum += p, ++count;
    }
    if (!zone) return;
    const double middle = 0.5 * (low + high), half = std::max(0.5 * (high - low), 0.5 * kMinStrokeLength);
    const glm::dvec3 centre = sum / double(count);
    const double width = std::clamp(acrossHigh - acrossLow + kScrapeBand, kScrapeBand, kMaxStrokeWidth);
    DamageState& d = v.damage;
    for (int i = 0; i < d.strokeCount; ++i) {
      ScrapeStroke& stroke = d.strokes[size_t(i)];
      const glm::dvec3 from = toVec(stroke.from), to = toVec(stroke.to);
      const double strokeLow = lateralOf(*zone, from), strokeHigh = lateralOf(*zone, to);
      if (stroke.zone != *zone || middle - half > strokeHigh + kStrokeReach || middle + half < strokeLow - kStrokeReach ||
          std::abs(acrossOf(*zone, 0.5 * (from + to)) - acrossOf(*zone, centre)) > kStrokeReach * 0.3)
        continue;
      if (middle - half < strokeLow) stroke.from = toArray(atLateral(*zone, from, middle - half));
      if (middle + half > strokeHigh) stroke.to = toArray(atLateral(*zone, to, middle + half));
      stroke.width = std::max(stroke.width, width);
      return;
    }
    if (d.strokeCount >= kMaxScrapeStrokes) return;
    d.strokes[size_t(d.strokeCount++)] = {*zone, toArray(atLateral(*zone, centre, middle - half)),
                                          toArray(atLateral(*zone, centre, middle + half)), width};
  }

  static void crush(Vehicle& v, const CrushPatch& patch, double energy) {
    if (absorb(v.settings.crash, v.damage.zone(patch.zone), patch, energy)) ++v.damage.revision;
  }

  // The pair's impulse (its fastest closing speed times its reduced mass) is shared by the points it
  // reported in this step in proportion to their closing speeds, so the sum over a crash depends
  // neither on how many points the collider happened to find nor on flanks that only slide.
  // Reads pairClosing, which crushFromContacts filled from this step's candidates.
  void emitImpacts() {
    const size_t pairs = cars.size() * (cars.size() + 1);
    pairClosingSum.assign(pairs, 0.0);
    pairReports.assign(pairs, 0);
    for (const ImpactCandidate& c : candidates) pairClosingSum[pairKey(c.car, c.other)] += std::max(0.0, c.closingSpeed);
    for (ImpactCandidate& c : candidates) {
      const size_t key = pairKey(c.car, c.other);
      const double share = pairClosingSum[key] > 0.0 ? std::max(0.0, c.closingSpeed) / pairClosingSum[key] : 0.0;
      c.impulse = pairClosing[key] * c.reducedMass * share;
      const bool cooled = lastReport[key] == kNever || steps - lastReport[key] >= cooldownSteps;
      if (std::isfinite(c.impulse) && c.impulse >= settings.minEventImpulse && cooled) pairReports[key] = 1;
    }
    for (const ImpactCandidate& c : candidates) {
      const size_t key = pairKey(c.car, c.other);
      if (!pairReports[key] || !(c.impulse >= settings.minEventImpulse)) continue;
      const Vehicle& v = cars[static_cast<size_t>(c.car)];
      ImpactEvent e;
      e.car = c.car;
      e.other = c.other;
      e.worldPoint = c.point;
      e.worldNormal = c.normal;
      e.localPoint = worldToLocalPoint(v, c.point);
      e.localNormal = worldToLocalVector(v, c.normal);
      e.impulse = c.impulse;
      e.relativeSpeed = c.closingSpeed;
      e.step = steps;
      impacts.push_back(e);
    }
    for (size_t key = 0; key < pairs; ++key)
      if (pairReports[key]) lastReport[key] = steps;
    candidates.clear();
  }

  // A car with a non-finite or absurd value goes back to its last sane pose at rest; the bad
  // values never reach the other cars or the next step.
  void recoverBlownUpCars() {
    for (Vehicle& v : cars) {
      if (isSane(v)) continue;
      restoreSanePose(v);
      ++nanResets;
    }
  }

  void step() {
    recoverBlownUpCars();  // values set from outside since the last step
    for (Vehicle& v : cars) driveVehicle(v, stepSeconds);
    dSpaceCollide(carSpace.get(), this, &nearCallback);
    dSpaceCollide2(reinterpret_cast<dGeomID>(carSpace.get()), reinterpret_cast<dGeomID>(staticSpace.get()), this, &nearCallback);
    ++steps;
    crushFromContacts();
    emitImpacts();
    dRandSetSeed(randomSeed);
    dWorldQuickStep(world.get(), stepSeconds);
    randomSeed = dRandGetSeed();
    dJointGroupEmpty(contacts.get());
    for (size_t car = 0; car < cars.size(); ++car) {
      Vehicle& v = cars[car];
      const PartChanges changed = followDamage(v);
      for (const PartSettings& part : v.settings.parts) {
        if (changed.loose & partBit(part.kind)) debris.hang(v, int(car), part);
        if ((changed.torn & partBit(part.kind)) && !debris.release(int(car), part.kind)) debris.tearOff(v, int(car), part);
      }
      ageDebris(v, stepSeconds);
    }
    for (const auto& [car, kind] : debris.breakOverloadedHinges(cars)) {
      DamageState& d = cars[size_t(car)].damage;
      d.hangingPartMask &= ~partBit(kind);
      d.detachedPartMask |= partBit(kind);
      d.detachedParts = std::popcount(d.detachedPartMask);
      ++d.revision;
    }
    debris.age(stepSeconds, cars);
    debris.clearBlownUp();
    recoverBlownUpCars();
    for (Vehicle& v : cars) rememberSanePose(v);
  }
};

World::World(const WorldSettings& settings) {
  validate(settings);
  impl_ = std::make_unique<Impl>(settings);
}

World::~World() = default;

void World::addWall(const StaticBox& box) {
  const Check require{"World::addWall"};
  require(finite(box.centre) && finite(box.halfExtents) && std::isfinite(box.heading), "values must be finite");
  require(box.halfExtents.x > 0 && box.halfExtents.y > 0 && box.halfExtents.z > 0, "halfExtents must be > 0");
  dGeomID g = dCreateBox(impl_->staticSpace.get(), 2 * box.halfExtents.x, 2 * box.halfExtents.y, 2 * box.halfExtents.z);
  dGeomSetPosition(g, box.centre.x, box.centre.y, box.centre.z);
  dMatrix3 r;
  dRFromAxisAndAngle(r, 0, 1, 0, box.heading);
  dGeomSetRotation(g, r);
  dGeomSetCategoryBits(g, category::wall);
  dGeomSetCollideBits(g, category::chassis | category::wheel | category::debris | category::flung);
  dGeomSetData(g, geomTag(-1));
}

int World::addCar(const VehicleSettings& settings, glm::dvec3 groundPosition, double heading) {
  Impl& m = *impl_;
  const int index = static_cast<int>(m.cars.size());
  Vehicle v = makeVehicle(m.world.get(), m.carSpace.get(), settings, index, m.settings.gravity, m.stepSeconds);
  placeVehicle(v, m.restPose(v, groundPosition, heading));
  // Re-lay the per-pair report table for one more car (and one more possible "other").
  const size_t oldStride = m.cars.size() + 1;
  std::vector<uint64_t> table((m.cars.size() + 1) * (oldStride + 1), kNever);
  for (size_t car = 0; car < m.cars.size(); ++car)
    for (size_t other = 0; other < oldStride; ++other) table[car * (oldStride + 1) + other] = m.lastReport[car * oldStride + other];
  m.lastReport = std::move(table);
  m.cars.push_back(std::move(v));
  m.crushCaused.push_back(0.0);
  return index;
}

int World::carCount() const { return static_cast<int>(impl_->cars.size()); }

void World::setInput(int car, const VehicleInput& input) {
  VehicleInput& in = impl_->checked(car).input;
  in.throttle = pedal(input.throttle);
  in.brake = pedal(input.brake);
  in.steer = std::isfinite(input.steer) ? std::clamp(input.steer, -1.0, 1.0) : 0.0;
  in.handbrake = input.handbrake;
}

void World::resetCar(int car, glm::dvec3 groundPosition, double heading) {
  Vehicle& v = impl_->checked(car);
  placeVehicle(v, impl_->restPose(v, groundPosition, heading));
}

void World::setCarPose(int car, const Pose& chassis) {
  Vehicle& v = impl_->checked(car);
  const glm::dquat& q = chassis.rotation;
  const double norm = glm::length(q);
  const Check require{"World::setCarPose"};
  require(finite(chassis.position) && std::isfinite(norm) && norm > 1e-9, "pose must be finite with a non-zero rotation");
  placeVehicle(v, chassis);
}

void World::setCarSpeed(int car, double forwardSpeed) {
  Vehicle& v = impl_->checked(car);
  const Check require{"World::setCarSpeed"};
  require(std::isfinite(forwardSpeed), "speed must be finite");
  setVehicleSpeed(v, forwardSpeed);
}

void World::step() { impl_->step(); }

double World::stepSeconds() const { return impl_->stepSeconds; }

uint64_t World::stepCount() const { return impl_->steps; }

std::vector<ImpactEvent> World::takeImpacts() { return std::exchange(impl_->impacts, {}); }

VehicleState World::car(int index) const { return vehicleState(impl_->checked(index)); }

const VehicleSettings& World::carSettings(int index) const { return impl_->checked(index).settings; }

int World::nanResets() const { return impl_->nanResets; }

const DamageState& World::damage(int car) const { return impl_->checked(car).damage; }

double World::crushEnergyCaused(int car) const {
  impl_->checked(car);
  return impl_->crushCaused[size_t(car)];
}

void World::setDamage(int car, const DamageState& damage) {
  Vehicle& v = impl_->checked(car);
  const uint32_t revision = v.damage.revision;
  v.damage = damage;
  v.damage.revision = revision + 1;
  followDamage(v);
}

void World::repairCar(int car) {
  Vehicle& v = impl_->checked(car);
  const uint32_t revision = v.damage.revision;
  v.damage = undamaged(v.settings);
  v.damage.revision = revision + 1;
  followDamage(v);
  reattachWheels(v);
  impl_->debris.clearCar(car);
}

std::vector<PartDebris> World::debris() const { return impl_->debris.pieces(); }

std::string World::stateHash() const {
  // FNV-1a, 64 bit, over the raw bytes of the doubles: bit-identical states hash identically.
  uint64_t hash = 14695981039346656037ull;
  const auto mixBytes = [&hash](const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      hash ^= bytes[i];
      hash *= 1099511628211ull;
    }
  };
  const auto mix = [&mixBytes](const dReal* values, int count) { mixBytes(values, size_t(count) * sizeof(dReal)); };
  const auto mixBody = [&mix](dBodyID b) {
    mix(dBodyGetPosition(b), 3);
    mix(dBodyGetQuaternion(b), 4);
    mix(dBodyGetLinearVel(b), 3);
    mix(dBodyGetAngularVel(b), 3);
  };
  for (const Vehicle& v : impl_->cars) {
    for (int i = 0; i < kBodies; ++i) mixBody(v.body(i));
    for (const ZoneCrush& zone : v.damage.zones) mix(zone.depth.data(), kCrushBins);
    mixBytes(&v.damage.detachedPartMask, sizeof v.damage.detachedPartMask);
    // Scraped paint is the one damage not drawn from the crush, the bodies and the parts (glass and
    // hanging parts are): a car with none hashes as its motion and crush alone.
    if (v.damage.scrapedArea > 0.0) mixBytes(&v.damage.scrapedArea, sizeof v.damage.scrapedArea);
    // Where it was scraped, field by field (a stroke has padding); none mixes nothing.
    for (int i = 0; i < v.damage.strokeCount; ++i) {
      const ScrapeStroke& stroke = v.damage.strokes[size_t(i)];
      const int zone = int(stroke.zone);
      mixBytes(&zone, sizeof zone);
      mixBytes(stroke.from.data(), sizeof stroke.from);
      mixBytes(stroke.to.data(), sizeof stroke.to);
      mixBytes(&stroke.width, sizeof stroke.width);
    }
  }
  for (dBodyID piece : impl_->debris.bodies()) mixBody(piece);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

void World::debugCorruptCar(int car) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  dBodySetLinearVel(impl_->checked(car).chassis.get(), nan, nan, nan);
}

void World::debugScrape(int car, double area) { impl_->checked(car).damage.scrapedArea += area; }

}  // namespace crumple::physics
