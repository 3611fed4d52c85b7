#include "crumple/warp/warp.hpp"
#include "meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace crumple::warp {
namespace {

TEST(WarpSettings, DefaultsAreThePapersAndValid) {
  const WarpSettings s;
  EXPECT_EQ(validate(s), "");
  EXPECT_EQ(s.mode, Mode::Smooth);
  EXPECT_FLOAT_EQ(s.tolerance.x, 0.10f);
  EXPECT_FLOAT_EQ(s.tolerance.y, 0.40f);
  EXPECT_FLOAT_EQ(s.tolerance.z, 0.15f);
  EXPECT_FLOAT_EQ(s.k, 0.7f);
}

struct BadField {
  const char* field;
  std::function<void(WarpSettings&)> spoil;
};

TEST(WarpSettings, ValidateNamesTheBadFieldInOneLine) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const BadField cases[] = {
      {"tolerance.x", [](WarpSettings& s) { s.tolerance.x = 0.0f; }},
      {"tolerance.y", [](WarpSettings& s) { s.tolerance.y = -0.4f; }},
      {"tolerance.z", [&](WarpSettings& s) { s.tolerance.z = nan; }},
      {"k", [](WarpSettings& s) { s.k = 0.0f; }},
      {"k", [](WarpSettings& s) { s.k = -0.7f; }},
      {"k", [&](WarpSettings& s) { s.k = inf; }},
      {"minImpulse", [](WarpSettings& s) { s.minImpulse = -1.0f; }},
      {"minImpulse", [&](WarpSettings& s) { s.minImpulse = nan; }},
      {"referenceImpulse", [](WarpSettings& s) { s.referenceImpulse = 0.0f; }},
      {"maxImpactDepth", [&](WarpSettings& s) { s.maxImpactDepth = inf; }},
      {"maxDepth", [](WarpSettings& s) { s.maxDepth = -0.1f; }},
      {"mode", [](WarpSettings& s) { s.mode = static_cast<Mode>(7); }},
      {"shape", [](WarpSettings& s) { s.shape = static_cast<Neighbourhood>(7); }},
      {"paperSelection", [](WarpSettings& s) { s.paperSelection = static_cast<PaperSelection>(7); }},
  };
  for (const BadField& c : cases) {
    WarpSettings s;
    c.spoil(s);
    const std::string reason = validate(s);
    EXPECT_NE(reason.find(std::string("WarpSettings.") + c.field), std::string::npos) << reason;
    EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
    try {
      DeformableBody body(test::sheet(2, 2, 0.1f), s);
      ADD_FAILURE() << "constructor accepted " << c.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), reason);
    }
  }
}

TEST(DepthForImpulse, ZeroUpToTheMinimumThenIncreasing) {
  const WarpSettings s;
  EXPECT_EQ(depthForImpulse(s, 0.0f), 0.0f);
  EXPECT_EQ(depthForImpulse(s, s.minImpulse - 1.0f), 0.0f);
  EXPECT_EQ(depthForImpulse(s, s.minImpulse), 0.0f);
  float previous = 0.0f;
  for (float j = s.minImpulse + 100.0f; j < 40000.0f; j += 500.0f) {
    const float depth = depthForImpulse(s, j);
    EXPECT_GT(depth, previous) << j;
    previous = depth;
  }
}

TEST(DepthForImpulse, BoundedByMaxImpactDepthOverK) {
  const WarpSettings s;
  const float bound = s.maxImpactDepth / s.k;
  EXPECT_LE(depthForImpulse(s, 1e12f), bound);
  EXPECT_NEAR(depthForImpulse(s, 1e12f), bound, 1e-6f);
  EXPECT_LT(depthForImpulse(s, 8000.0f), bound);
  EXPECT_EQ(depthForImpulse(s, std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(DepthForImpulse, HarderMaterialDentsLess) {
  WarpSettings soft, hard;
  soft.k = 0.5f;
  hard.k = 2.0f;
  for (float j : {1000.0f, 8000.0f, 1e6f}) EXPECT_GT(depthForImpulse(soft, j), depthForImpulse(hard, j)) << j;
}

}  // namespace
}  // namespace crumple::warp
