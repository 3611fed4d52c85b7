#pragma once
// Levels of detail of a car body (LodLevel, model.hpp): simplified copies of its triangles made
// once at load. A level is an index list only, so whatever the warp draws on the body shows on
// every level as it is, and a switch of level never loses it.
#include "crumple/model/model.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace crumple::model {

// Share of the full detail's triangles that each simplified level aims at, coarser level by level.
inline constexpr float kLodTriangleShares[] = {0.25f, 0.06f};

// The simplified levels of a body (full detail is the model itself and not among them), each part
// simplified on its own so that its material and its piece (a door, a bumper) keep their own runs;
// a part's open edges stay where they are, so parts still meet. A level that saves less than a
// tenth of the previous one's vertices is left out: a small body may have none.
std::vector<LodLevel> makeLodLevels(const warp::SurfaceMesh& mesh, std::span<const ModelPart> parts);

// Distinct vertices that the triangles of `indices` use.
uint32_t usedVertexCount(std::span<const uint32_t> indices, size_t vertexCount);

}  // namespace crumple::model
