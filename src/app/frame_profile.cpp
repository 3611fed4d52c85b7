#include "frame_profile.hpp"

#include "crumple/files/atomic_output.hpp"
#include "race_source.hpp"

#include <algorithm>
#include <sstream>

namespace crumple::app {

void FrameProfile::beginFrame(const DeformStats& bodies) {
  current_ = FrameTimes{};
  statsBefore_ = bodies;
}

void FrameProfile::addPhysics(double ms, long events) {
  current_.physicsMs += ms;
  current_.events += events;
}

void FrameProfile::addUpload(long long bytes, double ms) {
  uploadBytes_ += bytes;
  uploadMs_ += ms;
  current_.uploadMs += ms;
}

void FrameProfile::countDrawnLevel(size_t level) {
  if (framesAtLevel_.size() <= level) framesAtLevel_.resize(level + 1, 0);
  ++framesAtLevel_[level];
}

void FrameProfile::endFrame(double ms, double swapMs, double cpuMs, const DeformStats& bodies, bool drawn) {
  frameMs_.push_back(ms);
  current_.warpMs = bodies.wallMs - statsBefore_.wallMs;
  current_.redrawMs = bodies.spanMs - statsBefore_.spanMs;
  current_.impacts = bodies.impacts - statsBefore_.impacts;
  current_.swapMs = swapMs;
  current_.cpuMs = cpuMs + bodies.helperCpuMs - statsBefore_.helperCpuMs;
  current_.deformCpuMs = bodies.redrawCpuMs - statsBefore_.redrawCpuMs + current_.uploadMs;
  frameTimes_.push_back(current_);
  if (drawn) fps_ = 0.9 * fps_ + 0.1 * (1000.0 / std::max(0.1, ms));
}

void FrameProfile::fill(RunReport& r, double wallSeconds) const {
  reportFrames(r, frames(), wallSeconds);
  r.frameP50 = percentile(frameMs_, 50.0);
  r.frameP99 = percentile(frameMs_, 99.0);
  r.deformCpuMs += uploadMs_;
  std::vector<double> deformMs, deformCpuMs;
  for (const FrameTimes& t : frameTimes_) {
    deformMs.push_back(t.warpMs + t.uploadMs);
    deformCpuMs.push_back(t.deformCpuMs);
  }
  r.deformFrameMs = spreadOf(deformMs);
  r.deformFrameCpuMs = spreadOf(deformCpuMs);
  r.lod.frames = framesAtLevel_;
  r.lod.frames.resize(r.lod.vertices.size(), 0);
  r.uploadBytes = uploadBytes_;
}

void FrameProfile::writeCsv(const std::string& path) const {
  std::ostringstream out;
  out << "frame,ms,warp_ms,upload_ms,impacts,physics_ms,scene_ms,render_ms,swap_ms,cpu_ms,events,redraw_ms\n";
  for (size_t i = 0; i < frameMs_.size(); ++i) {
    const FrameTimes& t = frameTimes_[i];
    out << i << ',' << frameMs_[i] << ',' << t.warpMs << ',' << t.uploadMs << ',' << t.impacts << ',' << t.physicsMs << ','
        << t.sceneMs << ',' << t.renderMs << ',' << t.swapMs << ',' << t.cpuMs << ',' << t.events << ',' << t.redrawMs << '\n';
  }
  files::writeFileAtomically(path, out.str(), "the frame times");
}

}  // namespace crumple::app
