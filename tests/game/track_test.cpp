// The circuit's geometry: closed, evenly sampled, projections that agree with sampling, walls that
// stay out of the drivable band and a centreline that never comes back near itself.
#include "crumple/game/track.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace crumple::game {
namespace {

class DefaultTrack : public ::testing::Test {
 protected:
  // Left of a ground-plane driving direction, derived from the world frame (+Y up, right-handed)
  // rather than from the track code: left = up x forward.
  static glm::dvec2 leftOf(const glm::dvec2& forward) {
    const glm::dvec3 left = glm::cross(glm::dvec3(0, 1, 0), glm::dvec3(forward.x, 0, forward.y));
    return {left.x, left.z};
  }

  // Shortest distance from a point to the closed centreline polyline (every segment, no search hint),
  // so it does not depend on Track::project.
  double distanceToCentreline(const glm::dvec2& p) const {
    const auto& samples = track.samples();
    double best = 1e300;
    for (size_t i = 0; i < samples.size(); ++i) {
      const glm::dvec2 a = samples[i].point, b = samples[(i + 1) % samples.size()].point;
      const glm::dvec2 ab = b - a;
      const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
      best = std::min(best, glm::distance(p, a + t * ab));
    }
    return best;
  }

  Track track;
};

TEST_F(DefaultTrack, IsClosedWithPlausibleLength) {
  const auto& samples = track.samples();
  ASSERT_GE(samples.size(), 100u);
  const double spacing = track.length() / double(samples.size());
  // The last sample leads back to the first one by a single ordinary step.
  EXPECT_NEAR(glm::distance(samples.back().point, samples.front().point), spacing, 0.05 * spacing);

  // A smooth curve through the control points is about as long as the control polygon (the spline
  // rounds corners off, so a little shorter or longer, never wildly different).
  const auto& cp = track.settings().controlPoints;
  double polygon = 0.0;
  for (size_t i = 0; i < cp.size(); ++i) polygon += glm::distance(cp[i], cp[(i + 1) % cp.size()]);
  EXPECT_NEAR(track.length(), polygon, 0.05 * polygon);
  EXPECT_GT(track.length(), 1000.0);
  EXPECT_LT(track.length(), 4000.0);
}

TEST_F(DefaultTrack, SamplesAreEvenlySpaced) {
  const auto& samples = track.samples();
  const double spacing = track.length() / double(samples.size());
  EXPECT_NEAR(spacing, track.settings().sampleSpacing, 0.1 * track.settings().sampleSpacing);
  for (size_t i = 0; i < samples.size(); ++i) {
    const size_t next = (i + 1) % samples.size();
    EXPECT_NEAR(glm::distance(samples[i].point, samples[next].point), spacing, 0.02 * spacing) << "after sample " << i;
    EXPECT_NEAR(samples[i].distance, spacing * double(i), 1e-6) << "sample " << i;
    EXPECT_NEAR(glm::length(samples[i].tangent), 1.0, 1e-9) << "sample " << i;
  }
}

TEST_F(DefaultTrack, ProjectingACentrelinePointGivesItsDistanceAndNoLateralOffset) {
  for (double d = 0.0; d < track.length(); d += 37.3) {
    const TrackSample s = track.sampleAt(d);
    for (int hint : {-1, track.project(s.point).sample}) {
      const TrackProjection p = track.project(s.point, hint);
      EXPECT_NEAR(p.lateral, 0.0, 1e-3) << "at " << d << " m, hint " << hint;
      EXPECT_NEAR(track.deltaDistance(d, p.distance), 0.0, 1e-3) << "at " << d << " m, hint " << hint;
      EXPECT_GE(p.distance, 0.0);
      EXPECT_LT(p.distance, track.length());
    }
  }
}

TEST_F(DefaultTrack, LateralIsPositiveOnTheLeftOfTheDrivingDirection) {
  for (double d = 5.0; d < track.length(); d += 101.0) {
    const TrackSample s = track.sampleAt(d);
    const glm::dvec2 left = leftOf(s.tangent);
    EXPECT_NEAR(track.project(s.point + 3.0 * left).lateral, 3.0, 0.1) << "at " << d << " m";
    EXPECT_NEAR(track.project(s.point - 3.0 * left).lateral, -3.0, 0.1) << "at " << d << " m";
  }
  // Where the road runs along +Z (heading 0, on the main straight), a car's left is world +X.
  const auto& samples = track.samples();
  const TrackSample& north = *std::min_element(samples.begin(), samples.end(), [](const auto& a, const auto& b) {
    return std::abs(headingOf(a.tangent)) < std::abs(headingOf(b.tangent));
  });
  ASSERT_LT(std::abs(headingOf(north.tangent)), 0.01);
  EXPECT_NEAR(track.project(north.point + glm::dvec2(2.0, 0.0)).lateral, 2.0, 0.02);
}

TEST_F(DefaultTrack, DeltaDistanceWrapsAroundTheLine) {
  const double L = track.length();
  EXPECT_NEAR(track.deltaDistance(L - 5.0, 5.0), 10.0, 1e-9);
  EXPECT_NEAR(track.deltaDistance(5.0, L - 5.0), -10.0, 1e-9);
  EXPECT_NEAR(track.deltaDistance(100.0, 130.0), 30.0, 1e-9);
  EXPECT_NEAR(track.deltaDistance(130.0, 100.0), -30.0, 1e-9);
  EXPECT_NEAR(track.deltaDistance(-10.0, 10.0), 20.0, 1e-9);
  EXPECT_NEAR(track.deltaDistance(10.0, 10.0 + 3.0 * L), 0.0, 1e-6);
  // Exactly half a lap is in (-L/2, L/2]: the positive end, from either side.
  EXPECT_NEAR(track.deltaDistance(0.0, L / 2.0), L / 2.0, 1e-9);
  EXPECT_NEAR(track.deltaDistance(L / 2.0, 0.0), L / 2.0, 1e-9);
  for (double from = 0.0; from < L; from += 97.0)
    for (double to = 0.0; to < L; to += 89.0) {
      const double d = track.deltaDistance(from, to);
      EXPECT_GT(d, -L / 2.0);
      EXPECT_LE(d, L / 2.0);
    }
}

TEST_F(DefaultTrack, WallsStayOutsideTheDrivableBand) {
  const std::vector<physics::StaticBox> walls = track.walls();
  ASSERT_GT(walls.size(), 100u);
  const double halfWidth = track.settings().width / 2.0;
  double closest = 1e300;
  for (const physics::StaticBox& box : walls) {
    // Footprint axes of a box turned by heading about +Y: local +X and +Z in the ground plane.
    const glm::dvec2 across(std::cos(box.heading), -std::sin(box.heading));
    const glm::dvec2 along(std::sin(box.heading), std::cos(box.heading));
    const glm::dvec2 centre(box.centre.x, box.centre.z);
    // Every point of the footprint's outline, every 0.25 m; the inner face is one of the long sides.
    for (double sx : {-1.0, 1.0})
      for (double t = -box.halfExtents.z; t <= box.halfExtents.z + 1e-9; t += 0.25) {
        const glm::dvec2 p = centre + across * (sx * box.halfExtents.x) + along * t;
        closest = std::min(closest, distanceToCentreline(p));
        ASSERT_GE(distanceToCentreline(p), halfWidth - 1e-3)
            << "wall box at (" << box.centre.x << ", " << box.centre.z << ") reaches into the road";
      }
  }
  RecordProperty("closest_wall_to_centreline_m", std::to_string(closest));
}

TEST_F(DefaultTrack, DoesNotCrossOrTouchItself) {
  const auto& samples = track.samples();
  const auto& s = track.settings();
  // Two stretches of track must keep their walls apart: centrelines farther apart than a road width
  // and a wall. Samples within a few widths along the track are neighbours, not another stretch.
  const double minGap = s.width + s.wallThickness;
  const double neighbourhood = 3.0 * (s.width + 2.0 * s.wallThickness);
  double closest = 1e300;
  for (size_t i = 0; i < samples.size(); ++i)
    for (size_t j = i + 1; j < samples.size(); ++j) {
      if (std::abs(track.deltaDistance(samples[i].distance, samples[j].distance)) < neighbourhood) continue;
      const double gap = glm::distance(samples[i].point, samples[j].point);
      closest = std::min(closest, gap);
      ASSERT_GT(gap, minGap) << "samples at " << samples[i].distance << " m and " << samples[j].distance << " m";
    }
  RecordProperty("closest_other_stretch_m", std::to_string(closest));
}

TEST_F(DefaultTrack, GridSlotsAreBehindTheLineOnTheRoadFacingForward) {
  for (int slot = 0; slot < 12; ++slot) {
    const Placement p = track.gridSlot(slot);
    const TrackProjection proj = track.project({p.position.x, p.position.z});
    EXPECT_LT(track.deltaDistance(0.0, proj.distance), -5.0) << "slot " << slot;
    EXPECT_LT(std::abs(proj.lateral), track.settings().width / 2.0 - 2.0) << "slot " << slot;
    EXPECT_NEAR(std::remainder(p.heading - track.headingAt(proj.distance), 2.0 * M_PI), 0.0, 0.05) << "slot " << slot;
    for (int other = 0; other < slot; ++other) {
      const Placement q = track.gridSlot(other);
      EXPECT_GT(glm::distance(p.position, q.position), 4.5) << "slots " << other << " and " << slot << " overlap";
    }
  }
}

TEST(TrackSettings, RejectsTooFewControlPointsOrCheckpoints) {
  TrackSettings settings;
  settings.controlPoints = {{0, 0}, {10, 0}, {10, 10}};
  EXPECT_THROW(Track{settings}, std::invalid_argument);
  settings = TrackSettings{};
  settings.checkpoints = 1;
  EXPECT_THROW(Track{settings}, std::invalid_argument);
}

}  // namespace
}  // namespace crumple::game
