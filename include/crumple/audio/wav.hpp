#pragma once
// 16-bit PCM WAV files: written by the mixer's --audio-out, read back by tests.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace crumple::audio {

// Streams interleaved 16-bit samples; the header's sizes are filled in by finish().
class WavWriter {
 public:
  // Throws std::runtime_error naming the path when it cannot be opened.
  WavWriter(const std::string& path, int channels, int sampleRate);
  ~WavWriter();
  WavWriter(const WavWriter&) = delete;
  WavWriter& operator=(const WavWriter&) = delete;

  void write(const int16_t* samples, size_t frames);
  // Throws std::runtime_error naming the path when the file could not be completed.
  void finish();
  size_t frames() const { return frames_; }

 private:
  std::string path_;
  std::ofstream out_;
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
