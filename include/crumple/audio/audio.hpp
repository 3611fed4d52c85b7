#pragma once
// Crumple's sound: an engine note per car that follows RPM and load, crashes scaled by impulse,
// metal scraping and tyre squeal, all synthesized (no recorded assets), every voice placed in 3D with
// doppler, through OpenAL Soft. Knows no Ogre and no ODE: app hands it plain per-frame car states,
// impacts and the listener (the camera).
// Units: metres, seconds, m/s; the same world frame as physics (+Y up).
#include <glm/vec3.hpp>

#include <memory>
#include <span>
#include <string>

namespace crumple::audio {

struct AudioSettings {
  float volume = 0.8f;            // master gain, 0..1
  bool mute = false;              // no sound (a WAV, if asked for, is written silent)
  std::string wavPath;            // non-empty: render the mix in simulated time into this 16-bit WAV, play nothing
  int wavChannels = 2;            // 1 (mono) or 2 (stereo)
  int sampleRate = 44100;         // Hz
  float dopplerFactor = 1.0f;     // OpenAL's doppler factor; 0 switches doppler off
  float speedOfSound = 343.3f;    // m/s
  float referenceDistance = 12.0f; // m; nearer voices play at full gain, further ones fall off as 1/distance
};

// What one car sounds like this frame.
struct CarSound {
  glm::vec3 position{0.0f};  // m, world
  glm::vec3 velocity{0.0f};  // m/s, world (doppler)
  float rpm = 0.0f;          // engine speed, rev/min
  float load = 0.0f;         // 0 (coasting) .. 1 (full throttle)
  float slipSpeed = 0.0f;    // m/s the tyres slide sideways; squeal starts near 2.5 m/s
  float scrapeSpeed = 0.0f;  // m/s of the car sliding along something it touches; 0: no contact
};

// One crash this frame: a car–car or car–wall impact.
struct CrashSound {
  glm::vec3 position{0.0f};  // m, world
  float impulse = 0.0f;      // N·s of the whole impact (physics::ImpactEvent::impulse summed)
};

// Where the ears are: the camera.
struct Listener {
  glm::vec3 position{0.0f};
  glm::vec3 velocity{0.0f};
  glm::vec3 forward{0.0f, 0.0f, 1.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
};

// Crash gain at a given impulse: linear in the impulse, full scale from kFullCrashImpulse up; quieter
// impacts than kMinCrashImpulse make no crash sound (scraping covers them).
constexpr float kFullCrashImpulse = 6000.0f;  // N·s
constexpr float kMinCrashImpulse = 300.0f;    // N·s
float crashGain(float impulse);

// The mixer. With no sound device it runs silent: active() is false and warning() says why (the caller
// prints it once). Throws std::runtime_error naming the WAV path when that cannot be written.
class Mixer {
 public:
  explicit Mixer(const AudioSettings& settings);
  ~Mixer();
  Mixer(const Mixer&) = delete;
  Mixer& operator=(const Mixer&) = delete;

  bool active() const;
  const std::string& warning() const;

  // The cars (always the same count and order within one mixer's life), this frame's crashes, the ears.
  void update(const Listener& listener, std::span<const CarSound> cars, std::span<const CrashSound> crashes);
  // Simulated time passes: with a WAV, the mix of that time is rendered into it.
  void advance(double seconds);
  // Master gain 0..1 (the settings' volume, changed from a menu).
  void setVolume(float volume);
  // Silences every voice (pause, menus); update() brings the cars back.
  void silence();
  // Completes the WAV header (also done by the destructor, which cannot report failure).
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crumple::audio
