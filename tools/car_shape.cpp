#include "car_shape.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace crumple::tools {

namespace {

constexpr std::array<const char*, kCarNodes> carNodeNames() {
  std::array<const char*, kCarNodes> names{"body"};
  for (vocab::PartKind part : vocab::kPartNames.all()) names[partNode(part)] = vocab::kPartNames[part];
  for (vocab::Wheel wheel : vocab::kWheelNames.all()) names[wheelNode(wheel)] = vocab::kWheelNames[wheel];
  return names;
}

}  // namespace

const std::array<const char*, kCarNodes> kCarNodeNames = carNodeNames();

namespace {

// ---- Side view and plan of each style -----------------------------------------------------------

// Heights are car-local y (the ground is at -0.75), lengths car-local z.
struct StyleProfile {
  float frontZ = 2.12f;           // nose of the body rings; the front face bulges kEndBulge beyond
  float rearZ = -2.05f;
  float floorY = -0.58f;          // underside between the bumpers: 0.17 m ground clearance
  float frontFloorY = -0.47f;     // bumper bottoms at the very ends
  float rearFloorY = -0.45f;
  float bonnetFrontY = 0.14f;     // top of the lower body at the nose
  float screenBaseZ = 1.05f;      // windscreen meets the bonnet
  float screenBaseY = 0.27f;
  float screenTopZ = 0.15f;       // windscreen meets the roof
  float roofY = 0.70f;            // 1.45 m above the ground
  float roofRearZ = -1.15f;       // roof ends, the rear window (or hatch, or cab back) begins
  float rearBaseZ = -2.00f;       // ... and meets the rear deck
  float beltRearY = 0.31f;        // top of the lower body at rearBaseZ (the belt line rises rearwards)
  float tailY = 0.29f;            // ... at the very rear
  float roofHalfWidth = 0.58f;
  float sideGlassRearZ = -0.98f;  // C-pillar
  float bootCutZ = -1.15f;        // front edge of the boot lid or tailgate on the top
};

StyleProfile profileFor(BodyStyle style) {
  StyleProfile p;
  switch (style) {
    case BodyStyle::Hatchback: break;
    case BodyStyle::Sedan:
      p.roofY = 0.69f;
      p.roofRearZ = -0.80f;
      p.rearBaseZ = -1.55f;
      p.beltRearY = 0.32f;
      p.tailY = 0.27f;
      p.sideGlassRearZ = -1.10f;
      p.bootCutZ = -1.58f;
      break;
    case BodyStyle::Pickup:  // crew cab, the bed under a flat tonneau cover
      p.floorY = -0.53f;
      p.bonnetFrontY = 0.20f;
      p.screenBaseZ = 1.10f;
      p.screenBaseY = 0.33f;
      p.screenTopZ = 0.32f;
      p.roofY = 0.72f;
      p.roofRearZ = -0.52f;
      p.rearBaseZ = -0.64f;
      p.beltRearY = 0.35f;
      p.tailY = 0.33f;
      p.roofHalfWidth = 0.62f;
      p.sideGlassRearZ = -0.46f;
      p.bootCutZ = -1.98f;
      break;
  }
  return p;
}

// Cross-section constants shared by the styles, m.
constexpr float kHalfWidth = 0.895f;       // widest point of the body sides
constexpr float kSealX = 0.765f;           // where the glasshouse (or bonnet) meets the shoulder
constexpr float kWellInnerX = 0.60f;       // inner wall of the wheel wells
constexpr float kBumperLineY = 0.02f;      // the side crease, which is the bumpers' top edge at the ends
constexpr float kGap = 0.012f;             // panel gaps and seals: one row of dark triangles
constexpr float kEndBulge = 0.04f;         // the front and rear faces bulge out this far in the middle
constexpr float kArchClearance = 0.065f;   // arch radius = tyre radius + this
constexpr float kCabinSideExponent = 2.5f; // superellipse of the glasshouse side: 2 would be round
constexpr float kStripeOuterX = 0.24f;     // twin stripes over bonnet, roof and boot, from x = 0.08 to 0.24
constexpr float kStripeInnerX = 0.08f;

// Door and bumper cut lines along z (the styles share doors and wheelbase).
constexpr float kFrontDoorZ = 0.86f;
constexpr float kBPillarZ = -0.02f;
constexpr float kRearDoorZ = -0.82f;
constexpr float kFrontBumperZ = 1.78f;
constexpr float kRearBumperZ = -1.73f;

// Pieces of the right half of a cross-section, from the bottom centre line to the top centre line.
enum class Piece { Underside, WellWall, WellTop, LowerSide, Crease, UpperSide, Shoulder, Seal, Glass, Roof, Stripe, Centre };
constexpr int kPieceCount = 12;

// Nominal length of each piece, m, which shares out the points of a ring; 0 for one-row pieces.
constexpr std::array<float, kPieceCount> kPieceLength{0.60f, 0.0f, 0.27f, 0.45f, 0.0f, 0.20f,
                                                      0.16f, 0.0f, 0.45f, 0.34f, 0.16f, 0.08f};

float smoothstep(float edge0, float edge1, float x) {
  const float t = glm::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Everything the cross-section at one z depends on.
struct Section {
  float z = 0.0f;
  float floor = 0.0f;  // underside y
  float arch = 0.0f;   // wheel-well ceiling y (= floor away from the wheels)
  float deck = 0.0f;   // top of the lower body: bonnet, belt line, boot
  float cabin = 0.0f;  // glasshouse height above the deck (0 over bonnet and boot)
  float taper = 1.0f;  // plan-view rounding of the corners: x scale
};

class Shape {
 public:
  Shape(BodyStyle style, const WheelLayout& wheels) : p_(profileFor(style)), wheels_(wheels) {}

  const StyleProfile& profile() const { return p_; }

  float deck(float z) const {
    if (z >= p_.screenBaseZ) {
      const float u = (z - p_.screenBaseZ) / (p_.frontZ - p_.screenBaseZ);
      return glm::mix(p_.screenBaseY, p_.bonnetFrontY, u * u);
    }
    if (z >= p_.rearBaseZ) return glm::mix(p_.beltRearY, p_.screenBaseY, (z - p_.rearBaseZ) / (p_.screenBaseZ - p_.rearBaseZ));
    const float u = (p_.rearBaseZ - z) / (p_.rearBaseZ - p_.rearZ);
    return glm::mix(p_.beltRearY, p_.tailY, u * u);
  }

  // Top of the glasshouse: quarter-sine ramps leave a crease where the glass meets bonnet and deck
  // and blend smoothly into the roof.
  float roof(float z) const {
    const float d = deck(z);
    if (z > p_.screenBaseZ || z < p_.rearBaseZ) return d;
    if (z > p_.screenTopZ) {
      const float t = (p_.screenBaseZ - z) / (p_.screenBaseZ - p_.screenTopZ);
      return glm::mix(d, p_.roofY, std::sin(t * glm::half_pi<float>()));
    }
    const float roofRearY = p_.roofY - 0.02f;
    if (z >= p_.roofRearZ) return glm::mix(roofRearY, p_.roofY, (z - p_.roofRearZ) / (p_.screenTopZ - p_.roofRearZ));
    const float t = (z - p_.rearBaseZ) / (p_.roofRearZ - p_.rearBaseZ);
    return glm::mix(d, roofRearY, std::sin(t * glm::half_pi<float>()));
  }

  Section section(float z) const {
    Section s;
    s.z = z;
    s.floor = p_.floorY;
    constexpr float kFrontRise = 1.75f, kRearRise = -1.72f;  // the underside curves up to the bumpers from here
    const auto quarterCircle = [](float u) { return 1.0f - std::sqrt(std::max(0.0f, 1.0f - u * u)); };
    if (z > kFrontRise) s.floor = glm::mix(p_.floorY, p_.frontFloorY, quarterCircle((z - kFrontRise) / (p_.frontZ - kFrontRise)));
    if (z < kRearRise) s.floor = glm::mix(p_.floorY, p_.rearFloorY, quarterCircle((kRearRise - z) / (kRearRise - p_.rearZ)));
    s.arch = s.floor;
    const float archRadius = wheels_.radius + kArchClearance;
    for (float wheelZ : {wheels_.frontZ, wheels_.rearZ}) {
      const float d = z - wheelZ;
      if (std::abs(d) < archRadius) {
        const float y = wheels_.centreY + std::sqrt(archRadius * archRadius - d * d);
        s.arch = std::max(s.arch, std::min(y, kBumperLineY - 0.015f));
      }
    }
    s.deck = deck(z);
    s.cabin = roof(z) - s.deck;
    constexpr float kFrontTaper = 1.62f, kRearTaper = -1.68f;
    if (z > kFrontTaper) s.taper = 1.0f - 0.20f * quarterCircle((z - kFrontTaper) / (p_.frontZ - kFrontTaper));
    if (z < kRearTaper) s.taper = 1.0f - 0.14f * quarterCircle((kRearTaper - z) / (kRearTaper - p_.rearZ));
    return s;
  }

  // The body side between sill and shoulder: tucked under at the bottom, leaning in above the crease.
  static float sideX(float y, const Section& s) {
    const float tuck = glm::clamp((-0.30f - y) / 0.28f, 0.0f, 1.0f);
    const float lean = glm::clamp((y - kBumperLineY) / std::max(0.02f, s.deck - 0.10f - kBumperLineY), 0.0f, 1.0f);
    return kHalfWidth - 0.06f * tuck * tuck - 0.025f * lean * lean;
  }

  // A point of a piece at t in [0, 1], before the plan taper; lift is how much of the cabin height
  // raises it (pieces from Seal on), the bonnet and roof crown on top.
  glm::vec2 piecePoint(Piece piece, float t, const Section& s) const {
    const float shoulderY = s.deck - 0.10f;
    float x = 0.0f, y = 0.0f, lift = -1.0f;
    switch (piece) {
      case Piece::Underside: return {glm::mix(0.0f, kWellInnerX, t), s.floor};
      case Piece::WellWall: return {kWellInnerX, glm::mix(s.floor, s.arch, t)};
      case Piece::WellTop: return {glm::mix(kWellInnerX, sideX(s.arch, s), t), s.arch};
      case Piece::LowerSide: y = glm::mix(s.arch, kBumperLineY, t); return {sideX(y, s), y};
      case Piece::Crease: y = kBumperLineY + kGap * t; return {sideX(y, s), y};
      case Piece::UpperSide: y = glm::mix(kBumperLineY + kGap, shoulderY, t); return {sideX(y, s), y};
      case Piece::Shoulder: {
        const float a = t * glm::half_pi<float>();
        return {kSealX + (sideX(shoulderY, s) - kSealX) * std::cos(a), shoulderY + 0.10f * std::sin(a)};
      }
      case Piece::Seal: x = kSealX - kGap * t; lift = 0.0f; break;
      case Piece::Glass: {
        const float a = t * glm::half_pi<float>();
        const float exponent = 2.0f / kCabinSideExponent;
        x = p_.roofHalfWidth + (kSealX - kGap - p_.roofHalfWidth) * std::pow(std::cos(a), exponent);
        lift = std::pow(std::sin(a), exponent);
        break;
      }
      case Piece::Roof: x = glm::mix(p_.roofHalfWidth, kStripeOuterX, t); lift = 1.0f; break;
      case Piece::Stripe: x = glm::mix(kStripeOuterX, kStripeInnerX, t); lift = 1.0f; break;
      case Piece::Centre: x = glm::mix(kStripeInnerX, 0.0f, t); lift = 1.0f; break;
    }
    const float crown = 0.03f * (1.0f - (x / kSealX) * (x / kSealX));
    return {x, s.deck + s.cabin * lift + crown};
  }

  const WheelLayout& wheels() const { return wheels_; }

 private:
  StyleProfile p_;
  WheelLayout wheels_;
};

// ---- The body grid: rings along z, closed by two bulging end faces --------------------------------

enum class End { None, Front, Rear };

struct Ring {
  float z = 0.0f;      // body rings: their z; end-face rings: the end's z (the bulge is added)
  float scale = 1.0f;  // end-face rings shrink the end outline towards its centre
  End end = End::None;
};

// Segment counts per piece and the piece of each segment of the half outline.
struct Outline {
  std::vector<Piece> pieceOf;   // per segment
  std::vector<float> tOf;       // per point (segments + 1): t within its piece
  std::vector<Piece> pointPiece;
  int segments() const { return static_cast<int>(pieceOf.size()); }
};

Outline outlineFor(float spacing) {
  Outline o;
  for (int p = 0; p < kPieceCount; ++p) {
    const int n = kPieceLength[p] > 0.0f ? std::max(1, static_cast<int>(std::lround(kPieceLength[p] / spacing))) : 1;
    for (int i = 0; i < n; ++i) {
      o.pieceOf.push_back(static_cast<Piece>(p));
      o.pointPiece.push_back(static_cast<Piece>(p));
      o.tOf.push_back(static_cast<float>(i) / static_cast<float>(n));
    }
  }
  o.pointPiece.push_back(Piece::Centre);
  o.tOf.push_back(1.0f);
  return o;
}

// Ring z positions: every cut line and crease is a ring (the gaps are a pair of rings kGap apart),
// and between them rings are spread evenly by arc length along the roof line, so the steep glass
// gets as many rings per metre of surface as the flat roof.
std::vector<float> bodyRingZ(const Shape& shape, float spacing) {
  const StyleProfile& p = shape.profile();
  const WheelLayout& w = shape.wheels();
  const float archRadius = w.radius + kArchClearance;
  std::vector<float> stations{p.rearZ, p.frontZ, p.screenBaseZ, p.screenTopZ, p.roofRearZ, p.rearBaseZ,
                              w.frontZ - archRadius, w.frontZ + archRadius, w.rearZ - archRadius, w.rearZ + archRadius};
  const float hoodCut = p.screenBaseZ + 0.03f;
  for (float cut : {kFrontDoorZ, kBPillarZ, kRearDoorZ, kFrontBumperZ, kRearBumperZ, hoodCut, p.bootCutZ}) {
    stations.push_back(cut - 0.5f * kGap);
    stations.push_back(cut + 0.5f * kGap);
  }
  std::sort(stations.begin(), stations.end());
  stations.erase(std::unique(stations.begin(), stations.end(), [](float a, float b) { return b - a < 1e-3f; }), stations.end());

  std::vector<float> rings{stations.front()};
  constexpr int kSteps = 64;
  for (size_t k = 0; k + 1 < stations.size(); ++k) {
    const float a = stations[k], b = stations[k + 1];
    std::array<float, kSteps + 1> length{};
    for (int i = 1; i <= kSteps; ++i) {
      const float z0 = glm::mix(a, b, float(i - 1) / kSteps), z1 = glm::mix(a, b, float(i) / kSteps);
      length[i] = length[i - 1] + std::hypot(z1 - z0, shape.roof(z1) - shape.roof(z0));
    }
    const int n = std::max(1, static_cast<int>(std::lround(length[kSteps] / spacing)));
    for (int r = 1; r <= n; ++r) {
      const float target = length[kSteps] * float(r) / float(n);
      int i = 1;
      while (i < kSteps && length[i] < target) ++i;
      const float f = (target - length[i - 1]) / std::max(1e-9f, length[i] - length[i - 1]);
      rings.push_back(glm::mix(a, b, (float(i - 1) + f) / kSteps));
    }
  }
  return rings;
}

struct Grid {
  Outline outline;
  std::vector<Ring> rings;
  uint32_t ringVertices() const { return 2u * static_cast<uint32_t>(outline.segments()) + 1u; }
  size_t vertexCount() const { return 2 + rings.size() * ringVertices(); }
};

Grid gridFor(const Shape& shape, float spacing) {
  Grid grid;
  grid.outline = outlineFor(spacing);
  const std::vector<float> body = bodyRingZ(shape, spacing);
  // End faces about 0.55 m tall: as many rings from rim to centre as half that over the spacing.
  const int endRings = std::max(1, static_cast<int>(std::lround(0.28f / spacing)) - 1);
  for (int i = 1; i <= endRings; ++i) grid.rings.push_back({body.front(), float(i) / float(endRings + 1), End::Rear});
  for (float z : body) grid.rings.push_back({z, 1.0f, End::None});
  for (int i = endRings; i >= 1; --i) grid.rings.push_back({body.back(), float(i) / float(endRings + 1), End::Front});
  return grid;
}

// Grid vertex j of a ring: j in [0, 2 * segments], running from the bottom centre up the +X side,
// over the top and down the -X side; the last is the seam duplicate of the first.
glm::vec3 gridPoint(const Shape& shape, const Grid& grid, const Ring& ring, uint32_t j) {
  const int segments = grid.outline.segments();
  const bool mirrored = static_cast<int>(j) > segments;
  const int k = mirrored ? 2 * segments - static_cast<int>(j) : static_cast<int>(j);
  const Section s = shape.section(ring.z);
  glm::vec2 xy = shape.piecePoint(grid.outline.pointPiece[k], grid.outline.tOf[k], s);
  xy.x *= s.taper;
  float z = ring.z;
  if (ring.end != End::None) {
    const glm::vec2 centre(0.0f, 0.5f * (s.floor + s.deck));
    xy = centre + (xy - centre) * ring.scale;
    z += (ring.end == End::Front ? 1.0f : -1.0f) * kEndBulge * (1.0f - ring.scale * ring.scale);
  }
  return {mirrored ? -xy.x : xy.x, xy.y, z};
}

// ---- Which part and material each piece of surface belongs to -------------------------------------

enum class Part { Body, FrontBumper, RearBumper, Hood, Boot, DoorFL, DoorFR, DoorRL, DoorRR };
constexpr int kPartCount = 9;

struct Region {
  Part part = Part::Body;
  CarMaterial material = CarMaterial::Paint;
};

bool nearCut(float z, float cut) { return std::abs(z - cut) < 0.75f * kGap; }

class Classifier {
 public:
  explicit Classifier(const Shape& shape) : shape_(shape), p_(shape.profile()) {}

  // c: the centre of a quad or triangle; piece: its outline piece; end: whether it is on an end face.
  Region classify(const glm::vec3& c, Piece piece, End end) const {
    const float z = glm::clamp(c.z, p_.rearZ, p_.frontZ);
    const float ax = std::abs(c.x), y = c.y;
    const bool left = c.x > 0.0f;
    const Section s = shape_.section(z);
    if (end == End::Front) return y < kBumperLineY ? Region{Part::FrontBumper, frontBumper(ax, y)} : Region{Part::Body, frontFascia(ax, y, s)};
    if (end == End::Rear) return y < kBumperLineY ? Region{Part::RearBumper, rearBumper(ax, y)} : Region{Part::Boot, rearPanel(ax, y, s)};
    if (piece <= Piece::WellTop) {
      return {z > kFrontBumperZ ? Part::FrontBumper : z < kRearBumperZ ? Part::RearBumper : Part::Body, CarMaterial::Plastic};
    }
    if (piece <= Piece::Shoulder) return side(z, ax, y, piece, left, s);
    return top(z, ax, y, piece, left, s);
  }

 private:
  static CarMaterial frontBumper(float ax, float y) {
    if (y < -0.42f) return CarMaterial::Plastic;                                   // splitter
    if (ax < 0.52f && y > -0.38f && y < -0.24f) return CarMaterial::Plastic;       // lower intake
    if (ax < 0.34f && y > -0.14f) return CarMaterial::Plastic;                     // grille, lower half
    if (ax < 0.37f && y > -0.17f) return CarMaterial::Chrome;                      // grille surround
    return CarMaterial::Paint;
  }
  static CarMaterial frontFascia(float ax, float y, const Section& s) {
    if (ax > 0.40f && ax < 0.80f && y > kBumperLineY + 0.025f && y < s.deck - 0.025f) return CarMaterial::Headlight;
    if (ax < 0.34f && y < s.deck - 0.045f) return CarMaterial::Plastic;
    if (ax < 0.37f && y < s.deck - 0.02f) return CarMaterial::Chrome;
    return CarMaterial::Paint;
  }
  static CarMaterial rearBumper(float ax, float y) {
    if (y < -0.36f) return CarMaterial::Plastic;                                   // diffuser
    if (ax < 0.26f && y > -0.20f && y < -0.06f) return CarMaterial::Chrome;        // number plate
    return CarMaterial::Paint;
  }
  static CarMaterial rearPanel(float ax, float y, const Section& s) {
    if (ax > 0.40f && ax < 0.82f && y > kBumperLineY + 0.06f && y < s.deck - 0.03f) return CarMaterial::Taillight;
    return CarMaterial::Paint;
  }

  static Part door(float z, bool left) {
    if (z > kBPillarZ && z <= kFrontDoorZ) return left ? Part::DoorFL : Part::DoorFR;
    if (z > kRearDoorZ && z <= kBPillarZ) return left ? Part::DoorRL : Part::DoorRR;
    return Part::Body;
  }
  static bool onDoorCut(float z) { return nearCut(z, kFrontDoorZ) || nearCut(z, kBPillarZ) || nearCut(z, kRearDoorZ); }

  Region side(float z, float ax, float y, Piece piece, bool left, const Section& s) const {
    const bool lower = piece <= Piece::Crease;
    if (lower && z > kFrontBumperZ) return {Part::FrontBumper, piece == Piece::Crease ? CarMaterial::Plastic : CarMaterial::Paint};
    if (lower && z < kRearBumperZ) return {Part::RearBumper, piece == Piece::Crease ? CarMaterial::Plastic : CarMaterial::Paint};
    if (nearCut(z, kFrontBumperZ) || nearCut(z, kRearBumperZ)) return {Part::Body, lower ? CarMaterial::Plastic : CarMaterial::Paint};
    // Lamps wrap round the corners.
    if (z > 1.95f && ax > 0.40f && y > kBumperLineY + 0.025f && y < s.deck - 0.025f) return {Part::Body, CarMaterial::Headlight};
    if (z < -1.93f && y > kBumperLineY + 0.06f && y < s.deck - 0.03f) return {Part::Boot, CarMaterial::Taillight};
    const Part part = door(z, left);
    if (onDoorCut(z)) return {part, CarMaterial::Plastic};
    const bool handleHeight = piece == Piece::UpperSide && y > s.deck - 0.15f && y < s.deck - 0.115f;
    const bool handleZ = (z > kBPillarZ + 0.10f && z < kBPillarZ + 0.24f) || (z > kRearDoorZ + 0.10f && z < kRearDoorZ + 0.24f);
    if (handleHeight && handleZ) return {part, CarMaterial::Chrome};
    return {part, CarMaterial::Paint};
  }

  Region top(float z, float ax, float y, Piece piece, bool left, const Section& s) const {
    const float hoodCut = p_.screenBaseZ + 0.03f;
    const float h = y - s.deck;  // height above the belt line
    Part part = z > hoodCut ? Part::Hood : z < p_.bootCutZ ? Part::Boot : Part::Body;
    if (piece == Piece::Seal) {  // hood and boot side lines; the window seal along the cabin
      if (part == Part::Body && h < s.cabin - 0.03f) part = door(z, left);
      return {part, CarMaterial::Plastic};
    }
    if (piece == Piece::Glass) {
      const bool belowRail = h < s.cabin - 0.03f;
      if (part == Part::Body && belowRail) part = door(z, left);
      if (onDoorCut(z) && belowRail) return {part, CarMaterial::Plastic};
      const bool windowZ = z > p_.sideGlassRearZ && z < kFrontDoorZ - 0.04f;
      if (windowZ && s.cabin > 0.10f && h > 0.035f && h < s.cabin - 0.05f)
        return {part, std::abs(z - kBPillarZ) < 0.045f ? CarMaterial::Plastic : CarMaterial::Glass};
      if (windowZ && h > 0.0f && h <= 0.035f && s.cabin > 0.10f) return {part, CarMaterial::Chrome};  // belt trim
      return {part, CarMaterial::Paint};
    }
    if (nearCut(z, hoodCut) || nearCut(z, p_.bootCutZ)) return {part, CarMaterial::Plastic};
    const bool inWidth = ax < p_.roofHalfWidth - 0.055f;
    const bool windscreen = z > p_.screenTopZ + 0.04f && z < p_.screenBaseZ - 0.005f;
    const bool rearWindow = z > p_.rearBaseZ + 0.03f && z < p_.roofRearZ - 0.04f && h > 0.05f;
    if (inWidth && (windscreen || rearWindow)) return {part, CarMaterial::Glass};
    return {part, piece == Piece::Stripe ? CarMaterial::Stripe : CarMaterial::Paint};
  }

  const Shape& shape_;
  StyleProfile p_;
};

// ---- Meshes -----------------------------------------------------------------------------------------

// Area-weighted vertex normals; vertices with no area around them get +Y. shareOf maps a vertex to
// the one whose sum it shares (seam duplicates), identity when null.
void areaNormals(warp::SurfaceMesh& mesh, const std::vector<uint32_t>* shareOf = nullptr) {
  const auto shared = [&](uint32_t v) { return shareOf ? (*shareOf)[v] : v; };
  std::vector<glm::vec3> sums(mesh.positions.size(), glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const glm::vec3 n = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    for (uint32_t v : {a, b, c}) sums[shared(v)] += n;
  }
  mesh.normals.resize(mesh.positions.size());
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 sum = sums[shared(v)];
    mesh.normals[v] = glm::length(sum) > 1e-12f ? glm::normalize(sum) : glm::vec3(0.0f, 1.0f, 0.0f);
  }
}

// Splits triangles of a source mesh (positions, normals, UVs per vertex) into primitives that each
// hold only the vertices they use.
class PrimitiveSplitter {
 public:
  explicit PrimitiveSplitter(const warp::SurfaceMesh& source) : source_(source) {}

  void add(const Region& region, uint32_t a, uint32_t b, uint32_t c) {
    Bucket& bucket = buckets_[{static_cast<int>(region.part), static_cast<int>(region.material)}];
    for (uint32_t v : {a, b, c}) {
      auto [slot, inserted] = bucket.local.try_emplace(v, static_cast<uint32_t>(bucket.mesh.positions.size()));
      if (inserted) {
        bucket.mesh.positions.push_back(source_.positions[v]);
        bucket.mesh.normals.push_back(source_.normals[v]);
        bucket.mesh.uvs.push_back(source_.uvs[v]);
      }
      bucket.mesh.indices.push_back(slot->second);
    }
  }

  // Primitives of one part, in material order.
  std::vector<CarPrimitive> take(Part part) {
    std::vector<CarPrimitive> primitives;
    for (auto& [key, bucket] : buckets_) {
      if (key.first != static_cast<int>(part)) continue;
      primitives.push_back({static_cast<CarMaterial>(key.second), std::move(bucket.mesh)});
    }
    return primitives;
  }

 private:
  struct Bucket {
    warp::SurfaceMesh mesh;
    std::map<uint32_t, uint32_t> local;  // source vertex -> primitive vertex
  };
  const warp::SurfaceMesh& source_;
  std::map<std::pair<int, int>, Bucket> buckets_;
};

warp::SurfaceMesh bodyGridMesh(const Shape& shape, const Grid& grid) {
  warp::SurfaceMesh mesh;
  const uint32_t ringVertices = grid.ringVertices();
  const float vStep = 1.0f / static_cast<float>(grid.rings.size() + 1);
  const float rearZ = grid.rings.front().z, frontZ = grid.rings.back().z;
  const Section rear = shape.section(rearZ), front = shape.section(frontZ);
  mesh.positions.push_back({0.0f, 0.5f * (rear.floor + rear.deck), rearZ - kEndBulge});
  mesh.uvs.push_back({0.5f, 0.0f});
  for (size_t r = 0; r < grid.rings.size(); ++r) {
    for (uint32_t j = 0; j < ringVertices; ++j) {
      // The seam duplicate copies the ring's first position bit for bit, so welding finds it.
      mesh.positions.push_back(j + 1 == ringVertices ? mesh.positions[mesh.positions.size() - j]
                                                     : gridPoint(shape, grid, grid.rings[r], j));
      mesh.uvs.push_back({static_cast<float>(j) / static_cast<float>(ringVertices - 1), static_cast<float>(r + 1) * vStep});
    }
  }
  mesh.positions.push_back({0.0f, 0.5f * (front.floor + front.deck), frontZ + kEndBulge});
  mesh.uvs.push_back({0.5f, 1.0f});
  return mesh;
}

// The body shell: the grid, its smooth normals (across part seams, so panels meet without a
// shading step) and its triangles shared out to the parts.
void addBodyParts(const Shape& shape, const Grid& grid, std::vector<CarNode>& nodes) {
  warp::SurfaceMesh mesh = bodyGridMesh(shape, grid);
  const uint32_t ringVertices = grid.ringVertices();
  const auto ringCount = static_cast<uint32_t>(grid.rings.size());
  const uint32_t rearCentre = 0, frontCentre = 1 + ringCount * ringVertices;
  const auto vertex = [&](uint32_t ring, uint32_t j) { return 1 + ring * ringVertices + j; };

  struct Triangle {
    uint32_t a, b, c;
    Piece piece;
    End end;
    glm::vec3 centre;  // of its quad (both triangles of a quad share a region, so cut lines stay straight)
  };
  std::vector<Triangle> triangles;
  const int segments = grid.outline.segments();
  const auto& at = mesh.positions;
  // Counter-clockwise seen from outside: around the ring runs +X at the bottom, rings run rear to front.
  for (uint32_t j = 0; j + 1 < ringVertices; ++j) {
    const int k = static_cast<int>(j) < segments ? static_cast<int>(j) : 2 * segments - 1 - static_cast<int>(j);
    const Piece piece = grid.outline.pieceOf[k];
    const auto fan = [&](uint32_t a, uint32_t b, uint32_t c, End end) {
      triangles.push_back({a, b, c, piece, end, (at[a] + at[b] + at[c]) / 3.0f});
    };
    fan(rearCentre, vertex(0, j + 1), vertex(0, j), End::Rear);
    for (uint32_t r = 0; r + 1 < ringCount; ++r) {
      const End end = grid.rings[r].end != End::None ? grid.rings[r].end : grid.rings[r + 1].end;
      const uint32_t a = vertex(r, j), b = vertex(r, j + 1), c = vertex(r + 1, j + 1), d = vertex(r + 1, j);
      const glm::vec3 centre = 0.25f * (at[a] + at[b] + at[c] + at[d]);
      triangles.push_back({a, b, d, piece, end, centre});
      triangles.push_back({b, c, d, piece, end, centre});
    }
    fan(vertex(ringCount - 1, j), vertex(ringCount - 1, j + 1), frontCentre, End::Front);
  }
  for (const Triangle& t : triangles) mesh.indices.insert(mesh.indices.end(), {t.a, t.b, t.c});
  std::vector<uint32_t> shareOf(mesh.positions.size());
  for (uint32_t v = 0; v < shareOf.size(); ++v) {
    const bool seamDuplicate = v > 0 && v + 1 < shareOf.size() && (v - 1) % ringVertices == ringVertices - 1;
    shareOf[v] = seamDuplicate ? v - (ringVertices - 1) : v;
  }
  areaNormals(mesh, &shareOf);

  const Classifier classifier(shape);
  PrimitiveSplitter splitter(mesh);
  for (const Triangle& t : triangles) splitter.add(classifier.classify(t.centre, t.piece, t.end), t.a, t.b, t.c);
  for (int part = 0; part < kPartCount; ++part) {
    nodes[static_cast<size_t>(part)].primitives = splitter.take(static_cast<Part>(part));
  }
}

// A surface of revolution about the X axis. profile: (x, radius) points walked with the outside on
// the left (x to the right, radius up); radius 0 closes the surface at a pole. xAt may move each
// point along x by angle (spoke pockets).
template <typename XAt>
warp::SurfaceMesh revolve(const std::vector<glm::vec2>& profile, int around, XAt xAt) {
  warp::SurfaceMesh mesh;
  const auto n = static_cast<uint32_t>(profile.size());
  for (uint32_t i = 0; i < n; ++i) {
    for (int k = 0; k < around; ++k) {
      const float angle = glm::two_pi<float>() * float(k) / float(around);
      const glm::vec2 p = profile[i];
      mesh.positions.push_back({xAt(p, angle), p.y * std::cos(angle), p.y * std::sin(angle)});
      mesh.uvs.push_back({float(k) / float(around), float(i) / float(n - 1)});
    }
  }
  const auto at = [&](uint32_t i, int k) { return i * static_cast<uint32_t>(around) + static_cast<uint32_t>(k % around); };
  for (uint32_t i = 0; i + 1 < n; ++i) {
    for (int k = 0; k < around; ++k) {
      const uint32_t a = at(i, k), b = at(i + 1, k), c = at(i + 1, k + 1), d = at(i, k + 1);
      mesh.indices.insert(mesh.indices.end(), {a, c, b, a, d, c});
    }
  }
  areaNormals(mesh);
  return mesh;
}

void mirrorX(warp::SurfaceMesh& mesh) {
  for (glm::vec3& p : mesh.positions) p.x = -p.x;
  for (glm::vec3& n : mesh.normals) n.x = -n.x;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
}

// Tyre and rim in the wheel's frame: centred, axle along X, the rim's face towards +X.
std::vector<CarPrimitive> wheelPrimitives(const WheelLayout& w, int around) {
  const float r = w.radius, half = 0.5f * w.width, rim = w.rimRadius;
  // Sidewalls bulge past the tread's width; two grooves run round the tread.
  std::vector<glm::vec2> tyre{{-half + 0.01f, rim + 0.005f}, {-half - 0.008f, rim + 0.03f}, {-half - 0.01f, 0.5f * (rim + r)},
                              {-half - 0.004f, r - 0.02f},   {-half + 0.012f, r - 0.004f},  {-half + 0.03f, r},
                              {-0.045f, r},                  {-0.038f, r - 0.008f},         {-0.026f, r - 0.008f},
                              {-0.019f, r},                  {0.019f, r},                   {0.026f, r - 0.008f},
                              {0.038f, r - 0.008f},          {0.045f, r},                   {half - 0.03f, r},
                              {half - 0.012f, r - 0.004f},   {half + 0.004f, r - 0.02f},    {half + 0.01f, 0.5f * (rim + r)},
                              {half + 0.008f, rim + 0.03f},  {half - 0.01f, rim + 0.005f}};
  const float face = half - 0.025f;
  std::vector<glm::vec2> rimProfile{{-half + 0.01f, rim}, {face - 0.03f, rim}, {face + 0.008f, rim + 0.002f}, {face + 0.012f, rim - 0.012f}};
  constexpr int kFaceRings = 14;
  for (int i = 0; i <= kFaceRings; ++i) rimProfile.push_back({face, (rim - 0.02f) * (1.0f - float(i) / kFaceRings)});
  // Five spokes: between them the face is pocketed 3 cm deep, from the hub to the rim's lip.
  const auto pockets = [&](const glm::vec2& p, float angle) {
    if (p.x != face) return p.x;
    const float radial = smoothstep(0.05f, 0.075f, p.y) * (1.0f - smoothstep(rim - 0.055f, rim - 0.03f, p.y));
    const float between = smoothstep(0.3f, 0.6f, std::abs(std::sin(2.5f * angle)));
    return face - 0.03f * radial * between + 0.012f * (1.0f - smoothstep(0.0f, 0.04f, p.y));
  };
  return {{CarMaterial::Rubber, revolve(tyre, around, [](const glm::vec2& p, float) { return p.x; })},
          {CarMaterial::Chrome, revolve(rimProfile, around, pockets)}};
}

// An ellipsoid (housing of a wing mirror) with the given centre and half extents.
warp::SurfaceMesh ellipsoid(const glm::vec3& centre, const glm::vec3& half, int around) {
  std::vector<glm::vec2> profile;
  const int steps = around / 2;
  for (int i = 0; i <= steps; ++i) {  // from the -X pole to the +X pole over the top: the outside is up
    const float a = glm::pi<float>() * (1.0f - float(i) / float(steps));
    profile.push_back({std::cos(a), std::sin(a)});
  }
  warp::SurfaceMesh mesh = revolve(profile, around, [](const glm::vec2& p, float) { return p.x; });
  for (glm::vec3& p : mesh.positions) p = centre + p * half;
  areaNormals(mesh);
  return mesh;
}

// A wing mirror on the left (+X) door: housing and the arm that holds it, node-local.
std::vector<CarPrimitive> mirrorPrimitives() {
  return {{CarMaterial::Paint, ellipsoid({0.19f, 0.04f, -0.01f}, {0.11f, 0.07f, 0.055f}, 20)},
          {CarMaterial::Plastic, ellipsoid({0.07f, 0.01f, 0.0f}, {0.09f, 0.025f, 0.04f}, 10)}};
}

// ---- Under the panels ------------------------------------------------------------------------------

// A box between two corners, each face a grid of cells about `cell` wide with flat outward normals,
// so that it dents with the body around it.
void addBox(warp::SurfaceMesh& mesh, const glm::vec3& low, const glm::vec3& high, float cell) {
  const glm::vec3 size = high - low;
  for (int axis = 0; axis < 3; ++axis)
    for (const float side : {-1.0f, 1.0f}) {
      // u and v span the face so that u x v points along the outward normal.
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      glm::vec3 normal(0.0f), origin = low, u(0.0f), v(0.0f);
      normal[axis] = side;
      if (side > 0.0f) origin[axis] = high[axis];
      u[ua] = size[ua];
      v[va] = size[va];
      if (side < 0.0f) std::swap(u, v);
      const int nu = std::max(1, int(std::ceil(glm::length(u) / cell))), nv = std::max(1, int(std::ceil(glm::length(v) / cell)));
      const auto first = static_cast<uint32_t>(mesh.positions.size());
      for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
          const float fu = float(i) / float(nu), fv = float(j) / float(nv);
          mesh.positions.push_back(origin + fu * u + fv * v);
          mesh.normals.push_back(normal);
          mesh.uvs.push_back({fu, fv});
        }
      const auto at = [&](int i, int j) { return first + uint32_t(j * (nu + 1) + i); };
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
}

// What a car missing its bonnet or windscreen shows: the engine block, the radiator behind the grille,
// the bulkhead, inner wings over both axles' wheel wells and the floor. All clear of the shell (the
// bonnet's underside is the deck less its crown), in the body node, so they dent with it.
std::vector<CarPrimitive> underPanelPrimitives(const Shape& shape) {
  constexpr float kCell = 0.16f;                 // m: a few rows per face, enough to follow a crush
  const StyleProfile& p = shape.profile();
  const WheelLayout& w = shape.wheels();
  const float bayFront = 1.86f, bulkheadZ = p.screenBaseZ - 0.06f;
  const float bonnetUnder = std::min(shape.deck(bulkheadZ), shape.deck(bayFront)) - 0.05f;  // the lowest the bonnet comes
  const float innerFloorY = p.floorY + 0.06f;
  const float archTop = w.centreY + w.radius + kArchClearance;
  warp::SurfaceMesh engine, underbody;
  // Block and its rocker cover, on the centre line between the front wheels.
  addBox(engine, {-0.30f, innerFloorY + 0.10f, bulkheadZ + 0.12f}, {0.30f, bonnetUnder - 0.12f, bayFront - 0.16f}, kCell);
  addBox(engine, {-0.22f, bonnetUnder - 0.12f, bulkheadZ + 0.20f}, {0.22f, bonnetUnder - 0.05f, bayFront - 0.26f}, kCell);
  addBox(underbody, {-0.52f, innerFloorY + 0.16f, bayFront}, {0.52f, bonnetUnder - 0.02f, bayFront + 0.05f}, kCell);  // radiator
  addBox(underbody, {-kWellInnerX + 0.02f, innerFloorY, bulkheadZ - 0.03f}, {kWellInnerX - 0.02f, bonnetUnder, bulkheadZ}, kCell);
  // Inner floor, from the rear axle's well to the bay's front.
  addBox(underbody, {-kWellInnerX + 0.02f, innerFloorY - 0.03f, w.rearZ - 0.35f}, {kWellInnerX - 0.02f, innerFloorY, bayFront}, kCell);
  // Inner wings: the well walls carried up to under the deck, over each wheel.
  for (const float wheelZ : {w.frontZ, w.rearZ}) {
    const float archRadius = w.radius + kArchClearance;
    const float top = wheelZ > 0.0f ? bonnetUnder : std::min(shape.deck(wheelZ - archRadius), shape.deck(wheelZ + archRadius)) - 0.05f;
    for (const float side : {-1.0f, 1.0f}) {
      const float inner = side * (kWellInnerX - 0.05f), outer = side * (kWellInnerX - 0.02f);
      addBox(underbody, {std::min(inner, outer), archTop - 0.35f, wheelZ - archRadius}, {std::max(inner, outer), top, wheelZ + archRadius}, kCell);
    }
  }
  return {{CarMaterial::Engine, std::move(engine)}, {CarMaterial::Underbody, std::move(underbody)}};
}

size_t vertexCount(const std::vector<CarPrimitive>& primitives) {
  size_t count = 0;
  for (const CarPrimitive& primitive : primitives) count += primitive.mesh.positions.size();
  return count;
}

}  // namespace

size_t CarAsset::vertexCount() const {
  size_t count = 0;
  for (const CarNode& node : nodes)
    for (const CarPrimitive& primitive : node.primitives) count += primitive.mesh.positions.size();
  return count;
}

size_t CarAsset::bodyVertexCount() const {
  size_t count = 0;
  for (const CarNode& node : nodes) {
    if (node.name.rfind("wheel_", 0) == 0) continue;
    for (const CarPrimitive& primitive : node.primitives) count += primitive.mesh.positions.size();
  }
  return count;
}

CarAsset makeCar(BodyStyle style, int targetVertices, const WheelLayout& wheels) {
  if (targetVertices < 2000) throw std::invalid_argument("makeCar: at least 2000 vertices");
  const Shape shape(style, wheels);
  // The grid's spacing for the shell's share of the target (what is under the panels takes the rest):
  // start from the surface area (~25 m²), then refine on counts.
  const int shellTarget = targetVertices - int(vertexCount(underPanelPrimitives(shape)));
  float spacing = std::sqrt(25.0f / float(shellTarget));
  Grid grid = gridFor(shape, spacing);
  for (int pass = 0; pass < 4; ++pass) {
    spacing *= std::sqrt(float(grid.vertexCount()) / float(shellTarget));
    grid = gridFor(shape, spacing);
  }
  while (grid.vertexCount() < size_t(shellTarget)) grid = gridFor(shape, spacing *= 0.99f);

  CarAsset car;
  for (const char* name : kCarNodeNames) car.nodes.push_back({name, glm::vec3(0.0f), {}});
  addBodyParts(shape, grid, car.nodes);
  std::vector<CarPrimitive> underPanels = underPanelPrimitives(shape);
  for (CarPrimitive& primitive : underPanels) car.nodes[0].primitives.push_back(std::move(primitive));

  // Mirrors at the front of the front doors' windows, on the belt line.
  const float mirrorZ = kFrontDoorZ - 0.03f;
  const Section at = shape.section(mirrorZ);
  const glm::vec3 mirrorLeft(kSealX - 0.02f, at.deck + 0.06f, mirrorZ);
  const size_t left = partNode(vocab::PartKind::MirrorLeft), right = partNode(vocab::PartKind::MirrorRight);
  car.nodes[left] = {kCarNodeNames[left], mirrorLeft, mirrorPrimitives()};
  car.nodes[right] = {kCarNodeNames[right], mirrorLeft * glm::vec3(-1.0f, 1.0f, 1.0f), mirrorPrimitives()};
  for (CarPrimitive& primitive : car.nodes[right].primitives) mirrorX(primitive.mesh);

  const int around = targetVertices >= 150000 ? 96 : 64;
  const struct {
    size_t node;
    glm::vec3 centre;
  } wheelNodes[] = {{wheelNode(vocab::Wheel::FrontLeft), {wheels.lateral, wheels.centreY, wheels.frontZ}},
                    {wheelNode(vocab::Wheel::FrontRight), {-wheels.lateral, wheels.centreY, wheels.frontZ}},
                    {wheelNode(vocab::Wheel::RearLeft), {wheels.lateral, wheels.centreY, wheels.rearZ}},
                    {wheelNode(vocab::Wheel::RearRight), {-wheels.lateral, wheels.centreY, wheels.rearZ}}};
  for (const auto& wheel : wheelNodes) {
    CarNode& node = car.nodes[wheel.node];
    node.translation = wheel.centre;
    node.primitives = wheelPrimitives(wheels, around);
    if (wheel.centre.x < 0.0f)
      for (CarPrimitive& primitive : node.primitives) mirrorX(primitive.mesh);
  }
  return car;
}

}  // namespace crumple::tools
