// Drawing physics' crush: the map's depth, reach and direction against the settings, equality of
// the indexed and brute-force paths, purity (the same state gives the same body however reached),
// welds, bad states, repair and the edge-stretch bound.
#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>

namespace crumple::warp {
namespace {

// A car-sized ellipsoid: 1.8 m wide, 1.4 m high, 4.2 m long, ~7k vertices with seam and pole welds.
SurfaceMesh carShell() { return test::ellipsoid(60, 120, {0.9f, 0.7f, 2.1f}); }

float frontmost(std::span<const glm::vec3> positions) {
  float z = -1e9f;
  for (const glm::vec3& p : positions) z = std::max(z, p.z);
  return z;
}

TEST(Crush, TheFaceMovesInByTheCrushAndNothingMovesOutward) {
  DeformableBody body(carShell(), WarpSettings{});
  const ImpactOutcome outcome = body.applyCrush(test::frontCrush(0.6f));
  ASSERT_EQ(outcome.status, ImpactStatus::Applied);
  EXPECT_GT(outcome.verticesMoved, 0u);
  // The nose (the pole at z = 2.1) is pushed back by exactly the crush.
  EXPECT_NEAR(frontmost(body.positions()), 2.1f - 0.6f, 1e-5f);
  EXPECT_NEAR(body.maxDisplacement(), 0.6f, 0.05f);
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    EXPECT_LE(body.positions()[v].z, body.restPositions()[v].z + 1e-6f) << "vertex " << v << " moved forward";
  }
}

TEST(Crush, OnlyVerticesWithinReachMove) {
  const WarpSettings settings;
  DeformableBody body(carShell(), settings);
  constexpr float kCrush = 0.5f;
  body.applyCrush(test::frontCrush(kCrush));
  // Reach behind the face: crush + band + bandPerCrush * crush.
  const float reach = kCrush + settings.crush.band + settings.crush.bandPerCrush * kCrush;
  size_t inside = 0;
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    const glm::vec3 rest = body.restPositions()[v];
    if (2.1f - rest.z >= reach) {
      EXPECT_EQ(body.positions()[v], rest) << "vertex " << v << " is out of reach";
    } else if (body.positions()[v] != rest) {
      ++inside;
    }
  }
  EXPECT_GT(inside, 100u);
  EXPECT_GT(body.dentCentroid().z, 2.1f - reach);
}

TEST(Crush, AnOffsetCrushLeavesTheOtherHalfAlone) {
  CrushState state = test::frontCrush(0.0f);
  FaceCrush& front = state.faces[int(CrushFace::Front)];
  for (int i = kCrushSamples / 2; i < kCrushSamples; ++i) front.depth[i] = 0.5f;  // x > 0: the left half
  DeformableBody body(carShell(), WarpSettings{});
  body.applyCrush(state);
  // The front bends as a beam, back out over 0.5 m beside the crushed samples, and the profile is a
  // cubic B-spline of those (each reaches two sample spacings of 0.075 m either side of its point),
  // so the crush ends 0.5 m and two spacings below the first crushed sample's point at x = 0.0375 m.
  const float sampleSpacing = 1.8f / kCrushSamples, beamBend = 0.5f;
  bool leftMoved = false;
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    const glm::vec3 rest = body.restPositions()[v];
    if (rest.x < 0.5f * sampleSpacing - beamBend - 2.0f * sampleSpacing) {
      EXPECT_EQ(body.positions()[v], rest);
    }
    if (rest.x > 0.3f && body.positions()[v] != rest) leftMoved = true;
  }
  EXPECT_TRUE(leftMoved);
  EXPECT_GT(body.dentCentroid().x, 0.0f);
}

// A narrow hit on the front: the bumper beam bends around it, coming back out smoothly beside it
// (less and less the farther from the hit), not pushed in flat with a step at the patch's edge; it
// is nowhere deeper than the crush.
TEST(Crush, TheFrontBendsAroundANarrowHitAsABeam) {
  CrushState state = test::frontCrush(0.0f);
  FaceCrush& front = state.faces[int(CrushFace::Front)];
  for (int i = 12; i < 16; ++i) front.depth[i] = 0.4f;  // x from 0.04 to 0.26 m
  DeformableBody body(carShell(), WarpSettings{});
  body.applyCrush(state);
  // How far back the face went, by distance beside the hit, at the height of the nose.
  std::vector<float> back(8, 0.0f);  // per 0.1 m to the right of x = 0
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    const glm::vec3 rest = body.restPositions()[v];
    if (rest.z < 1.6f || std::abs(rest.y) > 0.15f || rest.x > 0.0f) continue;
    const size_t bin = size_t(std::min(7.0f, -rest.x / 0.1f));
    back[bin] = std::max(back[bin], rest.z - body.positions()[v].z);
    EXPECT_LE(rest.z - body.positions()[v].z, 0.4f + 1e-5f) << "never deeper than the crush";
  }
  for (size_t bin = 0; bin < back.size(); ++bin) std::printf("[ measured ] %.1f m beside the hit: back %.3f m\n", 0.1 * bin, back[bin]);
  EXPECT_GT(back[2], 0.1f) << "0.2-0.3 m beside the hit, past the profile's own reach, the beam still bends in";
  for (size_t bin = 1; bin < 6; ++bin) EXPECT_LT(back[bin], back[bin - 1]) << "and less the farther out, smoothly";
  EXPECT_EQ(back[7], 0.0f) << "beyond the bend, untouched";
}

TEST(Crush, HitsLowDownLeaveTheTopAlone) {
  const WarpSettings settings;
  CrushState state = test::frontCrush(0.4f);
  FaceCrush& front = state.faces[int(CrushFace::Front)];
  front.hitLow = -0.7f;
  front.hitHigh = -0.3f;
  DeformableBody body(carShell(), settings);
  body.applyCrush(state);
  const float fadeEnd = front.hitHigh + settings.crush.acrossMargin + settings.crush.acrossFalloff + settings.crush.acrossFalloffPerCrush * 0.4f;
  for (size_t v = 0; v < body.vertexCount(); ++v) {
    if (body.restPositions()[v].y > fadeEnd) {
      EXPECT_EQ(body.positions()[v], body.restPositions()[v]);
    }
  }
}

TEST(Crush, IndexedAndBruteForceAgreeBitForBit) {
  CrushState state = test::frontCrush(0.7f);
  FaceCrush& left = state.faces[int(CrushFace::Left)];
  left.spanLow = -2.1f;
  left.spanHigh = 2.1f;
  left.hitLow = -0.5f;
  left.hitHigh = 0.2f;
  for (int i = 0; i < kCrushSamples; ++i) left.depth[i] = 0.25f * std::max(0.0f, 1.0f - std::abs(i - 16.0f) / 5.0f);
  DeformableBody indexed(carShell(), WarpSettings{}), brute(carShell(), WarpSettings{});
  const ImpactOutcome a = indexed.applyCrush(state), b = brute.applyCrushBruteForce(state);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.verticesMoved, b.verticesMoved);
  for (size_t v = 0; v < indexed.vertexCount(); ++v) {
    ASSERT_EQ(indexed.positions()[v], brute.positions()[v]) << "vertex " << v;
    ASSERT_EQ(indexed.normals()[v], brute.normals()[v]) << "vertex " << v;
  }
  const std::vector<VertexRange> ra = indexed.takeDirtyRanges(), rb = brute.takeDirtyRanges();
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t i = 0; i < ra.size(); ++i) EXPECT_TRUE(ra[i].first == rb[i].first && ra[i].count == rb[i].count);
  EXPECT_EQ(indexed.maxEdgeStretch(), brute.maxEdgeStretch());
}

// Redraws after contacts that change a few samples, the hits' range or the span, as physics'
// contacts do: the indexed path leaves alone what draws the same, so after every step it must still
// match recomputing every vertex, and drawing the state on an undented body, bit for bit.
// After a redraw, a body must be exactly what recomputing every vertex gives, and what a body
// built afresh and drawn once gives: positions, normals and the ranges it reports changed.
void expectAsRecomputed(DeformableBody& indexed, DeformableBody& brute, const CrushState& state, size_t step) {
  indexed.applyCrush(state);
  brute.applyCrushBruteForce(state);
  DeformableBody direct(carShell(), WarpSettings{});
  direct.applyCrush(state);
  for (size_t v = 0; v < indexed.vertexCount(); ++v) {
    ASSERT_EQ(indexed.positions()[v], brute.positions()[v]) << "step " << step << ", vertex " << v;
    ASSERT_EQ(indexed.normals()[v], brute.normals()[v]) << "step " << step << ", vertex " << v;
    ASSERT_EQ(indexed.positions()[v], direct.positions()[v]) << "step " << step << ", vertex " << v;
  }
  const std::vector<VertexRange> ra = indexed.takeDirtyRanges(), rb = brute.takeDirtyRanges();
  ASSERT_EQ(ra.size(), rb.size()) << "step " << step;
  for (size_t i = 0; i < ra.size(); ++i)
    EXPECT_TRUE(ra[i].first == rb[i].first && ra[i].count == rb[i].count) << "step " << step;
}

void expectEveryStepAsRecomputed(CrushState& state, const std::vector<std::function<void()>>& steps) {
  DeformableBody indexed(carShell(), WarpSettings{}), brute(carShell(), WarpSettings{});
  for (size_t step = 0; step < steps.size(); ++step) {
    steps[step]();
    expectAsRecomputed(indexed, brute, state, step);
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(indexed.movedVertexCount(), 0u);
}

void patch(FaceCrush& face, int first, int last, float depth) {
  for (int i = first; i <= last; ++i) face.depth[i] = std::max(face.depth[i], depth);
}

TEST(Crush, RedrawsAfterPartialChangesMatchRecomputingEverything) {
  CrushState state;
  FaceCrush& front = state.faces[int(CrushFace::Front)];
  front.spanLow = -0.9f;
  front.spanHigh = 0.9f;
  front.hitLow = 0.1f;
  front.hitHigh = 0.3f;
  expectEveryStepAsRecomputed(state, {
      [&] { patch(front, 5, 8, 0.2f); },                 // a narrow first contact
      [&] { patch(front, 6, 7, 0.35f); },                // deeper in its middle, same hits
      [&] { front.hitLow = -0.2f; },                     // the hits reach lower, no sample changes
      [&] { patch(front, 0, 1, 0.3f); },                 // the first samples (read beyond the span too)
      [&] { patch(front, 22, 23, 0.25f); front.hitHigh = 0.5f; },  // the last ones, and higher hits
      [&] { patch(front, 12, 12, 0.6f); },               // one sample, deeper than all: a longer reach
      [&] { front.spanLow = -0.95f; },                   // the span itself
      // Shallower again (a state need not grow): what the old crush moved beyond the new reach,
      // in its strips or across, must go back.
      [&] { front.depth[12] = 0.05f; },                  // one strip's reach shrinks
      [&] { front.hitHigh = 0.2f; },                     // the hits' range, and its falloff, narrow
      [&] { patch(front, 3, 20, 0.15f); front.hitLow = 0.0f; },  // wide and shallow, hits moved once more
      [&] { front.hitLow = -0.7f; front.hitHigh = -0.6f; },      // only low hits: the top goes back
  });
}

// The other faces (their own axes and signs), two faces changed in one redraw, and spans that
// are odd: one moving at its far end, none, and one too narrow for floats.
TEST(Crush, RedrawsOfEveryFaceOfTwoAtOnceAndOfOddSpansMatchRecomputingEverything) {
  CrushState state;
  FaceCrush &rear = state.faces[int(CrushFace::Rear)], &roof = state.faces[int(CrushFace::Roof)];
  FaceCrush &left = state.faces[int(CrushFace::Left)], &right = state.faces[int(CrushFace::Right)];
  FaceCrush& front = state.faces[int(CrushFace::Front)];
  for (FaceCrush* f : {&rear, &front}) *f = {{}, -0.9f, 0.9f, 0.1f, 0.3f};  // across the width, hits by height
  for (FaceCrush* f : {&left, &right}) *f = {{}, -2.1f, 2.1f, -0.2f, 0.3f};  // along the length
  roof = {{}, -2.1f, 2.1f, -0.2f, 0.4f};                                      // along the length, hits across x
  expectEveryStepAsRecomputed(state, {
      [&] { patch(rear, 5, 8, 0.3f); },
      [&] { rear.depth[6] = 0.1f; },
      [&] { patch(roof, 10, 14, 0.25f); },
      [&] { roof.hitHigh = 0.0f; },
      [&] { patch(front, 20, 23, 0.3f); patch(left, 19, 23, 0.2f); },  // the front left corner: within reach of both
      [&] { patch(right, 2, 6, 0.2f); },
      [&] { right.spanHigh = 2.2f; },                                 // the span's far end moves
      [&] { front = {{}, -0.5f, 0.5f, -0.7f, 0.7f}; },               // narrower than the body: the end
      [&] { front.depth[0] = 0.2f; front.depth[23] = 0.3f; },         //   samples are read beyond the span
      [&] { front.spanLow = front.spanHigh = 0.5f; },                 // no span: every vertex reads sample 0
      [&] { front.depth[0] = 0.4f; },
      [&] { roof.spanLow = -1e-38f; roof.spanHigh = 1e-38f; },        // samples per metre overflow
      [&] { roof.depth[23] = 0.3f; },
      [&] { std::fill(std::begin(left.depth), std::end(left.depth), 0.0f); left.hitLow = 1.0f; left.hitHigh = -1.0f; },
  });
}

TEST(Crush, TheBodyDependsOnTheStateNotOnHowItGrew) {
  DeformableBody stepwise(carShell(), WarpSettings{}), direct(carShell(), WarpSettings{});
  for (float c : {0.1f, 0.35f, 0.2f, 0.8f}) stepwise.applyCrush(test::frontCrush(c));  // also a shallower one in between
  direct.applyCrush(test::frontCrush(0.8f));
  for (size_t v = 0; v < direct.vertexCount(); ++v) {
    ASSERT_EQ(stepwise.positions()[v], direct.positions()[v]) << "vertex " << v;
    ASSERT_EQ(stepwise.normals()[v], direct.normals()[v]) << "vertex " << v;
  }
}

// However a body's crush changed, redraw after redraw (random sample patches on every face, deeper
// and shallower, hits and spans moving, a repair now and then), it shows what a fresh body drawn
// once from the last state shows, bit for bit: an incremental redraw that leaves one vertex or
// normal behind fails here.
TEST(Crush, RandomSequencesOfRedrawsEndAsAFreshFullRedraw) {
  const SurfaceMesh shell = carShell();
  DeformableBody incremental(shell, WarpSettings{});
  uint32_t seed = 12345;
  const auto random = [&seed] {  // xorshift: the same sequence on every platform
    seed ^= seed << 13;
    seed ^= seed >> 17;
    seed ^= seed << 5;
    return float(seed % 100000u) / 100000.0f;
  };
  CrushState state;
  for (int f = 0; f < kCrushFaces; ++f) {
    const bool acrossWidth = f == int(CrushFace::Front) || f == int(CrushFace::Rear);
    state.faces[f] = {{}, acrossWidth ? -0.9f : -2.1f, acrossWidth ? 0.9f : 2.1f, 1.0f, -1.0f};
  }
  for (int step = 0; step < 60; ++step) {
    FaceCrush& face = state.faces[int(random() * kCrushFaces) % kCrushFaces];
    const int first = int(random() * kCrushSamples) % kCrushSamples;
    const int last = std::min(kCrushSamples - 1, first + int(random() * 6.0f));
    const float depth = random() < 0.8f ? 0.6f * random() : 0.0f;  // now and then shallower again
    for (int i = first; i <= last; ++i) face.depth[i] = depth;
    const float across = 1.4f * random() - 0.7f;
    face.hitLow = face.hitLow > face.hitHigh ? across : std::min(face.hitLow, across);
    face.hitHigh = std::max(face.hitHigh, across + 0.1f);
    if (random() < 0.1f) face.spanHigh += 0.05f;
    if (random() < 0.05f) {
      incremental.repair();
      continue;
    }
    ASSERT_EQ(incremental.applyCrush(state).status, ImpactStatus::Applied) << "step " << step;
  }
  incremental.applyCrush(state);  // after a repair, too
  DeformableBody fresh(shell, WarpSettings{});
  fresh.applyCrushBruteForce(state);
  ASSERT_GT(fresh.movedVertexCount(), 1000u);
  for (size_t v = 0; v < fresh.vertexCount(); ++v) {
    ASSERT_EQ(incremental.positions()[v], fresh.positions()[v]) << "vertex " << v;
    ASSERT_EQ(incremental.normals()[v], fresh.normals()[v]) << "vertex " << v;
  }
}

// A crash deepens a crush by a few centimetres a frame, on two faces that meet at a corner (the
// groups there are reached from both), with a repair half way: every redraw recomputes only what
// the change can move, so any vertex it wrongly leaves alone would stay behind. The body must end
// bit for bit as one drawn once from the last state, and what a renderer holds (a copy updated
// only through the dirty ranges) as the body.
TEST(Crush, GrowingByCentimetresEndsAsAFreshRedrawAndTheDirtyRangesCarryEveryChange) {
  const SurfaceMesh shell = carShell();
  DeformableBody incremental(shell, WarpSettings{});
  std::vector<glm::vec3> shownPositions(incremental.positions().begin(), incremental.positions().end());
  std::vector<glm::vec3> shownNormals(incremental.normals().begin(), incremental.normals().end());
  CrushState state;
  FaceCrush &front = state.faces[int(CrushFace::Front)], &left = state.faces[int(CrushFace::Left)];
  front = {{}, -0.9f, 0.9f, -0.1f, 0.1f};
  left = {{}, -2.1f, 2.1f, -0.2f, 0.0f};
  for (int step = 0; step < 40; ++step) {
    if (step == 20) {
      incremental.repair();
      state = {};
      front = {{}, -0.9f, 0.9f, -0.1f, 0.1f};
      left = {{}, -2.1f, 2.1f, -0.2f, 0.0f};
    }
    const int grown = step % 20;
    // The front's left corner (+x, the last samples) and the left side's front (+z, its last
    // samples) deepen by 2 and 1.5 cm a frame; the patch widens and the hits grow every few frames.
    patch(front, std::max(0, 18 - grown / 2), kCrushSamples - 1, 0.02f * float(grown + 1));
    patch(left, std::max(0, 20 - grown / 3), kCrushSamples - 1, 0.015f * float(grown + 1));
    if (grown % 4 == 3) front.hitLow -= 0.05f, left.hitHigh += 0.04f;
    ASSERT_EQ(incremental.applyCrush(state).status, ImpactStatus::Applied) << "step " << step;
    for (const VertexRange& r : incremental.takeDirtyRanges()) {
      std::copy_n(incremental.positions().begin() + r.first, r.count, shownPositions.begin() + r.first);
      std::copy_n(incremental.normals().begin() + r.first, r.count, shownNormals.begin() + r.first);
    }
  }
  DeformableBody fresh(shell, WarpSettings{}), recomputed(shell, WarpSettings{});
  fresh.applyCrush(state);
  recomputed.applyCrushBruteForce(state);
  ASSERT_GT(fresh.movedVertexCount(), 500u);
  const size_t bytes = fresh.vertexCount() * sizeof(glm::vec3);
  for (const DeformableBody* other : {&fresh, &recomputed}) {
    EXPECT_EQ(std::memcmp(incremental.positions().data(), other->positions().data(), bytes), 0);
    EXPECT_EQ(std::memcmp(incremental.normals().data(), other->normals().data(), bytes), 0);
  }
  EXPECT_EQ(std::memcmp(shownPositions.data(), incremental.positions().data(), bytes), 0);
  EXPECT_EQ(std::memcmp(shownNormals.data(), incremental.normals().data(), bytes), 0);
}

// Cars of one model share a body built once and copied: a copy must draw and dent exactly as a
// body built from the mesh, and apart from its original.
TEST(Crush, ACopyDrawsAsABodyBuiltFromTheMeshAndApartFromItsOriginal) {
  DeformableBody original(carShell(), WarpSettings{});
  DeformableBody copy(original);
  DeformableBody built(carShell(), WarpSettings{});
  copy.applyCrush(test::frontCrush(0.5f));
  built.applyCrush(test::frontCrush(0.5f));
  ASSERT_EQ(copy.movedVertexCount(), built.movedVertexCount());
  EXPECT_GT(copy.movedVertexCount(), 0u);
  for (size_t v = 0; v < copy.vertexCount(); ++v) {
    ASSERT_EQ(copy.positions()[v], built.positions()[v]) << "vertex " << v;
    ASSERT_EQ(copy.normals()[v], built.normals()[v]) << "vertex " << v;
    ASSERT_EQ(original.positions()[v], original.restPositions()[v]) << "the original moved with its copy, vertex " << v;
  }
  // A copy of a dented body carries its dents, and what is done to it stays with it.
  DeformableBody dentedCopy(copy);
  DeformableBody dentedBuilt(carShell(), WarpSettings{});
  dentedBuilt.applyCrush(test::frontCrush(0.5f));
  ASSERT_GT(dentedCopy.applyCrush(test::frontCrush(0.8f)).verticesMoved, 0u);
  dentedBuilt.applyCrush(test::frontCrush(0.8f));
  for (size_t v = 0; v < copy.vertexCount(); ++v) {
    ASSERT_EQ(dentedCopy.positions()[v], dentedBuilt.positions()[v]) << "vertex " << v;
    ASSERT_EQ(copy.positions()[v], built.positions()[v]) << "the copied body changed, vertex " << v;
  }
}

TEST(Crush, WeldedDuplicatesMoveTogether) {
  DeformableBody body(carShell(), WarpSettings{});
  body.applyCrush(test::frontCrush(0.9f));
  const std::span<const glm::vec3> rest = body.restPositions(), now = body.positions();
  size_t pairs = 0;
  for (size_t a = 0; a < body.vertexCount(); ++a)
    for (size_t b = a + 1; b < std::min(body.vertexCount(), a + 130); ++b)
      if (rest[a] == rest[b]) {
        ++pairs;
        ASSERT_EQ(now[a], now[b]) << a << " and " << b;
      }
  EXPECT_GT(pairs, 50u);
}

TEST(Crush, FoldsStayWithinTheStretchBound) {
  DeformableBody body(carShell(), WarpSettings{});
  EXPECT_EQ(body.maxEdgeStretch(), 1.0f);
  body.applyCrush(test::frontCrush(1.1f));
  EXPECT_GT(body.maxEdgeStretch(), 1.0f) << "folds lengthen some edges";
  EXPECT_LE(body.maxEdgeStretch(), 3.0f);
  EXPECT_EQ(DeformableBody(carShell(), WarpSettings{}).maxAreaStretch(), 1.0f);
  std::printf("[ measured ] front crush 1.1 m: edge stretch %.3f, area stretch %.3f\n", body.maxEdgeStretch(), body.maxAreaStretch());
  EXPECT_GT(body.maxAreaStretch(), 1.0f) << "folds stretch some triangles";
  EXPECT_LE(body.maxAreaStretch(), 3.0f);
}

TEST(Crush, BadStatesAreRejectedAndLeaveTheBodyAlone) {
  DeformableBody body(carShell(), WarpSettings{});
  CrushState nan = test::frontCrush(0.3f), negative = test::frontCrush(0.3f), span = test::frontCrush(0.3f);
  nan.faces[0].depth[3] = std::numeric_limits<float>::quiet_NaN();
  negative.faces[2].depth[0] = -0.1f;
  span.faces[1].spanHigh = std::numeric_limits<float>::infinity();
  for (const CrushState& bad : {nan, negative, span}) EXPECT_EQ(body.applyCrush(bad).status, ImpactStatus::Rejected);
  EXPECT_EQ(body.rejectedImpacts(), 3u);
  EXPECT_EQ(body.movedVertexCount(), 0u);
  EXPECT_TRUE(body.takeDirtyRanges().empty());
}

TEST(Crush, RepairRestoresAndTheSameStateDrawsAgain) {
  DeformableBody body(carShell(), WarpSettings{});
  body.applyCrush(test::frontCrush(0.5f));
  const std::vector<glm::vec3> crushed(body.positions().begin(), body.positions().end());
  body.repair();
  for (size_t v = 0; v < body.vertexCount(); ++v) ASSERT_EQ(body.positions()[v], body.restPositions()[v]);
  EXPECT_EQ(body.maxEdgeStretch(), 1.0f);
  body.applyCrush(test::frontCrush(0.5f));
  for (size_t v = 0; v < body.vertexCount(); ++v) ASSERT_EQ(body.positions()[v], crushed[v]);
}

}  // namespace
}  // namespace crumple::warp
