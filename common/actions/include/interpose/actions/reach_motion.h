#pragma once
// Run time of reach motions (paper sections 4-5, Fig. 5b): the whole motion
// rest -> reach -> return for any target, from a kFinite reach-motion grid
// (built offline by reach_motion_builder.h; 3-D over the hand position at the
// key instant, per-node durations and key times).
//
// Synthesis. For a query point q the interpolation window (synthesis::
// MotionWindow: corners, pyramid weights, interpolated duration and key time)
// is computed once; every sample is interpolated with it (synthesis::
// MotionFrameJob: final time scaling to any instant or frame rate), then, when
// enforce_limb_lengths is set, motion::LimbLengthJob gives every line link its
// exact length.
//
// Iterative accuracy at the key instant (ReachMotionPlanJob). q starts at the
// target; the key-instant pose (key_time x duration of the window at q,
// limbs enforced) is synthesized, its hand residual r = hand - target
// measured by forward kinematics, and q corrected by Broyden steps q <-
// clamp(q - J^-1 r) (J from the identity: nodes sit on their coordinates;
// rank-one secant updates kept while det J stays in (0.5, 2)) until |r| <=
// tolerance_m or max_iterations corrections. The window of the final q is
// the plan: the whole motion uses it. Targets outside the grid are clamped to
// the grid box (outside_mask) and the residual then cannot vanish.
//
// Key-residual correction (options.correct_key_residual, on by default). On
// the grid's faces the query cannot follow the target out of the box: between
// nodes the interpolated hand bulges off the face (the forearm's slerped
// orientation swings the hand on an arc about the lerped elbow; measured on
// the default grid: up to 34 mm in front of the near face z = 0.25 m, 17 mm
// below the top face y = 1.45 m), the query that would cancel it lies
// outside the grid, and the clamped refinement stalls there. Worst error over
// a face-inclusive sweep: 37 mm with limb lengths enforced, 33 mm without, so
// the cause is the interpolation plus the clamp, not the enforcement; a
// larger grid would only move the faces. Interior targets converge to 0.01
// mm. What the refinement leaves is removed from the arm by a two-link
// correction of the site segment (a line link, e.g. the forearm hanging from
// the shoulder point by the upper arm): the elbow bends so that |hand -
// shoulder| = |target - shoulder|, then the whole arm swings about the
// shoulder onto the target (both rigid rotations: limb lengths stay exact).
// Both rotations are stored in the frame of the arm's parent (the chest) and
// applied to every frame scaled by the weight w(t): a minimum-jerk rise
// 10 s^3 - 15 s^4 + 6 s^5 from 0 at t = 0 to 1 at the key instant and the same
// fall to 0 at the end (w = 0 leaves the frame untouched, so the motion
// still starts and ends at rest). The target of the correction is the
// target clamped to the grid box; it runs only when the refinement did not
// converge. Sweep of the whole box including its faces
// (tests/common/actions/reach_motion_test.cpp): worst key-instant error
// below 0.01 mm with the correction.
//
// Determinism: IEEE add/sub/mul/div/sqrt only, FP contraction off
// project-wide, no libm transcendental in any job, so a networked client
// reproduces a plan and every frame bit for bit from (database, target,
// options, time). Jobs own nothing, never allocate, and write only their
// outputs (plain data: a plan is trivially copyable).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "interpose/motion/database.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/status.h"
#include "interpose/synthesis/motion_window.h"

namespace interpose::actions {

using motion::JobStatus;
using motion::Quat;
using motion::Vec3;

// A reach-motion grid bound to its database, resolved once. Non-owning: the
// database must outlive the space. Create checks (message names the grid):
// the grid exists, kind kFinite, 3 dimensions, key_times present (one per
// node), parameter_site a site of the skeleton.
struct ReachMotionSpace {
  const motion::Database* database = nullptr;
  std::size_t grid_index = 0;
  const motion::MotionGrid* grid = nullptr;
  std::size_t site_segment = 0;
  Vec3 site_offset{0.0f};

  static std::optional<ReachMotionSpace> Create(const motion::Database& database, std::string_view grid_name,
                                                std::string* error);
  std::size_t segment_count() const { return database->skeleton().segment_count(); }
  Vec3 site_position(motion::PoseConstView pose) const { return motion::transform_point(pose, site_segment, site_offset); }
  Vec3 lower() const;  // grid box, metres
  Vec3 upper() const;
};

struct ReachMotionOptions {
  bool enforce_limb_lengths = true;
  std::uint32_t max_iterations = 8;  // 0 = direct (eq. 3 coefficients at the target); <= kMaxIterations
  float tolerance_m = 1e-5f;         // > 0
  bool correct_key_residual = true;  // two-link arm correction of what the refinement leaves (see above)
  static constexpr std::uint32_t kMaxIterations = 64;
};

// The synthesized motion's parameters: plain data.
struct ReachMotionPlan {
  synthesis::MotionWindow window;  // at the refined query point (points into the database)
  const motion::Skeleton* skeleton = nullptr;  // the database's, for limb lengths
  bool enforce_limb_lengths = true;
  Vec3 target{0.0f};
  Vec3 query{0.0f};               // refined grid query point, metres
  double duration_seconds = 0.0;  // interpolated duration
  double key_seconds = 0.0;       // key instant: interpolated key time x duration
  std::uint32_t outside_mask = 0;  // target coordinates outside the grid (clamped)
  std::uint32_t iterations = 0;
  bool converged = false;          // key_error_m <= tolerance
  float direct_error_m = 0.0f;     // key-instant hand error before any correction
  float key_error_m = 0.0f;        // key-instant hand error of the plan
  Vec3 key_hand{0.0f};
  // Key-residual correction (see above): rotations in the arm parent's frame,
  // identity when not applied. refined_error_m: the residual it removed.
  bool corrected = false;
  std::size_t arm_segment = 0;  // the site segment (its descendants move with it)
  Quat correction_bend{1.0f, 0.0f, 0.0f, 0.0f};   // about the elbow (the arm segment's origin)
  Quat correction_swing{1.0f, 0.0f, 0.0f, 0.0f};  // about the shoulder point (the line's attach point)
  float refined_error_m = 0.0f;  // key-instant error after the refinement, before the correction

  bool valid() const { return window.valid() && skeleton != nullptr; }
};

// Computes a plan. key_pose receives the plan's key-instant pose.
struct ReachMotionPlanJob {
  const ReachMotionSpace* space = nullptr;
  Vec3 target{0.0f};
  ReachMotionOptions options;
  motion::PoseView key_pose;  // caller-owned, space->segment_count() segments
  ReachMotionPlan* plan = nullptr;

  // Fails on: unbound space, null plan, null / wrongly sized key_pose,
  // non-finite target, tolerance not finite and > 0, max_iterations above
  // kMaxIterations. On failure *plan is left invalid.
  JobStatus Validate() const;
  JobStatus Run() const;
};

// The pose at t seconds (clamped to [0, duration]: before the start the rest
// pose, after the end the rest pose again).
struct ReachMotionFrameJob {
  const ReachMotionPlan* plan = nullptr;
  double t_seconds = 0.0;  // finite
  motion::PoseView output;

  JobStatus Validate() const;  // null / invalid plan, non-finite time, bad output
  JobStatus Run() const;
};

// Number of frames of the whole plan at a frame rate (synthesis::
// finite_motion_frame_count: the last frame is the last instant not past the end).
std::size_t reach_motion_frame_count(const ReachMotionPlan& plan, double frame_rate_hz);

// The whole motion at frame_rate_hz: frame k is the pose at k / frame_rate_hz,
// at output[k * pose_float_count(segments) ...]. Bit-identical to
// ReachMotionFrameJob at those times.
struct ReachMotionClipJob {
  const ReachMotionPlan* plan = nullptr;
  double frame_rate_hz = 0.0;   // finite, > 0
  std::size_t frame_count = 0;  // >= 1
  std::span<float> output;

  JobStatus Validate() const;  // plus rate, count, output size
  JobStatus Run() const;
};

// Stateless: plan + frame in one call, a pure function of (database, target,
// options, t). Costs the plan's iterations every call; cache a plan for
// playback.
struct ReachMotionJob {
  const ReachMotionSpace* space = nullptr;
  Vec3 target{0.0f};
  ReachMotionOptions options;
  double t_seconds = 0.0;
  motion::PoseView output;          // the pose at t
  motion::PoseView scratch;         // caller-owned pose buffer (the key pose is computed there)
  ReachMotionPlan* plan = nullptr;  // optional: receives the plan

  JobStatus Validate() const;
  JobStatus Run() const;
};

}  // namespace interpose::actions
