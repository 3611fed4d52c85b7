#pragma once
// Private to the render module: sparks, smoke and glass shards as Ogre particle systems (affectors from the
// ParticleFX plugin), skid marks as flat billboard chains on the ground.
//
// Particles are created by hand where app says (no emitters), and the systems advance by the
// simulated time app passes, not by Ogre's wall clock: a slow software-GL frame shows the same
// smoke as a fast one, and --frames runs draw the same effects every time.
#include "crumple/render/effects.hpp"

#include <Ogre.h>

#include <cstdint>
#include <vector>

namespace crumple::render {

class Effects {
 public:
  // Needs Plugin_ParticleFX loaded (its affector factories): throws Ogre::Exception otherwise, and
  // std::invalid_argument for settings that make no sense.
  Effects(Ogre::SceneManager& scene, const EffectsSettings& settings);
  ~Effects();
  Effects(const Effects&) = delete;
  Effects& operator=(const Effects&) = delete;

  // Advances what is alive by dt seconds, then adds what the frame asks for.
  void update(const EffectsFrame& frame, float dt);

 private:
  Ogre::ParticleSystem* makeSystem(const char* name, int quota, const Ogre::MaterialPtr& material);
  Ogre::MaterialPtr makeMaterial(const char* name, Ogre::SceneBlendType blend, const Ogre::TexturePtr& texture);
  void emitSparks(const SparkBurst& burst);
  void emitSmoke(const SmokePuffs& puffs);
  void addSkidPoint(const SkidPoint& point);
  void emitShards(const ShardBurst& burst);
  Ogre::TexturePtr makeShardTexture();
  float random01();
  Ogre::Vector3 randomInBall();

  Ogre::SceneManager& scene_;
  EffectsSettings settings_;
  Ogre::SceneNode* node_ = nullptr;
  Ogre::ParticleSystem* sparks_ = nullptr;
  Ogre::ParticleSystem* smoke_ = nullptr;
  Ogre::ParticleSystem* shards_ = nullptr;
  Ogre::BillboardChain* skids_ = nullptr;
  std::vector<int> chainMark_;  // per chain: the mark id it draws, -1 when free
  size_t nextChain_ = 0;        // the chain a new mark takes (round robin: the oldest mark)
  std::vector<Ogre::MaterialPtr> materials_;
  Ogre::TexturePtr puffTexture_;
  Ogre::TexturePtr shardTexture_;
  uint64_t random_ = 0x9E3779B97F4A7C15ull;
};

}  // namespace crumple::render
