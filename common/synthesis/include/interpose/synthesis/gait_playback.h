#pragma once
// Gait playback (paper section 5, "walk cycle at any slope"): a cycle grid
// (MotionKind::kCycle) played continuously while its parameters change.
//
//  - Phase: the normalized time in [0, 1) is the state, not the time in
//    seconds, so a parameter change keeps the figure at the same point of its
//    stride. Each step advances it by dt / D, where D is the duration
//    interpolated for the current parameters (the cycle speeds up or slows
//    down smoothly as the slope changes).
//  - Root progression: cycle poses are stored relative to the start of the
//    cycle (motion_synthesis.h), its position and (turning gaits, whose grid
//    has cycle_rotations) its heading. The output pose is
//      root_rotation * cycle pose + root_offset
//    (positions rotated then translated, orientations premultiplied). Each
//    completed cycle does, with the current window's interpolated cycle
//    displacement d and rotation r:
//      root_offset += root_rotation * d;  root_rotation = normalize(root_rotation * r)
//    so the figure moves forward, up or down a slope and round a turn
//    continuously, with no jump at the wrap. Grids without rotations keep
//    root_rotation at identity and the output is the cycle pose translated by
//    root_offset, bit for bit as before rotations existed.
//
// GaitState is plain data (what a server sends a client to resume a walk).
// GaitStepJob owns nothing and never allocates.

#include <cstdint>

#include "interpose/motion/math.h"
#include "interpose/motion/pose.h"
#include "interpose/synthesis/motion_window.h"

namespace interpose::synthesis {

struct GaitState {
  double phase = 0.0;              // normalized time in [0, 1)
  motion::Vec3 root_offset{0.0f};  // world offset of the current cycle's start, metres
  std::uint64_t completed_cycles = 0;
  motion::Quat root_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // world heading of the current cycle's start (unit)
};

struct GaitStepJob {
  const MotionWindow* window = nullptr;  // current parameters; a kCycle grid
  double dt_seconds = 0.0;               // finite, >= 0 (0 re-evaluates the current pose)
  GaitState* state = nullptr;            // in/out
  motion::PoseView output;               // world pose, window->segment_count segments

  // Fails on: null or invalid window, a grid that is not a cycle, dt not
  // finite or negative, null state, state phase outside [0, 1) or root offset
  // not finite, root rotation not unit, null output, wrong segment count, or
  // output overlapping the grid's pose storage; in Run, a turning grid whose
  // step completes more than kMaxCyclesPerStep cycles (each is composed in
  // turn). On failure the state is unchanged.
  static constexpr double kMaxCyclesPerStep = 1 << 20;
  JobStatus Validate() const;
  // Advances the state, then writes the pose at the new phase.
  JobStatus Run() const;
};

}  // namespace interpose::synthesis
