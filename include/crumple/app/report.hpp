#pragma once
// The run report (--report), JSON; field names are the contract of docs/CONTRACT.md.
#include "crumple/game/derby.hpp"
#include "crumple/vocab.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace crumple::app {

struct WheelReport {
  double toeDeg = 0.0, camberDeg = 0.0;
  bool detached = false;
};

struct CarReport {
  std::string name;
  long vertices = 0;                // the deformable body, after refinement
  long verticesLoaded = 0;          // every vertex of the model file
  int modelWheels = 0;              // wheels that came from the model: 0 or 4
  glm::dvec3 bodySize{0.0};         // m, [width, height, length] of the collision body
  long impacts = 0;                 // impact events physics reported for this car
  double maxDisplacement = 0.0;     // m from rest
  glm::dvec3 dentCentroid{0.0};     // car-local mean of moved vertices' rest positions
  glm::dvec3 world{0.0};            // chassis position
  int lap = 0;                      // laps completed
  int position = 1;                 // race position, 1 = leading
  bool retired = false;             // out of the race (DNF): lost its wheels
  std::array<double, vocab::kZones> crush{};    // m, deepest crush of each zone, in vocab::Zone order (physics state)
  double engineLoss = 0.0;          // share of engine power lost, 0..1
  std::array<WheelReport, vocab::kWheels> wheels;  // in vocab::Wheel order: FL, FR, RL, RR
  int detachedParts = 0;            // body parts torn off since the last repair
  std::vector<std::string> partsOff;  // their node names, in physics::PartKind order
  std::vector<std::string> broken;    // windows and lamps shattered, in physics::Pane order
  std::vector<std::string> hangingParts;  // parts hanging on their hinge now, node names
  double scrapedM2 = 0.0;                 // m² of paint scraped off
  struct Stroke {
    std::string zone;                     // physics::zoneName
    glm::dvec3 from{0.0}, to{0.0};        // m, car-local ends of the track
    double width = 0.0;                   // m
  };
  std::vector<Stroke> scrapeStrokes;      // where it was scraped (physics::DamageState::strokes)
  std::optional<double> driftDeg;   // pull scenario: heading change over its straight-line window
  std::string bodyHash;             // FNV-1a of the deformed body's vertex positions, hex (bodyHash())
  std::string driver;               // network races: "ai", "remote" (a player's) or "me" (this client's); empty elsewhere
  // Derby only: score, crush dealt to others, wrecked and when (s of derby time; 0 while driving).
  struct Derby {
    double score = 0.0, damageDealtKj = 0.0, wreckedAtS = 0.0;
    bool wrecked = false;
  };
  std::optional<Derby> derby;
};

// A derby's outcome: the same in every report of the same derby.
struct DerbyReport {
  int winner = -1;           // car index; -1 while the derby is undecided
  std::vector<int> order;    // car indices in the order wrecked
  double durationS = 0.0;    // s of derby time, to the end (or to now while undecided)
};

// A network race's traffic and timing, as this process saw it (--serve or --join).
struct NetReport {
  std::string role;                 // "server" or "client"
  std::optional<int> car;           // client: the car it drives; none while it watches a race
  double seconds = 0.0;             // wall time from the start (server) or the first snapshot (client) to the end
  double kbitPerS = 0.0;            // kbit/s received, averaged over `seconds` (UDP payload, ENet's headers included)
  double sentKbitPerS = 0.0;        // kbit/s sent
  long long receivedBytes = 0, sentBytes = 0;
  int players = 0, lateJoins = 0, disconnects = 0;  // server
  int refusedConnections = 0;       // server: connections dropped before they became players (net::ConnectionGuard)
  struct Client {                   // server: what it sent each player (game messages, no ENet framing)
    std::optional<int> car;         // none: it watched the race (joined late, drives in the next)
    std::string address;
    double kbitPerS = 0.0;          // over the player's time in the race
    long long sentBytes = 0;
  };
  std::vector<Client> clients;
  int droppedPackets = 0;           // refused by the decoder
  long snapshots = 0, staleSnapshots = 0, damageMessages = 0, sequenceGaps = 0;  // client
  uint32_t damageSequence = 0;      // the last damage message's number
  long dents = 0;                   // client: damage changes drawn
  double dentLatencyMean = 0.0, dentLatencyMax = 0.0;  // steps from the server's crush to this client's dent
  // client: frames from a change of its input until its drawn car responded, the median and the most
  int inputDelayFrames = 0, inputDelayFramesMax = 0;
  long inputChanges = 0;            // client: the input changes that delay was measured on
  double correctionP50 = 0.0, correctionP99 = 0.0;  // client: m, own car's prediction against the server's state
  double cpuMsPerFrame = 0.0;       // process CPU time (user + system) per 1/60 s frame
  double cpuShare = 0.0;            // process CPU time / wall time
};

// p50, p99 and largest value of a per-frame sample, ms.
struct FrameSpread {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};

// Levels of detail of the bodies: vertices of each level (full detail first) of car 0's body, and
// how many times a car was drawn at each level over the run (every car, every drawn frame; all 0
// headless).
struct LodReport {
  std::vector<long> vertices;
  std::vector<long> frames;
};

struct RunReport {
  long frames = 0;
  double simSeconds = 0.0;
  double fps = 0.0;
  double frameP50 = 0.0, frameP99 = 0.0;  // ms
  std::string scenario;
  uint32_t seed = 0;
  bool deformEnabled = true;
  std::string deformMode;
  std::string warpPath;
  long deformImpacts = 0;           // impacts that moved vertices
  long verticesMoved = 0;           // sum over those impacts
  double deformCpuMs = 0.0;         // warp + normals + upload
  FrameSpread deformFrameMs;        // per frame: the caller's time on redraws (drawing or waiting) + upload
  FrameSpread deformFrameCpuMs;     // per frame: CPU time of the redraws on all threads + upload
  int lagFramesMax = 0;             // most frames from a crush change to the frame that shows it
  LodReport lod;
  long long uploadBytes = 0;
  long rejectedImpacts = 0;
  double maxEdgeStretch = 1.0;      // largest deformed / rest length over moved edges
  double maxAreaStretch = 1.0;      // largest deformed / rest area over moved triangles
  int nanResets = 0;
  // What the effects emitted over the run (counted with or without a window; 0 with --no-effects).
  struct Effects {
    bool enabled = true;
    long sparks = 0;
    long smokePuffs = 0;
    long skidPoints = 0;
    long shards = 0;
  } effects;
  std::vector<CarReport> cars;
  std::optional<DerbyReport> derby;
  std::string stateHash;            // empty on a network client (it runs no physics)
  std::optional<NetReport> net;
};

// Fills the report's derby object and its cars' derby fields (cars already listed, in car order).
void addDerby(RunReport& report, const game::DerbyResult& derby);

std::string toJson(const RunReport& report);
// Throws std::runtime_error naming the path when it cannot be written.
void writeReport(const RunReport& report, const std::string& path);

// Percentile (0..100) of a sample by nearest rank; 0 for an empty one.
double percentile(std::vector<double> values, double p);
// p50, p99 and max of a sample; all 0 for an empty one.
FrameSpread spreadOf(const std::vector<double>& values);

}  // namespace crumple::app
