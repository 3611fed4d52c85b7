#pragma once
// Private to app: taking turns to draw frames with other processes (--turns R,W). fps_bench runs
// the arms of a round at once, in a ring of pipes: each draws a frame when the token reaches it and
// then hands it on, so every arm's frame i is drawn within one ring's time of the others' and a
// slow minute of a shared machine slows every arm alike.
namespace crumple::app {

class FrameTurns {
 public:
  FrameTurns(int readFd, int writeFd);
  // Blocks until the token arrives. A ring whose other end is gone (a peer died) stops blocking:
  // the run goes on alone rather than hang.
  void wait();
  // Hands the token on; a peer that has already finished is no error.
  void pass();

 private:
  int read_, write_;
  bool ringBroken_ = false;
};

}  // namespace crumple::app
