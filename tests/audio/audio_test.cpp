// The audio module: the synthesized sounds have the shape they claim, WAV files round-trip, and the
// mixer's output follows what it is told (crash loudness with impulse, distance, mute, length in
// simulated time).
#include "crumple/audio/audio.hpp"
#include "crumple/audio/wav.hpp"
#include "synth.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using namespace crumple::audio;

constexpr int kRate = 44100;

double peak(const std::vector<int16_t>& s, size_t from = 0, size_t to = SIZE_MAX) {
  double p = 0.0;
  for (size_t i = from; i < std::min(to, s.size()); ++i) p = std::max(p, std::abs(double(s[i])) / 32767.0);
  return p;
}

double rms(const std::vector<float>& s, size_t from, size_t to) {
  double sum = 0.0;
  for (size_t i = from; i < to; ++i) sum += double(s[i]) * s[i];
  return std::sqrt(sum / double(to - from));
}

TEST(Synth, EngineLoopIsOneSecondOfFiftyHertzFiringsThatLoops) {
  const std::vector<int16_t> engine = engineLoop(kRate);
  ASSERT_EQ(engine.size(), size_t(kRate));
  EXPECT_NEAR(peak(engine), 0.6, 0.01);
  // 1500 rpm, four cylinders: 50 firings a second, so the signal repeats (nearly: noise rides on it)
  // every 882 samples, and not at half that.
  auto correlation = [&](size_t lag) {
    double ab = 0.0, aa = 0.0;
    for (size_t i = 0; i + lag < engine.size(); ++i) ab += double(engine[i]) * engine[i + lag], aa += double(engine[i]) * engine[i];
    return ab / aa;
  };
  EXPECT_GT(correlation(kRate / 50 * 2), 0.8);  // two firings: the half-order burble repeats too
  EXPECT_LT(correlation(kRate / 50 / 2), correlation(kRate / 50 * 2) - 0.2);
  // The seam falls on a firing: its step is like the steps at the other firings (the exhaust noise
  // riding on the pulses is not periodic, hence the margin).
  int largestStep = 0;
  for (size_t i = 1; i < engine.size(); ++i) largestStep = std::max(largestStep, std::abs(engine[i] - engine[i - 1]));
  EXPECT_LE(std::abs(engine.front() - engine.back()), 1.15 * largestStep);
}

TEST(Synth, CrashPeaksAtFullScaleAtOnceAndDecays) {
  const std::vector<int16_t> crash = crashHit(kRate);
  EXPECT_NEAR(double(crash.size()) / kRate, 1.2, 1e-3);
  EXPECT_NEAR(peak(crash), 1.0, 1e-4);
  EXPECT_GT(peak(crash, 0, kRate / 10), 0.99) << "the peak is in the first 100 ms";
  EXPECT_LT(peak(crash, crash.size() - kRate / 5), 0.1) << "the last 200 ms have died away";
  EXPECT_LT(std::abs(crash.front()), 400) << "no click at the start";
}

TEST(Synth, LoopsAreTheirStatedLengths) {
  EXPECT_EQ(squealLoop(kRate).size(), size_t(kRate / 2));
  EXPECT_EQ(scrapeLoop(kRate).size(), size_t(kRate));
  EXPECT_EQ(engineLoop(kRate), engineLoop(kRate)) << "deterministic";
}

TEST(CrashGain, LinearInTheImpulseUpToFullScale) {
  EXPECT_EQ(crashGain(kMinCrashImpulse * 0.9f), 0.0f);
  EXPECT_FLOAT_EQ(crashGain(kFullCrashImpulse / 2), 0.5f);
  EXPECT_FLOAT_EQ(crashGain(kFullCrashImpulse / 4), 0.25f);
  EXPECT_EQ(crashGain(kFullCrashImpulse * 3), 1.0f);
  EXPECT_EQ(crashGain(std::nanf("")), 0.0f);
}

class Files : public ::testing::Test {
 protected:
  std::string path(const char* name) const { return (dir / name).string(); }

  // The mono mix of `seconds` with one crash of `impulse` N·s at `distance` m in front of the ears.
  WavData crashAt(float impulse, float distance, double seconds, bool mute = false) const {
    AudioSettings settings;
    settings.wavPath = path("crash.wav");
    settings.wavChannels = 1;
    settings.volume = 1.0f;
    settings.mute = mute;
    {
      Mixer mixer(settings);
      Listener ears;
      const CrashSound crash{{0.0f, 0.0f, distance}, impulse};
      mixer.update(ears, {}, std::span<const CrashSound>(&crash, 1));
      mixer.advance(seconds);
      mixer.finish();
    }
    return readWav(settings.wavPath);
  }

  crumple::testing_support::TempDir temp{"crumple-audio"};
  const fs::path& dir = temp.path();
};

TEST_F(Files, WavRoundTrip) {
  const std::vector<int16_t> samples = {0, 1000, -1000, 32767, -32768, 5, -5, 0};
  {
    WavWriter writer(path("a.wav"), 2, 22050);
    writer.write(samples.data(), 4);
    writer.finish();
  }
  const WavData wav = readWav(path("a.wav"));
  EXPECT_EQ(wav.channels, 2);
  EXPECT_EQ(wav.sampleRate, 22050);
  ASSERT_EQ(wav.samples.size(), samples.size());
  for (size_t i = 0; i < samples.size(); ++i) EXPECT_FLOAT_EQ(wav.samples[i], float(samples[i]) / 32768.0f);
  EXPECT_EQ(fs::file_size(path("a.wav")), 44u + 16u);
  std::ofstream(path("b.wav")) << "RIFF....WAVEjunk";
  EXPECT_THROW(readWav(path("b.wav")), std::runtime_error);
  EXPECT_THROW(WavWriter(path("no/such/dir/c.wav"), 1, 44100), std::runtime_error);
}

TEST_F(Files, MixRendersExactlyTheSimulatedTime) {
  const WavData wav = crashAt(4000.0f, 2.0f, 240.0 / 60.0);
  EXPECT_EQ(wav.samples.size(), size_t(4 * kRate));
}

TEST_F(Files, CrashLoudnessFollowsImpulseAndDistance) {
  const auto loudest = [](const WavData& w) {
    float p = 0.0f;
    for (const float s : w.samples) p = std::max(p, std::abs(s));
    return p;
  };
  const float full = loudest(crashAt(kFullCrashImpulse, 2.0f, 0.3));
  const float quarter = loudest(crashAt(kFullCrashImpulse / 4, 2.0f, 0.3));
  EXPECT_GT(full, 0.5f);
  EXPECT_NEAR(quarter / full, 0.25f, 0.03f) << "gain linear in the impulse";
  // Inverse distance beyond the reference distance (12 m): at 48 m a quarter of the gain.
  const float far = loudest(crashAt(kFullCrashImpulse, 48.0f, 0.5));
  EXPECT_NEAR(far / full, 0.25f, 0.03f);
  // OpenAL Soft dithers 16-bit output: silence is within a least significant bit of zero.
  EXPECT_LE(loudest(crashAt(kFullCrashImpulse, 2.0f, 0.3, true)), 1.5f / 32768.0f) << "muted";
}

TEST_F(Files, EngineNoteFollowsRpm) {
  // The engine repeats every two firings (the half-order burble): 25 Hz at 1500 rpm, 75 Hz at 4500.
  auto engineAt = [&](float rpm) {
    AudioSettings settings;
    settings.wavPath = path("engine.wav");
    settings.wavChannels = 1;
    {
      Mixer mixer(settings);
      CarSound car;
      car.position = {0.0f, 0.0f, 3.0f};
      car.rpm = rpm;
      mixer.update({}, std::span<const CarSound>(&car, 1), {});
      mixer.advance(1.0);
      mixer.finish();
    }
    return readWav(settings.wavPath).samples;
  };
  auto correlation = [](const std::vector<float>& s, size_t lag) {
    double ab = 0.0, aa = 0.0;
    for (size_t i = 0; i + lag < s.size(); ++i) ab += double(s[i]) * s[i + lag], aa += double(s[i]) * s[i];
    return ab / aa;
  };
  const std::vector<float> low = engineAt(1500.0f), high = engineAt(4500.0f);
  EXPECT_GT(rms(low, 0, low.size()), 0.02);
  const size_t lowPeriod = kRate / 25, highPeriod = kRate / 75;
  EXPECT_GT(correlation(low, lowPeriod), 0.7);
  EXPECT_GT(correlation(high, highPeriod), 0.7);
  EXPECT_LT(correlation(low, highPeriod), correlation(low, lowPeriod) - 0.3) << "1500 rpm does not repeat at 75 Hz";
}

}  // namespace
