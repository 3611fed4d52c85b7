#pragma once
// The ranges of a run's set-up, one table for every way a set-up arrives: the command line and a
// replay file's recorded set-up are held to the same rules (docs/CONTRACT.md).
#include "crumple/game/session.hpp"
#include "crumple/model/car_fit.hpp"

namespace crumple::app::ranges {

inline constexpr double kMinSpeed = 0.0, kMaxSpeed = 120.0;             // m/s
inline constexpr double kMinOverlap = 0.0, kMaxOverlap = 1.0;
inline constexpr double kMinAngle = 0.0, kMaxAngle = 90.0;              // degrees (swipe; the command line wants > 0)
inline constexpr long kMinOpponents = 0, kMaxOpponents = game::kMaxOpponents;
inline constexpr long kMinLaps = 1, kMaxLaps = 100;
inline constexpr long kMinSeed = 0, kMaxSeed = 4294967295L;
inline constexpr double kMinCarLength = model::kMinCarLengthOption, kMaxCarLength = model::kMaxCarLengthOption;  // m
inline constexpr double kMinTolerance = 1e-4, kMaxTolerance = 10.0;     // m, each of X, Y, Z
inline constexpr double kMinK = 0.01, kMaxK = 100.0;
inline constexpr long kMinFrames = 1, kMaxFrames = 100000000;

}  // namespace crumple::app::ranges
