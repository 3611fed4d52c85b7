#pragma once
// GLM values as Ogre's: the render room's one conversion. Internal to the render module.
#include <OgreQuaternion.h>
#include <OgreVector.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace crumple::render {

inline Ogre::Vector3 toOgre(const glm::vec3& v) { return {v.x, v.y, v.z}; }
inline Ogre::Quaternion toOgre(const glm::quat& q) { return {q.w, q.x, q.y, q.z}; }

}  // namespace crumple::render
