// dark_pixels PICTURE.png [REFERENCE.png]: the share of near-black pixels (every channel below 30)
// in a picture, and with a reference of the same size how many more the picture has than the
// reference, as a percentage of the picture. Inside-out shading shows as near-black patches that
// the same frame drawn with --no-deform does not have: "new" counts the pixels near-black in the
// picture and not in the reference, pixel by pixel, so dark moved elsewhere is not netted out.
// Prints "near_black_percent P [reference R excess E new N]"; exit 2 for a file it cannot read.
#define STB_IMAGE_IMPLEMENTATION  // stb is header-only; this program is its one user
#include <stb_image.h>

#include <cstdio>
#include <memory>

namespace {

constexpr int kDark = 30;  // every channel below this is near-black

struct Picture {
  int width = 0, height = 0;
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels{nullptr, stbi_image_free};
};

bool load(const char* path, Picture& picture) {
  int channels = 0;
  picture.pixels.reset(stbi_load(path, &picture.width, &picture.height, &channels, 3));
  return picture.pixels != nullptr;
}

bool darkAt(const Picture& p, long i) {
  const stbi_uc* c = p.pixels.get() + 3 * i;
  return c[0] < kDark && c[1] < kDark && c[2] < kDark;
}

// The share of pixels near-black in the picture and, with a reference, not near-black there.
double darkPercent(const Picture& p, const Picture* unlessDarkIn = nullptr) {
  long dark = 0;
  const long count = long(p.width) * p.height;
  for (long i = 0; i < count; ++i) dark += darkAt(p, i) && !(unlessDarkIn && darkAt(*unlessDarkIn, i));
  return count > 0 ? 100.0 * double(dark) / double(count) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: dark_pixels PICTURE.png [REFERENCE.png]\n");
    return 2;
  }
  Picture picture, reference;
  if (!load(argv[1], picture)) {
    std::fprintf(stderr, "dark_pixels: %s: cannot read the picture\n", argv[1]);
    return 2;
  }
  const double share = darkPercent(picture);
  if (argc == 2) {
    std::printf("near_black_percent %.4f\n", share);
    return 0;
  }
  if (!load(argv[2], reference) || reference.width != picture.width || reference.height != picture.height) {
    std::fprintf(stderr, "dark_pixels: %s: cannot read it, or its size is not the picture's\n", argv[2]);
    return 2;
  }
  const double base = darkPercent(reference);
  std::printf("near_black_percent %.4f reference %.4f excess %.4f new %.4f\n", share, base, share - base,
              darkPercent(picture, &reference));
  return 0;
}
