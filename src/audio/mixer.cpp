#include "crumple/audio/audio.hpp"

#include "crumple/audio/wav.hpp"
#include "synth.hpp"

#define AL_ALEXT_PROTOTYPES
#include <AL/al.h>
#include <AL/alc.h>
#include <AL/alext.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

namespace crumple::audio {

namespace {

// OpenAL Soft's ALSA backend prints about ten lines to stderr when a machine has no sound card, before
// alcOpenDevice returns NULL. The game promises one warning line, so stderr is closed for the call.
ALCdevice* openQuietly() {
  const int saved = dup(STDERR_FILENO);
  const int null = open("/dev/null", O_WRONLY);
  if (saved >= 0 && null >= 0) dup2(null, STDERR_FILENO);
  ALCdevice* device = alcOpenDevice(nullptr);
  if (saved >= 0) {
    dup2(saved, STDERR_FILENO);
    close(saved);
  }
  if (null >= 0) close(null);
  return device;
}

// A looping or one-shot voice: an OpenAL source and the buffer it plays.
struct Voice {
  ALuint source = 0;
  void create(ALuint buffer, bool loop, float referenceDistance) {
    alGenSources(1, &source);
    alSourcei(source, AL_BUFFER, ALint(buffer));
    alSourcei(source, AL_LOOPING, loop ? AL_TRUE : AL_FALSE);
    alSourcef(source, AL_REFERENCE_DISTANCE, referenceDistance);
    alSourcef(source, AL_ROLLOFF_FACTOR, 1.0f);
    alSourcef(source, AL_GAIN, 0.0f);
  }
  void place(const glm::vec3& p, const glm::vec3& v) const {
    alSource3f(source, AL_POSITION, p.x, p.y, p.z);
    alSource3f(source, AL_VELOCITY, v.x, v.y, v.z);
  }
  // Looping voices start once and then only change gain (a silent loop costs nothing audible).
  void setLoopGain(float gain, float pitch) const {
    alSourcef(source, AL_GAIN, gain);
    alSourcef(source, AL_PITCH, pitch);
    ALint state = 0;
    alGetSourcei(source, AL_SOURCE_STATE, &state);
    if (state != AL_PLAYING) alSourcePlay(source);
  }
};

struct CarVoices {
  Voice engine, squeal, scrape;
  float loadSmoothed = 0.0f;  // the note's gain eases with the throttle instead of jumping
};

}  // namespace

float crashGain(float impulse) {
  if (!(impulse >= kMinCrashImpulse)) return 0.0f;
  return std::min(1.0f, impulse / kFullCrashImpulse);
}

struct Mixer::Impl {
  AudioSettings settings;
  std::string warning;
  ALCdevice* device = nullptr;
  ALCcontext* context = nullptr;
  std::optional<WavWriter> wav;
  std::array<ALuint, 4> buffers{};  // engine, squeal, scrape, crash
  std::vector<CarVoices> cars;
  std::array<Voice, 8> crashes;     // round-robin: a new crash takes the oldest voice
  size_t nextCrash = 0;
  double renderedSeconds = 0.0;     // simulated time asked for so far
  size_t renderedFrames = 0;        // sample frames rendered into the WAV
  std::vector<int16_t> scratch;

  explicit Impl(const AudioSettings& s) : settings(s) {
    if (!settings.wavPath.empty()) openLoopback();
    else if (!settings.mute) openDevice();
    if (!context) return;
    alcMakeContextCurrent(context);
    alDistanceModel(AL_INVERSE_DISTANCE_CLAMPED);
    alDopplerFactor(settings.dopplerFactor);
    alSpeedOfSound(settings.speedOfSound);
    alListenerf(AL_GAIN, settings.mute ? 0.0f : settings.volume);
    const int rate = settings.sampleRate;
    const std::array<std::vector<int16_t>, 4> pcm = {engineLoop(rate), squealLoop(rate), scrapeLoop(rate), crashHit(rate)};
    alGenBuffers(ALsizei(buffers.size()), buffers.data());
    for (size_t i = 0; i < buffers.size(); ++i)
      alBufferData(buffers[i], AL_FORMAT_MONO16, pcm[i].data(), ALsizei(pcm[i].size() * 2), rate);
    for (Voice& voice : crashes) voice.create(buffers[3], false, settings.referenceDistance);
  }

  void openDevice() {
    device = openQuietly();
    if (!device) {
      warning = "no audio device; running silent";
      return;
    }
    context = alcCreateContext(device, nullptr);
    if (!context) {
      warning = "the audio device refused a context; running silent";
      alcCloseDevice(device);
      device = nullptr;
    }
  }

  void openLoopback() {
    const std::string& path = settings.wavPath;
    if (settings.wavChannels != 1 && settings.wavChannels != 2) throw std::runtime_error(path + ": 1 or 2 channels");
    wav.emplace(path, settings.wavChannels, settings.sampleRate);
    device = alcLoopbackOpenDeviceSOFT(nullptr);
    const ALCenum channels = settings.wavChannels == 1 ? ALC_MONO_SOFT : ALC_STEREO_SOFT;
    if (!device || !alcIsRenderFormatSupportedSOFT(device, settings.sampleRate, channels, ALC_SHORT_SOFT))
      throw std::runtime_error(path + ": OpenAL cannot render 16-bit audio here");
    const ALCint attributes[] = {ALC_FORMAT_CHANNELS_SOFT, channels, ALC_FORMAT_TYPE_SOFT, ALC_SHORT_SOFT,
                                 ALC_FREQUENCY, settings.sampleRate, 0};
    context = alcCreateContext(device, attributes);
    if (!context) throw std::runtime_error(path + ": OpenAL cannot render 16-bit audio here");
  }

  ~Impl() {
    if (context) {
      for (CarVoices& car : cars)
        for (Voice* v : {&car.engine, &car.squeal, &car.scrape}) alDeleteSources(1, &v->source);
      for (Voice& v : crashes) alDeleteSources(1, &v.source);
      alDeleteBuffers(ALsizei(buffers.size()), buffers.data());
      alcMakeContextCurrent(nullptr);
      alcDestroyContext(context);
    }
    if (device) alcCloseDevice(device);
  }

  void addCars(size_t count) {
    while (cars.size() < count) {
      CarVoices& car = cars.emplace_back();
      car.engine.create(buffers[0], true, settings.referenceDistance);
      car.squeal.create(buffers[1], true, settings.referenceDistance);
      car.scrape.create(buffers[2], true, settings.referenceDistance);
    }
  }
};

Mixer::Mixer(const AudioSettings& settings) : impl_(std::make_unique<Impl>(settings)) {}
Mixer::~Mixer() = default;

bool Mixer::active() const { return impl_->context != nullptr; }
const std::string& Mixer::warning() const { return impl_->warning; }

void Mixer::update(const Listener& listener, std::span<const CarSound> cars, std::span<const CrashSound> crashes) {
  Impl& m = *impl_;
  if (!m.context) return;
  const float orientation[6] = {listener.forward.x, listener.forward.y, listener.forward.z,
                                listener.up.x,      listener.up.y,      listener.up.z};
  alListener3f(AL_POSITION, listener.position.x, listener.position.y, listener.position.z);
  alListener3f(AL_VELOCITY, listener.velocity.x, listener.velocity.y, listener.velocity.z);
  alListenerfv(AL_ORIENTATION, orientation);
  m.addCars(cars.size());
  for (size_t i = 0; i < cars.size(); ++i) {
    const CarSound& car = cars[i];
    CarVoices& voices = m.cars[i];
    for (const Voice* v : {&voices.engine, &voices.squeal, &voices.scrape}) v->place(car.position, car.velocity);
    voices.loadSmoothed += 0.25f * (std::clamp(car.load, 0.0f, 1.0f) - voices.loadSmoothed);
    // Pitch follows the engine speed; under load the note is louder (more air, more combustion).
    const float pitch = std::clamp(car.rpm / kEngineLoopRpm, 0.4f, 5.0f);
    voices.engine.setLoopGain(0.5f + 0.5f * voices.loadSmoothed, pitch);
    const float squeal = std::clamp((car.slipSpeed - 2.5f) / 6.0f, 0.0f, 0.8f);
    voices.squeal.setLoopGain(squeal, 0.9f + 0.02f * std::min(car.slipSpeed, 10.0f));
    const float scrape = car.scrapeSpeed > 0.5f ? std::clamp(car.scrapeSpeed / 15.0f, 0.15f, 1.0f) : 0.0f;
    voices.scrape.setLoopGain(scrape, 0.7f + 0.03f * std::min(car.scrapeSpeed, 20.0f));
  }
  for (const CrashSound& crash : crashes) {
    const float gain = crashGain(crash.impulse);
    if (gain <= 0.0f) continue;
    const Voice& voice = m.crashes[m.nextCrash];
    m.nextCrash = (m.nextCrash + 1) % m.crashes.size();
    alSourceStop(voice.source);
    voice.place(crash.position, glm::vec3(0.0f));
    alSourcef(voice.source, AL_GAIN, gain);
    // Harder hits sound bigger: a slightly lower pitch.
    alSourcef(voice.source, AL_PITCH, 1.15f - 0.3f * gain);
    alSourcePlay(voice.source);
  }
}

void Mixer::advance(double seconds) {
  Impl& m = *impl_;
  if (!m.wav || seconds <= 0.0) return;
  // Whole sample frames for the simulated time so far, so 240 frames of 1/60 s are exactly 4.0 s.
  m.renderedSeconds += seconds;
  const size_t target = size_t(std::llround(m.renderedSeconds * m.settings.sampleRate));
  if (target <= m.renderedFrames) return;
  const size_t frames = target - m.renderedFrames;
  m.scratch.resize(frames * size_t(m.settings.wavChannels));
  alcRenderSamplesSOFT(m.device, m.scratch.data(), ALCsizei(frames));
  m.wav->write(m.scratch.data(), frames);
  m.renderedFrames = target;
}

void Mixer::setVolume(float volume) {
  impl_->settings.volume = std::clamp(volume, 0.0f, 1.0f);
  if (impl_->context && !impl_->settings.mute) alListenerf(AL_GAIN, impl_->settings.volume);
}

void Mixer::silence() {
  if (!impl_->context) return;
  for (CarVoices& car : impl_->cars)
    for (const Voice* v : {&car.engine, &car.squeal, &car.scrape}) alSourcef(v->source, AL_GAIN, 0.0f);
}

void Mixer::finish() {
  if (impl_->wav) impl_->wav->finish();
}

}  // namespace crumple::audio
