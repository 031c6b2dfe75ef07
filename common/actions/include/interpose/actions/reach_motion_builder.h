#pragma once
// Offline pre-processing of reach motions (paper sections 4-5, Fig. 5a).
// Library interpose::actions_builder; run-time code never includes it.
//
// The reach-motion actor. The tracker figure (motion/tracker_figure.h; metres,
// y up, x to the figure's left, z forward) stands at rest with its arms at its
// sides (rest_pose()), reaches with the RIGHT hand to a goal, holds the goal
// briefly and returns to rest:
//  - key pose: reach::reach_pose(goal, noise), the synthetic capture actor's
//    posture rules and analytic arm solve (reach/synthetic_actor.h), with a
//    seeded PostureNoise per reach;
//  - in between: every segment's parent-relative rotation is slerped and its
//    translation lerped from rest to the key pose (motion/kinematics.h
//    to_local / to_absolute) with a minimum-jerk profile s(t) = 10 t^3 -
//    15 t^4 + 6 t^5 (zero velocity and acceleration at both ends: natural
//    ease-in / ease-out), then limb lengths are enforced, so every frame obeys
//    the skeleton;
//  - timing, Fitts-like: reach time a + b log2(1 + D / W) with D the distance
//    from the rest hand to the goal (a = 0.35 s, b = 0.18 s, W = 0.05 m); hold
//    hold_seconds; return 0.9 x the reach time; each of the three times is
//    scaled by 1 + u duration_variation, u uniform in [-1, 1] (seeded), and
//    the whole take is stretched to a whole number of frames at
//    frame_rate_hz. Every reach therefore has its own natural duration and
//    frame count.
//  - key instant: the middle of the hold (the hand is on the goal for the
//    whole hold, so the middle is the instant most robust to the small
//    differences in normalized timing between the corners of a window).
// Goals are chosen exactly on the grid nodes, so no spatial resampling is
// used (as in the paper); the node coordinate is checked against the
// measured key-pose hand position (forward kinematics of the "right_hand"
// site at the key instant of the recorded clip, frame-interpolated) and a
// reach that misses its node by more than node_tolerance_m is rejected.
//
// The builder: each example motion is resampled to the longest example's
// frame count with a uniform time scaling (motions::resample_uniform), its
// duration stored; the normalized key time of each node goes to
// MotionGrid::key_times. Result: a motion::MotionGrid of kind kFinite,
// parameter_site "right_hand", 3-D grid over the key-pose hand position
// (names hand_x_m, hand_y_m, hand_z_m).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/motion/grid.h"
#include "interpose/motion/pose.h"
#include "interpose/motions/clip.h"
#include "interpose/reach/synthetic_actor.h"

namespace interpose::actions {

// Standing at rest, arms hanging: the tracker figure's rest pose (identity
// local rotations, rest translations) with the hips 0.95 m above the floor
// (ankles at y = 0.05, where the synthetic actor plants them).
motion::Pose rest_pose();
// The right-hand site of a tracker-figure pose (forward kinematics).
motion::Vec3 right_hand(motion::PoseConstView pose);

struct ReachTiming {
  double reach_seconds = 0.8;   // rest -> goal, > 0
  double hold_seconds = 0.25;   // at the goal, >= 0
  double return_seconds = 0.7;  // goal -> rest, > 0
};

// Fitts-like natural timing for a goal (no variation).
ReachTiming natural_timing(const motion::Vec3& goal, double hold_seconds = 0.25);

// One recorded reach.
struct RecordedReach {
  motions::Clip clip;         // frame k at k / frame_rate_hz; first and last frames are the rest pose
  motion::Vec3 goal{0.0f};    // requested
  double key_seconds = 0.0;   // key instant (middle of the hold), seconds into the clip
  motion::Vec3 key_hand{0.0f};  // measured right-hand position at key_seconds
  ReachTiming timing;         // after the stretch to whole frames
};

// Records one reach (the actor of the header comment). Fails (nullopt,
// *error) on a non-finite goal, timing not > 0 (hold >= 0) or frame rate not
// finite and > 0.
std::optional<RecordedReach> record_reach(const motion::Vec3& goal, const ReachTiming& timing,
                                          const reach::PostureNoise& noise, double frame_rate_hz,
                                          std::string* error);

struct ReachMotionSessionOptions {
  std::uint64_t seed = 5;
  double frame_rate_hz = 60.0;
  // Goals: the grid nodes (paper Fig. 5a: two planes of nine goal points).
  std::array<motion::GridAxis, 3> axes{motion::GridAxis{-0.40f, 0.20f, 3}, motion::GridAxis{0.95f, 0.25f, 3},
                                       motion::GridAxis{0.25f, 0.20f, 2}};
  double hold_seconds = 0.25;
  double duration_variation = 0.10;  // fraction, in [0, 0.5]
  float posture_noise_rad = 0.01f;   // seeded PostureNoise magnitude
};

// The whole session: one reach per node, in flat node order (grid.h: x
// fastest). Same options -> same reaches, bit for bit.
std::optional<std::vector<RecordedReach>> record_reach_session(const ReachMotionSessionOptions& options,
                                                               std::string* error);

struct ReachMotionGridOptions {
  std::string name = "reach_motion";
  float node_tolerance_m = 1e-3f;  // max |key_hand - node coordinate|
  std::uint32_t sample_count = 0;  // 0: the longest example's frame count (paper Fig. 4)
};

struct ReachMotionBuildReport {
  std::uint32_t sample_count = 0;
  std::vector<std::size_t> frame_counts;  // per node, as recorded
  std::vector<float> durations;           // seconds per node
  std::vector<float> key_times;           // normalized per node
  std::vector<float> node_residual_m;     // |key_hand - node coordinate|
  float max_node_residual_m = 0.0f;
};

// Builds the kFinite grid from one reach per node of `axes` (flat node order).
// Fails (nullopt, *error names the example) on: a count differing from the
// node count, a clip whose segment count differs from the skeleton's, an
// invalid clip (motions::validate_clip), a key instant outside the clip, a
// key hand farther than node_tolerance_m from its node, an invalid axis, or
// a sample_count below 2.
std::optional<motion::MotionGrid> build_reach_motion_grid(const motion::Skeleton& skeleton,
                                                          std::span<const RecordedReach> reaches,
                                                          const std::array<motion::GridAxis, 3>& axes,
                                                          const ReachMotionGridOptions& options,
                                                          ReachMotionBuildReport* report, std::string* error);

// The default reach-motion grid: default session, default options
// ("reach_motion"). Throws std::logic_error only if the built-in data were
// broken (covered by tests).
motion::MotionGrid build_default_reach_motion_grid(ReachMotionBuildReport* report = nullptr);

}  // namespace interpose::actions
