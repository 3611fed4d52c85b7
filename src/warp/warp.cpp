// DeformableBody: the shared core (core.hpp) with the two ways of moving it on top, the crush
// drawer that the game runs (crush.hpp) and the paper's dent (paper.hpp).
#include "crumple/warp/warp.hpp"

#include "core.hpp"
#include "crush.hpp"
#include "paper.hpp"

#include <stdexcept>

namespace crumple::warp {

namespace {

const WarpSettings& checked(const WarpSettings& s) {
  if (std::string reason = validate(s); !reason.empty()) throw std::invalid_argument(reason);
  return s;
}

}  // namespace

struct DeformableBody::Impl {
  WarpSettings settings;
  detail::BodyCore core;
  detail::CrushDrawer crush;
  detail::PaperDent paper;

  Impl(SurfaceMesh&& mesh, const WarpSettings& s)
      : settings(checked(s)), core(std::move(mesh)), crush(core, s.crush), paper(core, s) {}
};

DeformableBody::DeformableBody(SurfaceMesh mesh, const WarpSettings& settings)
    : impl_(std::make_unique<Impl>(std::move(mesh), settings)) {}
DeformableBody::DeformableBody(const DeformableBody& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
DeformableBody::~DeformableBody() = default;
DeformableBody::DeformableBody(DeformableBody&&) noexcept = default;
DeformableBody& DeformableBody::operator=(DeformableBody&&) noexcept = default;

ImpactOutcome DeformableBody::applyImpact(const Impact& impact) { return impl_->paper.apply(impl_->core, impact); }
ImpactOutcome DeformableBody::applyImpactBruteForce(const Impact& impact) {
  return impl_->paper.applyEveryVertex(impl_->core, impact);
}
ImpactOutcome DeformableBody::applyCrush(const CrushState& state) { return impl_->crush.draw<false>(impl_->core, state); }
ImpactOutcome DeformableBody::applyCrushBruteForce(const CrushState& state) {
  return impl_->crush.draw<true>(impl_->core, state);
}

void DeformableBody::repair() {
  impl_->core.repair();
  impl_->crush.reset();
}

std::vector<VertexRange> DeformableBody::takeDirtyRanges() { return impl_->core.dirty.take(kDirtyRangeMaxGap); }

const WarpSettings& DeformableBody::settings() const { return impl_->settings; }
std::span<const glm::vec3> DeformableBody::positions() const { return impl_->core.vertexPositions(); }
std::span<const glm::vec3> DeformableBody::normals() const { return impl_->core.normals; }
std::span<const glm::vec3> DeformableBody::restPositions() const {
  return {impl_->core.restPositions.data(), impl_->core.vertexCount};
}
std::span<const uint32_t> DeformableBody::indices() const { return impl_->core.indices; }
size_t DeformableBody::vertexCount() const { return impl_->core.vertexCount; }
Bounds DeformableBody::bounds() const { return impl_->core.bounds; }
uint32_t DeformableBody::rejectedImpacts() const { return impl_->core.rejected; }
float DeformableBody::maxDisplacement() const { return impl_->core.maxDisplacement(); }
glm::vec3 DeformableBody::dentCentroid() const { return impl_->core.dentCentroid(); }
uint32_t DeformableBody::movedVertexCount() const { return impl_->core.movedVertexCount(); }
float DeformableBody::maxEdgeStretch() const { return impl_->core.maxEdgeStretch(); }
float DeformableBody::maxAreaStretch() const { return impl_->core.maxAreaStretch(); }

}  // namespace crumple::warp
