// make_export_car KIND OUT.glb|OUT.gltf — writes one of the export-like test cars (export_cars.hpp):
// facing_plus_x, centimetres, low_poly, detailed, mirrored or low_flat.
#include "export_cars.hpp"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  const auto& cars = crumple::tools::exportCars();
  for (const crumple::tools::ExportCar& car : cars) {
    if (argc != 3 || car.name != std::string(argv[1])) continue;
    if (crumple::tools::writeExportCar(car.kind, argv[2])) return 0;
    std::fprintf(stderr, "%s: cannot write the model\n", argv[2]);
    return 1;
  }
  std::string kinds;
  for (const crumple::tools::ExportCar& car : cars) {
    if (!kinds.empty()) kinds += '|';
    kinds += car.name;
  }
  std::fprintf(stderr, "usage: make_export_car %s OUT.glb|OUT.gltf\n", kinds.c_str());
  return 2;
}
