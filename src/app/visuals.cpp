#include "crumple/app/visuals.hpp"

#include "crumple/app/car_setup.hpp"
#include "crumple/game/drivers.hpp"

#include <glm/geometric.hpp>

#include <cstdio>

#include <algorithm>
#include <cmath>

namespace crumple::app {

std::string formatLapTime(double seconds) {
  if (seconds <= 0.0) return "-:--.--";
  char text[32];
  std::snprintf(text, sizeof text, "%d:%05.2f", int(seconds / 60.0), seconds - 60.0 * int(seconds / 60.0));
  return text;
}

std::string speedText(const physics::VehicleState& car) {
  char text[64];
  std::snprintf(text, sizeof text, "%3.0f km/h   gear %s\n", std::abs(car.speed) * 3.6, car.gear < 0 ? "R" : std::to_string(car.gear).c_str());
  return text;
}

namespace {

const glm::vec4 kGrass{0.30f, 0.50f, 0.22f, 1.0f};
const glm::vec4 kAsphalt{0.24f, 0.24f, 0.26f, 1.0f};
const glm::vec4 kKerbRed{0.78f, 0.12f, 0.10f, 1.0f};
const glm::vec4 kKerbWhite{0.92f, 0.92f, 0.92f, 1.0f};
const glm::vec4 kConcrete{0.66f, 0.66f, 0.63f, 1.0f};
const glm::vec4 kSteel{0.74f, 0.76f, 0.80f, 1.0f};
const glm::vec4 kPost{0.95f, 0.75f, 0.10f, 1.0f};
const glm::vec4 kLine{0.95f, 0.95f, 0.92f, 1.0f};
const glm::vec4 kNone{0.0f};  // a band colour that leaves its quads out (dashed lines)
constexpr float kTextureTile = 4.0f;  // m of ground per repeat of the grass and asphalt textures

// Deterministic scatter (trees, crowd): the same scenery every run.
double scatter(uint32_t i, uint32_t salt) {
  uint32_t h = i * 0x9e3779b1u ^ salt * 0x85ebca77u;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  return double(h & 0xffffffu) / double(0x1000000);
}

glm::vec3 ground(const glm::dvec2& p, float height) { return {float(p.x), height, float(p.y)}; }

// A flat quad facing +Y (a, b, c, d counter-clockwise seen from above).
void appendQuad(render::StaticMesh& mesh, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d,
                const glm::vec4& colour) {
  const auto base = static_cast<uint32_t>(mesh.positions.size());
  for (const glm::vec3& p : {a, b, c, d}) {
    mesh.positions.push_back(p);
    mesh.normals.push_back({0.0f, 1.0f, 0.0f});
    mesh.colours.push_back(colour);
    // Textured ground: planar UVs in world metres, so tiles of every mesh line up.
    if (mesh.surface != render::Surface::Plain) mesh.uvs.push_back(glm::vec2(p.x, p.z) / kTextureTile);
  }
  mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// A grass plane in tiles (so per-vertex fog and lighting vary across it), centred on the scene.
render::StaticMesh groundPlane(const glm::dvec2& centre, double halfSize, const glm::vec4& colour, const glm::vec4& alternate) {
  render::StaticMesh mesh;
  mesh.surface = render::Surface::Grass;
  constexpr int kTiles = 40;
  const double tile = 2.0 * halfSize / kTiles;
  for (int i = 0; i < kTiles; ++i)
    for (int j = 0; j < kTiles; ++j) {
      const double x0 = centre.x - halfSize + i * tile, z0 = centre.y - halfSize + j * tile;
      const glm::vec4& c = (i + j) % 2 ? colour : alternate;
      appendQuad(mesh, {x0, 0.0, z0 + tile}, {x0 + tile, 0.0, z0 + tile}, {x0 + tile, 0.0, z0}, {x0, 0.0, z0}, c);
    }
  return mesh;
}

// A band along the track between two lateral offsets, in pieces of `piece` samples with alternating colours.
void appendBand(render::StaticMesh& mesh, const game::Track& track, double inner, double outer, float height, int piece,
                const glm::vec4& colour, const glm::vec4& alternate) {
  const auto& samples = track.samples();
  const size_t n = samples.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& a = samples[i];
    const auto& b = samples[(i + 1) % n];
    const glm::dvec2 la = game::leftOf(a.tangent), lb = game::leftOf(b.tangent);
    const glm::vec4& c = (int(i) / piece) % 2 ? alternate : colour;
    if (c.a == 0.0f) continue;
    // Wound counter-clockwise from above whichever side of the centreline the band is on.
    const glm::vec3 p0 = ground(a.point + la * inner, height), p1 = ground(a.point + la * outer, height);
    const glm::vec3 p2 = ground(b.point + lb * outer, height), p3 = ground(b.point + lb * inner, height);
    if (outer > inner) appendQuad(mesh, p0, p3, p2, p1, c);
    else appendQuad(mesh, p0, p1, p2, p3, c);
  }
}

// A wall box as a concrete wall with a steel guard rail (two beams on posts' heads) along each face.
void appendArmco(render::StaticMesh& mesh, const physics::StaticBox& wall) {
  const glm::vec3 centre(wall.centre), half(wall.halfExtents);
  const float heading = float(wall.heading);
  render::appendBox(mesh, {centre, half, heading, kConcrete});
  const glm::vec3 across(std::cos(heading), 0.0f, -std::sin(heading));  // the box's local +X in the world
  for (float side : {1.0f, -1.0f})
    for (float height : {0.50f, 0.78f}) {
      const glm::vec3 rail = glm::vec3(centre.x, height, centre.z) + across * (side * (half.x + 0.04f));
      render::appendBox(mesh, {rail, glm::vec3(0.04f, 0.11f, half.z), heading, kSteel});
    }
}

// Two posts and a beam over the start line with the five red start lights.
void appendGantry(render::StaticMesh& mesh, const game::Track& track) {
  const game::TrackSample start = track.sampleAt(0.0);
  const glm::dvec2 left = game::leftOf(start.tangent);
  const float heading = float(game::headingOf(start.tangent));
  const double reach = track.settings().width / 2.0 + 1.4;
  for (double side : {1.0, -1.0}) {
    const glm::dvec2 p = start.point + left * (side * reach);
    render::appendBox(mesh, {glm::vec3(p.x, 3.6, p.y), glm::vec3(0.25f, 3.6f, 0.25f), heading, kSteel});
  }
  const glm::vec4 beamColour{0.15f, 0.16f, 0.20f, 1.0f};
  render::appendBox(mesh, {glm::vec3(start.point.x, 6.9, start.point.y), glm::vec3(float(reach), 0.45f, 0.35f), heading + 1.5707963f,
                           beamColour});
  for (int i = -2; i <= 2; ++i) {
    const glm::dvec2 p = start.point + left * (0.9 * i) - start.tangent * 0.4;
    render::appendBox(mesh, {glm::vec3(p.x, 6.9, p.y), glm::vec3(0.28f, 0.28f, 0.06f), heading, {1.0f, 0.12f, 0.08f, 1.0f}});
  }
}

// The side of the track at distance d with open ground beyond it: +1 left, -1 right.
double openSide(const game::Track& track, double d) {
  const game::TrackSample s = track.sampleAt(d);
  const glm::dvec2 left = game::leftOf(s.tangent);
  const double probe = track.settings().width / 2.0 + 40.0;
  return std::abs(track.project(s.point + left * probe).lateral) >= std::abs(track.project(s.point - left * probe).lateral) ? 1.0 : -1.0;
}

// Stepped concrete tiers with a crowd, under a roof, beside the start straight.
void appendGrandstand(render::StaticMesh& mesh, const game::Track& track) {
  const game::TrackSample start = track.sampleAt(0.0);
  const glm::dvec2 out = game::leftOf(start.tangent) * openSide(track, 0.0);
  const float heading = float(game::headingOf(start.tangent));
  constexpr int kTiers = 8;
  constexpr double kHalfLength = 40.0, kStep = 0.9, kRise = 0.55;
  const double first = track.settings().width / 2.0 + 6.0;
  const glm::vec4 shirts[] = {{0.8f, 0.15f, 0.1f, 1}, {0.15f, 0.3f, 0.75f, 1}, {0.9f, 0.85f, 0.8f, 1}, {0.95f, 0.75f, 0.1f, 1},
                              {0.2f, 0.55f, 0.25f, 1}, {0.1f, 0.1f, 0.12f, 1}};
  for (int tier = 0; tier < kTiers; ++tier) {
    const double top = 0.6 + kRise * tier;
    const glm::dvec2 c = start.point + out * (first + kStep * (tier + 0.5));
    render::appendBox(mesh, {glm::vec3(c.x, top / 2.0, c.y), glm::vec3(float(kStep / 2.0), float(top / 2.0), float(kHalfLength)), heading,
                             kConcrete});
    for (int seat = 0; double(seat) * 0.6 < 2.0 * kHalfLength; ++seat) {
      const uint32_t id = uint32_t(tier * 1000 + seat);
      if (scatter(id, 1) < 0.18) continue;  // empty seats
      const glm::dvec2 p = c + start.tangent * (-kHalfLength + 0.3 + 0.6 * seat);
      render::appendBox(mesh, {glm::vec3(p.x, top + 0.35, p.y), glm::vec3(0.17f, 0.35f, 0.2f), heading,
                               shirts[size_t(scatter(id, 2) * 6.0) % 6]});
    }
  }
  const double back = first + kStep * kTiers;
  const glm::dvec2 roof = start.point + out * (first + kStep * kTiers / 2.0);
  const double roofY = 0.6 + kRise * kTiers + 2.6;
  render::appendBox(mesh, {glm::vec3(roof.x, roofY, roof.y), glm::vec3(float(kStep * kTiers / 2.0 + 0.8), 0.12f, float(kHalfLength + 1.0)),
                           heading, {0.88f, 0.88f, 0.90f, 1.0f}});
  for (double along = -kHalfLength; along <= kHalfLength; along += 10.0) {
    const glm::dvec2 p = start.point + out * back + start.tangent * along;
    render::appendBox(mesh, {glm::vec3(p.x, roofY / 2.0, p.y), glm::vec3(0.15f, float(roofY / 2.0), 0.15f), heading, kSteel});
  }
}

std::vector<render::StaticMesh> raceScenery(const game::Session& session) {
  const game::Track& track = *session.track();
  const double half = track.settings().width / 2.0;
  const glm::dvec2 lo = track.lowerCorner(), hi = track.upperCorner();
  std::vector<render::StaticMesh> meshes;
  meshes.push_back(groundPlane((lo + hi) * 0.5, std::max(hi.x - lo.x, hi.y - lo.y) * 0.5 + 300.0, kGrass,
                               kGrass * glm::vec4(0.92f, 0.95f, 0.92f, 1.0f)));
  render::StaticMesh road;
  road.surface = render::Surface::Asphalt;
  appendBand(road, track, -half, half, 0.01f, 1000000, kAsphalt, kAsphalt);
  appendBand(road, track, half - 1.2, half, 0.02f, 2, kKerbRed, kKerbWhite);
  appendBand(road, track, -half + 1.2, -half, 0.02f, 2, kKerbRed, kKerbWhite);
  // Edge lines inside the kerbs and a dashed centre line (4 m dashes, 8 m gaps).
  appendBand(road, track, half - 1.55, half - 1.35, 0.02f, 1000000, kLine, kLine);
  appendBand(road, track, -half + 1.35, -half + 1.55, 0.02f, 1000000, kLine, kLine);
  appendBand(road, track, -0.1, 0.1, 0.02f, 2, kNone, kLine);
  appendBand(road, track, 0.1, -0.1, 0.02f, 2, kNone, kLine);
  // Start/finish line: a chequered strip across the road at distance 0.
  const game::TrackSample start = track.sampleAt(0.0);
  const glm::dvec2 left = game::leftOf(start.tangent);
  constexpr int kSquares = 16;
  for (int row = 0; row < 2; ++row)
    for (int i = 0; i < kSquares; ++i) {
      const double l0 = -half + 2.0 * half * i / kSquares, l1 = -half + 2.0 * half * (i + 1) / kSquares;
      const glm::dvec2 f0 = start.tangent * (row * 1.0), f1 = start.tangent * (row * 1.0 + 1.0);
      const glm::vec4& c = (i + row) % 2 ? kKerbWhite : glm::vec4(0.05f, 0.05f, 0.05f, 1.0f);
      appendQuad(road, ground(start.point + left * l0 + f0, 0.03f), ground(start.point + left * l0 + f1, 0.03f),
                 ground(start.point + left * l1 + f1, 0.03f), ground(start.point + left * l1 + f0, 0.03f), c);
    }
  meshes.push_back(std::move(road));

  render::StaticMesh walls;
  for (const physics::StaticBox& b : session.walls()) appendArmco(walls, b);
  appendGantry(walls, track);
  appendGrandstand(walls, track);
  // Distance posts outside the walls every 40 m: something passing by tells the speed.
  for (double d = 0.0; d < track.length(); d += 40.0) {
    const game::TrackSample s = track.sampleAt(d);
    const glm::dvec2 l = game::leftOf(s.tangent);
    for (double side : {1.0, -1.0}) {
      const glm::dvec2 p = s.point + l * (side * (half + 4.0));
      render::appendBox(walls, {glm::vec3(p.x, 2.0, p.y), glm::vec3(0.2f, 2.0f, 0.2f), 0.0f, kPost});
    }
  }
  meshes.push_back(std::move(walls));
  return meshes;
}

std::vector<render::StaticMesh> arenaScenery(const game::Session& session) {
  std::vector<render::StaticMesh> meshes;
  meshes.push_back(groundPlane({0.0, 0.0}, 400.0, kGrass, kGrass * glm::vec4(0.92f, 0.95f, 0.92f, 1.0f)));
  double half = 0.0;
  for (const physics::StaticBox& b : session.walls()) half = std::max({half, std::abs(b.centre.x), std::abs(b.centre.z)});
  // Chequered floor inside the walls, 5 m squares, so motion and distance read at a glance.
  render::StaticMesh floor;
  floor.surface = render::Surface::Asphalt;
  const int squares = int(std::ceil(2.0 * half / 5.0));
  for (int i = 0; i < squares; ++i)
    for (int j = 0; j < squares; ++j) {
      const double x0 = -half + 5.0 * i, z0 = -half + 5.0 * j;
      const double x1 = std::min(half, x0 + 5.0), z1 = std::min(half, z0 + 5.0);
      const glm::vec4 c = (i + j) % 2 ? kAsphalt : kAsphalt * glm::vec4(1.25f, 1.25f, 1.25f, 1.0f);
      appendQuad(floor, {x0, 0.01, z1}, {x1, 0.01, z1}, {x1, 0.01, z0}, {x0, 0.01, z0}, c);
    }
  meshes.push_back(std::move(floor));
  render::StaticMesh walls;
  for (const physics::StaticBox& b : session.walls()) appendArmco(walls, b);
  meshes.push_back(std::move(walls));
  return meshes;
}

// The car's scrape strokes as the renderer draws them (floats, car-local, the face by zone number).
std::vector<render::ScrapeMark> scrapeMarks(const physics::DamageState& damage) {
  std::vector<render::ScrapeMark> marks;
  const auto point = [](const std::array<double, 3>& p) { return glm::vec3(float(p[0]), float(p[1]), float(p[2])); };
  for (int i = 0; i < damage.strokeCount; ++i) {
    const physics::ScrapeStroke& stroke = damage.strokes[size_t(i)];
    marks.push_back({int(stroke.zone), point(stroke.from), point(stroke.to), float(stroke.width)});
  }
  return marks;
}

}  // namespace

std::vector<render::StaticMesh> sceneryFor(const game::Session& session) {
  return session.track() ? raceScenery(session) : arenaScenery(session);
}

std::vector<render::TreeVisual> treesFor(const game::Session& session) {
  std::vector<render::TreeVisual> trees;
  const game::Track* track = session.track();
  glm::dvec2 lo(-120.0), hi(120.0);
  if (track) {
    lo = track->lowerCorner() - glm::dvec2(120.0);
    hi = track->upperCorner() + glm::dvec2(120.0);
  }
  const double clearance = track ? track->settings().width / 2.0 + 14.0 : 0.0;
  for (uint32_t i = 0; i < 320; ++i) {
    const glm::dvec2 p(glm::mix(lo.x, hi.x, scatter(i, 3)), glm::mix(lo.y, hi.y, scatter(i, 4)));
    if (track ? std::abs(track->project(p).lateral) < clearance : std::max(std::abs(p.x), std::abs(p.y)) < 60.0) continue;
    trees.push_back({glm::vec3(float(p.x), 0.0f, float(p.y)), float(7.0 + 6.0 * scatter(i, 5))});
  }
  return trees;
}

render::CarPoses carPoses(const physics::VehicleState& state) {
  render::CarPoses poses;
  poses.body = {glm::vec3(state.chassis.position), glm::quat(state.chassis.rotation)};
  for (size_t w = 0; w < poses.wheels.size(); ++w)
    poses.wheels[w] = {glm::vec3(state.wheels[w].position), glm::quat(state.wheels[w].rotation)};
  return poses;
}

render::CarPoses carPoses(const physics::VehicleState& state, const physics::DamageState& damage) {
  render::CarPoses poses = carPoses(state);
  poses.piecesOff = damage.detachedPartMask | damage.hangingPartMask;
  poses.brokenPanes = damage.brokenPanes;
  poses.crackedPanes = damage.crackedPanes;
  poses.scrapes = scrapeMarks(damage);
  return poses;
}

render::CarPoses carPoses(const physics::World& world, int car, std::span<const physics::PartDebris> debris) {
  // A hanging part is drawn where its body swings on the hinge, as a torn-off one where it lies.
  render::CarPoses poses = carPoses(world.car(car), world.damage(car));
  for (const physics::PartDebris& piece : debris) {
    if (piece.car != car) continue;
    // The piece's vertices are car-local; its body started at localOffset, turned as the car was.
    const glm::quat rotation(piece.pose.rotation);
    const glm::vec3 origin = glm::vec3(piece.pose.position) - rotation * glm::vec3(piece.localOffset);
    poses.loosePieces.push_back({int(piece.kind), {origin, rotation}});
  }
  return poses;
}

render::WindowSettings windowSettingsFor(const Options& options) {
  render::WindowSettings settings;
  settings.width = options.width.value_or(settings.width);
  settings.height = options.height.value_or(settings.height);
  settings.vsync = options.vsync;
  return settings;
}

std::vector<glm::vec3> carPaints(const game::Session& session) {
  std::vector<glm::vec3> paints;
  for (int car = 0; car < session.carCount(); ++car) paints.push_back(session.carPaint(car));
  return paints;
}

void addScene(render::Renderer& renderer, const std::vector<const model::CarModel*>& models, const game::Session& session,
              const CarBodies& bodies, const std::vector<glm::vec3>& paints, float boundsPadding) {
  for (int car = 0; car < session.carCount() && car < bodies.count(); ++car) {
    const model::CarModel& model = *models.at(size_t(car));
    std::vector<int> pieceOfPart;  // the renderer's piece of each model part: its PartKind, -1 for the body
    for (const auto& kind : detachableKinds(model)) pieceOfPart.push_back(kind ? int(*kind) : -1);
    const physics::VehicleSettings& vehicle = session.world().carSettings(car);
    const warp::DeformableBody& body = bodies.body(car);
    renderer.addCar(model, body.positions(), body.normals(), paints.at(size_t(car)),
                    {float(vehicle.wheelRadius), float(vehicle.wheelWidth)}, boundsPadding, pieceOfPart, model.levels);
  }
  for (const render::StaticMesh& mesh : sceneryFor(session)) renderer.addStaticMesh(mesh);
  renderer.addTrees(treesFor(session));
}

void fillMinimap(const game::Session& session, render::HudContent& hud) {
  const game::Track* track = session.track();
  if (!track) return;
  const glm::dvec2 lo = track->lowerCorner(), hi = track->upperCorner();
  const double size = std::max(hi.x - lo.x, hi.y - lo.y) + 20.0;
  const glm::dvec2 origin = (lo + hi) * 0.5 - glm::dvec2(size * 0.5);
  // Screen u grows to the right, v downwards; the map is seen from above with +Z up the screen.
  auto toMap = [&](const glm::dvec2& p) {
    return render::HudContent::Dot{float(1.0 - (p.x - origin.x) / size), float(1.0 - (p.y - origin.y) / size), {}};
  };
  const auto& samples = track->samples();
  const size_t stride = std::max<size_t>(1, samples.size() / 160);
  for (size_t i = 0; i < samples.size(); i += stride) {
    auto dot = toMap(samples[i].point);
    dot.colour = {0.85f, 0.85f, 0.85f, 0.8f};
    hud.trackDots.push_back(dot);
  }
  for (int car = 0; car < session.carCount(); ++car) {
    const glm::dvec3 p = session.world().car(car).chassis.position;
    auto dot = toMap({p.x, p.z});
    dot.colour = glm::vec4(session.carPaint(car), 1.0f);
    hud.carDots.push_back(dot);
  }
}

void CameraRig::cycle() {
  switch (mode_) {
    case CameraMode::Chase: mode_ = CameraMode::Hood; break;
    case CameraMode::Hood: mode_ = CameraMode::Orbit; break;
    case CameraMode::Orbit: mode_ = CameraMode::Crash; break;
    case CameraMode::Crash: mode_ = CameraMode::Chase; break;
  }
  placed_ = false;
}

render::CameraView CameraRig::chase(const game::Session& session, const physics::VehicleState& car, double dt) {
  const double heading = game::carHeading(car);
  const glm::dvec3 forward(std::sin(heading), 0.0, std::cos(heading));
  const glm::dvec3 target = car.chassis.position + glm::dvec3(0.0, 0.9, 0.0);
  glm::dvec3 wanted = car.chassis.position - forward * 7.5 + glm::dvec3(0.0, 2.8, 0.0);
  if (const game::Track* track = session.track()) {
    // Keep the camera inside the walls, so a car hugging a wall is not hidden behind it.
    const game::TrackProjection p = track->project({wanted.x, wanted.z});
    const double limit = track->settings().width / 2.0 - 0.8;
    if (std::abs(p.lateral) > limit) {
      const game::TrackSample s = track->sampleAt(p.distance);
      const glm::dvec2 left = game::leftOf(s.tangent);
      const glm::dvec2 inside = s.point + left * std::clamp(p.lateral, -limit, limit);
      const glm::dvec2 along = glm::dvec2(wanted.x, wanted.z) - s.point - left * p.lateral;
      wanted.x = inside.x + along.x;
      wanted.z = inside.y + along.y;
    }
  }
  // Exponential smoothing: the camera trails the car's turns instead of snapping with them.
  const double blend = placed_ ? 1.0 - std::exp(-dt * 6.0) : 1.0;
  eye_ += (wanted - eye_) * blend;
  placed_ = true;
  return {glm::vec3(eye_), glm::vec3(target), 0.95f};
}

// Looks at the deepest crush among the scripted crash's cars, from outside that zone and off to the
// side where the crush is: driven by physics state only, so the view is the same with and without
// --no-deform. Before anything has crushed, it frames the cars on their way in.
render::CameraView CameraRig::crash(const game::Session& session) const {
  const physics::World& world = session.world();
  if (session.settings().kind == game::ScenarioKind::Pileup) return {{0.0f, 30.0f, -42.0f}, {0.0f, 0.0f, 0.0f}, 0.9f};
  if (session.settings().kind == game::ScenarioKind::Arena) return {{0.0f, 16.0f, -21.0f}, {0.0f, 0.0f, 0.0f}, 0.9f};
  if (session.settings().kind == game::ScenarioKind::Derby) return {{0.0f, 34.0f, -48.0f}, {0.0f, 0.0f, 0.0f}, 0.9f};
  const bool twoCars = session.settings().kind != game::ScenarioKind::Wall && world.carCount() > 1;
  // Scale of the view, so two cars that have backed apart both stay in it.
  const double frame = twoCars ? std::max(1.0, glm::distance(world.car(0).chassis.position, world.car(1).chassis.position) / 5.5) : 1.0;
  int car = 0;
  physics::Zone zone = physics::Zone::Front;
  double deepest = 0.0;
  for (int c = 0; c < (twoCars ? 2 : 1); ++c)
    for (int z = 0; z < physics::kZones; ++z)
      if (const double d = world.damage(c).zones[size_t(z)].deepest(); d > deepest) deepest = d, car = c, zone = physics::Zone(z);
  constexpr double kCrushSeen = 0.02;  // m
  if (deepest < kCrushSeen) {
    glm::dvec3 focus = world.car(0).chassis.position;
    if (twoCars) focus = (focus + world.car(1).chassis.position) * 0.5;
    else focus += glm::dvec3(0.0, 0.0, 1.5);
    return {glm::vec3(focus + glm::dvec3(5.0, 3.8, 1.8) * frame), glm::vec3(focus), 0.75f};
  }
  const physics::ZoneCrush& crush = world.damage(car).zone(zone);
  // Where along the zone the crush lies (its depth-weighted centre), in -1..1 of the span.
  double weighted = 0.0, total = 0.0;
  for (int bin = 0; bin < physics::kCrushBins; ++bin) {
    weighted += crush.depth[size_t(bin)] * ((bin + 0.5) / physics::kCrushBins * 2.0 - 1.0);
    total += crush.depth[size_t(bin)];
  }
  const double along = weighted / total >= 0.0 ? 1.0 : -1.0;
  const glm::dvec3 outward[physics::kZones] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}};
  const glm::dvec3 out = outward[size_t(zone)];
  const bool endOn = zone == physics::Zone::Front || zone == physics::Zone::Rear;
  const glm::dvec3 side = endOn ? glm::dvec3(along, 0, 0) : glm::dvec3(0, 0, along);
  const physics::VehicleState state = world.car(car);
  const glm::dvec3 extent = session.settings().vehicle.chassisHalfExtents;
  const glm::dvec3 anchor = state.chassis.position + state.chassis.rotation * (out * extent);
  // Offsets turn with the car's heading only: a car on its side must not roll the camera.
  const glm::dquat yaw = glm::angleAxis(game::carHeading(state), glm::dvec3(0, 1, 0));
  const glm::dvec3 offset = endOn ? out * 1.8 + side * 4.5 : out * 4.5 + side * 1.8;
  // The first of these views the sight line reaches the zone from, swinging round it and then
  // rising: a wall or the other car must not stand between the camera and the crush.
  constexpr double kSwings[] = {0.0, 40.0, -40.0, 80.0, -80.0, 120.0, -120.0, 180.0};  // degrees
  glm::dvec3 eye{0.0};
  for (double rise : {3.2, 6.0, 10.0}) {
    for (double swing : kSwings) {
      const glm::dquat turn = glm::angleAxis(glm::radians(swing), glm::dvec3(0, 1, 0));
      eye = anchor + turn * (yaw * (offset * frame)) + glm::dvec3(0.0, rise * frame, 0.0);
      if (!sightBlocked(session, car, eye, anchor)) return {glm::vec3(eye), glm::vec3(anchor), 0.75f};
    }
  }
  return {glm::vec3(eye), glm::vec3(anchor), 0.75f};  // from above, over everything
}

namespace {

// Whether the segment from a to b (in the box's frame) meets the box of half extents h about the
// origin: the slab test.
bool segmentMeetsBox(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& h) {
  double enter = 0.0, leave = 1.0;
  const glm::dvec3 d = b - a;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(d[axis]) < 1e-12) {
      if (std::abs(a[axis]) > h[axis]) return false;
      continue;
    }
    double t0 = (-h[axis] - a[axis]) / d[axis], t1 = (h[axis] - a[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0), leave = std::min(leave, t1);
    if (enter > leave) return false;
  }
  return true;
}

}  // namespace

bool sightBlocked(const game::Session& session, int targetCar, const glm::dvec3& eye, const glm::dvec3& target) {
  constexpr double kUntested = 1.0;  // m before the target
  const double length = glm::distance(eye, target);
  if (!(length > kUntested)) return false;
  const glm::dvec3 end = eye + (target - eye) * ((length - kUntested) / length);
  for (const physics::StaticBox& wall : session.walls()) {
    const glm::dquat unturn = glm::angleAxis(-wall.heading, glm::dvec3(0, 1, 0));
    if (segmentMeetsBox(unturn * (eye - wall.centre), unturn * (end - wall.centre), wall.halfExtents)) return true;
  }
  const physics::World& world = session.world();
  for (int c = 0; c < world.carCount(); ++c) {
    if (c == targetCar) continue;
    const physics::VehicleSettings& s = world.carSettings(c);
    const physics::VehicleState state = world.car(c);
    // The lower box grown up to the greenhouse's top, about its own centre.
    const double top = s.cabinOffset.y + s.cabinHalfExtents.y;
    const glm::dvec3 half(s.chassisHalfExtents.x, 0.5 * (top + s.chassisHalfExtents.y), s.chassisHalfExtents.z);
    const glm::dvec3 centre = state.chassis.position + state.chassis.rotation * glm::dvec3(0.0, half.y - s.chassisHalfExtents.y, 0.0);
    const glm::dquat unturn = glm::inverse(state.chassis.rotation);
    if (segmentMeetsBox(unturn * (eye - centre), unturn * (end - centre), half)) return true;
  }
  return false;
}

render::CameraView CameraRig::update(const game::Session& session, int focusCar, double dt) {
  if (mode_ == CameraMode::Crash) return crash(session);
  return update(session, session.world().car(focusCar), dt);
}

render::CameraView CameraRig::update(const game::Session& session, const physics::VehicleState& car, double dt) {
  const double heading = game::carHeading(car);
  const glm::dvec3 forward(std::sin(heading), 0.0, std::cos(heading));
  switch (mode_) {
    case CameraMode::Chase: return chase(session, car, dt);
    case CameraMode::Hood: {
      const glm::dvec3 eye = car.chassis.position + car.chassis.rotation * glm::dvec3(0.0, 0.75, 0.3);
      return {glm::vec3(eye), glm::vec3(eye + forward * 20.0 - glm::dvec3(0.0, 0.5, 0.0)), 1.1f};
    }
    case CameraMode::Orbit: {
      // Circles the car in its own heading frame, so the car's turns don't swing the view.
      orbitAngle_ += dt * 0.35;
      const double around = heading + orbitAngle_;
      const glm::dvec3 eye = car.chassis.position + glm::dvec3(8.0 * std::sin(around), 3.0, 8.0 * std::cos(around));
      return {glm::vec3(eye), glm::vec3(car.chassis.position), 0.9f};
    }
    case CameraMode::Crash: return chase(session, car, dt);
  }
  return {};
}

}  // namespace crumple::app
