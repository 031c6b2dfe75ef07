#pragma once
// Synthesis of a whole motion, or of its pose at any instant, from a window
// (motion_window.h): the paper's "every time sample is interpolated with the
// same window and coefficients, then a final time scaling".
//
// Time model. A motion of duration D seconds (the window's interpolated
// duration) maps time t to normalized time t / D; lookup_sample (the motion
// core's sample_lookup.h) turns that into samples (i0, i1) and alpha under the
// grid's policy: clamp for finite motions (t outside [0, D] holds the first or
// last pose), wrap for cycles (t wraps modulo D).
//
// Evaluation order (why it meets the speed target): time is interpolated
// first, per corner, then the 2^p corners go through the motion core's pose
// pyramid (PyramidJob's own kernel, motion/detail/pyramid_kernel.h, with the
// time blend fused into its first level). The time blend is a normalized lerp (nlerp) of the two
// neighbouring samples of the same corner motion, with the shortest-arc sign
// rule; positions are lerped. Neighbouring samples are close in time, so the
// nlerp differs from slerp by a tiny angle: for samples theta apart (rotation
// angle, radians) the worst error is 0.0040 theta^3 rad to 0.0041 theta^3 up
// to 90 degrees: 0.0012 degrees for samples 10 degrees apart, 0.033 degrees
// at 30. Its length is restored by a series (see motion_synthesis.cpp), not
// by a square root. Asserted against exact scalar slerp in
// tests/common/synthesis/motion_synthesis_test.cpp. Total per segment: 2^p
// nlerps + 2^p - 1 series slerps, against 2^p - 1 series slerps for a static
// pose (BENCHMARKS.md, "Motions").
//
// Cycles with a displacement (MotionGrid::cycle_displacements): positions are
// stored relative to the start of the cycle, so the last interval (sample
// n-1 -> "sample n") blends towards sample 0 shifted by the corner's cycle
// displacement. A pose late in a cycle is therefore near the displacement and
// the pose at phase 0 near the origin; GaitStepJob (gait_playback.h) adds the
// displacement accumulated over completed cycles. A grid with cycle rotations
// (turning gait) stores poses relative to the cycle start's heading too, and
// the wrap interval blends towards sample 0 rotated by the corner's cycle
// rotation, then displaced (MotionGrid::cycle_rotations).
//
// Determinism: only IEEE add/sub/mul/div/sqrt in a fixed order (FP
// contraction is off project-wide; no rsqrt, no FMA), on every dispatch path
// (AVX-512VL, AVX2 and baseline): every client computes bit-identical poses from the
// same database, parameters and time. MotionClipJob frame k is bit-identical
// to MotionFrameJob at time start_seconds + k / frame_rate_hz.
//
// Jobs own nothing, never allocate, and write only their output.

#include <cstddef>
#include <span>

#include "interpose/motion/pose.h"
#include "interpose/motion/pyramid.h"
#include "interpose/synthesis/motion_window.h"

namespace interpose::synthesis {

// The pose of the windowed motion at one instant.
struct MotionFrameJob {
  const MotionWindow* window = nullptr;
  double time_seconds = 0.0;  // any finite value; clamped or wrapped by the grid's policy
  motion::PoseView output;    // window->segment_count segments

  // Fails on: null or invalid window, non-finite time, null output, output
  // segment count differing from the window's, output overlapping the grid's
  // pose storage.
  JobStatus Validate() const;
  JobStatus Run() const;
};

// The same, addressed by normalized time (phase) instead of seconds: what a
// cycle player keeps across parameter changes. normalized_time must be finite.
struct MotionPhaseJob {
  const MotionWindow* window = nullptr;
  double normalized_time = 0.0;
  motion::PoseView output;

  JobStatus Validate() const;
  JobStatus Run() const;
};

// Frames of a finite motion of `duration_seconds` sampled at frame_rate_hz
// from t = 0, including the last instant that is not past the end:
// floor(duration * rate + 1e-9) + 1 (a 2 s motion at 120 Hz has 241 frames,
// the last at exactly 2 s). 0 when either argument is not finite and > 0
// (static poses: duration 0 gives 1 frame).
std::size_t finite_motion_frame_count(double duration_seconds, double frame_rate_hz);

// A whole motion at any frame rate into a caller buffer: frame k is the pose
// at start_seconds + k / frame_rate_hz, stored at
// output[k * window->floats_per_pose ...] (pose.h layout, segment_count
// segments).
struct MotionClipJob {
  const MotionWindow* window = nullptr;
  double frame_rate_hz = 0.0;   // finite, > 0
  double start_seconds = 0.0;   // finite
  std::size_t frame_count = 0;  // >= 1
  std::span<float> output;      // >= frame_count * window->floats_per_pose floats

  // Fails on: null or invalid window, frame rate not finite and > 0,
  // non-finite start, frame_count 0, output too small or null, output
  // overlapping the grid's pose storage.
  JobStatus Validate() const;
  JobStatus Run() const;
};

// The frame job forced onto one instruction-set path (Run picks the best the
// CPU has: x86-64-v4, then v3, then baseline; the motion core's pyramid
// kernel and dispatch, so the same path as PyramidJob). Fails when the CPU
// lacks the path. Tests assert every path is bit-identical.
using SynthesisPath = motion::PyramidPath;
JobStatus run_motion_frame_on_path_for_testing(const MotionFrameJob& job, SynthesisPath path);

}  // namespace interpose::synthesis
