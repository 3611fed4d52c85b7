#include "crumple/model/car_fit.hpp"

#include "crumple/files/bounded_read.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <numeric>
#include <unordered_map>

namespace crumple::model {
namespace {

// A typical compact car (DESIGN.md §2b), the reference for sizes the model does not give.
constexpr double kReferenceMass = 1200.0;                        // kg
constexpr glm::dvec3 kReferenceSize{1.8, 1.45, 4.2};             // m, width, height, length
constexpr double kMinMass = 400.0, kMaxMass = 4000.0;            // kg, a mass from size stays within
// The physics defaults (VehicleSettings) describe a car whose lower-body box is 0.90 x 0.40 x 2.10 m
// (half extents): generated wheels keep those proportions on any box.
constexpr double kReferenceHalfLength = 2.10;
constexpr double kGeneratedTrackShare = 0.80 / 0.90;              // wheel track half / box half width
constexpr double kGeneratedFrontShare = 1.30 / 2.10, kGeneratedRearShare = 1.25 / 2.10;  // axle / box half length
constexpr double kGeneratedRadius = 0.34, kGeneratedWidth = 0.24, kGeneratedDrop = 0.01;  // m at reference length
constexpr double kMinClearance = 0.06;     // m, the collision box stays this far above the ground at least
constexpr double kBinHeight = 0.02;        // m, height slices of the silhouette
constexpr double kBeltLengthShare = 0.75;  // slices this much of the full length long are lower body
constexpr double kMinCabinHeight = 0.05;   // m, a thinner greenhouse is no cabin box

struct Bounds3 {
  glm::dvec3 lo{std::numeric_limits<double>::max()};
  glm::dvec3 hi{std::numeric_limits<double>::lowest()};
  void add(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Bounds3& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool empty() const { return lo.x > hi.x; }
  glm::dvec3 size() const { return empty() ? glm::dvec3(0.0) : hi - lo; }
  glm::dvec3 centre() const { return 0.5 * (lo + hi); }
  bool overlaps(const Bounds3& b, double margin) const {
    return lo.x <= b.hi.x + margin && b.lo.x <= hi.x + margin && lo.y <= b.hi.y + margin && b.lo.y <= hi.y + margin &&
           lo.z <= b.hi.z + margin && b.lo.z <= hi.z + margin;
  }
};

// ---- names ---------------------------------------------------------------------------------------

// Lower-case words of a name: "WheelLF" -> wheel, lf; "front_left.Tyre001" -> front, left, tyre, 001.
std::vector<std::string> words(const std::string& name) {
  std::vector<std::string> out;
  std::string word;
  const auto flush = [&] {
    if (!word.empty()) out.push_back(word);
    word.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (!word.empty()) {
      const unsigned char previous = static_cast<unsigned char>(name[i - 1]);
      const bool camelStart = std::isupper(c) && std::islower(previous);
      const bool digitEdge = bool(std::isdigit(c)) != bool(std::isdigit(previous));
      if (camelStart || digitEdge) flush();
    }
    word.push_back(char(std::tolower(c)));
  }
  flush();
  return out;
}

bool startsWith(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }
bool contains(const std::string& text, const char* part) { return text.find(part) != std::string::npos; }

// Words that say "a road wheel" (wheel, tyre, tire, rim), unless they name something else that
// has wheel in it: the steering wheel, wheel arches, wells and houses, a spare wheel.
bool namesWheel(const std::vector<std::string>& ws) {
  bool wheel = false;
  for (const std::string& w : ws) {
    if (startsWith(w, "steer") || w == "spare" || contains(w, "arch") || contains(w, "well") || contains(w, "house"))
      return false;
    wheel = wheel || startsWith(w, "wheel") || startsWith(w, "tyre") || startsWith(w, "tire") || w == "rim" || w == "rims";
  }
  return wheel;
}

// +1 for a word that names the front of a car, -1 for the rear, 0 for neither.
int endOf(const std::string& w) {
  static const char* const kFront[] = {"front", "fore", "hood", "bonnet", "headlight", "headlights", "headlamp",
                                       "grille", "grill", "windshield", "windscreen", "fl", "fr", "lf", "rf"};
  static const char* const kRear[] = {"rear", "back", "trunk", "boot", "taillight", "taillights", "taillamp",
                                      "exhaust", "rl", "rr", "lr", "bl", "br", "lb", "rb"};
  for (const char* f : kFront)
    if (w == f) return 1;
  for (const char* r : kRear)
    if (w == r) return -1;
  return 0;
}

std::vector<std::string> partWords(const ModelPart& part, bool withMaterial) {
  std::vector<std::string> ws = words(part.node);
  const std::vector<std::string> meshWords = words(part.mesh);
  ws.insert(ws.end(), meshWords.begin(), meshWords.end());
  if (withMaterial) {
    const std::vector<std::string> materialWords = words(part.material);
    ws.insert(ws.end(), materialWords.begin(), materialWords.end());
  }
  return ws;
}

// A part is (part of) a wheel when the sidecar names its node, an ancestor or its mesh, or when
// its node, mesh or material is named like one.
bool isWheelPart(const ModelPart& part, const std::vector<std::string>& wheelNodes) {
  if (!wheelNodes.empty()) {
    for (const std::string& name : wheelNodes) {
      if (part.mesh == name) return true;
      size_t start = 0;
      while (start <= part.node.size()) {
        const size_t end = std::min(part.node.find('/', start), part.node.size());
        if (part.node.compare(start, end - start, name) == 0 && end - start == name.size()) return true;
        start = end + 1;
      }
    }
    return false;
  }
  return namesWheel(partWords(part, true));
}

// ---- geometry --------------------------------------------------------------------------------------

uint32_t findRoot(std::vector<uint32_t>& parent, uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

struct PositionHash {
  size_t operator()(const glm::vec3& p) const {
    uint32_t bits[3];
    std::memcpy(bits, &p, sizeof bits);
    return (size_t(bits[0]) * 73856093u) ^ (size_t(bits[1]) * 19349663u) ^ (size_t(bits[2]) * 83492791u);
  }
};

// Connected pieces of the given triangles (vertices at equal positions count as connected, since
// exports split them at seams): each piece's triangles and bounds.
struct Piece {
  std::vector<uint32_t> triangles;  // triangle numbers (index / 3)
  Bounds3 bounds;
};

std::vector<Piece> connectedPieces(const warp::SurfaceMesh& mesh, const std::vector<uint32_t>& triangles) {
  std::vector<uint32_t> parent(mesh.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto unite = [&](uint32_t a, uint32_t b) { parent[findRoot(parent, a)] = findRoot(parent, b); };
  std::unordered_map<glm::vec3, uint32_t, PositionHash> firstAt;
  for (uint32_t t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[size_t(t) * 3 + size_t(k)];
      if (k > 0) unite(v, mesh.indices[size_t(t) * 3]);
      const auto [at, inserted] = firstAt.try_emplace(mesh.positions[v], v);
      if (!inserted) unite(v, at->second);
    }
  }
  std::unordered_map<uint32_t, size_t> pieceOf;
  std::vector<Piece> pieces;
  for (uint32_t t : triangles) {
    const uint32_t root = findRoot(parent, mesh.indices[size_t(t) * 3]);
    const auto [at, inserted] = pieceOf.try_emplace(root, pieces.size());
    if (inserted) pieces.emplace_back();
    Piece& piece = pieces[at->second];
    piece.triangles.push_back(t);
    for (int k = 0; k < 3; ++k) piece.bounds.add(glm::dvec3(mesh.positions[mesh.indices[size_t(t) * 3 + size_t(k)]]));
  }
  return pieces;
}

// Pieces whose bounds overlap make one wheel (a tyre and the rim inside it, bolts, a brake disc).
std::vector<Piece> mergeOverlapping(std::vector<Piece> pieces, double margin) {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < pieces.size() && !merged; ++i) {
      for (size_t j = i + 1; j < pieces.size() && !merged; ++j) {
        if (!pieces[i].bounds.overlaps(pieces[j].bounds, margin)) continue;
        pieces[i].triangles.insert(pieces[i].triangles.end(), pieces[j].triangles.begin(), pieces[j].triangles.end());
        pieces[i].bounds.add(pieces[j].bounds);
        pieces.erase(pieces.begin() + long(j));
        merged = true;
      }
    }
  }
  return pieces;
}

// The largest wheel at each of the four corners (FL, FR, RL, RR around the body's centre in the
// oriented frame); nothing unless all four corners have one.
std::optional<std::array<Piece, 4>> fourCorners(std::vector<Piece> wheels, const glm::dvec3& centre) {
  std::sort(wheels.begin(), wheels.end(), [](const Piece& a, const Piece& b) {
    const glm::dvec3 sa = a.bounds.size(), sb = b.bounds.size();
    return std::max(sa.y, sa.z) > std::max(sb.y, sb.z);
  });
  std::array<Piece, 4> corners;
  std::array<bool, 4> filled{};
  for (Piece& wheel : wheels) {
    const glm::dvec3 c = wheel.bounds.centre();
    const size_t corner = (c.z >= centre.z ? 0 : 2) + (c.x >= centre.x ? 0 : 1);
    if (filled[corner]) continue;
    filled[corner] = true;
    corners[corner] = std::move(wheel);
  }
  if (!std::all_of(filled.begin(), filled.end(), [](bool f) { return f; })) return std::nullopt;
  return corners;
}

// Without named wheels: pieces shaped like a wheel seen along the axle (a disc, as high as long,
// thin across) in the lower part of the body.
std::vector<Piece> discLikePieces(const warp::SurfaceMesh& mesh, const std::vector<uint32_t>& triangles,
                                  const Bounds3& body) {
  std::vector<Piece> discs;
  const glm::dvec3 size = body.size();
  for (Piece& piece : connectedPieces(mesh, triangles)) {
    const glm::dvec3 s = piece.bounds.size();
    const double diameter = std::max(s.y, s.z);
    const bool round = s.y > 0.75 * s.z && s.z > 0.75 * s.y;
    const bool thin = s.x < 0.7 * std::min(s.y, s.z);
    const bool low = piece.bounds.centre().y < body.lo.y + 0.45 * size.y;
    const bool wheelSized = diameter > 0.08 * size.z && diameter < 0.3 * size.z;
    if (round && thin && low && wheelSized) discs.push_back(std::move(piece));
  }
  return discs;
}

// ---- orientation --------------------------------------------------------------------------------------

glm::dmat3 rotationFacing(Axis forward) {
  // Columns are the images of file X, Y, Z: a turn about +Y that takes `forward` to +Z.
  switch (forward) {
    case Axis::PlusX: return {glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0)};
    case Axis::MinusX: return {glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0)};
    case Axis::MinusZ: return {glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -1)};
    case Axis::PlusZ: break;
  }
  return glm::dmat3(1.0);
}

struct Facing {
  Axis axis;
  std::string from;
};

// The front: given, else said by part names (front-tagged geometry against rear-tagged along the
// long horizontal axis), else for a body long in X the end away from the roof (cabins sit behind
// the middle), else glTF's +Z.
Facing findFacing(const CarModel& model, const FitSettings& settings, const Bounds3& bounds) {
  if (settings.forward) return {*settings.forward, "option"};
  const glm::dvec3 size = bounds.size();
  const int axis = size.x > size.z ? 0 : 2;
  const Axis plus = axis == 0 ? Axis::PlusX : Axis::PlusZ, minus = axis == 0 ? Axis::MinusX : Axis::MinusZ;
  const warp::SurfaceMesh& mesh = model.mesh;
  std::array<double, 2> sum{}, count{};  // [front, rear]
  for (const ModelPart& part : model.parts) {
    int end = 0;
    for (const std::string& w : partWords(part, false)) end += endOf(w);
    if (end == 0) continue;
    const size_t slot = end > 0 ? 0 : 1;
    for (uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i) {
      sum[slot] += mesh.positions[mesh.indices[i]][axis];
      count[slot] += 1.0;
    }
  }
  const double middle = bounds.centre()[axis];
  const double front = count[0] > 0 ? sum[0] / count[0] : middle, rear = count[1] > 0 ? sum[1] / count[1] : middle;
  if (std::abs(front - rear) > 0.01 * size[axis]) return {front > rear ? plus : minus, "names"};
  if (axis == 0) {
    // Mean position along X of the top tenth of the body.
    double top = 0.0, n = 0.0;
    for (const glm::vec3& p : mesh.positions) {
      if (p.y < bounds.hi.y - 0.1 * size.y) continue;
      top += p.x;
      n += 1.0;
    }
    const double roof = n > 0 ? top / n : middle;
    if (std::abs(roof - middle) > 0.03 * size.x) return {roof < middle ? Axis::PlusX : Axis::MinusX, "shape"};
    return {Axis::PlusX, "shape"};
  }
  return {Axis::PlusZ, "glTF convention"};
}

// ---- splitting the model ----------------------------------------------------------------------------

// The given triangles of `mesh` as a mesh of their own (vertices renumbered, parts kept in order),
// positions moved by `shift`.
std::pair<warp::SurfaceMesh, std::vector<ModelPart>> extract(const warp::SurfaceMesh& mesh,
                                                             const std::vector<ModelPart>& parts,
                                                             const std::vector<bool>& take, const glm::vec3& shift) {
  warp::SurfaceMesh out;
  std::vector<ModelPart> outParts;
  std::vector<uint32_t> renumber(mesh.positions.size(), UINT32_MAX);
  const bool hasUvs = mesh.uvs.size() == mesh.positions.size();
  for (const ModelPart& part : parts) {
    ModelPart kept = part;
    kept.firstIndex = uint32_t(out.indices.size());
    for (uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i) {
      if (!take[i / 3]) continue;
      const uint32_t v = mesh.indices[i];
      if (renumber[v] == UINT32_MAX) {
        renumber[v] = uint32_t(out.positions.size());
        out.positions.push_back(mesh.positions[v] + shift);
        out.normals.push_back(mesh.normals[v]);
        if (hasUvs) out.uvs.push_back(mesh.uvs[v]);
      }
      out.indices.push_back(renumber[v]);
    }
    kept.indexCount = uint32_t(out.indices.size()) - kept.firstIndex;
    if (kept.indexCount > 0) outParts.push_back(kept);
  }
  return {std::move(out), std::move(outParts)};
}

// ---- the collision body ----------------------------------------------------------------------------

struct Silhouette {
  Box lower, cabin;
};

// floor(x) limited to [low, high] before it becomes an int: a body of absurd size gives bin counts
// and indices past what an int holds, and converting those is undefined.
int clampedFloor(double x, int low, int high) { return int(std::clamp(std::floor(x), double(low), double(high))); }

// The body cut in horizontal slices: slices (nearly) as long as the whole body are the lower body,
// the shorter ones above them the greenhouse. Each box takes the extents of its slices.
Silhouette silhouette(const warp::SurfaceMesh& mesh, double floorY) {
  Bounds3 all;
  for (const glm::vec3& p : mesh.positions) all.add(glm::dvec3(p));
  const double bottom = std::max(all.lo.y, floorY);
  const double height = std::max(all.hi.y - bottom, kBinHeight);
  const int bins = clampedFloor(std::ceil(height / kBinHeight), 4, 600);
  const double binHeight = height / bins;
  std::vector<Bounds3> slice(static_cast<size_t>(bins));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    Bounds3 triangle;
    for (int k = 0; k < 3; ++k) triangle.add(glm::dvec3(mesh.positions[mesh.indices[t + size_t(k)]]));
    const int first = clampedFloor((triangle.lo.y - bottom) / binHeight, 0, bins - 1);
    const int last = clampedFloor((triangle.hi.y - bottom) / binHeight, 0, bins - 1);
    if (triangle.hi.y < bottom) continue;
    for (int b = first; b <= last; ++b) slice[size_t(b)].add(triangle);
  }
  const double fullLength = all.size().z;
  int belt = 0;
  for (int b = 0; b < bins; ++b) {
    if (slice[size_t(b)].size().z >= kBeltLengthShare * fullLength) belt = b;
  }
  Bounds3 lower, upper;
  for (int b = 0; b < bins; ++b) (b <= belt ? lower : upper).add(slice[size_t(b)]);
  const double beltY = bottom + (belt + 1) * binHeight;
  // Half widths from the bulk of the surface, not its extremes: mirrors, door handles and aerials
  // stick out a hand's width, and a box that wide would hold the car off a wall it visibly touches.
  constexpr double kWidthQuantile = 0.98;
  std::vector<double> lowerSide, upperSide;
  for (const glm::vec3& p : mesh.positions) {
    if (p.y < bottom) continue;
    (p.y < beltY ? lowerSide : upperSide).push_back(std::abs(p.x - (p.y < beltY ? lower : upper).centre().x));
  }
  const auto bulk = [](std::vector<double>& sides, double fallback) {
    if (sides.empty()) return fallback;
    const auto at = sides.begin() + std::ptrdiff_t(kWidthQuantile * double(sides.size() - 1));
    std::nth_element(sides.begin(), at, sides.end());
    return *at;
  };
  Silhouette s;
  s.lower.centre = {lower.centre().x, 0.5 * (bottom + beltY), lower.centre().z};
  s.lower.halfExtents = {bulk(lowerSide, 0.5 * lower.size().x), 0.5 * (beltY - bottom), 0.5 * lower.size().z};
  if (!upper.empty() && all.hi.y - beltY >= kMinCabinHeight) {
    s.cabin.centre = {upper.centre().x, 0.5 * (beltY + all.hi.y), upper.centre().z};
    s.cabin.halfExtents = {bulk(upperSide, 0.5 * upper.size().x), 0.5 * (all.hi.y - beltY), 0.5 * upper.size().z};
  }
  return s;
}

FittedWheel wheelOf(const Bounds3& bounds) {
  const glm::dvec3 s = bounds.size();
  return {bounds.centre(), 0.5 * std::max(s.y, s.z), s.x};
}

// Wheels in the physics defaults' proportions on the given lower-body box (car-local, centred).
std::array<FittedWheel, 4> generatedWheels(const Box& lower) {
  const glm::dvec3 h = lower.halfExtents;
  const double k = h.z / kReferenceHalfLength;
  const double radius = kGeneratedRadius * k, width = kGeneratedWidth * k;
  const double y = -h.y - kGeneratedDrop * k;
  const double track = kGeneratedTrackShare * h.x, front = kGeneratedFrontShare * h.z, rear = -kGeneratedRearShare * h.z;
  return {FittedWheel{{track, y, front}, radius, width}, FittedWheel{{-track, y, front}, radius, width},
          FittedWheel{{track, y, rear}, radius, width}, FittedWheel{{-track, y, rear}, radius, width}};
}

[[noreturn]] void failFit(const CarModel& model, const std::string& reason) {
  throw ModelError(files::escapeControl(model.path + ": " + reason));
}

std::string metres(double value, int decimals = 2) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// The lengths (m) at which a body of these proportions would be a car's size; empty (lo > hi)
// when no scale makes it one.
std::pair<double, double> lengthsThatFit(double width, double height, double length) {
  const double lo = std::max({kMinFittedSize.z, kMinFittedSize.x * length / width, kMinFittedSize.y * length / height});
  const double hi = std::min({kMaxFittedSize.z, kMaxFittedSize.x * length / width, kMaxFittedSize.y * length / height});
  return {lo, hi};
}

// A fitted body outside the sizes a car can be is refused in the user's terms: its size, the
// limits, and the option that fixes it (a length that fits, or the other axis as the front).
void checkFittedSize(const CarModel& model, const CarFit& fit) {
  const glm::dvec3 size = fit.bodySize;  // width, height, length
  if (glm::all(glm::greaterThanEqual(size, kMinFittedSize)) && glm::all(glm::lessThanEqual(size, kMaxFittedSize))) return;
  std::string reason = "the car is fitted to " + metres(size.z) + " m long, " + metres(size.x) + " m wide and " +
                       metres(size.y) + " m high; a car must be " + metres(kMinFittedSize.z, 1) + "-" +
                       metres(kMaxFittedSize.z, 1) + " m long, " + metres(kMinFittedSize.x, 1) + "-" +
                       metres(kMaxFittedSize.x, 1) + " m wide and " + metres(kMinFittedSize.y, 1) + "-" +
                       metres(kMaxFittedSize.y, 1) + " m high: ";
  const auto lengthFix = [](std::pair<double, double> fits) {
    const double pick = std::clamp(kDefaultLength, fits.first, fits.second);
    return "--car-length " + metres(pick, 1) + " (or \"length\" in the sidecar)";
  };
  const bool alongZ = fit.forward == Axis::PlusZ || fit.forward == Axis::MinusZ;
  if (const auto fits = lengthsThatFit(size.x, size.y, size.z); fits.first <= fits.second) {
    reason += lengthFix(fits) + " fits it";
  } else if (const auto turned = lengthsThatFit(size.z, size.y, size.x); turned.first <= turned.second) {
    reason += "it may face another way: --car-forward " + std::string(alongZ ? "+x or -x" : "+z or -z") +
              " (or \"forward\" in the sidecar) with " + lengthFix(turned);
  } else {
    reason += "no length makes these proportions a car's; check the model's units and up axis";
  }
  failFit(model, reason);
}

// ---- the fit, step by step ----------------------------------------------------------------------

// Which triangles are wheels by name (decided before anything moves).
struct NamedWheels {
  std::vector<uint32_t> triangles;
  bool any = false;
};

NamedWheels namedWheels(const CarModel& model, const FitSettings& settings) {
  NamedWheels named;
  for (const ModelPart& part : model.parts) {
    if (!isWheelPart(part, settings.wheelNodes)) continue;
    named.any = true;
    for (uint32_t t = part.firstIndex / 3; t < (part.firstIndex + part.indexCount) / 3; ++t) named.triangles.push_back(t);
  }
  if (!settings.wheelNodes.empty() && !named.any) failFit(model, "no node or mesh named as the sidecar's wheels");
  return named;
}

// Orientation and scale, from the file's bounds: the mesh turned to face +Z and scaled.
void orient(CarModel& model, const FitSettings& settings, CarFit& fit) {
  warp::SurfaceMesh& mesh = model.mesh;
  Bounds3 file;
  for (const glm::vec3& p : mesh.positions) file.add(glm::dvec3(p));
  const Facing facing = findFacing(model, settings, file);
  fit.forward = facing.axis;
  fit.forwardFrom = facing.from;
  fit.rotation = rotationFacing(facing.axis);
  const glm::dvec3 turnedSize = glm::abs(fit.rotation * file.size());
  const double length = turnedSize.z;
  if (!(length > 0.0 && turnedSize.x > 0.0 && turnedSize.y > 0.0 && std::isfinite(length * turnedSize.x * turnedSize.y)))
    failFit(model, "the body has no extent in length, width or height to fit a car to");
  if (settings.length) fit.scale = *settings.length / length;
  else if (length < kMinPlausibleLength || length > kMaxPlausibleLength) fit.scale = kDefaultLength / length;
  const glm::dmat3 transform = fit.scale * fit.rotation;
  for (glm::vec3& p : mesh.positions) p = glm::vec3(transform * glm::dvec3(p));
  for (glm::vec3& n : mesh.normals) n = glm::vec3(fit.rotation * glm::dvec3(n));
}

// The model's own wheels: named ones, else wheel-shaped pieces at the corners; none unless all four
// corners have one.
struct ModelWheels {
  std::optional<std::array<Piece, 4>> corners;
  std::vector<bool> isWheel;  // per triangle
};

ModelWheels findWheels(const warp::SurfaceMesh& mesh, const NamedWheels& named) {
  Bounds3 turned;
  for (const glm::vec3& p : mesh.positions) turned.add(glm::dvec3(p));
  const double margin = 0.01 * turned.size().z;
  std::vector<Piece> candidates;
  if (named.any) {
    candidates = mergeOverlapping(connectedPieces(mesh, named.triangles), margin);
  } else {
    std::vector<uint32_t> all(mesh.indices.size() / 3);
    std::iota(all.begin(), all.end(), 0u);
    candidates = mergeOverlapping(discLikePieces(mesh, all, turned), margin);
  }
  ModelWheels wheels;
  wheels.corners = fourCorners(std::move(candidates), turned.centre());
  wheels.isWheel.assign(mesh.indices.size() / 3, false);
  if (wheels.corners) {
    for (const Piece& wheel : *wheels.corners)
      for (uint32_t t : wheel.triangles) wheels.isWheel[t] = true;
  }
  return wheels;
}

// The body without its wheels, refined and moved so its lower box's centre is the origin.
struct FittedBody {
  warp::SurfaceMesh mesh;
  std::vector<ModelPart> parts;
  glm::dvec3 origin{0.0};  // m, the lower box's centre in the turned model
};

// The body on its own, refined; its silhouette gives the collision boxes and the car's origin.
FittedBody fitBody(const CarModel& model, const ModelWheels& wheels, const FitSettings& settings, CarFit& fit) {
  std::vector<bool> isBody(wheels.isWheel.size());
  for (size_t t = 0; t < wheels.isWheel.size(); ++t) isBody[t] = !wheels.isWheel[t];
  if (std::none_of(isBody.begin(), isBody.end(), [](bool b) { return b; })) failFit(model, "the model is all wheels, no body");
  auto [body, bodyParts] = extract(model.mesh, model.parts, isBody, glm::vec3(0.0f));
  refineLongEdges(body, bodyParts, settings.refineEdge, std::max(settings.refineBudget, body.positions.size()));
  double floorY = std::numeric_limits<double>::lowest();
  if (wheels.corners) {
    double groundY = 0.0;
    for (const Piece& wheel : *wheels.corners) groundY += wheelOf(wheel.bounds).centre.y - wheelOf(wheel.bounds).radius;
    floorY = groundY / 4.0 + kMinClearance;
  }
  const Silhouette shape = silhouette(body, floorY);
  const glm::dvec3 origin = shape.lower.centre;
  const glm::vec3 shift(-origin);
  for (glm::vec3& p : body.positions) p += shift;
  fit.offset = -origin;
  fit.lowerBody = {glm::dvec3(0.0), shape.lower.halfExtents};
  fit.cabin = shape.cabin;
  if (glm::length(fit.cabin.halfExtents) > 0.0) fit.cabin.centre -= origin;
  return {std::move(body), std::move(bodyParts), origin};
}

// The model's four wheels as meshes of their own (model.wheels) and where they sit, or generated
// wheels when it has none; and the ground under them.
void takeWheels(CarModel& model, const ModelWheels& wheels, const glm::dvec3& origin, CarFit& fit) {
  model.wheels.clear();
  if (wheels.corners) {
    for (size_t w = 0; w < 4; ++w) {
      const Piece& piece = (*wheels.corners)[w];
      fit.wheels[w] = wheelOf(piece.bounds);
      fit.wheels[w].centre -= origin;
      std::vector<bool> take(wheels.isWheel.size(), false);
      for (uint32_t t : piece.triangles) take[t] = true;
      auto [wheelMesh, wheelParts] = extract(model.mesh, model.parts, take, glm::vec3(-piece.bounds.centre()));
      model.wheels.push_back({std::move(wheelMesh), std::move(wheelParts)});
    }
    fit.modelWheels = 4;
  } else {
    fit.wheels = generatedWheels(fit.lowerBody);
  }
  double groundY = 0.0;
  for (const FittedWheel& wheel : fit.wheels) groundY += (wheel.centre.y - wheel.radius) / 4.0;
  fit.groundY = groundY;
}

// The collision body's overall size, and its mass: the sidecar's, else the reference car's scaled by
// the volume it fills.
void sizeAndMass(const FitSettings& settings, CarFit& fit) {
  const Box& lo = fit.lowerBody;
  const Box& up = fit.cabin;
  const double top = glm::length(up.halfExtents) > 0.0 ? up.centre.y + up.halfExtents.y : lo.halfExtents.y;
  fit.bodySize = {2.0 * std::max(lo.halfExtents.x, up.halfExtents.x), top + lo.halfExtents.y,
                  2.0 * std::max(lo.halfExtents.z, up.halfExtents.z)};
  // The reference height is measured from the ground, as a car's height is quoted.
  const double overallHeight = top - fit.groundY;
  const double volumeShare =
      (fit.bodySize.x * overallHeight * fit.bodySize.z) / (kReferenceSize.x * kReferenceSize.y * kReferenceSize.z);
  fit.mass = settings.mass ? *settings.mass : std::clamp(kReferenceMass * volumeShare, kMinMass, kMaxMass);
}

}  // namespace

std::optional<Axis> parseAxis(const std::string& text) {
  if (text == "+x") return Axis::PlusX;
  if (text == "-x") return Axis::MinusX;
  if (text == "+z") return Axis::PlusZ;
  if (text == "-z") return Axis::MinusZ;
  return std::nullopt;
}

const char* axisName(Axis axis) {
  switch (axis) {
    case Axis::PlusX: return "+x";
    case Axis::MinusX: return "-x";
    case Axis::MinusZ: return "-z";
    case Axis::PlusZ: break;
  }
  return "+z";
}

CarFit fitCar(CarModel& model, const FitSettings& settings) {
  CarFit fit;
  warp::SurfaceMesh& mesh = model.mesh;
  fit.verticesLoaded = mesh.positions.size();
  fit.zoneStiffness = settings.zoneStiffness;
  if (mesh.normals.size() != mesh.positions.size()) mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 1, 0));

  const NamedWheels named = namedWheels(model, settings);
  orient(model, settings, fit);
  const ModelWheels wheels = findWheels(mesh, named);
  FittedBody body = fitBody(model, wheels, settings, fit);
  takeWheels(model, wheels, body.origin, fit);
  sizeAndMass(settings, fit);

  checkFittedSize(model, fit);

  mesh = std::move(body.mesh);
  model.parts = std::move(body.parts);
  fit.vertices = mesh.positions.size();
  return fit;
}

}  // namespace crumple::model
