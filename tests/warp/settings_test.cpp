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
      {"mode", [](WarpSettings& s) { s.mode = static_cast<Mode>(7); }},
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

}  // namespace
}  // namespace crumple::warp
