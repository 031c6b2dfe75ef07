#pragma once
// Path motions (paper section 5, Figs. 5c and 7): the reach point used for
// inverse kinematics along a path. The figure reaches from rest to the start
// of the path (a reach motion, reach_motion.h), follows the path with the
// static reach grid (reach::ReachJob per frame, limb lengths enforced,
// iterative accuracy), and returns to rest from the path's end.
//  - Helical path: centre, axis, radius, pitch, turns, traversed at a
//    constant speed. Points outside the static reach grid are clamped onto
//    its box and the hand stays on the reachable side (the paper's helix
//    deformed into a "D"); per frame the job reports how far the hand is from
//    the path and whether the target was outside the grid.
//  - Chalkboard writing: the timed hand path of writing::layout_text (any
//    text, board pose and letter height); pen-down frames keep the hand on the
//    board, pen-up moves leave it.
//
// Timeline (seconds, relative to plan.start_seconds, before which the pose is
// the approach's first pose, i.e. rest):
//   [0, path_start)            approach: reach motion to the path start,
//                              blended over its last blend_seconds into the
//                              static reach pose at the path start;
//   [path_start, path_end]     the path: static reach pose at path(t);
//   (path_end, duration]       return: from the static reach pose at the path
//                              end, blended over blend_seconds into the return
//                              half (after the key instant) of the reach motion
//                              to the path end, which ends at rest.
// path_start = the approach's key instant; path_end = path_start + path
// duration; duration = path_end + (departure duration - departure key
// instant). Blends use the smoothstep weight 3w^2 - 2w^3 and a normalized
// lerp of orientations (shortest arc), then limb lengths are enforced.
//
// Determinism: helix points use a polynomial sine / cosine of the turn
// fraction (IEEE add/mul only, no libm), so every job is a pure function of
// (database, parameters, time) reproducible bit for bit on any client. Jobs
// own nothing, never allocate, write only their outputs.

#include <cstdint>

#include "interpose/actions/reach_motion.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/status.h"
#include "interpose/reach/reach_query.h"
#include "interpose/writing/layout.h"

namespace interpose::actions {

struct Helix {
  Vec3 centre{-0.15f, 1.20f, 0.35f};  // middle of the helix's axis, metres
  Vec3 axis{0.0f, 0.0f, 1.0f};        // direction of advance (normalized by point())
  float radius = 0.10f;               // metres, > 0
  float pitch = 0.04f;                // metres of advance per turn, >= 0
  float turns = 2.0f;                 // > 0
  float start_turn = 0.0f;            // phase of the first point, in turns (finite)

  // Null when usable, else a static message.
  const char* validate() const;
  // Point at s in [0, 1] (clamped): angle 2 pi (start_turn + turns s) around
  // the axis, advance pitch turns (s - 1/2). The circle's basis: u =
  // normalize(axis x y) (x when the axis is along y), v = axis x u.
  Vec3 point(double s) const;
  double length() const;  // arc length, metres
};

// Deterministic sine and cosine of 2 pi turn (IEEE add/mul/floor only;
// error below 1e-12 in double). Exposed for tests.
void sincos_turns(double turn, double* sine, double* cosine);

struct PathMotionOptions {
  ReachMotionOptions reach_motion;   // approach and departure plans
  // Static reach along the path (reach::ReachJob).
  bool enforce_limb_lengths = true;
  std::uint32_t max_iterations = 6;  // <= reach::ReachJob::kMaxIterations
  float tolerance_m = 1e-4f;         // > 0
  double blend_seconds = 0.2;        // finite, >= 0
  double helix_speed_m_s = 0.25;     // helix only: finite, > 0
  double start_seconds = 0.0;        // finite: when the action starts
};

struct PathMotionPlan {
  ReachMotionPlan approach;   // to the path start
  ReachMotionPlan departure;  // to the path end
  bool enforce_limb_lengths = true;
  std::uint32_t max_iterations = 6;
  float tolerance_m = 1e-4f;
  double start_seconds = 0.0;
  double blend_seconds = 0.0;
  double path_start_seconds = 0.0;  // relative to start_seconds
  double path_seconds = 0.0;
  double path_end_seconds = 0.0;
  double duration_seconds = 0.0;

  bool valid() const { return approach.valid() && departure.valid(); }
};

enum class PathPhase : std::uint8_t { kBefore = 0, kApproach = 1, kPath = 2, kReturn = 3 };

// What a frame did.
struct PathFrameInfo {
  PathPhase phase = PathPhase::kBefore;
  Vec3 target{0.0f};        // the path point (on kPath; the path's start / end otherwise)
  Vec3 hand{0.0f};          // site position of the output pose
  float error_m = 0.0f;     // |hand - target| (meaningful on kPath)
  bool pen_down = false;    // writing: on a pen-down segment; helix: always false
  std::uint32_t outside_mask = 0;  // kPath: target outside the static grid (clamped)
};

// Plans a helix: approach to point(0), departure from point(1), path time
// length() / helix_speed_m_s. scratch: caller pose buffer.
struct HelixPlanJob {
  const ReachMotionSpace* motion_space = nullptr;
  Helix helix;
  PathMotionOptions options;
  motion::PoseView scratch;
  PathMotionPlan* plan = nullptr;

  // Fails on: unbound space, null plan, bad scratch, an invalid helix
  // (Helix::validate), an option out of range.
  JobStatus Validate() const;
  JobStatus Run() const;
};

// The pose at t (absolute seconds: plan.start_seconds is subtracted).
struct HelixFrameJob {
  const PathMotionPlan* plan = nullptr;
  const reach::ReachSpace* reach_space = nullptr;  // the static reach grid
  Helix helix;                                     // the planned one
  double t_seconds = 0.0;
  motion::PoseView output;
  motion::PoseView scratch;   // caller pose buffer, distinct from output
  PathFrameInfo* info = nullptr;  // optional

  JobStatus Validate() const;
  JobStatus Run() const;
};

// Stateless helix: plan + frame, a pure function of (database, helix,
// options, t). plan is optional output.
struct HelixJob {
  const ReachMotionSpace* motion_space = nullptr;
  const reach::ReachSpace* reach_space = nullptr;
  Helix helix;
  PathMotionOptions options;
  double t_seconds = 0.0;
  motion::PoseView output;
  motion::PoseView scratch;
  PathFrameInfo* info = nullptr;
  PathMotionPlan* plan = nullptr;

  JobStatus Validate() const;
  JobStatus Run() const;
};

// Plans writing along a laid-out hand path (writing::layout_text; the path
// is caller-owned and must outlive the frame jobs): approach to its first
// point, departure from its last, path time = path->duration.
struct WritingPlanJob {
  const ReachMotionSpace* motion_space = nullptr;
  const writing::HandPath* path = nullptr;  // >= 2 points
  PathMotionOptions options;
  motion::PoseView scratch;
  PathMotionPlan* plan = nullptr;

  JobStatus Validate() const;
  JobStatus Run() const;
};

struct WritingFrameJob {
  const PathMotionPlan* plan = nullptr;
  const reach::ReachSpace* reach_space = nullptr;
  const writing::HandPath* path = nullptr;  // the planned one
  double t_seconds = 0.0;
  motion::PoseView output;
  motion::PoseView scratch;
  PathFrameInfo* info = nullptr;

  JobStatus Validate() const;
  JobStatus Run() const;
};

// Stateless writing: plan + frame.
struct WritingJob {
  const ReachMotionSpace* motion_space = nullptr;
  const reach::ReachSpace* reach_space = nullptr;
  const writing::HandPath* path = nullptr;
  PathMotionOptions options;
  double t_seconds = 0.0;
  motion::PoseView output;
  motion::PoseView scratch;
  PathFrameInfo* info = nullptr;
  PathMotionPlan* plan = nullptr;

  JobStatus Validate() const;
  JobStatus Run() const;
};

}  // namespace interpose::actions
