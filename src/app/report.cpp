#include "crumple/app/report.hpp"

#include "crumple/files/atomic_output.hpp"
#include "crumple/vocab.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crumple::app {

void addDerby(RunReport& report, const game::DerbyResult& derby) {
  report.derby = DerbyReport{derby.winner, derby.order, derby.duration};
  for (size_t i = 0; i < report.cars.size() && i < derby.cars.size(); ++i) {
    const game::DerbyCar& c = derby.cars[i];
    report.cars[i].derby = CarReport::Derby{c.score, c.damageDealt / 1000.0, c.wrecked ? c.wreckedAt : 0.0, c.wrecked};
  }
}

namespace {

nlohmann::json vec3(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }
nlohmann::json spread(const FrameSpread& s) { return {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}}; }

nlohmann::json damageJson(const CarReport& c) {
  nlohmann::json wheels = nlohmann::json::array();
  for (const WheelReport& w : c.wheels) wheels.push_back({{"toe_deg", w.toeDeg}, {"camber_deg", w.camberDeg}, {"detached", w.detached}});
  nlohmann::json strokes = nlohmann::json::array();
  for (const CarReport::Stroke& s : c.scrapeStrokes)
    strokes.push_back({{"zone", s.zone}, {"from", vec3(s.from)}, {"to", vec3(s.to)}, {"width", s.width}});
  return {{"engine", c.engineLoss}, {"wheels", wheels}, {"detached_parts", c.detachedParts}, {"parts_off", c.partsOff},
          {"broken", c.broken}, {"hanging_parts", c.hangingParts}, {"scraped_m2", c.scrapedM2}, {"scrape_strokes", strokes}};
}

nlohmann::json crushJson(const CarReport& c) {
  nlohmann::json crush = nlohmann::json::object();
  for (vocab::Zone zone : vocab::kZoneNames.all()) crush[vocab::kZoneNames[zone]] = c.crush[size_t(zone)];
  return crush;
}

nlohmann::json carJson(const CarReport& c) {
  nlohmann::json car = {{"name", c.name},
                        {"vertices", c.vertices},
                        {"vertices_loaded", c.verticesLoaded},
                        {"model_wheels", c.modelWheels},
                        {"body_size", vec3(c.bodySize)},
                        {"impacts", c.impacts},
                        {"max_displacement", c.maxDisplacement},
                        {"dent_centroid", vec3(c.dentCentroid)},
                        {"world", vec3(c.world)},
                        {"lap", c.lap},
                        {"position", c.position},
                        {"retired", c.retired},
                        {"crush", crushJson(c)},
                        {"damage", damageJson(c)},
                        {"drift_deg", c.driftDeg ? nlohmann::json(*c.driftDeg) : nlohmann::json(nullptr)},
                        {"body_hash", c.bodyHash}};
  if (!c.driver.empty()) car["driver"] = c.driver;
  if (c.derby) {
    car["score"] = c.derby->score;
    car["damage_dealt_kj"] = c.derby->damageDealtKj;
    car["wrecked"] = c.derby->wrecked;
    car["wrecked_at_s"] = c.derby->wreckedAtS;
  }
  return car;
}

nlohmann::json deformJson(const RunReport& r) {
  return {{"enabled", r.deformEnabled},
          {"mode", r.deformMode},
          {"warp", r.warpPath},
          {"impacts", r.deformImpacts},
          {"vertices_moved", r.verticesMoved},
          {"cpu_ms", r.deformCpuMs},
          {"upload_bytes", r.uploadBytes},
          {"rejected_impacts", r.rejectedImpacts},
          {"max_edge_stretch", r.maxEdgeStretch},
          {"max_area_stretch", r.maxAreaStretch},
          {"frame_ms", spread(r.deformFrameMs)},
          {"frame_cpu_ms", spread(r.deformFrameCpuMs)},
          {"lag_frames_max", r.lagFramesMax}};
}

// The fields of a server's net section beyond those every role writes.
void addServerNet(nlohmann::json& net, const NetReport& n) {
  net["players"] = n.players;
  net["late_joins"] = n.lateJoins;
  net["disconnects"] = n.disconnects;
  net["refused_connections"] = n.refusedConnections;
  net["clients"] = nlohmann::json::array();
  for (const NetReport::Client& c : n.clients)
    net["clients"].push_back({{"car", c.car ? nlohmann::json(*c.car) : nlohmann::json()}, {"watching", !c.car},
                              {"address", c.address}, {"kbit_per_s", c.kbitPerS}, {"sent_bytes", c.sentBytes}});
}

// The fields of a client's net section beyond those every role writes.
void addClientNet(nlohmann::json& net, const NetReport& n) {
  net["car"] = n.car ? nlohmann::json(*n.car) : nlohmann::json();
  net["watching"] = !n.car;
  net["snapshots"] = n.snapshots;
  net["stale_snapshots"] = n.staleSnapshots;
  net["damage_messages"] = n.damageMessages;
  net["sequence_gaps"] = n.sequenceGaps;
  net["dents"] = n.dents;
  net["dent_latency_steps"] = {{"mean", n.dentLatencyMean}, {"max", n.dentLatencyMax}};
  net["input_delay_frames"] = n.inputDelayFrames;
  net["input_delay_frames_max"] = n.inputDelayFramesMax;
  net["input_changes"] = n.inputChanges;
  net["correction_m"] = {{"p50", n.correctionP50}, {"p99", n.correctionP99}};
}

nlohmann::json netJson(const NetReport& n) {
  nlohmann::json net = {{"role", n.role},
                        {"seconds", n.seconds},
                        {"kbit_per_s", n.kbitPerS},
                        {"sent_kbit_per_s", n.sentKbitPerS},
                        {"received_bytes", n.receivedBytes},
                        {"sent_bytes", n.sentBytes},
                        {"dropped_packets", n.droppedPackets},
                        {"damage_sequence", n.damageSequence},
                        {"cpu_ms_per_frame", n.cpuMsPerFrame},
                        {"cpu_share", n.cpuShare}};
  if (n.role == "server") addServerNet(net, n);
  else addClientNet(net, n);
  return net;
}

}  // namespace

std::string toJson(const RunReport& r) {
  nlohmann::json cars = nlohmann::json::array();
  for (const CarReport& c : r.cars) cars.push_back(carJson(c));
  nlohmann::json json = {
      {"frames", r.frames},
      {"sim_seconds", r.simSeconds},
      {"fps", r.fps},
      {"frame_ms", {{"p50", r.frameP50}, {"p99", r.frameP99}}},
      {"scenario", r.scenario},
      {"seed", r.seed},
      {"deform", deformJson(r)},
      {"lod", {{"levels", r.lod.vertices.size()}, {"vertices", r.lod.vertices}, {"frames", r.lod.frames}}},
      {"nan_resets", r.nanResets},
      {"effects",
       {{"enabled", r.effects.enabled},
        {"sparks", r.effects.sparks},
        {"smoke_puffs", r.effects.smokePuffs},
        {"skid_points", r.effects.skidPoints},
        {"shards", r.effects.shards}}},
      {"cars", cars},
      {"state_hash", r.stateHash},
  };
  if (r.derby) json["derby"] = {{"winner", r.derby->winner}, {"order", r.derby->order}, {"duration_s", r.derby->durationS}};
  if (r.net) json["net"] = netJson(*r.net);
  return json.dump(2) + "\n";
}

void writeReport(const RunReport& report, const std::string& path) {
  files::writeFileAtomically(path, toJson(report), "the report");
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * double(values.size()));
  const size_t index = size_t(std::clamp(rank, 1.0, double(values.size()))) - 1;
  return values[index];
}

FrameSpread spreadOf(const std::vector<double>& values) {
  if (values.empty()) return {};
  return {percentile(values, 50.0), percentile(values, 99.0), *std::max_element(values.begin(), values.end())};
}

}  // namespace crumple::app
