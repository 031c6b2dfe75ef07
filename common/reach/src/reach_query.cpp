#include "interpose/reach/reach_query.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "interpose/motion/kinematics.h"
#include "interpose/motion/pyramid.h"

namespace interpose::reach {

using motion::JobStatus;

std::optional<ReachSpace> ReachSpace::Create(const motion::Skeleton& skeleton, const motion::MotionGrid& grid,
                                             std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<ReachSpace> {
    if (error) *error = "reach grid '" + grid.name + "': " + why;
    return std::nullopt;
  };
  if (grid.kind != motion::MotionKind::kStaticPose || grid.sample_count != 1)
    return fail("must hold static poses (kind kStaticPose, one sample per node)");
  if (grid.grid.dimensions() != 3)
    return fail("must be 3-dimensional (site x, y, z), has " + std::to_string(grid.grid.dimensions()) + " dimensions");
  const auto site = skeleton.find_site(grid.parameter_site);
  if (!site) return fail("parameter_site '" + grid.parameter_site + "' is not a site of the skeleton");
  ReachSpace space;
  space.skeleton = &skeleton;
  space.grid = &grid;
  space.site_segment = static_cast<std::size_t>(skeleton.sites()[*site].segment);
  space.site_offset = skeleton.sites()[*site].offset;
  space.floats_per_pose = motion::pose_float_count(skeleton.segment_count());
  if (grid.poses.size() != static_cast<std::size_t>(grid.grid.node_count()) * space.floats_per_pose)
    return fail("pose array has " + std::to_string(grid.poses.size()) + " floats, expected node_count * " +
                std::to_string(space.floats_per_pose));
  return space;
}

Vec3 ReachSpace::lower() const {
  return {grid->grid.axis(0).origin, grid->grid.axis(1).origin, grid->grid.axis(2).origin};
}
Vec3 ReachSpace::upper() const {
  return {grid->grid.axis(0).last(), grid->grid.axis(1).last(), grid->grid.axis(2).last()};
}

namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// One direct interpolation at q (q is clamped by Locate). Allocation-free.
JobStatus interpolate_at(const ReachSpace& space, const Vec3& q, motion::PoseView output,
                         std::uint32_t* outside_mask) {
  const std::array<float, 3> point{q.x, q.y, q.z};
  motion::GridLocation location;
  if (JobStatus s = space.grid->grid.Locate(point, &location); !s) return s;
  if (outside_mask) *outside_mask = location.outside_mask;
  std::array<motion::PoseConstView, 8> corners;
  for (std::uint32_t c = 0; c < 8; ++c) corners[c] = space.node_pose(location.corner_nodes[c]);
  motion::PyramidWeights weights;
  if (JobStatus s = motion::PyramidWeights::Compute(location.coefficients(), &weights); !s) return s;
  const motion::PyramidJob pyramid{corners, &weights, output};
  return pyramid.Run();
}

}  // namespace

JobStatus ReachJob::Validate() const {
  if (space == nullptr || space->skeleton == nullptr || space->grid == nullptr)
    return JobStatus::Fail("ReachJob: space is not bound (use ReachSpace::Create)");
  if (output.data == nullptr) return JobStatus::Fail("ReachJob: output data is null");
  if (output.segment_count != space->skeleton->segment_count())
    return JobStatus::Fail("ReachJob: output segment count differs from the skeleton's");
  if (!finite(target)) return JobStatus::Fail("ReachJob: target is not finite");
  if (!(tolerance_m > 0.0f) || !std::isfinite(tolerance_m))
    return JobStatus::Fail("ReachJob: tolerance_m must be finite and > 0");
  if (max_iterations > kMaxIterations) return JobStatus::Fail("ReachJob: max_iterations above kMaxIterations");
  return JobStatus::Ok();
}

JobStatus ReachJob::Run() const {
  if (JobStatus s = Validate(); !s) return s;
  const Vec3 lo = space->lower();
  const Vec3 hi = space->upper();
  Vec3 query = target;
  std::uint32_t outside = 0;
  std::uint32_t iterations = 0;
  Vec3 hand{0.0f};
  float error = 0.0f;
  // Broyden's method: the Jacobian d site / d query starts as the grid's
  // (identity: nodes sit on their coordinates) and takes a rank-one secant
  // update after every step, so curvature inside a cell is learnt on the way.
  glm::mat3 jacobian(1.0f);
  Vec3 previous_query{0.0f}, previous_residual{0.0f};
  for (;;) {
    std::uint32_t mask = 0;
    if (JobStatus s = interpolate_at(*space, query, output, &mask); !s) return s;
    if (iterations == 0) outside = mask;
    if (enforce_limb_lengths) {
      const motion::LimbLengthJob limbs{space->skeleton, output};
      if (JobStatus s = limbs.Run(); !s) return s;
    }
    hand = space->site_position(output);
    const Vec3 residual = hand - target;
    error = glm::length(residual);
    if (error <= tolerance_m || iterations >= max_iterations) break;
    if (iterations > 0) {
      const Vec3 dq = query - previous_query;
      const float dq2 = glm::dot(dq, dq);
      if (dq2 > 0.0f) {
        const glm::mat3 updated = jacobian + glm::outerProduct((residual - previous_residual) - jacobian * dq, dq) / dq2;
        // Keep the update only while it stays well conditioned (near identity).
        const float det = glm::determinant(updated);
        if (det > 0.5f && det < 2.0f) jacobian = updated;
      }
    }
    previous_query = query;
    previous_residual = residual;
    query = glm::clamp(query - glm::inverse(jacobian) * residual, lo, hi);
    ++iterations;
  }
  if (outcome) {
    outcome->outside_mask = outside;
    outcome->iterations = iterations;
    outcome->converged = error <= tolerance_m;
    outcome->hand_error_m = error;
    outcome->hand = hand;
  }
  return JobStatus::Ok();
}

float max_relative_limb_length_error(const motion::Skeleton& skeleton, motion::PoseConstView pose) {
  float worst = 0.0f;
  for (std::size_t i = 1; i < skeleton.segment_count(); ++i) {
    const motion::SegmentDef& segment = skeleton.segment(i);
    if (segment.link != motion::LinkKind::kLine) continue;
    const auto parent = static_cast<std::size_t>(segment.parent);
    const Vec3 attach_world = motion::transform_point(pose, parent, segment.attach);
    const float length = glm::length(pose.position(i) - attach_world);
    worst = std::max(worst, std::fabs(length - segment.length) / segment.length);
  }
  return worst;
}

}  // namespace interpose::reach
