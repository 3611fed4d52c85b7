// make_car_model OUT.glb VERTICES — writes the procedural car body (car_shape.hpp) as binary glTF.
#include "car_model_file.hpp"
#include "car_shape.hpp"

#include <charconv>
#include <cstdio>
#include <string_view>

namespace {

bool parseVertexCount(std::string_view text, int& count) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), count);
  return error == std::errc() && end == text.data() + text.size() && count >= 1000 && count <= 4'000'000;
}

}  // namespace

int main(int argc, char** argv) {
  int targetVertices = 0;
  if (argc != 3 || !parseVertexCount(argv[2], targetVertices)) {
    std::fprintf(stderr, "usage: make_car_model OUT.glb VERTICES  (VERTICES from 1000 to 4000000)\n");
    return 2;
  }
  const crumple::warp::SurfaceMesh mesh = crumple::tools::makeCarBody(targetVertices);
  if (!crumple::tools::writeCarModel(mesh, argv[1])) {
    std::fprintf(stderr, "%s: cannot write the model\n", argv[1]);
    return 1;
  }
  std::printf("%s: %zu vertices, %zu triangles\n", argv[1], mesh.positions.size(), mesh.indices.size() / 3);
  return 0;
}
