#pragma once
// Private to the audio module: the synthesized sounds, as mono 16-bit sample buffers. Every buffer is
// deterministic (fixed noise seeds), so a WAV rendered twice is the same file.
#include <cstdint>
#include <vector>

namespace crumple::audio {

// The engine's pitch in the loop below is its firing frequency at this speed (four cylinders: two
// firings per revolution): a voice plays it at pitch rpm / kEngineLoopRpm.
constexpr float kEngineLoopRpm = 1500.0f;

// One second of a four-cylinder engine at kEngineLoopRpm: firing pulses rich in harmonics plus a little
// exhaust noise, a whole number of cycles so it loops without a click. Peak 0.6 of full scale.
std::vector<int16_t> engineLoop(int sampleRate);
// Half a second of tyre squeal: two detuned partials near 1 kHz with a fast wobble; loops.
std::vector<int16_t> squealLoop(int sampleRate);
// One second of metal scraping: band-limited noise with ringing partials; loops.
std::vector<int16_t> scrapeLoop(int sampleRate);
// A crash, about 1.2 s: a low thump, a noise burst and ringing metal, decaying; its peak is full scale.
std::vector<int16_t> crashHit(int sampleRate);

}  // namespace crumple::audio
