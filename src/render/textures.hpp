#pragma once
// Procedural pictures for the scene, RGBA8, generated at start-up (the project ships no image
// files): tileable grass and asphalt, a tree for billboards and the sky's cube map, which is also
// what paint, glass and chrome reflect.
#include "crumple/model/model.hpp"

#include <glm/vec3.hpp>

#include <array>

namespace crumple::render {

using model::Image;

// Tileable; mean brightness about 0.5, so a "modulate x2" blend keeps the vertex colours' average.
Image grassTexture(int size);
Image asphaltTexture(int size);
// A broadleaf tree's crown on a trunk, alpha 0 around it (alpha-tested billboards).
Image treeTexture(int size);

// The environment seen in direction d (unit, world): sky gradient with clouds above the horizon, a
// tree line on it, fields below. Colours are display values 0..1.
glm::vec3 environmentColour(const glm::vec3& d);
// The six faces of a cube map of environmentColour in GL's order (+X, -X, +Y, -Y, +Z, -Z), each
// size x size, rows top first as GL reads them.
std::array<Image, 6> environmentFaces(int size);

}  // namespace crumple::render
