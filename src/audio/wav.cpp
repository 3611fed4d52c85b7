#include "crumple/audio/wav.hpp"

#include "crumple/files/bounded_read.hpp"

#include <cstring>
#include <stdexcept>

namespace crumple::audio {

namespace {

void put16(std::string& out, uint16_t v) { out += {char(v & 0xFF), char(v >> 8)}; }
void put32(std::string& out, uint32_t v) { out += {char(v & 0xFF), char((v >> 8) & 0xFF), char((v >> 16) & 0xFF), char(v >> 24)}; }
uint32_t get32(const unsigned char* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }
uint16_t get16(const unsigned char* p) { return uint16_t(p[0] | p[1] << 8); }

// The canonical 44-byte header of a PCM WAV of `frames` frames.
std::string header(int channels, int sampleRate, size_t frames) {
  const uint32_t dataBytes = uint32_t(frames * size_t(channels) * 2);
  std::string out = "RIFF";
  put32(out, 36 + dataBytes);
  out += "WAVEfmt ";
  put32(out, 16);                                  // fmt chunk size
  put16(out, 1);                                   // PCM
  put16(out, uint16_t(channels));
  put32(out, uint32_t(sampleRate));
  put32(out, uint32_t(sampleRate * channels * 2)); // bytes per second
  put16(out, uint16_t(channels * 2));              // bytes per frame
  put16(out, 16);                                  // bits per sample
  out += "data";
  put32(out, dataBytes);
  return out;
}

// A WAV to read back: a test's, of minutes of sound at most.
constexpr size_t kMaxWavBytes = size_t(1) << 30;

}  // namespace

WavWriter::WavWriter(const std::string& path, int channels, int sampleRate)
    : out_(path, "the audio file"), channels_(channels), sampleRate_(sampleRate) {
  const std::string h = header(channels_, sampleRate_, 0);  // sizes patched by finish()
  out_.write(h.data(), h.size());
}

void WavWriter::write(const int16_t* samples, size_t frames) {
  // WAV is little-endian, as is every platform Crumple builds for (x86-64).
  out_.write(samples, frames * size_t(channels_) * 2);
  frames_ += frames;
}

void WavWriter::finish() {
  if (finished_) return;
  finished_ = true;
  const std::string h = header(channels_, sampleRate_, frames_);
  out_.writeAt(0, h.data(), h.size());
  out_.commit();
}

WavData readWav(const std::string& path) {
  const std::vector<unsigned char> bytes = files::readBounded(path, kMaxWavBytes, "WAV file");
  auto bad = [&](const char* why) { return std::runtime_error(path + ": not a 16-bit PCM WAV (" + why + ")"); };
  if (bytes.size() < 12 || std::memcmp(bytes.data(), "RIFF", 4) != 0 || std::memcmp(bytes.data() + 8, "WAVE", 4) != 0)
    throw bad("no RIFF/WAVE header");
  WavData wav;
  bool haveFormat = false;
  for (size_t at = 12; at + 8 <= bytes.size();) {
    const uint32_t size = get32(&bytes[at + 4]);
    if (size > bytes.size() - at - 8) throw bad("chunk runs past the end");
    const unsigned char* body = &bytes[at + 8];
    if (std::memcmp(&bytes[at], "fmt ", 4) == 0) {
      if (size < 16 || get16(body) != 1 || get16(body + 14) != 16) throw bad("format is not 16-bit PCM");
      wav.channels = get16(body + 2);
      wav.sampleRate = int(get32(body + 4));
      haveFormat = wav.channels > 0 && wav.sampleRate > 0;
    } else if (std::memcmp(&bytes[at], "data", 4) == 0) {
      if (!haveFormat) throw bad("data before format");
      wav.samples.resize(size / 2);
      for (size_t i = 0; i < wav.samples.size(); ++i) wav.samples[i] = float(int16_t(get16(body + 2 * i))) / 32768.0f;
      return wav;
    }
    at += 8 + size + (size & 1);
  }
  throw bad("no data chunk");
}

}  // namespace crumple::audio
