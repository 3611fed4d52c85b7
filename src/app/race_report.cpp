#include "race_source.hpp"

#include <algorithm>

namespace crumple::app {

BodyDrawing drawingOf(const Options& options) { return {options.deform, options.warpPath == WarpPath::Naive, options.warp.mode}; }

namespace {

void addDeform(RunReport& r, const RaceSource& source) {
  const BodyDrawing drawing = source.drawing();
  r.deformEnabled = drawing.deform;
  r.deformMode = warpModeName(drawing.mode);
  r.warpPath = warpPathName(drawing.naive ? WarpPath::Naive : WarpPath::Indexed);
  const CarBodies& bodies = source.bodies();
  const DeformStats& stats = bodies.stats();
  r.deformImpacts = stats.impacts;
  r.verticesMoved = stats.verticesMoved;
  r.rejectedImpacts = stats.rejected;
  for (int car = 0; car < bodies.count(); ++car) r.maxEdgeStretch = std::max(r.maxEdgeStretch, double(bodies.body(car).maxEdgeStretch()));
  for (int car = 0; car < bodies.count(); ++car) r.maxAreaStretch = std::max(r.maxAreaStretch, double(bodies.body(car).maxAreaStretch()));
  r.deformCpuMs = stats.cpuMs;
  r.lagFramesMax = stats.lagFramesMax;
  r.lod.vertices = {long(bodies.body(0).vertexCount())};
  for (const model::LodLevel& level : source.preparedCar(0).model.levels) r.lod.vertices.push_back(level.vertices);
  r.lod.frames.assign(r.lod.vertices.size(), 0);  // the drawn frames are the frame profile's
}

CarReport carLine(const RaceSource& source, int car) {
  const game::Session& session = source.session();
  const CarFacts facts = source.carFacts(car);
  CarReport c = bodyReport(source.bodies().body(car), source.preparedCar(car).fit, *facts.damage);
  c.name = session.carName(car);
  c.impacts = facts.impacts;
  c.world = facts.world;
  c.position = car + 1;
  c.driver = facts.driver;
  if (!source.hasPhysics()) return c;  // a player knows no laps, places or drift
  if (const game::Race* race = session.race()) {
    const game::RaceCar& standing = race->cars()[size_t(car)];
    c.lap = standing.lapsCompleted;
    c.position = standing.position;
    c.retired = standing.retired;
  }
  c.driftDeg = session.driftDegrees(car);
  return c;
}

}  // namespace

RunReport raceReport(const RaceSource& source) {
  const game::Session& session = source.session();
  RunReport r;
  r.simSeconds = source.simSeconds();
  r.scenario = game::scenarioName(session.settings().kind);
  r.seed = session.settings().seed;
  addDeform(r, source);
  for (int car = 0; car < source.bodies().count(); ++car) r.cars.push_back(carLine(source, car));
  if (const std::optional<game::DerbyResult> derby = source.derbyResult()) addDerby(r, *derby);
  if (source.hasPhysics()) {
    r.nanResets = session.world().nanResets();
    r.stateHash = session.world().stateHash();
  }
  return r;
}

void reportFrames(RunReport& r, long frames, double wallSeconds) {
  r.frames = frames;
  r.fps = wallSeconds > 0.0 ? double(frames) / wallSeconds : 0.0;
}

}  // namespace crumple::app
