#pragma once
// Small meshes for the warp tests, built in code so each test states its geometry.
#include "crumple/warp/warp.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <cstdint>
#include <numbers>

namespace crumple::warp::test {

// Flat sheet in the plane z = 0 facing +Z: (columns x rows) quads of side spacing, centred on the
// origin. When seamColumn is in (0, columns), that column of vertices is duplicated (as a glTF
// exporter does at a UV seam): quads left of it use one copy, quads right of it the other.
inline SurfaceMesh sheet(int columns, int rows, float spacing, int seamColumn = -1) {
  SurfaceMesh mesh;
  const bool split = seamColumn > 0 && seamColumn < columns;
  const int perRow = columns + 1 + (split ? 1 : 0);
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= columns; ++i) {
      const glm::vec3 p((i - columns / 2.0f) * spacing, (j - rows / 2.0f) * spacing, 0.0f);
      const int copies = split && i == seamColumn ? 2 : 1;
      for (int c = 0; c < copies; ++c) {
        mesh.positions.push_back(p);
        mesh.normals.push_back({0.0f, 0.0f, 1.0f});
        mesh.uvs.push_back({float(i) / columns + float(c), float(j) / rows});
      }
    }
  }
  // Vertex of grid point (i, j) as seen from the quad whose left column is quadColumn.
  const auto vertex = [&](int i, int j, int quadColumn) {
    int offset = i;
    if (split && i > seamColumn) offset = i + 1;
    if (split && i == seamColumn && quadColumn >= seamColumn) offset = i + 1;
    return uint32_t(j * perRow + offset);
  };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const uint32_t a = vertex(i, j, i), b = vertex(i + 1, j, i);
      const uint32_t c = vertex(i + 1, j + 1, i), d = vertex(i, j + 1, i);
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  }
  return mesh;
}

// Closed ellipsoid with semi-axes radii, latitude rows x longitude columns, poles on Y. Like an
// exported model it has duplicates: the seam column (longitude 0 and 2 pi) and every pole vertex.
inline SurfaceMesh ellipsoid(int rows, int columns, glm::vec3 radii) {
  SurfaceMesh mesh;
  const float pi = std::numbers::pi_v<float>;
  for (int j = 0; j <= rows; ++j) {
    const float latitude = -pi / 2 + pi * float(j) / float(rows);
    for (int i = 0; i <= columns; ++i) {
      const float longitude = 2 * pi * float(i % columns) / float(columns);
      const glm::vec3 unit(std::cos(latitude) * std::cos(longitude), std::sin(latitude),
                           std::cos(latitude) * std::sin(longitude));
      const bool pole = j == 0 || j == rows;
      const glm::vec3 axis(0.0f, j == 0 ? -1.0f : 1.0f, 0.0f);
      mesh.positions.push_back(pole ? axis * radii : unit * radii);
      mesh.normals.push_back(pole ? axis : glm::normalize(unit / radii));
      mesh.uvs.push_back({float(i) / columns, float(j) / rows});
    }
  }
  const auto at = [&](int i, int j) { return uint32_t(j * (columns + 1) + i); };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      // Counter-clockwise seen from outside.
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j),
                                               at(i, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  }
  return mesh;
}

// A front crush of `depth` m, even across the span (the whole width by default); hits over the
// whole height.
inline CrushState frontCrush(float depth, float spanLow = -0.9f, float spanHigh = 0.9f) {
  CrushState s;
  FaceCrush& f = s.faces[int(CrushFace::Front)];
  std::fill(std::begin(f.depth), std::end(f.depth), depth);
  f.spanLow = spanLow;
  f.spanHigh = spanHigh;
  f.hitLow = -0.7f;
  f.hitHigh = 0.7f;
  return s;
}

}  // namespace crumple::warp::test
