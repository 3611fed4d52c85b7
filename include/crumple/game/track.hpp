#pragma once
// The circuit: a closed Catmull-Rom centreline on the ground plane, its walls and checkpoints.
// Plane coordinates are (x, z) of the world (+Y up); distances along the centreline in metres.
#include "crumple/physics/world.hpp"

#include <glm/vec2.hpp>

#include <vector>

namespace crumple::game {

struct TrackSettings {
  // Control points (x, z) in metres, in driving order; the curve is closed. Default: a circuit with a
  // 420 m main straight, a hairpin, a chicane and a fast sweeper.
  std::vector<glm::dvec2> controlPoints{
      {0, -160},  {0, 0},      {0, 160},    {0, 260},    {25, 318},   {80, 332},   {128, 300},
      {140, 240}, {142, 190},  {128, 160},  {150, 128},  {142, 80},   {142, 20},   {165, -50},
      {215, -95}, {240, -160}, {220, -228}, {165, -245}, {120, -215}, {80, -250},  {30, -250},
  };
  double width = 16.0;          // m, drivable width between the walls' inner faces
  double wallHeight = 1.2;      // m
  double wallThickness = 0.6;   // m
  double sampleSpacing = 2.0;   // m between centreline samples
  double wallSegment = 8.0;     // m, nominal length of one wall box
  int checkpoints = 12;         // including the start/finish line (checkpoint 0)
};

// A point of the centreline.
struct TrackSample {
  glm::dvec2 point{0.0};
  glm::dvec2 tangent{0.0, 1.0};  // unit, driving direction
  double distance = 0.0;         // m from the start line
  double curvature = 0.0;        // 1/m, signed: > 0 turning left (towards +X of the car)
};

// A car standing on the ground: position (y = 0) and heading (rad about +Y, 0 = +Z).
struct Placement {
  glm::dvec3 position{0.0};
  double heading = 0.0;
};

// Where a point is relative to the centreline.
struct TrackProjection {
  double distance = 0.0;  // m along the centreline, [0, length)
  double lateral = 0.0;   // m, signed offset: > 0 on the car's left (+X at heading 0)
  int sample = 0;         // index of the nearest sample
};

class Track {
 public:
  explicit Track(const TrackSettings& settings = {});

  const TrackSettings& settings() const { return settings_; }
  double length() const { return length_; }
  const std::vector<TrackSample>& samples() const { return samples_; }
  // Corners of the centreline's bounding rectangle in the ground plane (x, z).
  glm::dvec2 lowerCorner() const { return lowerCorner_; }
  glm::dvec2 upperCorner() const { return upperCorner_; }

  // Interpolated centreline at a distance (wrapped into [0, length)).
  TrackSample sampleAt(double distance) const;
  // Heading (rad about +Y, 0 = +Z) of the driving direction at a distance.
  double headingAt(double distance) const;
  // Nearest centreline point. With a hint (the sample found last time) only nearby samples are searched.
  TrackProjection project(const glm::dvec2& point, int hintSample = -1) const;
  // Signed distance from a to b along the track, in (-length/2, length/2].
  double deltaDistance(double from, double to) const;

  double checkpointDistance(int index) const;
  int checkpointCount() const { return settings_.checkpoints; }

  // Starting grid: two staggered columns behind the start line, slot 0 at the front.
  Placement gridSlot(int slot) const;
  // On the centreline at a distance, facing the driving direction.
  Placement placementAt(double distance) const;

  // Wall boxes along both edges, for physics and rendering.
  std::vector<physics::StaticBox> walls() const;

 private:
  TrackSettings settings_;
  std::vector<TrackSample> samples_;
  double length_ = 0.0;
  glm::dvec2 lowerCorner_{0.0};
  glm::dvec2 upperCorner_{0.0};
};

// Left of a driving direction in the ground plane (+X of a car at heading 0).
inline glm::dvec2 leftOf(const glm::dvec2& tangent) { return {tangent.y, -tangent.x}; }

// Heading (rad about +Y, 0 = +Z) of a direction in the ground plane.
double headingOf(const glm::dvec2& direction);

}  // namespace crumple::game
