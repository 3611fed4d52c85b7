#include "synth.hpp"

#include <algorithm>
#include <cmath>

namespace crumple::audio {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// A small deterministic noise source in [-1, 1).
class Noise {
 public:
  explicit Noise(uint64_t seed) : state_(seed) {}
  double next() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state_ >> 11) / double(1ULL << 52) - 1.0;
  }

 private:
  uint64_t state_;
};

// Scales the signal so its largest magnitude is `peak` of full scale, and converts it.
std::vector<int16_t> toPcm(const std::vector<double>& signal, double peak) {
  double largest = 1e-12;
  for (const double s : signal) largest = std::max(largest, std::abs(s));
  std::vector<int16_t> out(signal.size());
  for (size_t i = 0; i < signal.size(); ++i) out[i] = int16_t(std::lround(signal[i] / largest * peak * 32767.0));
  return out;
}

}  // namespace

std::vector<int16_t> engineLoop(int sampleRate) {
  // Firing frequency at kEngineLoopRpm: rpm / 60 revolutions per second, two firings each.
  const double firing = kEngineLoopRpm / 60.0 * 2.0;  // 50 Hz: 50 whole cycles in one second
  const size_t n = size_t(sampleRate);
  std::vector<double> s(n);
  Noise noise(0x9E3779B97F4A7C15ULL);
  double rumble = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double phase = std::fmod(double(i) * firing / sampleRate, 1.0);
    // Each firing is a sharp pressure pulse that decays within the cycle: many harmonics, a buzzy note.
    const double pulse = std::exp(-phase * 7.0) - 0.14;
    // The half-order (every other firing slightly stronger) gives the uneven burble of a real engine.
    const double uneven = 0.25 * std::sin(kTwoPi * double(i) * firing / 2.0 / sampleRate);
    rumble = 0.97 * rumble + 0.03 * noise.next();
    s[i] = pulse + uneven + 0.8 * rumble;
  }
  return toPcm(s, 0.6);
}

std::vector<int16_t> squealLoop(int sampleRate) {
  const size_t n = size_t(sampleRate) / 2;
  std::vector<double> s(n);
  // Whole cycles in half a second: 1040 Hz (520), 1310 Hz (655), wobble 14 Hz (7).
  for (size_t i = 0; i < n; ++i) {
    const double t = double(i) / sampleRate;
    const double wobble = 1.0 + 0.35 * std::sin(kTwoPi * 14.0 * t);
    s[i] = wobble * (std::sin(kTwoPi * 1040.0 * t) + 0.6 * std::sin(kTwoPi * 1310.0 * t));
  }
  return toPcm(s, 0.6);
}

std::vector<int16_t> scrapeLoop(int sampleRate) {
  const size_t n = size_t(sampleRate);
  std::vector<double> s(n);
  Noise noise(0xD1B54A32D192ED03ULL);
  double low = 0.0, band = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double t = double(i) / sampleRate;
    // High-passed noise (noise minus its low-passed self) is the grinding; 2.1 and 3.7 kHz ring.
    low = 0.8 * low + 0.2 * noise.next();
    band = 0.5 * band + 0.5 * (noise.next() - low);
    const double ring = 0.3 * std::sin(kTwoPi * 2100.0 * t) + 0.2 * std::sin(kTwoPi * 3700.0 * t);
    const double grit = 0.6 + 0.4 * std::abs(std::sin(kTwoPi * 23.0 * t));  // stick-slip chatter
    s[i] = grit * (band + ring * (0.5 + 0.5 * noise.next()));
  }
  return toPcm(s, 0.55);
}

std::vector<int16_t> crashHit(int sampleRate) {
  const size_t n = size_t(sampleRate * 1.2);
  std::vector<double> s(n);
  Noise noise(0x94D049BB133111EBULL);
  double smooth = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double t = double(i) / sampleRate;
    const double attack = std::min(1.0, t / 0.002);  // 2 ms, no click
    smooth = 0.6 * smooth + 0.4 * noise.next();
    const double burst = smooth * std::exp(-t / 0.09);
    const double thump = std::sin(kTwoPi * (55.0 * t + 20.0 * (1.0 - std::exp(-t / 0.05)))) * std::exp(-t / 0.18);
    // Panels ringing at inharmonic frequencies, each decaying at its own rate; glass-like tinkle late.
    const double ring = 0.35 * std::sin(kTwoPi * 433.0 * t) * std::exp(-t / 0.35) +
                        0.25 * std::sin(kTwoPi * 1187.0 * t) * std::exp(-t / 0.22) +
                        0.15 * std::sin(kTwoPi * 2711.0 * t) * std::exp(-t / 0.15);
    s[i] = attack * (1.1 * burst + 0.9 * thump + ring * (0.6 + 0.4 * smooth));
  }
  return toPcm(s, 1.0);
}

}  // namespace crumple::audio
