#pragma once
// Small conversions between ODE's vectors and glm, and ODE's soft-constraint parameters. Internal to
// the physics module.
#include <ode/ode.h>

#include <glm/vec3.hpp>

#include <cmath>

namespace crumple::physics {

inline glm::dvec3 toGlm(const dReal* v) { return {v[0], v[1], v[2]}; }

inline double length3(const dReal* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The body's local axis (x, y, z) in world coordinates.
inline glm::dvec3 bodyAxis(dBodyID b, double x, double y, double z) {
  dVector3 r;
  dBodyVectorToWorld(b, x, y, z, r);
  return toGlm(r);
}

// A hinge2's axis 2 (a wheel's axle) in world coordinates.
inline glm::dvec3 hingeAxle(dJointID j) {
  dVector3 a;
  dJointGetHinge2Axis2(j, a);
  return toGlm(a);
}

// Spring/damper (kp N/m, kd N·s/m) as the ERP/CFM pair that makes ODE's soft constraint behave
// like it over one step of h seconds (ODE manual, "How to use ERP and CFM").
struct SoftConstraint {
  double erp;
  double cfm;
};
inline SoftConstraint springDamper(double kp, double kd, double h) { return {h * kp / (h * kp + kd), 1.0 / (h * kp + kd)}; }

}  // namespace crumple::physics
