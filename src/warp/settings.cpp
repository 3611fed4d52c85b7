#include "crumple/warp/warp.hpp"

#include <cmath>
#include <sstream>

namespace crumple::warp {

namespace {

// "<field> must be <rule> (got <value>)", or empty when value passes.
std::string check(const char* field, float value, bool ok, const char* rule) {
  if (ok) return {};
  std::ostringstream out;
  out << "WarpSettings." << field << " must be " << rule << " (got " << value << ")";
  return out.str();
}

bool positiveFinite(float v) { return std::isfinite(v) && v > 0.0f; }
bool nonNegativeFinite(float v) { return std::isfinite(v) && v >= 0.0f; }

}  // namespace

std::string validate(const WarpSettings& s) {
  if (s.mode != Mode::Smooth && s.mode != Mode::Paper) return "WarpSettings.mode is not a Mode value";
  if (s.paperSelection != PaperSelection::AnyAxis && s.paperSelection != PaperSelection::AllAxes)
    return "WarpSettings.paperSelection is not a PaperSelection value";
  const std::string reasons[] = {
      check("tolerance.x", s.tolerance.x, positiveFinite(s.tolerance.x), "finite and > 0 m"),
      check("tolerance.y", s.tolerance.y, positiveFinite(s.tolerance.y), "finite and > 0 m"),
      check("tolerance.z", s.tolerance.z, positiveFinite(s.tolerance.z), "finite and > 0 m"),
      check("k", s.k, positiveFinite(s.k), "finite and > 0"),
      check("minImpulse", s.minImpulse, nonNegativeFinite(s.minImpulse), "finite and >= 0 N·s"),
      check("crush.band", s.crush.band, positiveFinite(s.crush.band), "finite and > 0 m"),
      check("crush.bandPerCrush", s.crush.bandPerCrush, nonNegativeFinite(s.crush.bandPerCrush), "finite and >= 0"),
      check("crush.acrossMargin", s.crush.acrossMargin, nonNegativeFinite(s.crush.acrossMargin), "finite and >= 0 m"),
      check("crush.acrossFalloff", s.crush.acrossFalloff, positiveFinite(s.crush.acrossFalloff), "finite and > 0 m"),
      check("crush.acrossFalloffPerCrush", s.crush.acrossFalloffPerCrush, nonNegativeFinite(s.crush.acrossFalloffPerCrush),
            "finite and >= 0"),
      check("crush.foldWavelength", s.crush.foldWavelength, positiveFinite(s.crush.foldWavelength), "finite and > 0 m"),
      check("crush.foldRelief", s.crush.foldRelief, nonNegativeFinite(s.crush.foldRelief) && s.crush.foldRelief <= 1.0f,
            "in [0, 1]"),
      check("crush.foldNoiseScale", s.crush.foldNoiseScale, positiveFinite(s.crush.foldNoiseScale), "finite and > 0 m"),
  };
  for (const std::string& reason : reasons)
    if (!reason.empty()) return reason;
  return {};
}

}  // namespace crumple::warp
