#pragma once
// Run time of reach by interpolation (paper section 3): a target point for a
// skeleton site (the right hand) -> grid cell + coefficients (grid.h) ->
// pyramid interpolation of the 8 corner poses (pyramid.h) -> full-body pose.
//
// Library split: this header belongs to interpose::reach, the run-time
// library. It includes only motion-core headers and never a builder header
// (reach_builder.h, synthetic_actor.h live in interpose::reach_builder, which
// depends on this library, never the other way round). All data it reads is
// immutable runtime data (a motion::MotionGrid, usually inside a
// motion::Database) built offline.
//
// Hot path: ReachJob::Run and NearestExampleJob::Run never allocate; every
// output goes to caller-provided buffers.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/motion/grid.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/skeleton.h"
#include "interpose/motion/status.h"

namespace interpose::reach {

using motion::Vec3;

// Binding of one reach MotionGrid to its skeleton, resolved once so queries do
// no name lookups. Non-owning: skeleton and grid must outlive the space.
// Requirements checked by Create (message names the grid and what is wrong):
// kind kStaticPose, sample_count 1, a 3-dimensional grid, parameter_site names
// a site of the skeleton, poses.size() == node_count * pose_float_count.
struct ReachSpace {
  const motion::Skeleton* skeleton = nullptr;
  const motion::MotionGrid* grid = nullptr;
  std::size_t site_segment = 0;  // segment carrying parameter_site
  Vec3 site_offset{0.0f};        // site offset in that segment's frame, metres
  std::size_t floats_per_pose = 0;

  static std::optional<ReachSpace> Create(const motion::Skeleton& skeleton, const motion::MotionGrid& grid,
                                          std::string* error);

  motion::PoseConstView node_pose(std::uint32_t node) const {
    return {grid->poses.data() + static_cast<std::size_t>(node) * floats_per_pose, skeleton->segment_count()};
  }
  // World position of the parameter site in a pose (forward kinematics).
  Vec3 site_position(motion::PoseConstView pose) const {
    return motion::transform_point(pose, site_segment, site_offset);
  }
  // The grid's parameter box, metres: [lower, upper] per dimension.
  Vec3 lower() const;
  Vec3 upper() const;
};

// What a query did. Error figures are measured on the returned pose by
// forward kinematics against the *requested* target (so a clamped target shows
// its real miss distance).
struct ReachOutcome {
  std::uint32_t outside_mask = 0;  // bit d set: target coordinate d was outside the grid and clamped
  bool clamped() const { return outside_mask != 0; }
  std::uint32_t iterations = 0;    // corrections applied (0 for a direct query)
  bool converged = false;          // hand_error_m <= the job's tolerance_m (direct queries too)
  float hand_error_m = 0.0f;       // |site(pose) - target|, metres
  Vec3 hand{0.0f};                 // site(pose), metres
};

// Static reach query.
//  - Direct (max_iterations == 0): the paper's eq. 3 coefficients, one pyramid.
//  - Limb-length enforcement (enforce_limb_lengths): motion::LimbLengthJob on
//    the result, so every line link has its exact length.
//  - Iterative accuracy (max_iterations > 0): the query point q is corrected
//    by the forward-kinematics residual r = site(pose(q)) - target with
//    Newton steps q <- clamp(q - J^-1 r) until |r| <= tolerance_m or
//    max_iterations corrections were made. J starts as the grid's own Jacobian
//    d site / d q, the identity (the builder puts every node's site on its
//    coordinate), and gets Broyden's rank-one secant update after each step
//    (kept only while det J stays in (0.5, 2)). Inside a cell the residual is
//    a small fraction of the spacing, so 1-2 steps usually suffice. When limb
//    lengths are enforced the residual is measured after enforcement, so the
//    returned pose is the one refined. The query point stays in the grid box:
//    outside the grid the residual cannot vanish and the loop stops at its
//    bound with converged == false; so can targets within about a millimetre
//    of a grid face whose correction would need a point just outside the box.
struct ReachJob {
  const ReachSpace* space = nullptr;
  Vec3 target{0.0f};              // metres, world frame of the figure
  bool enforce_limb_lengths = false;
  std::uint32_t max_iterations = 0;  // 0 = direct; at most kMaxIterations
  float tolerance_m = 1e-4f;      // > 0; used for `converged` and to stop refinement
  motion::PoseView output;        // skeleton->segment_count() segments, caller-owned
  ReachOutcome* outcome = nullptr;  // optional

  static constexpr std::uint32_t kMaxIterations = 64;

  // Structural checks: space bound, output sized for the skeleton, finite
  // target, tolerance > 0, max_iterations <= kMaxIterations.
  motion::JobStatus Validate() const;
  motion::JobStatus Run() const;
};

// Nearest-example mode (paper section 7: the spatial ordering is useful even
// without interpolation): the reach grid's cells are a direct index into the
// stored examples, so a query returns the captured example whose site
// position is nearest to the target, exactly as captured.
//
// The examples are a MotionGrid too (kind kStaticPose, a 1-D grid over the
// example index: origin 0, spacing 1, one node per example; name
// "reach_examples" by convention) so they travel in the same Database.
// Create precomputes, per reach-grid cell, the examples that can be nearest to
// any point of the cell: with d0 the smallest distance from a cell corner to
// its nearest example and D the cell diagonal, every point of the cell has an
// example within d0 + D, so only examples within d0 + D of the cell box are
// candidates. The query scans that (short) list, so the answer is the exact
// nearest example for targets inside the grid (targets outside are clamped
// onto the grid box first and flagged).
class ExampleIndex {
 public:
  // `examples` must be a 1-D kStaticPose grid of the same skeleton with at
  // least one example; `reach` is the space whose grid is used as the index.
  static std::optional<ExampleIndex> Create(const ReachSpace& reach, const motion::MotionGrid& examples,
                                            std::string* error);

  std::size_t example_count() const { return example_sites_.size(); }
  Vec3 example_site(std::uint32_t example) const { return example_sites_[example]; }
  motion::PoseConstView example_pose(std::uint32_t example) const {
    return {examples_->poses.data() + static_cast<std::size_t>(example) * reach_.floats_per_pose,
            reach_.skeleton->segment_count()};
  }
  const ReachSpace& reach() const { return reach_; }
  // Candidates of one reach-grid cell (cell index = flat index of its corner 0).
  std::span<const std::uint32_t> cell_candidates(std::uint32_t base_node) const;
  std::size_t candidate_total() const { return candidates_.size(); }

 private:
  ExampleIndex() = default;
  ReachSpace reach_;
  const motion::MotionGrid* examples_ = nullptr;
  std::vector<Vec3> example_sites_;
  std::vector<std::uint32_t> cell_begin_;  // per node (cells indexed by base node), size node_count + 1
  std::vector<std::uint32_t> candidates_;
};

struct NearestExampleJob {
  const ExampleIndex* index = nullptr;
  Vec3 target{0.0f};
  motion::PoseView output;          // caller-owned; receives a copy of the example pose
  std::uint32_t* example = nullptr;  // optional: index of the chosen example
  ReachOutcome* outcome = nullptr;   // optional; iterations 0, converged false (no tolerance applies)

  motion::JobStatus Validate() const;
  motion::JobStatus Run() const;
};

// Largest relative line-link length error of a pose, max over line segments of
// |length - rest length| / rest length (0 for a pose that obeys its skeleton).
float max_relative_limb_length_error(const motion::Skeleton& skeleton, motion::PoseConstView pose);

}  // namespace interpose::reach
