#include "frame_turns.hpp"

#include <unistd.h>

#include <cerrno>
#include <csignal>

namespace crumple::app {

FrameTurns::FrameTurns(int readFd, int writeFd) : read_(readFd), write_(writeFd) {
  std::signal(SIGPIPE, SIG_IGN);  // the last to finish writes to a peer that has exited: EPIPE, not death
}

void FrameTurns::wait() {
  if (ringBroken_) return;
  char token = 0;
  ssize_t got = 0;
  do got = ::read(read_, &token, 1);
  while (got < 0 && errno == EINTR);
  ringBroken_ = got != 1;
}

void FrameTurns::pass() {
  const char token = 1;
  while (::write(write_, &token, 1) < 0 && errno == EINTR) {
  }
}

}  // namespace crumple::app
