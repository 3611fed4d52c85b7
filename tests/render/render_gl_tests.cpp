// GL tests of the renderer: a real window, Ogre GL3Plus + RTSS, screenshots read back and inspected.
// They need an X display; scripts/test runs ctest under xvfb-run (Mesa llvmpipe gives GL 3.3 core).
// Without DISPLAY every test fails with a message saying so, it never skips silently.
#include "crumple/model/car_fit.hpp"
#include "crumple/model/inner_shell.hpp"
#include "crumple/render/renderer.hpp"
#include "crumple/render/window.hpp"
#include "crumple/warp/warp.hpp"

#include <gtest/gtest.h>
#include <stb_image.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace crumple::render {
namespace {

// Small frames: llvmpipe is slow, and nothing here needs more pixels.
constexpr int kWidth = 640;
constexpr int kHeight = 360;
const glm::vec3 kPaint{0.85f, 0.10f, 0.08f};  // red: easy to tell from the grey ground and the blue sky
const glm::vec3 kBodyPosition{0.0f, 0.74f, 0.0f};          // m, chassis centre above the ground

std::string outputPath(const std::string& name) { return std::string(CRUMPLE_TEST_OUTPUT_DIR) + "/" + name; }

struct Rgb {
  int r = 0, g = 0, b = 0;
};

// An RGB image read back from a PNG written by the renderer; rows top to bottom.
struct Picture {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;

  Rgb at(int x, int y) const {
    const uint8_t* p = &rgb[3 * (size_t(y) * size_t(width) + size_t(x))];
    return {p[0], p[1], p[2]};
  }
};

Picture loadPng(const std::string& path) {
  Picture picture;
  int channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &picture.width, &picture.height, &channels, 3);
  if (!data) throw std::runtime_error(path + ": cannot read PNG: " + stbi_failure_reason());
  picture.rgb.assign(data, data + size_t(picture.width) * size_t(picture.height) * 3);
  stbi_image_free(data);
  return picture;
}

// Pixel rectangle [x0, x1) x [y0, y1), clipped to the picture.
struct Region {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

Region around(const glm::vec2& centre, int halfSize) {
  return {int(centre.x) - halfSize, int(centre.y) - halfSize, int(centre.x) + halfSize, int(centre.y) + halfSize};
}

template <typename Visit>
void forEachPixel(const Picture& picture, Region region, Visit visit) {
  region.x0 = std::max(region.x0, 0);
  region.y0 = std::max(region.y0, 0);
  region.x1 = std::min(region.x1, picture.width);
  region.y1 = std::min(region.y1, picture.height);
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x) visit(x, y, picture.at(x, y));
}

int channelDifference(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// Pixels of the region whose colour differs between two pictures of the same size by more than tolerance.
int changedPixels(const Picture& a, const Picture& b, Region region, int tolerance = 0) {
  int changed = 0;
  forEachPixel(a, region, [&](int x, int y, const Rgb& pa) { changed += channelDifference(pa, b.at(x, y)) > tolerance; });
  return changed;
}

// Mean colour of a region.
glm::vec3 meanColour(const Picture& picture, Region region) {
  glm::vec3 sum(0.0f);
  int count = 0;
  forEachPixel(picture, region, [&](int, int, const Rgb& c) {
    sum += glm::vec3(c.r, c.g, c.b);
    ++count;
  });
  return sum / float(std::max(count, 1));
}

// Pixels of the region with every channel below 30, and with `unlessIn`, not so there.
int nearBlack(const Picture& picture, Region region, const Picture* unlessIn = nullptr) {
  int dark = 0;
  const auto black = [](const Rgb& c) { return c.r < 30 && c.g < 30 && c.b < 30; };
  forEachPixel(picture, region, [&](int x, int y, const Rgb& c) { dark += black(c) && !(unlessIn && black(unlessIn->at(x, y))); });
  return dark;
}

float brightness(const glm::vec3& rgb) { return rgb.r + rgb.g + rgb.b; }

bool isPaint(const Rgb& c) { return c.r > 60 && c.r > 2 * c.g && c.r > 2 * c.b; }

// The default car body, fitted and reordered as the game does, as a deformable body.
struct CarBody {
  crumple::model::CarModel model;
  std::optional<warp::DeformableBody> body;

  // bareShell: the car as a user's export would come, without the engine bay and floor, given the
  // inner shell as the game gives such a car.
  explicit CarBody(bool bareShell = false) {
    model = crumple::model::loadCarModel(std::string(CRUMPLE_MEDIA_DIR) + "/car.glb");
    crumple::model::fitCar(model, {});
    if (bareShell) {
      std::erase_if(model.parts, [](const crumple::model::ModelPart& p) { return p.material == "engine" || p.material == "underbody"; });
      EXPECT_GT(crumple::model::addInnerShell(model), 0u);
    }
    warp::reorderForLocality(model.mesh);
    body.emplace(model.mesh, warp::WarpSettings{});
    for (const crumple::model::ModelPart& part : model.parts)
      pieceOfPart.push_back(part.node.find("front_bumper") != std::string::npos ? kBumperPiece
                            : part.node.find("hood") != std::string::npos       ? kHoodPiece
                            : part.node == "boot"                               ? kBootPiece
                                                                                : -1);
  }

  static constexpr int kBumperPiece = 0, kHoodPiece = 1, kBootPiece = 2;
  // The front bumper, the bonnet and the boot lid (with the rear window and tail-lights) are
  // detachable pieces, the rest is body.
  std::vector<int> pieceOfPart;

  // Car-local centre of the vertices of the parts whose material names `material` that pass `keep`
  // (given a vertex's rest position and normal).
  template <typename Keep>
  glm::vec3 materialCentre(const std::string& material, Keep keep) const {
    glm::vec3 sum(0.0f);
    int count = 0;
    for (const crumple::model::ModelPart& part : model.parts) {
      if (part.material.find(material) == std::string::npos) continue;
      for (uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i) {
        const uint32_t v = model.mesh.indices[i];
        if (!keep(body->positions()[v], body->normals()[v])) continue;
        sum += body->positions()[v];
        ++count;
      }
    }
    return sum / float(std::max(count, 1));
  }
  // The windscreen: glass ahead of the middle, not facing sideways; the left headlight (+X).
  glm::vec3 windscreenCentre() const {
    return materialCentre("glass", [](const glm::vec3& p, const glm::vec3& n) { return p.z > 0.0f && std::abs(n.x) < 0.55f; });
  }
  glm::vec3 leftHeadlightCentre() const {
    return materialCentre("headlight", [](const glm::vec3& p, const glm::vec3&) { return p.x > 0.0f; });
  }

  // The rear window: glass behind the middle, not facing sideways.
  glm::vec3 rearWindowCentre() const {
    return materialCentre("glass", [](const glm::vec3& p, const glm::vec3& n) { return p.z < 0.0f && std::abs(n.x) < 0.55f; });
  }

  // Car-local centre of a piece's vertices (by default the front bumper's).
  glm::vec3 bumperCentre(int piece = kBumperPiece) const {
    glm::vec3 sum(0.0f);
    int count = 0;
    for (size_t p = 0; p < model.parts.size(); ++p) {
      if (pieceOfPart[p] != piece) continue;
      for (uint32_t i = model.parts[p].firstIndex; i < model.parts[p].firstIndex + model.parts[p].indexCount; ++i, ++count)
        sum += body->positions()[model.mesh.indices[i]];
    }
    return sum / float(std::max(count, 1));
  }

  // The body vertex farthest along `outward` among those within `radius` (m) of `near` in the other
  // two axes: a point on the surface to hit.
  glm::vec3 surfacePoint(const glm::vec3& near, const glm::vec3& outward, float radius) const {
    glm::vec3 best = near;
    float bestReach = -1e9f;
    for (const glm::vec3& p : body->positions()) {
      const glm::vec3 offset = p - near;
      if (glm::length(offset - glm::dot(offset, outward) * outward) > radius) continue;
      if (glm::dot(p, outward) > bestReach) {
        bestReach = glm::dot(p, outward);
        best = p;
      }
    }
    return best;
  }

  // Pushes the surface inwards at the surface point found from `near` along `outward`.
  void dent(const glm::vec3& near, const glm::vec3& outward, float impulse) {
    const warp::Impact impact{surfacePoint(near, outward, 0.05f), -outward, impulse};
    const warp::ImpactOutcome outcome = body->applyImpact(impact);
    ASSERT_EQ(outcome.status, warp::ImpactStatus::Applied);
    ASSERT_GT(outcome.verticesMoved, 0u);
  }
};

RendererSettings testRendererSettings() {
  RendererSettings settings;
  settings.logPath = outputPath("ogre.log");
  return settings;
}

// A window, a renderer, one car on a ground slab and a camera (by default at the car's front left).
class RenderScene {
 public:
  explicit RenderScene(const RendererSettings& settings = testRendererSettings(), const CameraView& view = kFrontLeft,
                       std::span<const BoxVisual> extraBoxes = {}, bool bareShell = false)
      : camera(view), car(bareShell), window_(windowSettings()), renderer_(window_, settings) {
    car_ = renderer_.addCar(car.model, car.body->positions(), car.body->normals(), kPaint, WheelShape{},
                            warp::kDrawnBoundsPadding, car.pieceOfPart);
    poses.body.position = kBodyPosition;
    const float wheelX = 0.80f, wheelZ = 1.35f, wheelY = WheelShape{}.radius;
    poses.wheels = {VisualPose{{wheelX, wheelY, wheelZ}}, VisualPose{{-wheelX, wheelY, wheelZ}},
                    VisualPose{{wheelX, wheelY, -wheelZ}}, VisualPose{{-wheelX, wheelY, -wheelZ}}};
    renderer_.setCarPoses(car_, poses);
    StaticMesh ground;
    appendBox(ground, {{0.0f, -0.05f, 0.0f}, {40.0f, 0.05f, 40.0f}, 0.0f, {0.45f, 0.47f, 0.45f, 1.0f}});
    for (const BoxVisual& box : extraBoxes) appendBox(ground, box);
    renderer_.addStaticMesh(ground);
    renderer_.setCamera(camera);
    renderer_.setHud(HudContent{});
    // The first frame compiles every shader; the shots then time only what they draw.
    renderer_.renderFrame();
  }

  Renderer& renderer() { return renderer_; }
  int carIndex() const { return car_; }

  size_t uploadDirtyRanges() {
    const std::vector<warp::VertexRange> ranges = car.body->takeDirtyRanges();
    return renderer_.uploadBodyRanges(car_, car.body->positions(), car.body->normals(), ranges);
  }

  // Renders the scene as it stands and reads the PNG back.
  Picture shoot(const std::string& name) {
    const std::string path = outputPath(name);
    std::filesystem::remove(path);
    renderer_.saveScreenshot(path);
    return loadPng(path);
  }

  // Where a car-local point appears in the picture (pixels, y down): the camera's look-at with +Y up
  // and its vertical field of view, as Ogre's camera uses them.
  glm::vec2 project(const glm::vec3& local) const {
    const glm::mat4 view = glm::lookAt(camera.eye, camera.target, glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::mat4 projection = glm::perspective(camera.fovY, float(kWidth) / float(kHeight), 0.1f, 1200.0f);
    const glm::vec4 clip = projection * view * glm::vec4(local + kBodyPosition, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return {(ndc.x + 1.0f) * 0.5f * float(kWidth), (1.0f - ndc.y) * 0.5f * float(kHeight)};
  }

  inline static const CameraView kFrontLeft{{5.2f, 2.3f, 4.6f}, {0.0f, 0.6f, 0.0f}, 0.75f};
  const CameraView camera;
  CarBody car;
  CarPoses poses;  // the car standing still, every piece on

 private:
  static WindowSettings windowSettings() {
    WindowSettings settings;
    settings.width = kWidth;
    settings.height = kHeight;
    settings.vsync = false;
    settings.title = "crumple render tests";
    return settings;
  }
  Window window_;
  Renderer renderer_;
  int car_ = -1;
};

// A failure, not a skip: CI always has a display, so a missing one is a broken set-up.
::testing::AssertionResult haveDisplay() {
  const char* display = std::getenv("DISPLAY");
  if (display && *display) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "DISPLAY is not set: the GL tests need an X server "
                                          "(scripts/test runs ctest under xvfb-run)";
}

class RenderGl : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(haveDisplay());
    scene.emplace();
  }
  std::optional<RenderScene> scene;
};

TEST_F(RenderGl, SceneRendersCarGroundAndSky) {
  const Picture picture = scene->shoot("scene.png");
  ASSERT_EQ(picture.width, kWidth);
  ASSERT_EQ(picture.height, kHeight);

  std::set<int> colours;
  forEachPixel(picture, {0, 0, kWidth, kHeight}, [&](int, int, const Rgb& c) { colours.insert((c.r << 16) | (c.g << 8) | c.b); });
  EXPECT_GT(colours.size(), 250u) << "a lit, curved car body and a fogged ground have many shades";

  // The car's middle, where the paint must show (lit or in shade, still red).
  const glm::vec2 centre = scene->project(glm::vec3(0.0f));
  int paint = 0, total = 0;
  forEachPixel(picture, around(centre, 40), [&](int, int, const Rgb& c) {
    paint += isPaint(c);
    ++total;
  });
  EXPECT_GT(paint, total / 3) << "paint pixels around the car's centre (" << centre.x << ", " << centre.y << ")";

  // The top rows are the sky box: blue above the haze, or white clouds, never the ground.
  int skyPixels = 0;
  forEachPixel(picture, {0, 0, kWidth, 10}, [&](int, int, const Rgb& c) { skyPixels += c.b >= c.r && c.b >= c.g && c.b > 150; });
  EXPECT_GT(skyPixels, kWidth * 10 * 95 / 100);
}

TEST_F(RenderGl, UploadedRangesMatchTheBodyOnTheGpu) {
  Renderer& renderer = scene->renderer();
  const int car = scene->carIndex();
  warp::DeformableBody& body = *scene->car.body;
  ASSERT_EQ(renderer.readBackPositions(car).size(), body.vertexCount());

  scene->car.dent({0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 1.0f}, 15000.0f);  // the nose
  // Not uploaded yet: the GPU still has the rest pose, so the comparison below can tell.
  std::vector<glm::vec3> gpu = renderer.readBackPositions(car);
  ASSERT_NE(std::memcmp(gpu.data(), body.positions().data(), gpu.size() * sizeof(glm::vec3)), 0);

  EXPECT_GT(scene->uploadDirtyRanges(), 0u);
  gpu = renderer.readBackPositions(car);
  EXPECT_EQ(std::memcmp(gpu.data(), body.positions().data(), gpu.size() * sizeof(glm::vec3)), 0);
  std::vector<glm::vec3> gpuNormals = renderer.readBackNormals(car);
  ASSERT_EQ(gpuNormals.size(), body.vertexCount());
  EXPECT_EQ(std::memcmp(gpuNormals.data(), body.normals().data(), gpuNormals.size() * sizeof(glm::vec3)), 0);

  // The whole-body path: another dent, uploaded in one piece.
  scene->car.dent({0.5f, 0.0f, 2.0f}, {0.0f, 0.0f, 1.0f}, 15000.0f);
  body.takeDirtyRanges();
  const size_t bodyBytes = body.vertexCount() * (2 * sizeof(glm::vec3) + sizeof(uint32_t));  // and the wear colours
  EXPECT_EQ(renderer.uploadWholeBody(car, body.positions(), body.normals()), bodyBytes);
  gpu = renderer.readBackPositions(car);
  gpuNormals = renderer.readBackNormals(car);
  EXPECT_EQ(std::memcmp(gpu.data(), body.positions().data(), gpu.size() * sizeof(glm::vec3)), 0);
  EXPECT_EQ(std::memcmp(gpuNormals.data(), body.normals().data(), gpuNormals.size() * sizeof(glm::vec3)), 0);
}

TEST_F(RenderGl, UploadWritesExactlyTheRangesGiven) {
  Renderer& renderer = scene->renderer();
  const int car = scene->carIndex();
  const warp::DeformableBody& body = *scene->car.body;
  ASSERT_GT(body.vertexCount(), 1100u);
  // Vertices 10-12 and 1000-1001 moved to a marker position: 5 vertices, a position and a normal
  // of 3 floats each and a colour of 4 bytes, 5 * (2 * 12 + 4) = 140 bytes, and nothing else on the
  // GPU may change.
  std::vector<glm::vec3> positions(body.positions().begin(), body.positions().end());
  std::vector<glm::vec3> normals(body.normals().begin(), body.normals().end());
  const std::vector<warp::VertexRange> ranges = {{10, 3}, {1000, 2}};
  const glm::vec3 marker{7.0f, 8.0f, 9.0f}, up{0.0f, 1.0f, 0.0f};
  for (const warp::VertexRange& range : ranges)
    for (uint32_t v = range.first; v < range.first + range.count; ++v) positions[v] = marker, normals[v] = up;
  EXPECT_EQ(renderer.uploadBodyRanges(car, positions, normals, ranges), 140u);
  const std::vector<glm::vec3> gpu = renderer.readBackPositions(car), gpuNormals = renderer.readBackNormals(car);
  ASSERT_EQ(gpu.size(), body.vertexCount());
  size_t markers = 0, restKept = 0;
  for (size_t v = 0; v < gpu.size(); ++v) {
    const bool moved = (v >= 10 && v < 13) || (v >= 1000 && v < 1002);
    if (moved) markers += gpu[v] == marker && gpuNormals[v] == up;
    else restKept += gpu[v] == body.positions()[v] && gpuNormals[v] == body.normals()[v];
  }
  EXPECT_EQ(markers, 5u);
  EXPECT_EQ(restKept, body.vertexCount() - 5);
}

TEST_F(RenderGl, SmallDentUploadsFewBytes) {
  warp::DeformableBody& body = *scene->car.body;
  scene->car.dent({0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 1.0f}, 3000.0f);
  const std::vector<warp::VertexRange> ranges = body.takeDirtyRanges();
  ASSERT_FALSE(ranges.empty());
  const size_t bytes = scene->renderer().uploadBodyRanges(scene->carIndex(), body.positions(), body.normals(), ranges);
  const size_t bodyBytes = body.vertexCount() * (2 * sizeof(glm::vec3) + sizeof(uint32_t));
  EXPECT_GT(bytes, 0u);
  EXPECT_LT(double(bytes), 0.05 * double(bodyBytes)) << ranges.size() << " ranges for one small dent";
}

namespace {

glm::vec3 rgbOf(uint32_t c) { return glm::vec3(float(c & 255u), float(c >> 8 & 255u), float(c >> 16 & 255u)) / 255.0f; }
float luminance(uint32_t c) { return glm::dot(rgbOf(c), glm::vec3(0.2126f, 0.7152f, 0.0722f)); }

}  // namespace

// The wear colours: a crushed front turns its black plastic grey and its paint darker, nothing
// that did not move changes; a scrape mark on the left side turns paint there to grey steel, and
// taking it away gives the crushed colours back.
TEST_F(RenderGl, WearColoursFollowTheCrushAndTheScrapes) {
  Renderer& renderer = scene->renderer();
  const int car = scene->carIndex();
  warp::DeformableBody& body = *scene->car.body;
  const std::vector<glm::vec3> rest(body.positions().begin(), body.positions().end());
  const std::vector<uint32_t> whole = renderer.readBackColours(car);
  ASSERT_EQ(whole.size(), body.vertexCount());
  warp::CrushState crush;
  warp::FaceCrush& front = crush.faces[int(warp::CrushFace::Front)];
  for (float& depth : front.depth) depth = 0.4f;
  front.spanLow = -1.0f, front.spanHigh = 1.0f, front.hitLow = -1.0f, front.hitHigh = 2.0f;
  ASSERT_EQ(body.applyCrush(crush).status, warp::ImpactStatus::Applied);
  scene->uploadDirtyRanges();
  const std::vector<uint32_t> crushed = renderer.readBackColours(car);
  size_t unmovedKept = 0, unmoved = 0, darkMoved = 0, darkWhitened = 0, changed = 0;
  for (size_t v = 0; v < rest.size(); ++v) {
    const float moved = glm::length(body.positions()[v] - rest[v]);
    if (moved == 0.0f) ++unmoved, unmovedKept += crushed[v] == whole[v];
    changed += crushed[v] != whole[v];
    // Black plastic is drawn as dark grey rubber (luminance 0.16); the red paint is lighter and the
    // tinted glass (0.12), which does not wear, darker.
    if (moved > 0.15f && std::abs(luminance(whole[v]) - 0.16f) < 0.02f) ++darkMoved, darkWhitened += luminance(crushed[v]) > 0.3f;
  }
  std::printf("[ measured ] crush 0.4 m: %zu colours changed, %zu of %zu dark vertices moved > 0.15 m whitened\n", changed,
              darkWhitened, darkMoved);
  EXPECT_EQ(unmovedKept, unmoved);
  EXPECT_GT(changed, 1000u);
  ASSERT_GT(darkMoved, 50u);
  EXPECT_GT(darkWhitened, darkMoved * 9 / 10);

  CarPoses poses;
  poses.scrapes = {{2, {0.9f, 0.0f, 0.3f}, {0.9f, 0.0f, 1.5f}, 0.3f}};  // along the left (+x) side
  renderer.setCarPoses(car, poses);
  const std::vector<uint32_t> scraped = renderer.readBackColours(car);
  size_t steel = 0, elsewhere = 0;
  for (size_t v = 0; v < rest.size(); ++v) {
    if (scraped[v] == crushed[v]) continue;
    const glm::vec3 c = rgbOf(scraped[v]);
    steel += c.r > 0.45f && std::abs(c.r - c.b) < 0.2f;
    elsewhere += rest[v].x < 0.3f || rest[v].z < 0.0f || rest[v].z > 1.8f;
  }
  std::printf("[ measured ] scrape 1.2 x 0.3 m: %zu vertices grey steel\n", steel);
  EXPECT_GT(steel, 100u);
  EXPECT_EQ(elsewhere, 0u);
  renderer.setCarPoses(car, CarPoses{});
  EXPECT_EQ(renderer.readBackColours(car), crushed);
}

TEST_F(RenderGl, DentChangesOnlyThePixelsAroundIt) {
  const Picture before = scene->shoot("dent_before.png");
  // The left front wing (+X is the car's left), hit from the side a few times along its length.
  const glm::vec3 wing{0.9f, 0.05f, 1.35f}, left{1.0f, 0.0f, 0.0f};
  for (float dz : {-0.12f, 0.0f, 0.12f}) scene->car.dent(wing + glm::vec3(0.0f, 0.0f, dz), left, 20000.0f);
  scene->uploadDirtyRanges();
  const Picture after = scene->shoot("dent_after.png");

  const glm::vec2 dent = scene->project(scene->car.surfacePoint(wing, left, 0.05f));
  const int nearDent = changedPixels(before, after, around(dent, 30), 3);
  EXPECT_GT(nearDent, 150) << "pixels changed around the dent at (" << dent.x << ", " << dent.y << ")";

  const glm::vec2 tail = scene->project(scene->car.surfacePoint({0.6f, 0.05f, -2.0f}, left, 0.05f));
  EXPECT_GT(glm::length(tail - dent), 120.0f) << "the far region must be well away from the dent";
  EXPECT_EQ(changedPixels(before, after, around(tail, 25), 1), 0) << "the rear left of the car at (" << tail.x << ", "
                                                                    << tail.y << ")";
  EXPECT_EQ(changedPixels(before, after, {0, 0, kWidth, kHeight / 6}, 1), 0) << "the sky";
}

// The back faces of two-sided bodywork cost a second vertex pass over the body: a body at rest seen
// from outside is drawn without them, and with them once it dents. The first frame drew them (their
// shaders are built then). Picture-wise the pass changes nothing on a body at rest. (A screenshot
// draws the scene as the last renderFrame left it.)
TEST_F(RenderGl, BackFacesAreDrawnOnceTheBodyDents) {
  EXPECT_TRUE(scene->renderer().drewBackFaces(scene->carIndex())) << "the first frame";
  const Picture first = scene->shoot("back_faces_first_frame.png");
  scene->renderer().renderFrame();
  const Picture atRest = scene->shoot("back_faces_at_rest.png");
  EXPECT_FALSE(scene->renderer().drewBackFaces(scene->carIndex())) << "a body at rest from outside";
  EXPECT_EQ(changedPixels(first, atRest, {0, 0, kWidth, kHeight}, 1), 0) << "the same picture without the pass";
  scene->car.dent({0.9f, 0.05f, 1.35f}, {1.0f, 0.0f, 0.0f}, 20000.0f);
  scene->uploadDirtyRanges();
  scene->renderer().renderFrame();
  EXPECT_EQ(scene->renderer().drawnLevel(scene->carIndex()), 0);
  EXPECT_TRUE(scene->renderer().drewBackFaces(scene->carIndex())) << "a dented body at full detail";
}

// Seen from inside, a body at rest shows nothing but back faces: they are drawn.
TEST(RenderBackFaces, EyeInsideTheBodyDrawsThem) {
  ASSERT_TRUE(haveDisplay());
  RenderScene scene(testRendererSettings(), {kBodyPosition + glm::vec3(0.0f, 0.35f, -0.3f), kBodyPosition + glm::vec3(0.0f, 0.0f, 2.0f), 1.2f});
  scene.renderer().renderFrame();
  EXPECT_TRUE(scene.renderer().drewBackFaces(scene.carIndex()));
}

// Extent in x of the bright (text) pixels in a region, -1 when there are none.
struct Extent {
  int first = -1, last = -1;
};

Extent brightColumns(const Picture& picture, Region region) {
  Extent extent;
  forEachPixel(picture, region, [&](int x, int, const Rgb& c) {
    if (std::min({c.r, c.g, c.b}) < 200) return;
    if (extent.first < 0 || x < extent.first) extent.first = x;
    extent.last = std::max(extent.last, x);
  });
  return extent;
}

// A piece that comes off leaves its place on the body and is drawn where it lies; put back, the
// body is drawn exactly as before.
TEST_F(RenderGl, PieceOffIsHiddenOnTheBodyAndDrawnWhereItLies) {
  const Picture whole = scene->shoot("piece_on.png");
  const glm::vec3 bumper = scene->car.bumperCentre();
  const glm::vec3 moved = bumper + glm::vec3(1.5f, 0.0f, 1.2f);  // on the ground ahead and to the left
  CarPoses off = scene->poses;
  off.piecesOff = 1u << CarBody::kBumperPiece;
  off.loosePieces.push_back({CarBody::kBumperPiece, {kBodyPosition + moved - bumper, glm::quat(1.0f, 0.0f, 0.0f, 0.0f)}});
  scene->renderer().setCarPoses(scene->carIndex(), off);
  const Picture torn = scene->shoot("piece_off.png");
  const Region where = around(scene->project(bumper), 12), lying = around(scene->project(moved), 12);
  EXPECT_GT(changedPixels(whole, torn, where, 40), 100) << "the body no longer draws the bumper";
  int paintThere = 0, paintBefore = 0;
  forEachPixel(torn, lying, [&](int, int, const Rgb& c) { paintThere += isPaint(c); });
  forEachPixel(whole, lying, [&](int, int, const Rgb& c) { paintBefore += isPaint(c); });
  EXPECT_GT(paintThere, paintBefore + 100) << "the bumper is drawn where it lies";
  scene->renderer().setCarPoses(scene->carIndex(), scene->poses);
  const Picture back = scene->shoot("piece_back.png");
  EXPECT_EQ(changedPixels(whole, back, {0, 0, kWidth, kHeight}), 0);
}

// Bits of CarPoses' panes (the physics Pane order).
constexpr uint32_t kHeadlightLeft = 1u << 0, kWindscreen = 1u << 4;


// A cracked windscreen shows light cracks over its dark glass, there and nowhere else; repaired it
// is drawn exactly as before.
TEST_F(RenderGl, CrackedPaneDrawsCracksOverItsGlassOnly) {
  const Picture whole = scene->shoot("pane_whole.png");
  CarPoses cracked = scene->poses;
  cracked.crackedPanes = kWindscreen;
  scene->renderer().setCarPoses(scene->carIndex(), cracked);
  const Picture picture = scene->shoot("pane_cracked.png");
  const glm::vec2 windscreen = scene->project(scene->car.windscreenCentre());
  int lighter = 0;
  forEachPixel(picture, around(windscreen, 25), [&](int x, int y, const Rgb& c) {
    const Rgb& before = whole.at(x, y);
    lighter += c.r + c.g + c.b > before.r + before.g + before.b + 90;
  });
  EXPECT_GT(lighter, 60) << "crack pixels around the windscreen's middle at (" << windscreen.x << ", " << windscreen.y << ")";
  const glm::vec2 headlight = scene->project(scene->car.leftHeadlightCentre());
  EXPECT_EQ(changedPixels(whole, picture, around(headlight, 8), 1), 0) << "the headlight is not cracked";
  const glm::vec2 tail = scene->project(scene->car.surfacePoint({0.6f, 0.05f, -2.0f}, {1.0f, 0.0f, 0.0f}, 0.05f));
  EXPECT_EQ(changedPixels(whole, picture, around(tail, 25), 1), 0) << "the car's rear left";
  // Broken, the windscreen's glass is not drawn at all: the cabin shows through.
  cracked.brokenPanes = kWindscreen;
  scene->renderer().setCarPoses(scene->carIndex(), cracked);
  EXPECT_GT(changedPixels(picture, scene->shoot("pane_broken.png"), around(windscreen, 20), 20), 400) << "the glass is gone";
  scene->renderer().setCarPoses(scene->carIndex(), scene->poses);
  EXPECT_EQ(changedPixels(whole, scene->shoot("pane_repaired.png"), {0, 0, kWidth, kHeight}), 0) << "whole again";
}

// A torn-off boot lid's rear window breaks with the car's: lying on the ground (turned so its
// window faces the camera), it shows cracks when the car's damage cracks that pane, and no glass once
// the pane is broken; whole again, the car is drawn exactly as before.
TEST_F(RenderGl, TornOffBootLidsGlassFollowsTheCarsBrokenPanes) {
  constexpr uint32_t kRearWindow = 1u << 5;
  const Picture whole = scene->shoot("boot_on.png");
  const glm::vec3 boot = scene->car.bumperCentre(CarBody::kBootPiece), window = scene->car.rearWindowCentre();
  ASSERT_LT(window.z, -1.0f) << "the rear window is at the back";
  const glm::quat turned(0.0f, 0.0f, 1.0f, 0.0f);  // half a turn about +Y: the window faces forward
  const glm::vec3 lying = scene->car.bumperCentre() + glm::vec3(1.6f, 0.35f, 1.4f);
  CarPoses off = scene->poses;
  off.piecesOff = 1u << CarBody::kBootPiece;
  off.loosePieces.push_back({CarBody::kBootPiece, {kBodyPosition + lying - turned * boot, turned}});
  scene->renderer().setCarPoses(scene->carIndex(), off);
  const Picture intact = scene->shoot("boot_off.png");
  const Region glass = around(scene->project(lying + turned * (window - boot)), 10);
  off.crackedPanes = kRearWindow;
  scene->renderer().setCarPoses(scene->carIndex(), off);
  const Picture cracked = scene->shoot("boot_off_cracked.png");
  int lighter = 0;
  forEachPixel(cracked, glass, [&](int x, int y, const Rgb& c) {
    const Rgb& before = intact.at(x, y);
    lighter += c.r + c.g + c.b > before.r + before.g + before.b + 90;
  });
  EXPECT_GT(lighter, 15) << "cracks over the lying rear window";
  off.brokenPanes = kRearWindow;
  scene->renderer().setCarPoses(scene->carIndex(), off);
  const Picture broken = scene->shoot("boot_off_broken.png");
  EXPECT_GT(changedPixels(intact, broken, glass, 20), 100) << "the lying boot lid's glass is gone";
  scene->renderer().setCarPoses(scene->carIndex(), scene->poses);
  EXPECT_EQ(changedPixels(whole, scene->shoot("boot_back.png"), {0, 0, kWidth, kHeight}), 0) << "back on, whole again";
}

// A broken headlight goes dark: its lit glass gone, the dead housing drawn in its place, darker than
// the lamp was but not a black hole, and grey, not the paint or the far side seen through it.
// Repaired, it is back. Seen close, from ahead and to the left of the lamp.
TEST(RenderPanes, BrokenLampIsDarkNotAHole) {
  ASSERT_TRUE(haveDisplay());
  const glm::vec3 lampAt{0.63f, 0.21f, 2.05f};  // the default car's left headlight, car-local
  RenderScene scene(testRendererSettings(), {kBodyPosition + lampAt + glm::vec3(0.9f, 0.35f, 1.3f), kBodyPosition + lampAt, 0.45f});
  ASSERT_LT(glm::length(scene.car.leftHeadlightCentre() - lampAt), 0.05f) << "the lamp moved: aim the camera again";
  const Picture whole = scene.shoot("lamp_whole.png");
  CarPoses broken = scene.poses;
  broken.crackedPanes = broken.brokenPanes = kHeadlightLeft;
  scene.renderer().setCarPoses(scene.carIndex(), broken);
  const Picture picture = scene.shoot("lamp_broken.png");
  const Region lamp = around(scene.project(lampAt), 10);
  const glm::vec3 lit = meanColour(whole, lamp), dead = meanColour(picture, lamp);
  std::printf("[ measured ] headlight mean colour: lit (%.0f, %.0f, %.0f), broken (%.0f, %.0f, %.0f)\n", lit.r, lit.g, lit.b, dead.r,
              dead.g, dead.b);
  EXPECT_GT(std::min({lit.r, lit.g, lit.b}), 170.0f) << "the lamp glows white when whole";
  EXPECT_LT(brightness(dead), 0.5f * brightness(lit)) << "dark when broken";
  EXPECT_GT(std::min({dead.r, dead.g, dead.b}), 30.0f) << "a dull housing, not near-black";
  EXPECT_LT(std::max({dead.r, dead.g, dead.b}) - std::min({dead.r, dead.g, dead.b}), 20.0f) << "grey: not the paint behind it";
  scene.renderer().setCarPoses(scene.carIndex(), scene.poses);
  EXPECT_EQ(changedPixels(whole, scene.shoot("lamp_repaired.png"), {0, 0, kWidth, kHeight}), 0) << "whole again";
}

TEST_F(RenderGl, HudDrawsTextTopLeftWithNarrowSpaces) {
  const Region topLeft{0, 0, kWidth / 2, 60};
  const Picture plain = scene->shoot("hud_none.png");
  HudContent hud;
  hud.topLeft = "IIII";
  scene->renderer().setHud(hud);
  const Picture packed = scene->shoot("hud_packed.png");
  hud.topLeft = "I I I I";
  scene->renderer().setHud(hud);
  const Picture spaced = scene->shoot("hud_spaced.png");

  EXPECT_EQ(brightColumns(plain, topLeft).first, -1) << "no text, no white pixels (the sky is blue)";
  EXPECT_GT(changedPixels(plain, packed, topLeft, 40), 40) << "text pixels in the top-left corner";
  EXPECT_EQ(changedPixels(plain, packed, {0, kHeight / 3, kWidth, kHeight}), 0) << "the text stays in its corner";

  // Three spaces widen the line by three space advances: DejaVu Sans Bold's is 0.35 em, a little under
  // a third of the HUD's 22 px line, not the width of a capital letter.
  const Extent a = brightColumns(packed, topLeft), b = brightColumns(spaced, topLeft);
  ASSERT_GE(a.first, 0);
  ASSERT_GE(b.first, 0);
  EXPECT_EQ(a.first, b.first);
  const float spaceWidth = float((b.last - b.first) - (a.last - a.first)) / 3.0f;
  EXPECT_GT(spaceWidth, 4.0f);
  EXPECT_LT(spaceWidth, 9.0f);
}

TEST_F(RenderGl, MinimapIsTranslucentWithColouredDots) {
  HudContent hud;
  hud.carDots = {{0.5f, 0.5f, {1.0f, 0.9f, 0.0f, 1.0f}}};
  scene->renderer().setHud(hud);
  const Picture picture = scene->shoot("minimap.png");
  // The minimap's square (190 px, 16 px from the top right corner) darkens the sky behind it.
  const Rgb corner = picture.at(kWidth - 16 - 180, 16 + 10);
  const RendererSettings defaults;
  EXPECT_LT(corner.b, int(defaults.skyColour.b * 255.0f) - 40) << "a see-through dark panel, not an opaque white one";
  EXPECT_GT(corner.b, 40);
  const Rgb dot = picture.at(kWidth - 16 - 95, 16 + 95);
  EXPECT_GT(dot.r, 200);
  EXPECT_GT(dot.g, 180);
  EXPECT_LT(dot.b, 60) << "the car dot in its own colour";
}

// Sparks and smoke drawn where they are emitted, a skid mark where it is laid, nothing elsewhere.
TEST_F(RenderGl, EffectsDrawNearTheirEmittersOnly) {
  const Picture before = scene->shoot("effects_before.png");
  // Above the car's nose (car-local, as project() takes it) and on the ground beside its front right.
  const glm::vec3 emitter{0.0f, 1.2f, 2.4f};
  EffectsFrame frame;
  frame.sparks.push_back({emitter + kBodyPosition, {0.0f, 1.0f, 0.0f}, 2.0f, 60});
  frame.smoke.push_back({emitter + kBodyPosition, {0.0f, 0.5f, 0.0f}, 12, 0.7f, 0.3f, 0.8f});
  const glm::vec3 skidStart{2.6f, 0.0f, -1.0f}, skidEnd{2.6f, 0.0f, 1.5f};  // between the camera and the car
  for (int i = 0; i <= 10; ++i) frame.skids.push_back({7, glm::mix(skidStart, skidEnd, float(i) / 10.0f), 0.3f, 0.9f});
  scene->renderer().setEffects(frame, 0.0);
  scene->renderer().setEffects({}, 0.1);  // they fly and spread for 0.1 s
  const Picture after = scene->shoot("effects_after.png");

  const glm::vec2 at = scene->project(emitter);
  EXPECT_GT(changedPixels(before, after, around(at, 25), 8), 300) << "around the emitter at (" << at.x << ", " << at.y << ")";
  const glm::vec2 mark = scene->project(glm::mix(skidStart, skidEnd, 0.5f) - kBodyPosition);
  int darker = 0;
  forEachPixel(after, around(mark, 4), [&](int x, int y, const Rgb& c) { darker += c.g + 20 < before.at(x, y).g; });
  EXPECT_GT(darker, 40) << "the skid mark darkens the ground at (" << mark.x << ", " << mark.y << ")";
  EXPECT_EQ(nearBlack(after, around(mark, 4)), 0) << "rubber on the road is dark grey, as a tyre is";
  const glm::vec2 tail = scene->project(scene->car.surfacePoint({0.6f, 0.05f, -2.0f}, {1.0f, 0.0f, 0.0f}, 0.05f));
  EXPECT_EQ(changedPixels(before, after, around(tail, 25), 1), 0) << "the car's rear left";

  // Past their life (sparks 0.45 s at most 1.5x, smoke 2.2 s) everything has gone.
  for (int i = 0; i < 30; ++i) scene->renderer().setEffects({}, 0.1);
  const Picture later = scene->shoot("effects_later.png");
  EXPECT_EQ(changedPixels(before, later, around(at, 25), 1), 0) << "sparks and smoke gone";
}

// Glass shards burst from their pane, fall, lie on the ground and fade out within their life.
TEST_F(RenderGl, ShardsFallFromTheirPaneAndFade) {
  const Picture before = scene->shoot("shards_before.png");
  const glm::vec3 pane{2.8f, 0.9f, 1.0f};  // car-local: a pane held up beside the car
  EffectsFrame frame;
  frame.shards.push_back({pane + kBodyPosition, {0.0f, 0.0f, 0.3f}, {0.0f, 0.2f, 0.0f}, {0.0f, 0.5f, 0.0f}, 0.5f, {0.8f, 0.9f, 0.95f}, 60});
  scene->renderer().setEffects(frame, 0.0);
  scene->renderer().setEffects({}, 0.05);
  const Picture flying = scene->shoot("shards_flying.png");
  const glm::vec2 at = scene->project(pane);
  const int nearPane = changedPixels(before, flying, around(at, 30), 20);
  EXPECT_GT(nearPane, 40) << "shards around the pane at (" << at.x << ", " << at.y << ")";
  for (int i = 0; i < 12; ++i) scene->renderer().setEffects({}, 0.1);  // 1.2 s: fallen the 1.64 m to the ground
  const Picture fallen = scene->shoot("shards_fallen.png");
  const glm::vec2 ground = scene->project(glm::vec3(pane.x, 0.02f, pane.z) - glm::vec3(0.0f, kBodyPosition.y, 0.0f));
  EXPECT_GT(changedPixels(before, fallen, around(ground, 30), 20), 20) << "lying on the ground at (" << ground.x << ", " << ground.y << ")";
  EXPECT_LT(changedPixels(before, fallen, around(at, 12), 20), nearPane / 4) << "none left in the air";
  for (int i = 0; i < 20; ++i) scene->renderer().setEffects({}, 0.1);  // past their 2.5 s life
  EXPECT_EQ(changedPixels(before, scene->shoot("shards_gone.png"), {0, 0, kWidth, kHeight}, 1), 0) << "all gone";
}

// The damage diagram in the bottom-right corner: a crushed front red, a half-crushed left yellow,
// undamaged zones green, a present wheel black, a missing one a red outline with the scene inside.
TEST_F(RenderGl, DamageDiagramColoursZonesAndShowsMissingWheels) {
  const Picture plain = scene->shoot("damage_none.png");
  HudContent hud;
  hud.damage = DamageDiagram{{1.0f, 0.0f, 0.5f, 0.0f, 0.0f}, {false, true, false, false}};
  scene->renderer().setHud(hud);
  const Picture picture = scene->shoot("damage_diagram.png");
  const int x0 = kWidth - 16 - 88, y0 = kHeight - 16 - 124;  // the diagram's corner (16 px margin)
  // Zone centres (front, rear, left, right, roof), from the layout in damage_diagram.cpp.
  const Rgb front = picture.at(x0 + 44, y0 + 16), rear = picture.at(x0 + 44, y0 + 108), left = picture.at(x0 + 21, y0 + 60),
            right = picture.at(x0 + 66, y0 + 60), roof = picture.at(x0 + 44, y0 + 62);
  EXPECT_GT(front.r, 180);
  EXPECT_LT(front.g, 60) << "crushed: red";
  EXPECT_GT(left.r, 180);
  EXPECT_GT(left.g, 150);
  EXPECT_LT(left.b, 80) << "half crushed: yellow";
  for (const Rgb& green : {rear, right, roof}) {
    EXPECT_GT(green.g, 140);
    EXPECT_LT(green.r, 100) << "undamaged: green";
  }
  const Rgb tyre = picture.at(x0 + 5, y0 + 30), outline = picture.at(x0 + 77, y0 + 30);
  EXPECT_LT(std::max({tyre.r, tyre.g, tyre.b}), 40) << "the front-left wheel is there: black";
  EXPECT_GT(outline.r, 200);
  EXPECT_LT(outline.g, 80) << "the front-right wheel is missing: a red outline";
  EXPECT_EQ(changedPixels(plain, picture, {x0 + 80, y0 + 21, x0 + 85, y0 + 39}), 0) << "with the scene inside it";
  EXPECT_EQ(changedPixels(plain, picture, {0, 0, kWidth, y0}), 0) << "nothing outside the corner";
}


// Two red strips on the ground beside the car, seen from the side the sun's shadows fall to: one
// in the car's shadow (by the sun's direction, from the roofline down past the left flank), one in
// the sun well ahead of the car.
TEST(RenderShadows, ShadowMapsDarkenWhatTheCarHidesFromTheSunAndKeepItsColour) {
  ASSERT_TRUE(haveDisplay());
  const glm::vec3 shadowed{-1.35f, 0.0f, 0.0f}, sunlit{-1.35f, 0.0f, 4.0f};  // world, on the ground
  const glm::vec4 red{0.80f, 0.12f, 0.10f, 1.0f};
  const std::vector<BoxVisual> strips = {{shadowed + glm::vec3(0.0f, 0.005f, 0.0f), {0.25f, 0.005f, 0.6f}, 0.0f, red},
                                         {sunlit + glm::vec3(0.0f, 0.005f, 0.0f), {0.25f, 0.005f, 0.6f}, 0.0f, red}};
  const CameraView fromLeft{{-7.0f, 2.6f, 2.0f}, {-1.0f, 0.3f, 1.5f}, 0.75f};
  RendererSettings settings = testRendererSettings();
  settings.shadows = false;  // no blobs: with maps off, nothing darkens the ground
  // The ground point of the shadowed strip really is behind the car as the sun sees it: the ray
  // towards the sun passes under the roofline, through the body's flank.
  const glm::vec3 towardsSun = -glm::normalize(settings.sunDirection);
  ASSERT_GT(towardsSun.y, 0.0f);
  const glm::vec3 atBeltLine = shadowed + towardsSun * ((kBodyPosition.y + 0.2f) / towardsSun.y);
  ASSERT_LT(std::abs(atBeltLine.x), 0.9f) << "inside the car's width at belt-line height";
  ASSERT_LT(std::abs(atBeltLine.z), 2.0f) << "inside its length";

  auto shoot = [&](bool shadowMaps, const std::string& name) {
    settings.shadowMaps = shadowMaps;
    RenderScene scene(settings, fromLeft, strips);
    const Picture picture = scene.shoot(name);
    const Region inShadow = around(scene.project(shadowed - kBodyPosition), 4);
    const Region inSun = around(scene.project(sunlit - kBodyPosition), 4);
    for (const Region& r : {inShadow, inSun}) EXPECT_TRUE(r.x0 >= 0 && r.y0 >= 0 && r.x1 <= kWidth && r.y1 <= kHeight);
    return std::pair{meanColour(picture, inShadow), meanColour(picture, inSun)};
  };
  const auto [blobless, blobless_sun] = shoot(false, "no_shadow_maps.png");
  const auto [inShadow, inSun] = shoot(true, "shadow_maps.png");

  EXPECT_GT(brightness(blobless), 0.85f * brightness(blobless_sun)) << "without maps both strips are in the sun";
  EXPECT_LT(brightness(inShadow), 0.7f * brightness(inSun)) << "the car's shadow on the near strip";
  EXPECT_GT(brightness(inSun), 0.9f * brightness(blobless_sun)) << "maps do not darken what the sun reaches";
  EXPECT_GT(inShadow.r, 1.8f * inShadow.g) << "a red strip in shadow is dark red, not the ambient's grey";
}

// From inside the cabin, looking into the nose: every surface seen is the shell's back faces (bare
// steel) or the bay's parts in the bonnet's shadow. A fold turned past itself shows the same back
// faces, so none of it may draw near-black (every channel below 30).
TEST(RenderInsideOut, ShellSeenFromInsideIsGreyNotBlack) {
  ASSERT_TRUE(haveDisplay());
  const CameraView fromCabin{kBodyPosition + glm::vec3(0.0f, 0.35f, -0.3f), kBodyPosition + glm::vec3(0.0f, 0.0f, 2.0f), 1.2f};
  RenderScene scene(testRendererSettings(), fromCabin);
  scene.renderer().renderFrame();  // the passes this eye takes, not the first frame's (all of them)
  const Picture picture = scene.shoot("inside_out.png");
  const int dark = nearBlack(picture, {0, 0, kWidth, kHeight});
  const double share = 100.0 * dark / (kWidth * kHeight);
  std::printf("[ measured ] near-black from inside the cabin: %.3f %%\n", share);
  EXPECT_LT(share, 0.5);
}

// A bare shell (the default car without its engine bay and floor, as users' exports come) with its
// bonnet and bumper gone: the inner shell closes it, so the bay shows a dark grey inside, lit enough
// that it is not near-black, instead of the ground and the far wheel through an empty shell.
TEST(RenderInnerShell, OpenBayOfABareShellIsClosedDarkGrey) {
  ASSERT_TRUE(haveDisplay());
  const glm::vec3 bay{0.0f, 0.05f, 1.35f};  // car-local, under the bonnet
  const CameraView intoTheBay{kBodyPosition + glm::vec3(1.0f, 1.7f, 3.9f), kBodyPosition + bay, 0.6f};
  const auto shoot = [&](bool bareShell, const std::string& name) {
    RenderScene scene(testRendererSettings(), intoTheBay, {}, bareShell);
    CarPoses open = scene.poses;
    open.piecesOff = (1u << CarBody::kBumperPiece) | (1u << CarBody::kHoodPiece);
    scene.renderer().setCarPoses(scene.carIndex(), open);
    const Picture picture = scene.shoot(name);
    return std::pair{picture, around(scene.project(bay), 14)};
  };
  const auto [shell, region] = shoot(true, "inner_shell.png");
  const int near = nearBlack(shell, region);
  int total = 0;
  forEachPixel(shell, region, [&](int, int, const Rgb&) { ++total; });
  const glm::vec3 inside = meanColour(shell, region);
  std::printf("[ measured ] the open bay of a bare shell: mean (%.0f, %.0f, %.0f), near-black %d of %d\n", inside.r, inside.g, inside.b,
              near, total);
  EXPECT_LT(near, total / 20) << "not near-black";
  EXPECT_LT(std::max({inside.r, inside.g, inside.b}), 120.0f) << "dark";
  EXPECT_LT(std::max({inside.r, inside.g, inside.b}) - std::min({inside.r, inside.g, inside.b}), 20.0f) << "grey, not the paint";
  // The same car drawn with its generated bay instead differs there: what is seen is the shell's.
  const auto [bayCar, sameRegion] = shoot(false, "inner_bay.png");
  EXPECT_GT(changedPixels(shell, bayCar, sameRegion, 20), total / 4);
}

// The right front wheel, from its side: the car's right side faces away from the sun, so its tyre's
// sidewall has the sky's ambient only, as a tyre under a crushed arch has.
const glm::vec3 kRightFrontWheel{-0.80f, WheelShape{}.radius, 1.35f};  // world, as RenderScene poses it
const CameraView kAtTheRightFrontWheel{{-3.4f, 1.0f, 2.6f}, kRightFrontWheel, 0.42f};

// Points of the tyre's outer sidewall, car-local: a ring between the rim and the tread, lower half.
std::vector<glm::vec3> sidewallPoints() {
  const float r = 0.85f * WheelShape{}.radius, x = kRightFrontWheel.x - 0.5f * WheelShape{}.width;
  std::vector<glm::vec3> points;
  for (int i = 0; i <= 8; ++i) {
    const float a = float(M_PI) * (1.1f + 0.8f * float(i) / 8.0f);  // from behind, under the axle, to in front
    points.push_back(glm::vec3(x, kRightFrontWheel.y + r * std::sin(a), kRightFrontWheel.z - r * std::cos(a)) - kBodyPosition);
  }
  return points;
}

// A tyre in the shade is dark grey rubber, not a black hole: not near-black, darker than the
// ground, grey; the sunlit tread is lighter than the shaded sidewall, so its round shape shows.
TEST(RenderRubber, TyreInTheShadeIsDarkGreyAndShowsItsShape) {
  ASSERT_TRUE(haveDisplay());
  RenderScene scene(testRendererSettings(), kAtTheRightFrontWheel);
  const Picture picture = scene.shoot("tyre_in_the_shade.png");
  glm::vec3 sidewall(0.0f);
  int dark = 0, total = 0;
  for (const glm::vec3& p : sidewallPoints()) {
    const Region r = around(scene.project(p), 2);
    sidewall += meanColour(picture, r) / float(sidewallPoints().size());
    dark += nearBlack(picture, r);
    total += (r.x1 - r.x0) * (r.y1 - r.y0);
  }
  // The tyre's shoulder above the front of the axle faces up, into the sun.
  const float up = glm::radians(45.0f), shoulder = 0.97f * WheelShape{}.radius;
  const glm::vec3 shoulderPoint = kRightFrontWheel + glm::vec3(-0.08f, shoulder * std::sin(up), shoulder * std::cos(up));
  const glm::vec3 tread = meanColour(picture, around(scene.project(shoulderPoint - kBodyPosition), 1));
  std::printf("[ measured ] shaded sidewall mean (%.0f, %.0f, %.0f), near-black %d of %d; sunlit shoulder (%.0f, %.0f, %.0f)\n",
              sidewall.r, sidewall.g, sidewall.b, dark, total, tread.r, tread.g, tread.b);
  EXPECT_LT(dark, total / 20) << "not near-black";
  EXPECT_LT(std::max({sidewall.r, sidewall.g, sidewall.b}), 80.0f) << "dark, as black rubber is";
  EXPECT_LT(std::max({sidewall.r, sidewall.g, sidewall.b}) - std::min({sidewall.r, sidewall.g, sidewall.b}), 12.0f) << "grey";
  EXPECT_GT(brightness(tread), brightness(sidewall) + 30.0f) << "the shoulder the sun reaches is lighter";
}

// A side hit that pushes the skin over the front wheel inwards shows more of the tyre and the wheel
// well than before: what it uncovers is dark grey, so the dent adds (almost) no near-black pixel.
TEST(RenderRubber, SideCrushOverTheWheelUncoversNoNearBlack) {
  ASSERT_TRUE(haveDisplay());
  RenderScene scene(testRendererSettings(), kAtTheRightFrontWheel);
  const Picture before = scene.shoot("arch_before.png");
  const glm::vec3 archLip = kRightFrontWheel + glm::vec3(0.0f, WheelShape{}.radius + 0.25f, 0.0f) - kBodyPosition;
  for (const float dz : {-0.25f, 0.0f, 0.25f}) scene.car.dent(archLip + glm::vec3(0.0f, 0.0f, dz), {-1.0f, 0.0f, 0.0f}, 20000.0f);
  scene.uploadDirtyRanges();
  const Picture after = scene.shoot("arch_after.png");
  const Region wheel = around(scene.project(archLip), 90);
  const int changed = changedPixels(before, after, wheel, 20), added = nearBlack(after, wheel, &before);
  std::printf("[ measured ] side crush over the wheel: %d pixels changed, %d newly near-black\n", changed, added);
  EXPECT_GT(changed, 500) << "the dent shows";
  EXPECT_LT(added, changed / 50) << "what it uncovers is not near-black";
}

TEST(RenderLifetime, WindowAndRendererCanBeMadeTwice) {
  ASSERT_TRUE(haveDisplay());
  for (int round = 0; round < 2; ++round) {
    RenderScene scene;  // every Ogre singleton is created here and destroyed at the end of the round
    scene.car.dent({0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 1.0f}, 8000.0f);
    scene.uploadDirtyRanges();
    const Picture picture = scene.shoot("lifetime" + std::to_string(round) + ".png");
    int paint = 0;
    forEachPixel(picture, around(scene.project(glm::vec3(0.0f)), 30), [&](int, int, const Rgb& c) { paint += isPaint(c); });
    EXPECT_GT(paint, 300) << "round " << round;
    const std::vector<glm::vec3> gpu = scene.renderer().readBackPositions(scene.carIndex());
    EXPECT_EQ(std::memcmp(gpu.data(), scene.car.body->positions().data(), gpu.size() * sizeof(glm::vec3)), 0)
        << "round " << round;
  }
}

}  // namespace
}  // namespace crumple::render
