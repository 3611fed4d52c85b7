#include "crumple/model/inner_shell.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cctype>
#include <string>
#include <cmath>
#include <vector>

namespace crumple::model {
namespace {

// The body's skin in polar sections: per section along z, its middle (x = 0, y half-way up the
// section) and, per direction round it, how far out the skin lies.
struct Sections {
  float zLow = 0.0f, zStep = 0.0f;
  std::vector<float> middleY;              // per section
  std::vector<std::vector<float>> reach;   // per section, per direction: m; < 0 where no vertex lies
  int count = 0, around = 0;

  int sectionOf(float z) const { return std::clamp(int((z - zLow) / zStep), 0, count - 1); }
  int directionOf(float x, float y, int s) const {
    const float angle = std::atan2(y - middleY[size_t(s)], x);
    const int d = int(std::floor((angle + glm::pi<float>()) / glm::two_pi<float>() * float(around) + 0.5f));
    return (d % around + around) % around;
  }
  float angleOf(int d) const { return glm::two_pi<float>() * float(d) / float(around) - glm::pi<float>(); }
};

Sections measure(const warp::SurfaceMesh& mesh, const InnerShellSettings& settings) {
  Sections out;
  out.around = settings.around;
  glm::vec3 low(INFINITY), high(-INFINITY);
  for (const glm::vec3& p : mesh.positions) low = glm::min(low, p), high = glm::max(high, p);
  const int n = settings.sections;
  out.count = n;
  out.zLow = low.z;
  out.zStep = std::max(1e-4f, (high.z - low.z) / float(n));
  std::vector<float> yLow(size_t(n), INFINITY), yHigh(size_t(n), -INFINITY);
  for (const glm::vec3& p : mesh.positions) {
    const size_t s = size_t(out.sectionOf(p.z));
    yLow[s] = std::min(yLow[s], p.y), yHigh[s] = std::max(yHigh[s], p.y);
  }
  out.middleY.resize(size_t(n));
  for (size_t s = 0; s < size_t(n); ++s) out.middleY[s] = yLow[s] <= yHigh[s] ? 0.5f * (yLow[s] + yHigh[s]) : 0.5f * (low.y + high.y);
  out.reach.assign(size_t(n), std::vector<float>(size_t(settings.around), -1.0f));
  for (const glm::vec3& p : mesh.positions) {
    const int s = out.sectionOf(p.z);
    float& r = out.reach[size_t(s)][size_t(out.directionOf(p.x, p.y, s))];
    r = std::max(r, glm::length(glm::vec2(p.x, p.y - out.middleY[size_t(s)])));
  }
  return out;
}

// Directions no vertex lies in take the nearer of their known neighbours round the section;
// sections with none at all take the section before (or after) them.
void fillGaps(Sections& sections) {
  const int n = int(sections.reach.size()), around = sections.around;
  for (std::vector<float>& ring : sections.reach) {
    const std::vector<float> known = ring;
    for (int d = 0; d < around; ++d)
      for (int step = 1; ring[size_t(d)] < 0.0f && step <= around / 2; ++step) {
        const float a = known[size_t((d + step) % around)], b = known[size_t((d - step + around) % around)];
        if (a >= 0.0f || b >= 0.0f) ring[size_t(d)] = a >= 0.0f && b >= 0.0f ? std::min(a, b) : std::max(a, b);
      }
  }
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < n; ++i) {
      const int s = pass == 0 ? i : n - 1 - i, from = pass == 0 ? s - 1 : s + 1;
      if (from < 0 || from >= n || sections.reach[size_t(s)][0] >= 0.0f) continue;
      sections.reach[size_t(s)] = sections.reach[size_t(from)];
    }
}

// The tube's radius: the least reach of each direction and its neighbours round and along (so it
// stays inside where the skin curves in between them), less the inset.
std::vector<std::vector<float>> tubeRadii(const Sections& sections, float inset) {
  const int n = int(sections.reach.size()), around = sections.around;
  std::vector<std::vector<float>> radii(size_t(n), std::vector<float>(size_t(around), 0.0f));
  for (int s = 0; s < n; ++s)
    for (int d = 0; d < around; ++d) {
      float least = INFINITY;
      for (int ds = -1; ds <= 1; ++ds)
        for (int dd = -1; dd <= 1; ++dd) {
          const float r = sections.reach[size_t(std::clamp(s + ds, 0, n - 1))][size_t((d + dd + around) % around)];
          if (r >= 0.0f) least = std::min(least, r);
        }
      radii[size_t(s)][size_t(d)] = std::isfinite(least) ? std::max(0.01f, least - inset) : 0.01f;
    }
  return radii;
}

// A triangle facing the point `inside` (counter-clockwise seen from there).
void addFacing(warp::SurfaceMesh& mesh, uint32_t a, uint32_t b, uint32_t c, const glm::vec3& inside) {
  const glm::vec3 &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c];
  const bool towards = glm::dot(glm::cross(pb - pa, pc - pa), inside - pa) >= 0.0f;
  mesh.indices.insert(mesh.indices.end(), {a, towards ? b : c, towards ? c : b});
}

// A bulkhead across the tube at a ring (`around` vertices from `ring`), facing `facing` along z:
// a fan round the ring's middle.
void addBulkhead(warp::SurfaceMesh& mesh, uint32_t ring, int around, float facing) {
  glm::vec3 middle(0.0f);
  for (int d = 0; d < around; ++d) middle += mesh.positions[ring + uint32_t(d)];
  middle /= float(around);
  const uint32_t centre = uint32_t(mesh.positions.size());
  mesh.positions.push_back(middle);
  mesh.normals.emplace_back(0.0f, 0.0f, facing);
  const glm::vec3 seenFrom = middle + glm::vec3(0.0f, 0.0f, facing);
  for (int d = 0; d < around; ++d) addFacing(mesh, centre, ring + uint32_t(d), ring + uint32_t((d + 1) % around), seenFrom);
}

}  // namespace

bool hasInterior(const CarModel& model) {
  // Words an artist names the parts that close a car's insides by, in any node, mesh or material
  // name. Seats and a dashboard do not: they sit inside the tube, which closes what is around them.
  static constexpr const char* kWords[] = {"engine", "underbody", "floor", "radiator", "firewall", "chassis_frame"};
  for (const ModelPart& part : model.parts) {
    std::string names = part.node + "/" + part.mesh + "/" + part.material;
    std::transform(names.begin(), names.end(), names.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const char* word : kWords)
      if (names.find(word) != std::string::npos) return true;
  }
  return false;
}

size_t addInnerShell(CarModel& model, const InnerShellSettings& settings) {
  warp::SurfaceMesh& mesh = model.mesh;
  if (mesh.positions.empty() || settings.sections < 2 || settings.around < 3 || hasInterior(model)) return 0;
  Sections sections = measure(mesh, settings);
  fillGaps(sections);
  const std::vector<std::vector<float>> radii = tubeRadii(sections, settings.inset);
  const bool withUvs = mesh.uvs.size() == mesh.positions.size();
  const uint32_t first = uint32_t(mesh.positions.size());
  const size_t firstIndex = mesh.indices.size();
  const int n = settings.sections, around = settings.around;
  // Rings at the sections' middles (the first and last pulled in by the inset from the ends).
  for (int s = 0; s < n; ++s) {
    const float z = glm::clamp(sections.zLow + sections.zStep * (float(s) + 0.5f), sections.zLow + settings.inset,
                               sections.zLow + sections.zStep * float(n) - settings.inset);
    for (int d = 0; d < around; ++d) {
      const float angle = sections.angleOf(d);
      const glm::vec2 out(std::cos(angle), std::sin(angle));
      mesh.positions.emplace_back(radii[size_t(s)][size_t(d)] * out.x, sections.middleY[size_t(s)] + radii[size_t(s)][size_t(d)] * out.y, z);
      mesh.normals.emplace_back(-out.x, -out.y, 0.0f);  // into the tube: it is seen from inside
    }
  }
  const auto at = [&](int s, int d) { return first + uint32_t(s * around + (d % around)); };
  for (int s = 0; s + 1 < n; ++s)
    for (int d = 0; d < around; ++d) {
      const glm::vec3 axis(0.0f, 0.5f * (sections.middleY[size_t(s)] + sections.middleY[size_t(s + 1)]), mesh.positions[at(s, d)].z);
      addFacing(mesh, at(s, d), at(s + 1, d), at(s + 1, d + 1), axis);
      addFacing(mesh, at(s, d), at(s + 1, d + 1), at(s, d + 1), axis);
    }
  // Bulkheads where the crumple zones end, a fifth of the length in from each end (a firewall
  // behind the bay, one ahead of the boot): there crush hardly reaches, so they keep their shape
  // (caps at the very ends were the body's most stretched triangles in a hard crash).
  const int zone = std::max(1, int(std::lround(settings.bulkheadShare * float(n))));
  addBulkhead(mesh, first + uint32_t((n - 1 - zone) * around), around, 1.0f);
  addBulkhead(mesh, first + uint32_t(zone * around), around, -1.0f);
  if (withUvs) mesh.uvs.resize(mesh.positions.size(), glm::vec2(0.0f));
  ModelPart part;
  part.firstIndex = uint32_t(firstIndex);
  part.indexCount = uint32_t(mesh.indices.size() - firstIndex);
  part.baseColour = {0.20f, 0.20f, 0.21f, 1.0f};
  part.node = "body";
  part.mesh = kInnerShellMaterial;
  part.material = kInnerShellMaterial;
  part.metallic = 0.0f;
  part.roughness = 0.9f;
  part.emissive = glm::vec3(0.06f);  // a glow of its own, so its shapes show in the shade of the body around it
  model.parts.push_back(part);
  return mesh.positions.size() - first;
}

}  // namespace crumple::model
