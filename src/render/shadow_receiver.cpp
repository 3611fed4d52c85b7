#include "shadow_receiver.hpp"

#include <RTShaderSystem/OgreShaderFFPRenderState.h>
#include <RTShaderSystem/OgreShaderProgram.h>
#include <RTShaderSystem/OgreShaderProgramSet.h>

namespace crumple::render {

using namespace Ogre::RTShader;

const Ogre::String ShadowReceiver::Type = "crumple_ShadowReceiver";

void ShadowReceiver::copyFrom(const SubRenderState& rhs) {
  IntegratedPSSM3::copyFrom(rhs);
  ambientFromVertexColour_ = static_cast<const ShadowReceiver&>(rhs).ambientFromVertexColour_;
}

bool ShadowReceiver::preAddToRenderState(const RenderState* renderState, Ogre::Pass* srcPass, Ogre::Pass* dstPass) {
  ambientFromVertexColour_ = (srcPass->getVertexColourTracking() & Ogre::TVC_AMBIENT) != 0;
  return IntegratedPSSM3::preAddToRenderState(renderState, srcPass, dstPass);
}

bool ShadowReceiver::resolveParameters(ProgramSet* programSet) {
  if (!IntegratedPSSM3::resolveParameters(programSet)) return false;
  if (!ambientFromVertexColour_) return true;
  Program* fragment = programSet->getCpuProgram(Ogre::GPT_FRAGMENT_PROGRAM);
  Function* main = fragment->getEntryPointFunction();
  vertexColour_ = main->getInputParameter(Parameter::SPC_COLOR_DIFFUSE);
  if (!vertexColour_) {  // the pass has lighting off or no colour reaches the fragment stage
    ambientFromVertexColour_ = false;
    return true;
  }
  ambientLight_ = fragment->resolveParameter(Ogre::GpuProgramParameters::ACT_AMBIENT_LIGHT_COLOUR);
  emissive_ = fragment->resolveParameter(Ogre::GpuProgramParameters::ACT_SURFACE_EMISSIVE_COLOUR);
  shadowedColour_ = main->resolveLocalParameter(Ogre::GCT_FLOAT4, "lShadowedColour");
  return true;
}

// IntegratedPSSM3's own invocations, with the shadowed colour chosen above.
bool ShadowReceiver::addFunctionInvocations(ProgramSet* programSet) {
  Function* vertexMain = programSet->getCpuProgram(Ogre::GPT_VERTEX_PROGRAM)->getEntryPointFunction();
  if (!addVSInvocation(vertexMain, FFP_VS_TEXTURING + 1)) return false;

  Function* main = programSet->getCpuProgram(Ogre::GPT_FRAGMENT_PROGRAM)->getEntryPointFunction();
  if (ambientFromVertexColour_) {
    // Read before any stage writes the colour input: the raw vertex colour.
    FunctionStageRef early = main->getStage(FFP_PS_PRE_PROCESS);
    early.mul(ambientLight_, vertexColour_, shadowedColour_);
    early.add(In(shadowedColour_), emissive_, shadowedColour_);
  }
  FunctionStageRef stage = main->getStage(FFP_PS_COLOUR_BEGIN + 2);
  if (mShadowTextureParamsList.size() < 2) {
    const ShadowTextureParams& only = mShadowTextureParamsList[0];
    stage.callFunction("SGX_ShadowPCF4", {In(only.mTextureSampler), In(only.mPSInLightPosition),
                                          In(only.mInvTextureSize).xy(), Out(mPSLocalShadowFactor)});
  } else {
    std::vector<Operand> params = {In(mPSInDepth), In(mPSSplitPoints)};
    for (const ShadowTextureParams& split : mShadowTextureParamsList) {
      params.push_back(In(split.mPSInLightPosition));
      params.push_back(In(split.mTextureSampler));
      params.push_back(In(split.mInvTextureSize).xy());
    }
    params.push_back(Out(mPSLocalShadowFactor));
    stage.callFunction("SGX_ComputeShadowFactor_PSSM3", params);
  }
  const In shadowed = ambientFromVertexColour_ ? In(shadowedColour_) : In(mPSDerivedSceneColour);
  stage.callFunction("SGX_ApplyShadowFactor_Diffuse",
                     {shadowed, In(mPSDiffuse), In(mPSLocalShadowFactor), Out(mPSDiffuse)});
  stage.mul(mPSLocalShadowFactor, mPSSpecualr, mPSSpecualr);
  stage.assign(mPSDiffuse, mPSOutDiffuse);
  return true;
}

}  // namespace crumple::render
