// make_car_model OUT.glb STYLE VERTICES — writes a procedural car (car_shape.hpp) as binary glTF.
#include "car_model_file.hpp"
#include "car_shape.hpp"

#include <charconv>
#include <cstdio>
#include <optional>
#include <string_view>

namespace {

bool parseVertexCount(std::string_view text, int& count) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), count);
  return error == std::errc() && end == text.data() + text.size() && count >= 2000 && count <= 4'000'000;
}

std::optional<crumple::tools::BodyStyle> parseStyle(std::string_view text) {
  using crumple::tools::BodyStyle;
  if (text == "hatchback") return BodyStyle::Hatchback;
  if (text == "sedan") return BodyStyle::Sedan;
  if (text == "pickup") return BodyStyle::Pickup;
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  int targetVertices = 0;
  const std::optional<crumple::tools::BodyStyle> style = argc == 4 ? parseStyle(argv[2]) : std::nullopt;
  if (!style || !parseVertexCount(argv[3], targetVertices)) {
    std::fprintf(stderr, "usage: make_car_model OUT.glb hatchback|sedan|pickup VERTICES  (VERTICES from 2000 to 4000000)\n");
    return 2;
  }
  const crumple::tools::CarAsset car = crumple::tools::makeCar(*style, targetVertices);
  if (!crumple::tools::writeCarModel(car, argv[1])) {
    std::fprintf(stderr, "%s: cannot write the model\n", argv[1]);
    return 1;
  }
  std::printf("%s: %zu vertices (%zu deformable), %zu nodes\n", argv[1], car.vertexCount(), car.bodyVertexCount(), car.nodes.size());
  return 0;
}
