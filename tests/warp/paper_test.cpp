// Paper mode against the paper's own worked example and hand-computed displacements.
#include "crumple/warp/warp.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace crumple::warp {
namespace {

WarpSettings paper(PaperSelection selection) {
  WarpSettings s;
  s.mode = Mode::Paper;
  s.paperSelection = selection;
  return s;
}

// The example's vertex x plus two vertices far from c on every axis, to make a triangle.
SurfaceMesh exampleMesh() {
  SurfaceMesh mesh;
  mesh.positions = {{7.0f, 4.2f, 5.0f}, {50.0f, 50.0f, 50.0f}, {51.0f, 50.0f, 50.0f}};
  mesh.indices = {0, 1, 2};
  return mesh;
}

const glm::vec3 kCentre{5.5f, 4.0f, 6.2f};

TEST(PaperMode, WorkedExampleIsANeighbourUnderAnyAxis) {
  DeformableBody body(exampleMesh(), paper(PaperSelection::AnyAxis));
  // Frontal hit: direction -Z. d = T - |c - x| k = (0.1 - 1.05, 0.4 - 0.14, 0.15 - 0.84).
  const ImpactOutcome outcome = body.applyImpact({kCentre, {0.0f, 0.0f, -1.0f}, 5000.0f});
  EXPECT_EQ(outcome.status, ImpactStatus::Applied);
  EXPECT_EQ(outcome.verticesMoved, 1u);
  const glm::vec3 x = body.positions()[0];
  EXPECT_FLOAT_EQ(x.x, 7.0f);
  EXPECT_FLOAT_EQ(x.y, 4.2f);
  // d_z = -0.69, moved along -Z: the literal rule pushes this vertex OUT of the body by 0.69.
  EXPECT_NEAR(x.z, 5.0f + 0.69f, 1e-5f);
  EXPECT_EQ(body.positions()[1], glm::vec3(50.0f));
}

TEST(PaperMode, WorkedExampleAlongADiagonalDirection) {
  DeformableBody body(exampleMesh(), paper(PaperSelection::AnyAxis));
  const float h = std::sqrt(0.5f);
  body.applyImpact({kCentre, {0.0f, -1.0f, -1.0f}, 5000.0f});  // normalised to (0, -h, -h)
  const glm::vec3 x = body.positions()[0];
  EXPECT_FLOAT_EQ(x.x, 7.0f);
  EXPECT_NEAR(x.y, 4.2f - 0.26f * h, 1e-5f);
  EXPECT_NEAR(x.z, 5.0f + 0.69f * h, 1e-5f);
}

TEST(PaperMode, WorkedExampleIsNotANeighbourUnderAllAxes) {
  DeformableBody body(exampleMesh(), paper(PaperSelection::AllAxes));
  const ImpactOutcome outcome = body.applyImpact({kCentre, {0.0f, 0.0f, -1.0f}, 5000.0f});
  EXPECT_EQ(outcome.status, ImpactStatus::NoVertices);
  EXPECT_EQ(body.positions()[0], glm::vec3(7.0f, 4.2f, 5.0f));
}

TEST(PaperMode, AllAxesDisplacementsByHand) {
  SurfaceMesh mesh;
  mesh.positions = {{0.05f, 0.10f, 0.05f},   // inside: d = (0.1-0.035, 0.4-0.07, 0.15-0.035)
                    {0.00f, 0.00f, 0.149f},  // inside, at the z edge
                    {0.10f, 0.00f, 0.00f},   // |dx| = T_x exactly: not "less than", not a neighbour
                    {0.00f, 0.00f, 0.00f}};  // the centre itself: d = T
  mesh.indices = {0, 1, 2, 0, 2, 3};
  DeformableBody body(std::move(mesh), paper(PaperSelection::AllAxes));
  const ImpactOutcome outcome = body.applyImpact({{0, 0, 0}, {0, 0, -1}, 5000.0f});
  EXPECT_EQ(outcome.verticesMoved, 3u);
  const auto p = body.positions();
  EXPECT_NEAR(p[0].z, 0.05f - 0.115f, 1e-6f);
  EXPECT_FLOAT_EQ(p[0].x, 0.05f);  // a frontal hit moves only z
  EXPECT_FLOAT_EQ(p[0].y, 0.10f);
  // The paper's step: a vertex at the edge still moves ~ (1 - k) T_z.
  EXPECT_NEAR(p[1].z, 0.149f - (0.15f - 0.149f * 0.7f), 1e-6f);
  EXPECT_GT(0.149f - p[1].z, 0.04f);
  EXPECT_EQ(p[2], glm::vec3(0.10f, 0.0f, 0.0f));
  EXPECT_NEAR(p[3].z, -0.15f, 1e-6f);
}

TEST(PaperMode, AnyAxisSelectsSlabs) {
  // Vertices far away on x and z but level with c in y are all neighbours.
  SurfaceMesh mesh;
  mesh.positions = {{-2, 0.1f, -2}, {2, 0.1f, -2}, {2, 0.1f, 2}, {5, 5, 5}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  DeformableBody body(std::move(mesh), paper(PaperSelection::AnyAxis));
  EXPECT_EQ(body.applyImpact({{0, 0, 0}, {0, 0, -1}, 5000.0f}).verticesMoved, 3u);
}

TEST(PaperMode, ImpulseBelowMinimumLeavesNoDent) {
  DeformableBody body(exampleMesh(), paper(PaperSelection::AnyAxis));
  EXPECT_EQ(body.applyImpact({kCentre, {0, 0, -1}, 100.0f}).status, ImpactStatus::BelowMinimum);
  EXPECT_EQ(body.positions()[0], glm::vec3(7.0f, 4.2f, 5.0f));
}

}  // namespace
}  // namespace crumple::warp
