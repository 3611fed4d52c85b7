#pragma once
// RAII owners for ODE objects. Only the physics module sees these; other modules get car indices.
#include <ode/ode.h>

#include <memory>

namespace crumple::physics::ode {

// dInitODE2/dCloseODE are process-wide: every World holds a Library, the first one initialises
// ODE and the last one to go closes it.
class Library {
 public:
  Library();
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
};

struct WorldDeleter {
  void operator()(dxWorld* w) const { dWorldDestroy(w); }
};
struct SpaceDeleter {
  void operator()(dxSpace* s) const { dSpaceDestroy(s); }
};
struct JointGroupDeleter {
  void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); }
};
struct BodyDeleter {
  void operator()(dxBody* b) const { dBodyDestroy(b); }
};
struct GeomDeleter {
  void operator()(dxGeom* g) const { dGeomDestroy(g); }
};
struct JointDeleter {
  void operator()(dxJoint* j) const { dJointDestroy(j); }
};

using World = std::unique_ptr<dxWorld, WorldDeleter>;
// A space destroys the geoms still in it (ODE's default cleanup mode): static track geometry is
// owned that way; car geoms have their own owners and leave the space when destroyed.
using Space = std::unique_ptr<dxSpace, SpaceDeleter>;
using JointGroup = std::unique_ptr<dxJointGroup, JointGroupDeleter>;
using Body = std::unique_ptr<dxBody, BodyDeleter>;
using Geom = std::unique_ptr<dxGeom, GeomDeleter>;
using Joint = std::unique_ptr<dxJoint, JointDeleter>;

}  // namespace crumple::physics::ode
