#pragma once
// Writes a car body as binary glTF (.glb) the way media/car.glb is made: one mesh, one triangle
// primitive with FLOAT POSITION (with min/max), NORMAL and TEXCOORD_0, UNSIGNED_INT indices and one
// paint material.
#include "crumple/warp/warp.hpp"

#include <string>

namespace crumple::tools {

// Base colour of the paint material: near white, so each car's livery tints it.
inline constexpr float kPaintBaseColour = 0.92f;

// False when the file cannot be written.
bool writeCarModel(const warp::SurfaceMesh& mesh, const std::string& path);

}  // namespace crumple::tools
