#include "crumple/render/renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace crumple::render {

void appendBox(StaticMesh& mesh, const BoxVisual& box) {
  const float c = std::cos(box.heading), s = std::sin(box.heading);
  // Box frame to world: rotate about +Y by heading, then translate.
  auto toWorld = [&](const glm::vec3& v) { return box.centre + glm::vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z); };
  auto turn = [&](const glm::vec3& n) { return glm::vec3(c * n.x + s * n.z, n.y, -s * n.x + c * n.z); };
  const glm::vec3 h = box.halfExtents;
  // Each face: outward normal and two in-plane axes, so the four corners wind counter-clockwise.
  struct Face {
    glm::vec3 normal, u, v;
  };
  const Face faces[6] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  };
  for (const Face& face : faces) {
    const auto base = static_cast<uint32_t>(mesh.positions.size());
    const glm::vec3 centre = face.normal * h;
    const glm::vec3 u = face.u * h, v = face.v * h;
    for (const glm::vec2 corner : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
      mesh.positions.push_back(toWorld(centre + corner.x * u + corner.y * v));
      mesh.normals.push_back(turn(face.normal));
      mesh.colours.push_back(box.colour);
    }
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
}

}  // namespace crumple::render
