#pragma once
// Fits a loaded glTF car to the game: turns it to face +Z, scales it to metres, takes its own wheels
// out of the body, refines a coarse body, and describes the collision body that follows its shape.
// The physics is fitted to the car, never the car squeezed into a fixed box.
//
// Frames: the file's frame is glTF's (+Y up, metres by the spec, but exports face any horizontal
// axis and come in any unit). The fitted car's frame is the game's car-local frame: +X left, +Y up,
// +Z forward, metres, origin at the centre of the lower-body collision box.
#include "crumple/model/model.hpp"
#include "crumple/vocab.hpp"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace crumple::model {

// A horizontal axis of the model file.
enum class Axis { PlusX, MinusX, PlusZ, MinusZ };

// "+x", "-x", "+z", "-z"; nullopt for anything else (a bare "x" too: the sign is the point).
std::optional<Axis> parseAxis(const std::string& text);
const char* axisName(Axis axis);

// How to fit a car; every field may be left to the model (from a sidecar file or the command line).
struct FitSettings {
  std::optional<Axis> forward;          // file axis the front faces; none: wheel/part names, else the shape
  std::optional<double> length;         // m, > 0; none: as loaded if 3-6 m long, else kDefaultLength
  std::optional<double> mass;           // kg, > 0; none: from the collision body's volume
  // Names of nodes (or meshes) that are the car's wheels; empty: found by name, material or shape.
  std::vector<std::string> wheelNodes;
  std::optional<std::array<double, vocab::kZones>> zoneStiffness;  // N/m, > 0, per zone of vocab::kZoneNames
  double refineEdge = 0.06;             // m, edges of the body longer than this are split at load
  size_t refineBudget = 120000;         // vertices the refined body may have at most
};

// What a car can be, for values a user gives (--car-length, a sidecar): docs/CONTRACT.md lists them.
inline constexpr double kMinCarLengthOption = 0.5, kMaxCarLengthOption = 30.0;  // m, before the fitted-size check
inline constexpr double kMinCarMass = 100.0, kMaxCarMass = 20000.0;             // kg
// N/m per crush zone: below 1e5 a 25 m/s crash would crush a 1.5 t car by more than its length.
inline constexpr double kMinZoneStiffness = 1e5, kMaxZoneStiffness = 1e8;

// A fitted body (CarFit::bodySize: width, height, length) must lie within these, m; outside them
// fitCar refuses it, naming the option that would fix it.
inline constexpr glm::dvec3 kMinFittedSize{1.2, 0.7, 2.5}, kMaxFittedSize{3.2, 2.8, 7.0};

inline constexpr double kDefaultLength = 4.2;  // m, a body outside 3-6 m is scaled to this
inline constexpr double kMinPlausibleLength = 3.0, kMaxPlausibleLength = 6.0;  // m

struct Box {
  glm::dvec3 centre{0.0};       // m, car-local
  glm::dvec3 halfExtents{0.0};  // m; all zero for no box
};

struct FittedWheel {
  glm::dvec3 centre{0.0};  // m, car-local, at rest on the ground
  double radius = 0.0;     // m
  double width = 0.0;      // m, along the axle (car-local X)
};

// The fitted car: what physics set-up, the renderer and the report need to know of it.
struct CarFit {
  // car-local = scale * rotation * file + offset
  glm::dmat3 rotation{1.0};
  double scale = 1.0;
  glm::dvec3 offset{0.0};
  Axis forward = Axis::PlusZ;     // the file axis that became +Z
  std::string forwardFrom;        // why: "option", "names", "shape" or "glTF convention"
  Box lowerBody;                  // the collision box below the belt line; its centre is the origin
  Box cabin;                      // the greenhouse above the belt line; zero half extents when none
  std::array<FittedWheel, vocab::kWheels> wheels;  // in vocab::Wheel order: front-left, front-right, rear-left, rear-right
  int modelWheels = 0;            // wheels that came from the model: 0 or 4
  double mass = 0.0;              // kg, chassis without wheels
  std::optional<std::array<double, vocab::kZones>> zoneStiffness;  // N/m, from FitSettings when given
  size_t verticesLoaded = 0;      // every vertex in the file, wheels included
  size_t vertices = 0;            // the deformable body after refinement (wheels out)
  // m, [width, height, length] of the collision body (lower box and cabin together).
  glm::dvec3 bodySize{0.0};
  double groundY = 0.0;           // m, car-local height of the ground under the resting car
};

// Fits the model in place: afterwards model.mesh is the body alone in the car-local frame,
// refined where its edges were long, and model.wheels holds the model's four wheels (or nothing).
// Throws ModelError naming the model's file for a body with no extent to fit (flat, a line or a
// point), a body fitted outside kMinFittedSize..kMaxFittedSize, or a sidecar-given wheel node the
// model does not have.
CarFit fitCar(CarModel& model, const FitSettings& settings);

// Splits every edge longer than maxEdge (m) at its midpoint, interpolating normals and UVs, until
// none is longer or the mesh has vertexBudget vertices. Edges are split by their two end vertices,
// so both sides of a UV seam split at the same point and stay welded. parts keep their triangles.
void refineLongEdges(warp::SurfaceMesh& mesh, std::vector<ModelPart>& parts, double maxEdge, size_t vertexBudget);

}  // namespace crumple::model
