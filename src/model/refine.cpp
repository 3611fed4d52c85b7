// Edge refinement of coarse bodies: a dent can only move vertices that exist, and a 200-vertex
// body has none within a dent's reach of most contacts.
#include "crumple/model/car_fit.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <limits>
#include <unordered_map>

namespace crumple::model {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr int kMaxPasses = 24;  // each pass halves the long edges: 24 passes shrink any edge 16 million times

uint64_t edgeKey(uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

// The triangle (v[0], v[1], v[2]) with midpoints m[i] on edge (v[i], v[i+1]) (kNone: unsplit), as
// 1 to 4 triangles of the same winding.
void splitTriangle(std::array<uint32_t, 3> v, std::array<uint32_t, 3> m, std::vector<uint32_t>& out) {
  const int splits = int(m[0] != kNone) + int(m[1] != kNone) + int(m[2] != kNone);
  // Rotating corners and midpoints together keeps the winding; it brings the case to a fixed shape.
  const auto rotate = [&] {
    std::rotate(v.begin(), v.begin() + 1, v.end());
    std::rotate(m.begin(), m.begin() + 1, m.end());
  };
  switch (splits) {
    case 0: out.insert(out.end(), {v[0], v[1], v[2]}); return;
    case 1:
      while (m[0] == kNone) rotate();
      out.insert(out.end(), {v[0], m[0], v[2], m[0], v[1], v[2]});
      return;
    case 2:
      while (m[2] != kNone) rotate();  // the unsplit edge is (v2, v0)
      out.insert(out.end(), {m[0], v[1], m[1], v[0], m[0], m[1], v[0], m[1], v[2]});
      return;
    default:
      out.insert(out.end(), {v[0], m[0], m[2], v[1], m[1], m[0], v[2], m[2], m[1], m[0], m[1], m[2]});
  }
}

}  // namespace

void refineLongEdges(warp::SurfaceMesh& mesh, std::vector<ModelPart>& parts, double maxEdge, size_t vertexBudget) {
  const bool hasNormals = mesh.normals.size() == mesh.positions.size();
  const bool hasUvs = mesh.uvs.size() == mesh.positions.size();
  const double limit = maxEdge * maxEdge;
  for (int pass = 0; pass < kMaxPasses && mesh.positions.size() < vertexBudget; ++pass) {
    struct LongEdge {
      double length2;
      uint64_t key;
    };
    std::vector<LongEdge> edges;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = mesh.indices[t + size_t(k)], b = mesh.indices[t + size_t((k + 1) % 3)];
        const glm::dvec3 d = glm::dvec3(mesh.positions[a]) - glm::dvec3(mesh.positions[b]);
        const double length2 = glm::dot(d, d);
        if (length2 > limit) edges.push_back({length2, edgeKey(a, b)});
      }
    }
    std::sort(edges.begin(), edges.end(), [](const LongEdge& x, const LongEdge& y) { return x.key < y.key; });
    edges.erase(std::unique(edges.begin(), edges.end(), [](const LongEdge& x, const LongEdge& y) { return x.key == y.key; }),
                edges.end());
    if (edges.empty()) return;
    const size_t room = vertexBudget - mesh.positions.size();
    if (edges.size() > room) {
      // Only edges strictly longer than the first one left out: the two sides of a UV seam have the
      // same length, so they are split together or not at all (a split on one side only would crack).
      std::nth_element(edges.begin(), edges.begin() + long(room), edges.end(),
                       [](const LongEdge& x, const LongEdge& y) { return x.length2 > y.length2; });
      const double cut = edges[room].length2;
      std::erase_if(edges, [cut](const LongEdge& e) { return e.length2 <= cut; });
      if (edges.empty()) return;
    }
    std::unordered_map<uint64_t, uint32_t> midpoint;
    midpoint.reserve(edges.size() * 2);
    for (const LongEdge& edge : edges) {
      const auto a = uint32_t(edge.key >> 32), b = uint32_t(edge.key);
      midpoint.emplace(edge.key, uint32_t(mesh.positions.size()));
      // (pa + pb) * 0.5 is exact in either order, so welded copies of the edge get the same point.
      mesh.positions.push_back((mesh.positions[a] + mesh.positions[b]) * 0.5f);
      if (hasNormals) {
        const glm::vec3 sum = mesh.normals[a] + mesh.normals[b];
        mesh.normals.push_back(glm::length(sum) > 1e-6f ? glm::normalize(sum) : mesh.normals[a]);
      }
      if (hasUvs) mesh.uvs.push_back((mesh.uvs[a] + mesh.uvs[b]) * 0.5f);
    }
    const auto mid = [&](uint32_t a, uint32_t b) {
      const auto found = midpoint.find(edgeKey(a, b));
      return found == midpoint.end() ? kNone : found->second;
    };
    std::vector<uint32_t> indices;
    indices.reserve(mesh.indices.size() + edges.size() * 9);
    for (ModelPart& part : parts) {
      const size_t first = indices.size();
      for (size_t t = part.firstIndex; t + 2 < size_t(part.firstIndex) + part.indexCount; t += 3) {
        const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        splitTriangle({a, b, c}, {mid(a, b), mid(b, c), mid(c, a)}, indices);
      }
      part.firstIndex = uint32_t(first);
      part.indexCount = uint32_t(indices.size() - first);
    }
    mesh.indices = std::move(indices);
  }
}

}  // namespace crumple::model
