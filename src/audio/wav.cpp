#include "crumple/audio/wav.hpp"

#include <cstring>
#include <stdexcept>

namespace crumple::audio {

namespace {

void put16(std::ofstream& out, uint16_t v) {
  const char b[2] = {char(v & 0xFF), char(v >> 8)};
  out.write(b, 2);
}
void put32(std::ofstream& out, uint32_t v) {
  const char b[4] = {char(v & 0xFF), char((v >> 8) & 0xFF), char((v >> 16) & 0xFF), char(v >> 24)};
  out.write(b, 4);
}
uint32_t get32(const unsigned char* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }
uint16_t get16(const unsigned char* p) { return uint16_t(p[0] | p[1] << 8); }

// The canonical 44-byte header of a PCM WAV of `frames` frames.
void writeHeader(std::ofstream& out, int channels, int sampleRate, size_t frames) {
  const uint32_t dataBytes = uint32_t(frames * size_t(channels) * 2);
  out.write("RIFF", 4);
  put32(out, 36 + dataBytes);
  out.write("WAVEfmt ", 8);
  put32(out, 16);                                  // fmt chunk size
  put16(out, 1);                                   // PCM
  put16(out, uint16_t(channels));
  put32(out, uint32_t(sampleRate));
  put32(out, uint32_t(sampleRate * channels * 2)); // bytes per second
  put16(out, uint16_t(channels * 2));              // bytes per frame
  put16(out, 16);                                  // bits per sample
  out.write("data", 4);
  put32(out, dataBytes);
}

}  // namespace

WavWriter::WavWriter(const std::string& path, int channels, int sampleRate)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc), channels_(channels), sampleRate_(sampleRate) {
  if (!out_) throw std::runtime_error(path + ": cannot write the audio file");
  writeHeader(out_, channels_, sampleRate_, 0);  // sizes patched by finish()
}

WavWriter::~WavWriter() {
  try {
    finish();
  } catch (const std::exception&) {  // a destructor cannot report it; finish() called explicitly does
  }
}

void WavWriter::write(const int16_t* samples, size_t frames) {
  // WAV is little-endian, as is every platform Crumple builds for (x86-64).
  out_.write(reinterpret_cast<const char*>(samples), std::streamsize(frames * size_t(channels_) * 2));
  frames_ += frames;
}

void WavWriter::finish() {
  if (finished_) return;
  finished_ = true;
  out_.seekp(0);
  writeHeader(out_, channels_, sampleRate_, frames_);
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": cannot write the audio file");
}

WavData readWav(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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
