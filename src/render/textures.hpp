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

// Cracks in a pane of glass, radiating from an impact at the middle (0.5, 0.5) with rings of cracks
// between the rays, all within the circle of radius 0.5: white, alpha the crack's strength (0 where
// the glass is whole). Drawn over the glass by its alpha.
Image crackTexture(int size);
// A lamp whose glass has gone: the bare reflector bowl, dull and unlit, in the middle of a dark
// housing (the same circle as the crack texture).
Image deadLampTexture(int size);

// The environment seen in direction d (unit, world): sky gradient with clouds above the horizon, a
// tree line on it, fields below. Colours are display values 0..1.
glm::vec3 environmentColour(const glm::vec3& d);
// The six faces of a cube map of environmentColour in GL's order (+X, -X, +Y, -Y, +Z, -Z), each
// size x size, rows top first as GL reads them.
std::array<Image, 6> environmentFaces(int size);

}  // namespace crumple::render
