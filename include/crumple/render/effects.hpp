#pragma once
// What the effects draw in one frame, as plain data: sparks, smoke and skid marks in world space
// (metres, seconds, +Y up), and the HUD's damage diagram. app fills these from physics state; the
// renderer only draws them, so nothing here can feed back into the simulation.
#include "crumple/vocab.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <vector>

namespace crumple::render {

// Sparks thrown from one contact this frame.
struct SparkBurst {
  glm::vec3 position{0.0f};  // m, the contact point
  glm::vec3 velocity{0.0f};  // m/s, the burst's mean velocity
  float spread = 3.0f;       // m/s, random velocity added to each spark, in any direction
  int count = 0;             // sparks to emit
};

// Smoke puffs emitted this frame from one place (an engine bay, a sliding tyre).
struct SmokePuffs {
  glm::vec3 position{0.0f};  // m
  glm::vec3 velocity{0.0f};  // m/s, initial velocity of every puff
  int count = 0;             // puffs to emit
  float size = 0.5f;         // m, starting diameter of a puff (puffs grow as they rise)
  float shade = 0.8f;        // 0 black (oil smoke) .. 1 white (tyre smoke)
  float opacity = 0.5f;      // 0..1 at emission; puffs fade out over their life
};

// One more point of a skid mark. Points with the same `mark` join into one strip on the ground;
// a new id starts a new strip (a tyre that gripped or left the ground in between).
struct SkidPoint {
  int mark = 0;
  glm::vec3 position{0.0f};  // m, where the tyre touches the ground
  float width = 0.2f;        // m
  float opacity = 0.6f;      // 0..1
};

// Glass shards thrown from a pane that has just shattered, from anywhere on it: the pane is the
// parallelogram centre ± across ± up.
struct ShardBurst {
  glm::vec3 centre{0.0f};    // m
  glm::vec3 across{0.0f};    // m, half the pane's width
  glm::vec3 up{0.0f};        // m, half its height
  glm::vec3 velocity{0.0f};  // m/s, the burst's mean velocity
  float spread = 2.0f;       // m/s, random velocity added to each shard
  glm::vec3 colour{0.8f, 0.88f, 0.92f};  // glass, or a lamp's lens
  int count = 0;
};

struct EffectsFrame {
  std::vector<SparkBurst> sparks;
  std::vector<SmokePuffs> smoke;
  std::vector<SkidPoint> skids;
  std::vector<ShardBurst> shards;
};

// Limits that keep effects cheap on software GL: particles past a quota are not emitted, and the
// oldest skid mark is reused when all strips are in use.
struct EffectsSettings {
  int maxSparks = 400;        // sparks alive at once
  int maxSmoke = 300;         // smoke puffs alive at once
  int maxShards = 300;        // glass shards alive at once
  int skidMarks = 48;         // strips on the ground at once
  int skidMarkPoints = 60;    // points per strip; a longer mark loses its oldest points
  float sparkLife = 0.45f;    // s
  float smokeLife = 2.2f;     // s
  float shardLife = 2.5f;     // s: they fall, bounce, lie glinting and fade
};

// The HUD's top view of the followed car: zones coloured by crush, missing wheels marked.
struct DamageDiagram {
  // Share of each zone's crumple depth that is crushed, 0..1, in physics' zone order: front, rear,
  // left, right, roof.
  std::array<float, vocab::kZones> crush{};
  std::array<bool, vocab::kWheels> wheelMissing{};  // in vocab::Wheel order
};

}  // namespace crumple::render
