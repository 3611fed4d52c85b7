#pragma once
// Ogre 1.12 (GL3Plus + RTSS) scene of the race: track, cars with deformable bodies, camera, HUD.
// No Ogre type appears here: other modules speak of cars by index and pass plain data.
#include "crumple/model/model.hpp"
#include "crumple/render/effects.hpp"
#include "crumple/warp/warp.hpp"
#include "crumple/vocab.hpp"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace crumple::render {

class Window;

// A car is drawn at the coarsest level whose error (model::LodLevel::error) spans at most this
// many pixels on screen at the car's distance: a generated 4.2 m car at 720 lines keeps full
// detail to about 12 m (the chase camera's car is nearer) and takes the coarsest beyond about 30 m.
inline constexpr float kLodMaxPixelError = 1.0f;

struct RendererSettings {
  std::string logPath = "ogre.log";  // Ogre's (long) log goes here, never to the terminal
  // Haze at the horizon: the fog and the clear colour, which the sky box meets at the horizon.
  glm::vec3 skyColour{0.80f, 0.86f, 0.92f};
  glm::vec3 sunDirection{-0.55f, -0.75f, -0.35f};  // the way sunlight travels (any length)
  bool shadows = true;               // dark blobs under the cars (cheap on software GL)
  // Shadow maps from the sun for cars and scenery instead of blobs: for GPUs. Two 2048² depth
  // passes per frame more than double a frame on llvmpipe.
  bool shadowMaps = false;
  EffectsSettings effects;           // quotas of sparks, smoke and skid marks
};

struct VisualPose {
  glm::vec3 position{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
};

// A detachable piece of a car's body (bumper, door, ...) that has come off, where it lies: the
// pose takes the piece's body-local vertices to the world.
struct LoosePiece {
  int piece = 0;  // as addCar was told, 0..31
  VisualPose pose;
};

// A track of paint scraped to bare metal on one face of a car's body, car-local (physics' zone
// order: 0 front, 1 rear, 2 left (+x), 3 right, 4 roof): from one end of the track to the other,
// `width` across it on the face. Drawn on the body's painted and plastic skin near that face.
struct ScrapeMark {
  int face = 0;
  glm::vec3 from{0.0f};
  glm::vec3 to{0.0f};
  float width = 0.0f;  // m
  bool operator==(const ScrapeMark&) const = default;
};

// A car's parts in world space: the chassis (body origin), the four wheels, and the pieces of its
// body that have come off (a bit per piece: not drawn on the body) with where they lie.
struct CarPoses {
  VisualPose body;
  std::array<VisualPose, vocab::kWheels> wheels;
  uint32_t piecesOff = 0;
  std::vector<LoosePiece> loosePieces;
  // Windows and lamps shattered, a bit each in this order: headlight left (+x), headlight right,
  // taillight left, taillight right, windscreen, rear window, left window, right window (the
  // physics module's Pane order). A window's glass is not drawn, a lamp is drawn dark (its glass
  // gone, unlit).
  uint32_t brokenPanes = 0;
  // Cracked (or worse), in the same order: drawn with cracks over the glass.
  uint32_t crackedPanes = 0;
  std::vector<ScrapeMark> scrapes;  // drawn as bare steel; the colours change only when these do
};

struct WheelShape {
  float radius = 0.34f;  // m
  float width = 0.24f;   // m
};

// What a static mesh's surface is made of: plain vertex colours, or vertex colours modulated (x2)
// by a procedural texture through the mesh's UVs.
enum class Surface { Plain, Grass, Asphalt };

// Static coloured triangles (track surface, kerbs, lines), world space.
struct StaticMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec4> colours;
  std::vector<glm::vec2> uvs;  // one per position for textured surfaces, else empty
  std::vector<uint32_t> indices;
  Surface surface = Surface::Plain;
};

// A tree drawn as a camera-facing billboard standing on the ground.
struct TreeVisual {
  glm::vec3 base{0.0f};  // where the trunk meets the ground, m
  float height = 8.0f;   // m; the crown is as wide as 0.9 of it
};

struct BoxVisual {
  glm::vec3 centre{0.0f};
  glm::vec3 halfExtents{0.5f};
  float heading = 0.0f;  // rad about +Y
  glm::vec4 colour{1.0f};
};

// Appends a box's 24 vertices and 12 triangles to a static mesh, so many boxes draw as one batch.
void appendBox(StaticMesh& mesh, const BoxVisual& box);

struct CameraView {
  glm::vec3 eye{0.0f, 5.0f, -10.0f};
  glm::vec3 target{0.0f};
  float fovY = 0.9f;  // rad
};

struct LineSegment {
  glm::vec3 from{0.0f};
  glm::vec3 to{0.0f};
  glm::vec4 colour{1.0f};
};

// Text and minimap over the 3D view.
struct HudContent {
  std::string topLeft;       // lines separated by '\n'
  std::string centre;        // big text (countdown, results); empty hides it
  std::string bottomLeft;
  struct Dot {
    float u = 0.0f, v = 0.0f;  // 0..1 within the minimap
    glm::vec4 colour{1.0f};
  };
  std::vector<Dot> trackDots;  // drawn small
  std::vector<Dot> carDots;    // drawn large
  std::optional<DamageDiagram> damage;  // bottom-right corner; empty hides it
  // A centred menu over everything (start menu, pause, results); empty title and items hide it.
  struct Menu {
    std::string title;
    std::vector<std::string> items;  // one line each, centred
    int selected = -1;               // highlighted item; -1 none
    std::string footer;              // small lines under the items (hints, records)
  };
  Menu menu;
};

// Draws into the window at the size the window had when the renderer was made: with an adopted GL
// context Ogre 1.12's GLX window cannot learn a new size, so a resized window gets a new renderer.
class Renderer {
 public:
  // The window's GL context must be current. Throws std::runtime_error on failure.
  Renderer(Window& window, const RendererSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The body's vertices are the deformable body's (same order); positions and normals go to a
  // dynamic vertex source, UVs to a static one, and a colour per vertex (the wear: crushed paint
  // creased and dull, crushed black plastic whitened, scrapes bare steel, from how far each vertex
  // is from the model's rest pose and how far its normal turned) to a third dynamic one. The model's own four wheels, when it has them, are
  // drawn at the wheel poses; otherwise discs of the given shape. pieceOfPart gives, per model part,
  // the detachable piece (0..31) it belongs to or -1; empty: none. A piece that comes off
  // (CarPoses) is drawn on its own from the same vertex buffers, crushed as the body is.
  // lods: the body's simplified levels (CarModel::levels), drawn from the same vertex buffers, so each
  // shows the dents; renderFrame picks each car's level by its error's size on screen (kLodMaxPixelError).
  // Returns the car's index.
  int addCar(const model::CarModel& model, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
             const glm::vec3& paint, const WheelShape& wheel, float boundsPadding, std::span<const int> pieceOfPart = {},
             std::span<const model::LodLevel> lods = {});
  void setCarPoses(int car, const CarPoses& poses);

  // Uploads only the given vertex ranges (glBufferSubData, no orphaning), with the wear colours they
  // now have. Returns the bytes written: positions, normals and colours of every range. positions and normals hold the whole body; throws
  // std::out_of_range for a range or array that does not fit the car's vertex count.
  size_t uploadBodyRanges(int car, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                          std::span<const warp::VertexRange> ranges);
  // Uploads the whole body, discarding the old buffer contents (the naive way). Returns bytes written.
  // Throws std::out_of_range when the arrays are not the car's vertex count.
  size_t uploadWholeBody(int car, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);

  void addStaticMesh(const StaticMesh& mesh);
  // All trees as one billboard set (one batch).
  void addTrees(std::span<const TreeVisual> trees);

  void setCamera(const CameraView& view);
  void setDebugLines(std::span<const LineSegment> lines);
  void setHud(const HudContent& hud);
  void setHudVisible(bool visible);
  // Advances sparks and smoke by dt seconds of simulated time, then adds the frame's sparks, smoke
  // and skid-mark points. Nothing is emitted but what these frames ask for.
  void setEffects(const EffectsFrame& frame, double dt);

  // Renders one frame into the window's back buffer (the caller swaps).
  void renderFrame();
  // The level of detail the car was drawn at in the last frame (0: full detail), and how many it has.
  int drawnLevel(int car);
  int levelCount(int car);
  // Whether the car's two-sided bodywork was drawn with its back faces in the last frame: after the
  // first frame, only with the eye inside the car's bounds or once its body has dented and only at
  // full detail.
  bool drewBackFaces(int car);
  // Renders the scene as it stands and writes that frame as PNG, read from the back buffer before any
  // swap (after a swap its contents are undefined). Throws std::runtime_error naming the path on failure.
  void saveScreenshot(const std::string& path);

  // For tests: the vertex data the GPU will draw for a car body, read back from GL (this stalls).
  std::vector<glm::vec3> readBackPositions(int car);
  std::vector<glm::vec3> readBackNormals(int car);
  // RGBA8 per vertex, red in the lowest byte: the wear colours the body is drawn with.
  std::vector<uint32_t> readBackColours(int car);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crumple::render
