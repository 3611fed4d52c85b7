#pragma once
// A procedural sedan body, the stand-in car model that make_car_model writes to media/.
//
// The lower body is a rounded box that fills the physics chassis box (PhysicsSettings'
// chassisHalfExtents 0.9 x 0.4 x 2.1 m), so contact points ODE reports on the box lie within a few
// centimetres of the visible surface; the cabin rises above the box's top face.
#include "crumple/warp/warp.hpp"

#include <glm/vec3.hpp>

namespace crumple::tools {

// Half extents of the lower body, m; equal to the physics chassis box.
inline constexpr glm::vec3 kLowerBodyHalfExtents{0.90f, 0.40f, 2.10f};
// Radius of every edge of the lower body, m. Small, because a box corner is
// (sqrt(3) - 1) * radius away from the rounded surface.
inline constexpr float kLowerBodyEdgeRadius = 0.06f;
// Height of the roof above the lower body's top face, m.
inline constexpr float kCabinHeight = 0.50f;

// Car-local body (+X left, +Y up, +Z forward, centred in X/Z, lower body y in [-0.4, 0.4]) as a
// closed grid of rings along Z with flat end caps. Positions, smooth outward normals and UVs; the
// UV seam runs along the bottom centre line as duplicated vertices (same position and normal,
// different UV). The vertex count is within 5 % of targetVertices for targets of 2 000 and more.
warp::SurfaceMesh makeCarBody(int targetVertices);

}  // namespace crumple::tools
