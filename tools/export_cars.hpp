#pragma once
// Car models shaped like the glTF exports users bring (facing +X, in centimetres, low-poly,
// with seats and windows, built from mirrored halves), generated here so tests and the README use
// them without shipping anyone else's model. Each is a small sedan in a design frame (metres, +X
// left, +Y up, +Z forward) written the way its kind of export writes it.
#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace crumple::tools {

enum class ExportKind {
  FacingPlusX,  // front towards +X, wheel nodes WheelLF/WheelRF/WheelLB/WheelRB (tyre + rim meshes), metres
  Centimetres,  // +Z forward, every coordinate in cm, Tire_FL-style wheel nodes, a root node with a rotation
  LowPoly,      // a 1.8 m toy of about 200 vertices, +Z forward, no names at all ("Object.003"): wheels by shape
  Detailed,     // ~8 units wide, front towards -X, seats, number plates, window openings with separate panes, all four
                // tyres in one primitive of material "Tyre", rims in meshes of their own
  Mirrored,     // +Z forward, the right half drawn by the left half's nodes with scale (-1, 1, 1), textured
  LowFlat,      // a low, flat toy of about 200 vertices, 1.8 x 0.8 x 0.4 units, +Z forward, nothing named
};

struct ExportCar {
  ExportKind kind;
  const char* name;  // file stem, e.g. "facing_plus_x"
};

// Every kind, with the file stems the tools and tests use.
const std::vector<ExportCar>& exportCars();

// Writes the kind as binary glTF (.glb) or JSON glTF (.gltf, buffers embedded), chosen by the
// extension. False when the file cannot be written.
bool writeExportCar(ExportKind kind, const std::string& path);

// A plain box of `size` (m: width, height, length) on the ground, +Z forward, no wheels and no
// names: the simplest car a user can make. False when the file cannot be written.
bool writeBoxCar(const glm::vec3& size, const std::string& path);

}  // namespace crumple::tools
