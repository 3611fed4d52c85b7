#include "effects.hpp"

#include "ogre_math.hpp"

#include <OgreParticleAffector.h>
#include <OgreParticleSystemRenderer.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::render {

namespace {

constexpr int kPuffTexels = 32;
constexpr float kSmokeGrowth = 0.9f;     // m/s a puff's diameter grows
constexpr float kSmokeFade = 0.35f;      // opacity lost per second
constexpr float kSkidHeight = 0.045f;    // m above y = 0: over the road (0.01), kerbs and start line (0.03)
// Rubber laid on the road: as dark as a tyre's shaded side (asRubberPhotographs), so marks laid over
// each other darken towards that grey, never to black.
constexpr float kSkidGrey = 0.15f;
const Ogre::AxisAlignedBox kWorldBounds({-5000.0f, -50.0f, -5000.0f}, {5000.0f, 500.0f, 5000.0f});

// A soft round spot, white with alpha falling smoothly to the rim: one texture for sparks and smoke.
Ogre::TexturePtr makePuffTexture() {
  std::vector<uint8_t> texels(kPuffTexels * kPuffTexels * 4);
  for (int y = 0; y < kPuffTexels; ++y)
    for (int x = 0; x < kPuffTexels; ++x) {
      const float dx = (float(x) + 0.5f) / kPuffTexels * 2.0f - 1.0f, dy = (float(y) + 0.5f) / kPuffTexels * 2.0f - 1.0f;
      const float edge = std::max(0.0f, 1.0f - std::sqrt(dx * dx + dy * dy));
      uint8_t* t = &texels[size_t(4 * (y * kPuffTexels + x))];
      t[0] = t[1] = t[2] = 255;
      t[3] = uint8_t(255.0f * edge * edge * (3.0f - 2.0f * edge));
    }
  Ogre::Image image;
  image.loadDynamicImage(texels.data(), kPuffTexels, kPuffTexels, 1, Ogre::PF_BYTE_RGBA);
  // The texture manager copies the texels; the vector may go.
  return Ogre::TextureManager::getSingleton().loadImage("crumple/effects/puff", Ogre::RGN_DEFAULT, image);
}

void addAffector(Ogre::ParticleSystem* system, const char* type, std::initializer_list<std::pair<const char*, std::string>> params) {
  Ogre::ParticleAffector* affector = system->addAffector(type);
  for (const auto& [name, value] : params) affector->setParameter(name, value);
}

}  // namespace

Effects::Effects(Ogre::SceneManager& scene, const EffectsSettings& settings) : scene_(scene), settings_(settings) {
  if (settings_.maxSparks <= 0 || settings_.maxSmoke <= 0 || settings_.maxShards <= 0 || settings_.skidMarks <= 0 ||
      settings_.skidMarkPoints < 2 || !(settings_.sparkLife > 0.0f) || !(settings_.smokeLife > 0.0f) || !(settings_.shardLife > 0.0f))
    throw std::invalid_argument("EffectsSettings: quotas and lives must be positive (and a mark at least 2 points)");
  puffTexture_ = makePuffTexture();
  node_ = scene_.getRootSceneNode()->createChildSceneNode();

  sparks_ = makeSystem("crumple/effects/sparks", settings_.maxSparks, makeMaterial("crumple/effects/spark", Ogre::SBT_ADD, puffTexture_));
  // Streaks along their flight; additive, so a spark that fades to black has gone.
  sparks_->getRenderer()->setParameter("billboard_type", "oriented_self");
  sparks_->setDefaultDimensions(0.02f, 0.22f);
  addAffector(sparks_, "LinearForce", {{"force_vector", "0 -9.81 0"}});
  addAffector(sparks_, "ColourFader", {{"red", "-0.9"}, {"green", "-2.0"}, {"blue", "-2.6"}});

  smoke_ = makeSystem("crumple/effects/smoke", settings_.maxSmoke,
                      makeMaterial("crumple/effects/smoke", Ogre::SBT_TRANSPARENT_ALPHA, puffTexture_));
  addAffector(smoke_, "LinearForce", {{"force_vector", "0 0.5 0"}});  // warm smoke rises
  addAffector(smoke_, "ColourFader", {{"alpha", std::to_string(-kSmokeFade)}});
  addAffector(smoke_, "Scaler", {{"rate", std::to_string(kSmokeGrowth)}});

  // Shards: small sharp splinters that tumble as they fall, bounce off the ground and lie there
  // until they fade.
  shardTexture_ = makeShardTexture();
  shards_ = makeSystem("crumple/effects/shards", settings_.maxShards,
                       makeMaterial("crumple/effects/shard", Ogre::SBT_TRANSPARENT_ALPHA, shardTexture_));
  shards_->setDefaultDimensions(0.05f, 0.05f);
  addAffector(shards_, "LinearForce", {{"force_vector", "0 -9.81 0"}});
  addAffector(shards_, "DeflectorPlane", {{"plane_point", "0 0.02 0"}, {"plane_normal", "0 1 0"}, {"bounce", "0.2"}});
  addAffector(shards_, "Rotator", {});
  addAffector(shards_, "ColourFader", {{"alpha", std::to_string(-1.0f / settings_.shardLife)}});

  skids_ = scene_.createBillboardChain("crumple/effects/skids");
  skids_->setNumberOfChains(size_t(settings_.skidMarks));
  skids_->setMaxChainElements(size_t(settings_.skidMarkPoints));
  skids_->setUseTextureCoords(false);
  skids_->setUseVertexColours(true);
  // Flat on the ground: each strip spreads across its path, perpendicular to +Y.
  skids_->setFaceCamera(false, Ogre::Vector3::UNIT_Y);
  Ogre::MaterialPtr rubber = makeMaterial("crumple/effects/skid", Ogre::SBT_TRANSPARENT_ALPHA, {});
  rubber->getTechnique(0)->getPass(0)->setDepthBias(1.0f, 1.0f);
  skids_->setMaterialName(rubber->getName(), rubber->getGroup());
  node_->attachObject(skids_);
  chainMark_.assign(size_t(settings_.skidMarks), -1);
}

Effects::~Effects() {
  scene_.destroyParticleSystem(sparks_);
  scene_.destroyParticleSystem(smoke_);
  scene_.destroyParticleSystem(shards_);
  scene_.destroyBillboardChain(skids_);
  scene_.destroySceneNode(node_);
  // Handles released while their managers exist; Root frees the resources.
  materials_.clear();
  puffTexture_.reset();
  shardTexture_.reset();
}

Ogre::MaterialPtr Effects::makeMaterial(const char* name, Ogre::SceneBlendType blend, const Ogre::TexturePtr& texture) {
  Ogre::MaterialPtr material = Ogre::MaterialManager::getSingleton().create(name, Ogre::RGN_DEFAULT);
  Ogre::Pass* pass = material->getTechnique(0)->getPass(0);
  pass->setLightingEnabled(false);
  pass->setVertexColourTracking(Ogre::TVC_DIFFUSE);
  pass->setSceneBlending(blend);
  pass->setDepthWriteEnabled(false);
  pass->setCullingMode(Ogre::CULL_NONE);
  // Fog would add the sky's colour to additive sparks far away: they glow through it instead.
  if (blend == Ogre::SBT_ADD) pass->setFog(true, Ogre::FOG_NONE);
  if (texture) pass->createTextureUnitState()->setTexture(texture);
  materials_.push_back(material);
  return material;
}

Ogre::ParticleSystem* Effects::makeSystem(const char* name, int quota, const Ogre::MaterialPtr& material) {
  Ogre::ParticleSystem* system = scene_.createParticleSystem(name, size_t(quota));
  system->setMaterialName(material->getName(), material->getGroup());
  // World-space particles spread over the whole arena: fixed bounds, never culled, never recomputed.
  system->setBounds(kWorldBounds);
  system->setBoundsAutoUpdated(false);
  system->setCullIndividually(false);
  system->setSortingEnabled(false);
  // Ogre's own per-frame update runs on wall-clock time; update() advances by simulated time instead.
  system->setSpeedFactor(0.0f);
  node_->attachObject(system);
  return system;
}

void Effects::update(const EffectsFrame& frame, float dt) {
  for (Ogre::ParticleSystem* system : {sparks_, smoke_, shards_}) {
    system->setSpeedFactor(1.0f);
    system->_update(std::max(0.0f, dt));  // ages, moves and retires particles; allocates the pool the first time
    system->setSpeedFactor(0.0f);
  }
  for (const SparkBurst& burst : frame.sparks) emitSparks(burst);
  for (const SmokePuffs& puffs : frame.smoke) emitSmoke(puffs);
  for (const SkidPoint& point : frame.skids) addSkidPoint(point);
  for (const ShardBurst& burst : frame.shards) emitShards(burst);
}

// splitmix64: cheap, and the same sparks on every run.
float Effects::random01() {
  uint64_t z = (random_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return float((z ^ (z >> 31)) >> 40) / float(1ull << 24);
}

Ogre::Vector3 Effects::randomInBall() {
  Ogre::Vector3 v;
  do v = {2.0f * random01() - 1.0f, 2.0f * random01() - 1.0f, 2.0f * random01() - 1.0f};
  while (v.squaredLength() > 1.0f);
  return v;
}

void Effects::emitSparks(const SparkBurst& burst) {
  for (int i = 0; i < burst.count; ++i) {
    Ogre::Particle* p = sparks_->createParticle();
    if (!p) return;  // quota reached
    p->mPosition = toOgre(burst.position);
    p->mDirection = toOgre(burst.velocity) + randomInBall() * burst.spread;
    p->mColour = Ogre::ColourValue(1.0f, 0.85f, 0.45f + 0.3f * random01(), 1.0f);
    p->mTimeToLive = p->mTotalTimeToLive = settings_.sparkLife * (0.5f + random01());
  }
}

void Effects::emitSmoke(const SmokePuffs& puffs) {
  const float opacity = std::clamp(puffs.opacity, 0.0f, 1.0f);
  for (int i = 0; i < puffs.count; ++i) {
    Ogre::Particle* p = smoke_->createParticle();
    if (!p) return;
    p->mPosition = toOgre(puffs.position) + randomInBall() * (0.25f * puffs.size);
    p->mDirection = toOgre(puffs.velocity) + randomInBall() * 0.4f;
    p->mColour = Ogre::ColourValue(puffs.shade, puffs.shade, puffs.shade, opacity);
    const float size = puffs.size * (0.8f + 0.4f * random01());
    p->setDimensions(size, size);
    // Retired when it has faded out, or at the end of its life.
    p->mTimeToLive = p->mTotalTimeToLive = std::min(settings_.smokeLife, opacity / kSmokeFade);
  }
}

// A splinter: a thin sliver of glass, brighter along its edge (where it catches the light).
Ogre::TexturePtr Effects::makeShardTexture() {
  constexpr int kTexels = 32;
  std::vector<uint8_t> texels(kTexels * kTexels * 4);
  for (int y = 0; y < kTexels; ++y)
    for (int x = 0; x < kTexels; ++x) {
      const float u = (float(x) + 0.5f) / kTexels, v = (float(y) + 0.5f) / kTexels;
      // Inside the triangle (0.1, 0.9), (0.9, 0.75), (0.35, 0.08): distance in from its nearest edge.
      const float e1 = (0.9f - 0.1f) * (v - 0.9f) - (0.75f - 0.9f) * (u - 0.1f);
      const float e2 = (0.35f - 0.9f) * (v - 0.75f) - (0.08f - 0.75f) * (u - 0.9f);
      const float e3 = (0.1f - 0.35f) * (v - 0.08f) - (0.9f - 0.08f) * (u - 0.35f);
      const float inside = std::min({-e1, -e2, -e3});
      uint8_t* t = &texels[size_t(4 * (y * kTexels + x))];
      const float edge = std::clamp(1.0f - inside * 12.0f, 0.0f, 1.0f);
      t[0] = t[1] = t[2] = uint8_t(190.0f + 65.0f * edge);
      t[3] = inside > 0.0f ? uint8_t(150.0f + 100.0f * edge) : 0;
    }
  Ogre::Image image;
  image.loadDynamicImage(texels.data(), kTexels, kTexels, 1, Ogre::PF_BYTE_RGBA);
  return Ogre::TextureManager::getSingleton().loadImage("crumple/effects/shard", Ogre::RGN_DEFAULT, image);
}

void Effects::emitShards(const ShardBurst& burst) {
  for (int i = 0; i < burst.count; ++i) {
    Ogre::Particle* p = shards_->createParticle();
    if (!p) return;  // quota reached
    const float a = 2.0f * random01() - 1.0f, b = 2.0f * random01() - 1.0f;
    p->mPosition = toOgre(burst.centre + a * burst.across + b * burst.up);
    p->mDirection = toOgre(burst.velocity) + randomInBall() * burst.spread;
    const float glint = 0.85f + 0.3f * random01();
    p->mColour = Ogre::ColourValue(burst.colour.r * glint, burst.colour.g * glint, burst.colour.b * glint, 1.0f);
    const float size = 0.02f + 0.05f * random01() * random01();  // many small ones, a few large
    p->setDimensions(size, size * (0.6f + 0.8f * random01()));
    p->setRotation(Ogre::Radian(6.2832f * random01()));
    p->mRotationSpeed = Ogre::Radian(12.0f * (random01() - 0.5f));
    p->mTimeToLive = p->mTotalTimeToLive = settings_.shardLife * (0.7f + 0.3f * random01());
  }
}

void Effects::addSkidPoint(const SkidPoint& point) {
  const auto found = std::find(chainMark_.begin(), chainMark_.end(), point.mark);
  size_t chain = size_t(found - chainMark_.begin());
  if (found == chainMark_.end()) {  // a new mark takes the strip of the oldest
    chain = nextChain_;
    nextChain_ = (nextChain_ + 1) % chainMark_.size();
    skids_->clearChain(chain);
    chainMark_[chain] = point.mark;
  }
  const glm::vec3 at{point.position.x, kSkidHeight, point.position.z};
  skids_->addChainElement(chain, Ogre::BillboardChain::Element(toOgre(at), point.width, 0.0f,
                                                               Ogre::ColourValue(kSkidGrey, kSkidGrey, kSkidGrey, point.opacity),
                                                               Ogre::Quaternion::IDENTITY));
}

}  // namespace crumple::render
