#pragma once
// The checks physics makes of what it is given (settings structs, a call's arguments): a value that
// makes no sense throws std::invalid_argument naming where it was given and what is wrong.
#include <glm/vec3.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::physics {

// `require(ok, what)` throws std::invalid_argument("<where>: <what>") unless ok; `where` names the
// settings struct or the call ("CrashSettings", "World::addWall").
struct Check {
  const char* where;
  void operator()(bool ok, const char* what) const {
    if (!ok) throw std::invalid_argument(std::string(where) + ": " + what);
  }
};

inline bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace crumple::physics
