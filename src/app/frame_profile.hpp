#pragma once
// Private to app: where a race's frames spend their time. The loop writes each frame's wall, present
// and CPU time, the simulation its physics and the bodies' redraws, the view its scene, render and
// uploads; at the end it gives the --frame-times CSV and the report's timing fields.
#include "crumple/app/car_bodies.hpp"
#include "crumple/app/report.hpp"

#include <string>
#include <vector>

namespace crumple::app {

class FrameProfile {
 public:
  // Where one drawn frame's time went: the --frame-times columns beside its wall time.
  struct FrameTimes {
    double physicsMs = 0.0;  // drivers, world steps, race rules
    double warpMs = 0.0;     // finding and moving vertices, normals: what this thread spent on them or waited
    double redrawMs = 0.0;   // the crush redraws from hand-over to the last body drawn, beside the present
    double uploadMs = 0.0;   // writing them to the vertex buffers
    double sceneMs = 0.0;    // car poses, camera, debug lines and HUD handed to Ogre
    double renderMs = 0.0;   // Ogre's renderFrame: culling, state, draw calls
    double swapMs = 0.0;     // presenting: software GL finishes rasterising here, a GPU driver may wait
    double cpuMs = 0.0;      // CPU time of the main thread over the whole frame, and of the redraws' helpers
    double deformCpuMs = 0.0;  // CPU time of the redraws on all threads, and of the upload
    long impacts = 0;        // body redraws (smooth) or impacts (paper) that moved vertices
    long events = 0;         // impact events physics reported
  };

  // A race frame starts; `bodies` as they stand before it.
  void beginFrame(const DeformStats& bodies);
  void addPhysics(double ms, long events);
  // `bytes` written to the vertex buffers in `ms`.
  void addUpload(long long bytes, double ms);
  void setScene(double ms) { current_.sceneMs = ms; }
  void setRender(double ms) { current_.renderMs = ms; }
  // A car was drawn at level of detail `level` in this frame.
  void countDrawnLevel(size_t level);
  // The frame just shown took `ms` of wall time, `swapMs` of it presenting, and `cpuMs` of the main
  // thread's CPU time; `bodies` as they stand after it; `drawn`: a window showed it.
  void endFrame(double ms, double swapMs, double cpuMs, const DeformStats& bodies, bool drawn);

  long frames() const { return long(frameMs_.size()); }
  // Frames per second as the HUD shows it: smoothed over the drawn frames.
  double fps() const { return fps_; }
  // The report's timing fields (frames, fps, frame and deformation spreads, lod frames, upload);
  // r.lod.vertices is set already.
  void fill(RunReport& r, double wallSeconds) const;
  void writeCsv(const std::string& path) const;

 private:
  std::vector<double> frameMs_;
  std::vector<FrameTimes> frameTimes_;
  FrameTimes current_;  // the frame being timed
  DeformStats statsBefore_;
  std::vector<long> framesAtLevel_;  // cars drawn at each level of detail, over the drawn frames
  long long uploadBytes_ = 0;
  double uploadMs_ = 0.0;
  double fps_ = 0.0;
};

}  // namespace crumple::app
