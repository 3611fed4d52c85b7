#pragma once
// Whether every coordinate of a drawn or simulated point is a number: what the fault tests check
// of every vertex and pose after a fault.
#include <glm/vec3.hpp>

#include <cmath>

namespace crumple {

inline bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace crumple
