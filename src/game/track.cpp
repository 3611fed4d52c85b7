#include "crumple/game/track.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crumple::game {

namespace {

glm::dvec2 catmullRom(const glm::dvec2& p0, const glm::dvec2& p1, const glm::dvec2& p2, const glm::dvec2& p3, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3);
}

double wrapAngle(double a) {
  while (a > M_PI) a -= 2.0 * M_PI;
  while (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

}  // namespace

double headingOf(const glm::dvec2& direction) { return std::atan2(direction.x, direction.y); }

Track::Track(const TrackSettings& settings) : settings_(settings) {
  const auto& cp = settings_.controlPoints;
  const size_t n = cp.size();
  if (n < 4) throw std::invalid_argument("track: needs at least 4 control points");
  if (settings_.checkpoints < 2) throw std::invalid_argument("track: needs at least 2 checkpoints");

  // Dense polyline through the closed spline, then resampled at even spacing.
  std::vector<glm::dvec2> dense;
  constexpr int kSubdivisions = 64;
  for (size_t i = 0; i < n; ++i)
    for (int j = 0; j < kSubdivisions; ++j)
      dense.push_back(catmullRom(cp[(i + n - 1) % n], cp[i], cp[(i + 1) % n], cp[(i + 2) % n], double(j) / kSubdivisions));
  std::vector<double> along(dense.size() + 1, 0.0);
  for (size_t i = 0; i < dense.size(); ++i) along[i + 1] = along[i] + glm::distance(dense[i], dense[(i + 1) % dense.size()]);
  length_ = along.back();

  const int count = std::max(8, int(std::round(length_ / settings_.sampleSpacing)));
  samples_.resize(size_t(count));
  size_t segment = 0;
  for (int i = 0; i < count; ++i) {
    const double s = length_ * i / count;
    while (along[segment + 1] < s) ++segment;
    const double t = (s - along[segment]) / std::max(1e-9, along[segment + 1] - along[segment]);
    samples_[size_t(i)].point = glm::mix(dense[segment], dense[(segment + 1) % dense.size()], t);
    samples_[size_t(i)].distance = s;
  }
  for (int i = 0; i < count; ++i) {
    const auto& prev = samples_[size_t((i + count - 1) % count)].point;
    const auto& next = samples_[size_t((i + 1) % count)].point;
    samples_[size_t(i)].tangent = glm::normalize(next - prev);
  }
  for (int i = 0; i < count; ++i) {
    const auto& prev = samples_[size_t((i + count - 1) % count)];
    const auto& next = samples_[size_t((i + 1) % count)];
    const double turn = wrapAngle(headingOf(next.tangent) - headingOf(prev.tangent));
    samples_[size_t(i)].curvature = turn / (2.0 * length_ / count);
  }
  lowerCorner_ = upperCorner_ = samples_.front().point;
  for (const TrackSample& s : samples_) {
    lowerCorner_ = glm::min(lowerCorner_, s.point);
    upperCorner_ = glm::max(upperCorner_, s.point);
  }
}

TrackSample Track::sampleAt(double distance) const {
  const double s = std::fmod(std::fmod(distance, length_) + length_, length_);
  const double spacing = length_ / double(samples_.size());
  const size_t i = std::min(samples_.size() - 1, size_t(s / spacing));
  const TrackSample& a = samples_[i];
  const TrackSample& b = samples_[(i + 1) % samples_.size()];
  const double t = (s - a.distance) / spacing;
  TrackSample out;
  out.point = glm::mix(a.point, b.point, t);
  out.tangent = glm::normalize(glm::mix(a.tangent, b.tangent, t));
  out.curvature = glm::mix(a.curvature, b.curvature, t);
  out.distance = s;
  return out;
}

double Track::headingAt(double distance) const { return headingOf(sampleAt(distance).tangent); }

TrackProjection Track::project(const glm::dvec2& point, int hintSample) const {
  const int count = int(samples_.size());
  int best = 0;
  double bestDistance = 1e300;
  auto consider = [&](int i) {
    const double d = glm::distance(point, samples_[size_t(i)].point);
    if (d < bestDistance) {
      bestDistance = d;
      best = i;
    }
  };
  constexpr int kWindow = 30;  // samples either side of the hint: 60 m of track
  if (hintSample >= 0 && hintSample < count) {
    for (int k = -kWindow; k <= kWindow; ++k) consider((hintSample + k + count) % count);
  }
  // Far from the hint's neighbourhood (reset, teleport, off the track): search everything.
  if (hintSample < 0 || bestDistance > settings_.width * 2.0)
    for (int i = 0; i < count; ++i) consider(i);

  // Refine on the centreline polyline: the foot of the perpendicular on the segment before or after
  // the nearest sample, whichever is closer. Using the nearest sample's tangent line instead is off by
  // curvature * spacing^2 / 8 (a few cm in a hairpin) even for points on the centreline.
  const double spacing = length_ / double(count);
  TrackProjection out;
  out.sample = best;
  double bestFoot = 1e300;
  for (int first : {(best + count - 1) % count, best}) {
    const TrackSample& a = samples_[size_t(first)];
    const TrackSample& b = samples_[size_t((first + 1) % count)];
    const glm::dvec2 ab = b.point - a.point;
    const double t = std::clamp(glm::dot(point - a.point, ab) / std::max(1e-12, glm::dot(ab, ab)), 0.0, 1.0);
    const glm::dvec2 foot = a.point + t * ab;
    const double d = glm::distance(point, foot);
    if (d >= bestFoot) continue;
    bestFoot = d;
    // Signed by the side of the local driving direction; exact perpendicular distance on the segment.
    const glm::dvec2 tangent = glm::normalize(glm::mix(a.tangent, b.tangent, t));
    out.lateral = glm::dot(point - foot, leftOf(tangent)) >= 0.0 ? d : -d;
    out.distance = std::fmod(a.distance + t * spacing, length_);
  }
  return out;
}

double Track::deltaDistance(double from, double to) const {
  double d = std::fmod(to - from, length_);
  if (d > length_ / 2.0) d -= length_;
  if (d <= -length_ / 2.0) d += length_;
  return d;
}

double Track::checkpointDistance(int index) const { return length_ * index / settings_.checkpoints; }

Placement Track::placementAt(double distance) const {
  const TrackSample s = sampleAt(distance);
  return {glm::dvec3(s.point.x, 0.0, s.point.y), headingOf(s.tangent)};
}

Placement Track::gridSlot(int slot) const {
  constexpr double kFirstRow = 10.0;   // m behind the line
  constexpr double kRowSpacing = 9.0;  // m between rows
  constexpr double kStagger = 4.5;     // m the right column sits behind the left
  const double column = (slot % 2 == 0) ? 1.0 : -1.0;
  const double back = kFirstRow + kRowSpacing * (slot / 2) + (slot % 2) * kStagger;
  const TrackSample s = sampleAt(-back);
  const glm::dvec2 p = s.point + leftOf(s.tangent) * (column * settings_.width * 0.22);
  return {glm::dvec3(p.x, 0.0, p.y), headingOf(s.tangent)};
}

std::vector<physics::StaticBox> Track::walls() const {
  std::vector<physics::StaticBox> boxes;
  const int count = int(samples_.size());
  const int stride = std::max(1, int(std::round(settings_.wallSegment / (length_ / count))));
  const double offset = settings_.width / 2.0 + settings_.wallThickness / 2.0;
  for (double side : {1.0, -1.0}) {
    for (int i = 0; i < count; i += stride) {
      const TrackSample& a = samples_[size_t(i)];
      const TrackSample& b = samples_[size_t(std::min(i + stride, count) % count)];
      const glm::dvec2 pa = a.point + leftOf(a.tangent) * (side * offset);
      const glm::dvec2 pb = b.point + leftOf(b.tangent) * (side * offset);
      const glm::dvec2 span = pb - pa;
      const double spanLength = glm::length(span);
      if (spanLength < 1e-6) continue;  // inside of a very tight bend: the neighbours cover it
      const glm::dvec2 mid = (pa + pb) * 0.5;
      physics::StaticBox box;
      box.centre = glm::dvec3(mid.x, settings_.wallHeight / 2.0, mid.y);
      // A little longer than the span so the outside of a bend has no gaps between boxes.
      box.halfExtents = glm::dvec3(settings_.wallThickness / 2.0, settings_.wallHeight / 2.0,
                                   spanLength / 2.0 + settings_.wallThickness / 2.0);
      box.heading = headingOf(span / spanLength);
      // The box is straight, the road edge is not: on the outside of a bend the box's inner face sags
      // into the road by about chord^2 * curvature / 8, and inside a tight bend its ends poke into it
      // (up to 8 cm on the default circuit). Push the box out until no point of its inner face is
      // nearer the centreline than the half width; a push along a diagonal gains less than its length,
      // hence the few rounds.
      const glm::dvec2 across(std::cos(box.heading), -std::sin(box.heading));
      const glm::dvec2 along = span / spanLength;
      const glm::dvec2 outward = glm::dot(across, mid - (a.point + b.point) * 0.5) >= 0.0 ? across : -across;
      constexpr double kClearance = 0.005;  // m; covers the face between the points checked
      auto deficit = [&](const glm::dvec2& centre) {
        double worst = 0.0;
        for (double u = -1.0; u <= 1.0 + 1e-9; u += 1.0 / 32.0) {
          const glm::dvec2 face = centre - outward * (settings_.wallThickness / 2.0) + along * (u * box.halfExtents.z);
          double nearest = 1e300;
          for (int k = i - 2 * stride - 4; k <= i + 3 * stride + 4; ++k) {
            const glm::dvec2 p = samples_[size_t((k % count + count) % count)].point;
            const glm::dvec2 q = samples_[size_t(((k + 1) % count + count) % count)].point;
            const double t = std::clamp(glm::dot(face - p, q - p) / std::max(1e-12, glm::dot(q - p, q - p)), 0.0, 1.0);
            nearest = std::min(nearest, glm::distance(face, p + t * (q - p)));
          }
          worst = std::max(worst, settings_.width / 2.0 + kClearance - nearest);
        }
        return worst;
      };
      glm::dvec2 centre = mid;
      for (int round = 0; round < 8; ++round) {
        const double lacking = deficit(centre);
        if (lacking <= 0.0) break;
        centre += outward * lacking;
      }
      box.centre.x = centre.x;
      box.centre.z = centre.y;
      boxes.push_back(box);
    }
  }
  return boxes;
}

}  // namespace crumple::game
