#pragma once

#include <OgreRTShaderSystem.h>

namespace crumple::render {

// The RTSS's integrated shadow-map receiver, except in what a shadowed pixel keeps: the stock one
// keeps the pass's derived ambient colour, which for vertex-coloured passes (kerbs, lines, walls,
// stands) has no vertex colour in it, so a red kerb under the armco's shadow turned grey. Here such
// a pass keeps ambient light x vertex colour + emissive, the ambient its lighting stage added.
class ShadowReceiver : public Ogre::RTShader::IntegratedPSSM3 {
 public:
  static const Ogre::String Type;
  const Ogre::String& getType() const override { return Type; }
  void copyFrom(const Ogre::RTShader::SubRenderState& rhs) override;
  bool preAddToRenderState(const Ogre::RTShader::RenderState* renderState, Ogre::Pass* srcPass,
                           Ogre::Pass* dstPass) override;

 protected:
  bool resolveParameters(Ogre::RTShader::ProgramSet* programSet) override;
  bool addFunctionInvocations(Ogre::RTShader::ProgramSet* programSet) override;

 private:
  bool ambientFromVertexColour_ = false;
  Ogre::RTShader::ParameterPtr vertexColour_;
  Ogre::RTShader::UniformParameterPtr ambientLight_;
  Ogre::RTShader::UniformParameterPtr emissive_;
  Ogre::RTShader::ParameterPtr shadowedColour_;
};

class ShadowReceiverFactory : public Ogre::RTShader::SubRenderStateFactory {
 public:
  const Ogre::String& getType() const override { return ShadowReceiver::Type; }

 protected:
  Ogre::RTShader::SubRenderState* createInstanceImpl() override { return OGRE_NEW ShadowReceiver; }
};

}  // namespace crumple::render
