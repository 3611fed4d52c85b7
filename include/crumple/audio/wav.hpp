#pragma once
// 16-bit PCM WAV files: written by the mixer's --audio-out, read back by tests.
#include "crumple/files/atomic_output.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace crumple::audio {

// Streams interleaved 16-bit samples into a temporary file; finish() fills in the header's sizes
// and puts the file in place. Without finish() (a refused or failed run) an existing file at the
// path stays as it was, and a killed run leaves no half-written WAV.
class WavWriter {
 public:
  // Throws files::OutputError naming the path when it cannot be written.
  WavWriter(const std::string& path, int channels, int sampleRate);

  // Throw files::OutputError naming the path on a write error (a full disk).
  void write(const int16_t* samples, size_t frames);
  void finish();
  size_t frames() const { return frames_; }

 private:
  files::AtomicOutput out_;
  int channels_;
  int sampleRate_;
  size_t frames_ = 0;
  bool finished_ = false;
};

struct WavData {
  int channels = 0;
  int sampleRate = 0;
  std::vector<float> samples;  // interleaved, -1..1
  double seconds() const { return channels > 0 && sampleRate > 0 ? double(samples.size()) / channels / sampleRate : 0.0; }
};

// Reads a 16-bit PCM WAV. Throws std::runtime_error naming the path and the reason.
WavData readWav(const std::string& path);

}  // namespace crumple::audio
