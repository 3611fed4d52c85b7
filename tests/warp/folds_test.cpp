// Sheet-metal folds: irregular (a washboard of equal ridges fails), at the structure's weak lines,
// a pure function of rest pose and crush, and within the stretch bounds.
#include "crumple/warp/folds.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace crumple::warp {
namespace {

constexpr float kNose = 2.1f;  // m, the front of the test shells (+z)

// A car-sized ellipsoid, dense enough along its length to resolve folds of a few centimetres.
SurfaceMesh denseShell() { return test::ellipsoid(240, 120, {0.9f, 0.7f, kNose}); }

struct Ridge {
  float z, rise;  // crushed position along the length, m; rise above the rest surface, m
};

// Ridges along one meridian of the top (the bonnet) of a crushed shell, `degrees` from the centre
// line: local maxima of how far each vertex rose, front to back.
std::vector<Ridge> bonnetRidges(const DeformableBody& body, float degrees = 0.0f) {
  const float longitude = (90.0f + degrees) * std::numbers::pi_v<float> / 180.0f;
  std::vector<Ridge> line;
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    const glm::vec3 rest = body.restPositions()[v], now = body.positions()[v];
    const bool onMeridian = std::abs(std::atan2(rest.z / kNose, rest.x / 0.9f) - longitude) < 1e-3f;
    if (onMeridian && rest.y > 0.2f && rest.z > 0.0f) line.push_back({now.z, now.y - rest.y});
  }
  std::sort(line.begin(), line.end(), [](const Ridge& a, const Ridge& b) { return a.z > b.z; });
  std::vector<Ridge> ridges;
  for (size_t i = 1; i + 1 < line.size(); ++i)
    if (line[i].rise > 2e-3f && line[i].rise > line[i - 1].rise && line[i].rise >= line[i + 1].rise) ridges.push_back(line[i]);
  return ridges;
}

// Along the centre line and two lines 15 degrees either side of it (about 0.25 m at the front).
TEST(Folds, RidgesAlongTheBonnetDifferInSpacingAndHeight) {
  DeformableBody body(denseShell(), WarpSettings{});
  body.applyCrush(test::frontCrush(0.8f));
  std::vector<float> spacing, rise;
  for (float degrees : {-15.0f, 0.0f, 15.0f}) {
    const std::vector<Ridge> ridges = bonnetRidges(body, degrees);
    ASSERT_GE(ridges.size(), 3u) << "a crushed bonnet folds more than once";
    for (size_t i = 0; i < ridges.size(); ++i) {
      std::printf("[ measured ] %+.0f deg: ridge %zu at z %.3f m, rise %.3f m\n", degrees, i, ridges[i].z, ridges[i].rise);
      rise.push_back(ridges[i].rise);
      if (i > 0) spacing.push_back(ridges[i - 1].z - ridges[i].z);
    }
  }
  const auto spread = [](const std::vector<float>& x) { return *std::max_element(x.begin(), x.end()) / *std::min_element(x.begin(), x.end()); };
  EXPECT_GT(spread(spacing), 1.3f) << "equal spacing is a washboard";
  EXPECT_GT(spread(rise), 1.5f) << "equal heights are a washboard";
}

TEST(Folds, TheBonnetBucklesHighestAtItsWeakLine) {
  const SurfaceMesh mesh = denseShell();
  std::vector<float> behind;
  for (const glm::vec3& p : mesh.positions) behind.push_back(kNose - p.z);
  const FoldField field({2, 0, 1}, int(CrushFace::Front), mesh.positions, behind, CrushLook{});
  DeformableBody body(mesh, WarpSettings{});
  body.applyCrush(test::frontCrush(0.8f));
  const std::vector<Ridge> ridges = bonnetRidges(body);
  ASSERT_FALSE(ridges.empty());
  const Ridge highest = *std::max_element(ridges.begin(), ridges.end(), [](const Ridge& a, const Ridge& b) { return a.rise < b.rise; });
  // Where the highest ridge's material was at rest: the crush moves a vertex `behind` metres
  // behind the face in by c (1 - behind / band), so invert that for the rest depth.
  const float c = 0.8f, band = c + CrushLook{}.band + CrushLook{}.bandPerCrush * c;
  const float restBehind = (kNose - highest.z - c) / (1.0f - c / band);
  std::printf("[ measured ] weak line %.3f m behind the nose, highest ridge from %.3f m, rise %.3f m\n", field.weakLine(),
              restBehind, highest.rise);
  EXPECT_NEAR(restBehind, field.weakLine(), 0.8f * CrushLook{}.foldWavelength);
}

// A box-section body 4.2 m long whose side skin lifts over a wheel between 0.8 and 1.4 m behind the
// nose: the wings' large fold sits behind it.
TEST(Folds, TheWingFoldsBehindTheWheelArch) {
  std::vector<glm::vec3> rest;
  std::vector<float> behind;
  for (float b = 0.0f; b <= 4.2f; b += 0.02f) {
    const bool arch = b > 0.8f && b < 1.4f;
    for (float y = arch ? 0.6f : 0.15f; y <= 1.4f; y += 0.05f)
      for (float x : {-0.9f, 0.9f}) rest.push_back({x, y, kNose - b}), behind.push_back(b);
    for (float x = -0.9f; x <= 0.9f; x += 0.05f) rest.push_back({x, 1.4f, kNose - b}), behind.push_back(b);
  }
  const FoldField field({2, 0, 1}, int(CrushFace::Front), rest, behind, CrushLook{});
  EXPECT_NEAR(field.archEnd(), 1.4f, 0.06f);
  float highestAt = -1.0f, highest = 0.0f;
  for (size_t i = 0; i < rest.size(); ++i) {
    if (rest[i].x != 0.9f || std::abs(rest[i].y - 0.9f) > 0.01f || behind[i] > 2.5f) continue;
    const float rise = glm::length(field.at(rest[i], behind[i]));
    if (rise > highest) highest = rise, highestAt = behind[i];
  }
  std::printf("[ measured ] arch ends %.3f m behind the nose; the wing rises most at %.3f m (%.3f m)\n", field.archEnd(), highestAt, highest);
  EXPECT_GT(highestAt, field.archEnd());
  EXPECT_LT(highestAt, field.archEnd() + 1.3f * CrushLook{}.foldWavelength + 0.1f);
}

TEST(Folds, TheSameRestPoseAndFaceGiveTheSameFoldsAndFacesDiffer) {
  const SurfaceMesh mesh = denseShell();
  std::vector<float> behind;
  for (const glm::vec3& p : mesh.positions) behind.push_back(kNose - p.z);
  const FoldField a({2, 0, 1}, int(CrushFace::Front), mesh.positions, behind, CrushLook{});
  const FoldField b({2, 0, 1}, int(CrushFace::Front), mesh.positions, behind, CrushLook{});
  const FoldField rear({2, 0, 1}, int(CrushFace::Rear), mesh.positions, behind, CrushLook{});
  size_t differ = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    ASSERT_EQ(a.at(mesh.positions[v], behind[v]), b.at(mesh.positions[v], behind[v]));
    differ += a.at(mesh.positions[v], behind[v]) != rear.at(mesh.positions[v], behind[v]);
  }
  EXPECT_GT(differ, mesh.positions.size() / 4) << "each face folds its own way";
}

// Bodies no car is: one 2e30 m long, one as wide and high, one flat, one a single point. Built in bounded time, and
// every fold finite.
TEST(Folds, BodiesOfAnySizeGetFiniteFolds) {
  const std::vector<std::vector<glm::vec3>> bodies = {
      {{0.0f, 0.0f, 1e30f}, {1.0f, 1.0f, -1e30f}, {-1.0f, 0.5f, 0.0f}},
      {{-1e30f, -1e30f, 1.0f}, {1e30f, 1e30f, 0.0f}, {0.0f, 0.0f, 0.5f}},
      {{-1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}},
      {{0.5f, 0.5f, 0.5f}},
  };
  for (const std::vector<glm::vec3>& rest : bodies) {
    const float front = std::max_element(rest.begin(), rest.end(), [](const glm::vec3& a, const glm::vec3& b) { return a.z < b.z; })->z;
    std::vector<float> behind;
    for (const glm::vec3& p : rest) behind.push_back(front - p.z);
    const FoldField field({2, 0, 1}, int(CrushFace::Front), rest, behind, CrushLook{});
    for (size_t i = 0; i < rest.size(); ++i) {
      const glm::vec3 fold = field.at(rest[i], behind[i]);
      EXPECT_TRUE(std::isfinite(fold.x) && std::isfinite(fold.y) && std::isfinite(fold.z)) << i;
    }
  }
}

// An offset crush: 0.9 m over the left 0.6 m, falling to none over the next 0.6 m (as steep as
// the edge of a head-on's patch: 1.5 m of crush per metre across); neither edges nor triangle
// areas stretch past the contract's bound of 3.
TEST(Folds, AnOffsetCrushStaysWithinTheEdgeAndAreaBounds) {
  DeformableBody body(denseShell(), WarpSettings{});
  CrushState state = test::frontCrush(0.0f);
  for (int i = 0; i < kCrushSamples; ++i)
    state.faces[int(CrushFace::Front)].depth[i] = 0.9f * std::clamp(float(i - 8) / 8.0f, 0.0f, 1.0f);
  body.applyCrush(state);
  std::printf("[ measured ] offset front crush 0.9 m: edge stretch %.3f, area stretch %.3f\n", body.maxEdgeStretch(), body.maxAreaStretch());
  EXPECT_GT(body.maxAreaStretch(), 1.0f);
  EXPECT_LE(body.maxEdgeStretch(), 3.0f);
  EXPECT_LE(body.maxAreaStretch(), 3.0f);
}

}  // namespace
}  // namespace crumple::warp
