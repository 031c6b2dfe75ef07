#pragma once
// The synthetic capture actor: a deterministic, seeded stand-in for the paper's
// motion-capture session (section 3, Fig. 3a). Part of the offline library
// interpose::reach_builder; run-time code never includes it.
//
// Session. The tracker figure (tracker_figure.h; metres, y up, x to the
// figure's left, z forward) stands with its feet planted and traces, with the
// RIGHT hand (site "right_hand"), four vertical planes of nine roughly
// horizontal lines in front of the body, about samples_per_plane samples per
// plane. Lines are traced alternately right-to-left and left-to-right (a
// boustrophedon), as an actor would. Imperfections a real capture has:
//  - uneven spacing along a line (each step is the mean step times 1 +/-
//    spacing_variation, uniformly random);
//  - millimetre jitter (gaussian, jitter_m per coordinate) on every sample;
//  - lines that are not straight (a sinusoidal bow of up to line_bow_m in y and
//    z) and not parallel (a random tilt of up to line_tilt_m end to end);
//  - a random drift of each whole plane (up to plane_drift_m per coordinate);
//  - posture noise: each example's posture parameters get a small random
//    perturbation (posture_noise_rad), so the body is not a perfectly smooth
//    function of the hand.
//
// How a pose is made (reach_pose). Given a hand target T:
//  1. Posture rules, smooth functions of T and of an "effort" e >= 0:
//     lowness = smoothstep of how far T is below 1.25 m (0 at 1.25 m, 1 at
//     0.75 m), forwardness = (T.z - 0.2) / 0.3 clamped to [0, 1]; knees bend
//     (hips drop 0.03 + 0.16 lowness + 0.05 e m, hips move back 0.03 lowness +
//     0.03 forwardness + 0.06 e for balance), the pelvis pitches forward
//     (0.10 lowness + 0.15 e rad), the back bends forward relative to the
//     pelvis (0.05 + 0.30 lowness + 0.20 forwardness + 0.45 e rad: the body
//     leans toward far targets even when they are in reach), the chest turns toward the
//     target (yaw 0.35 atan2(T.x + 0.18, T.z) + 0.25 e, limited to +/-0.6 rad,
//     the pelvis follows by 40 %), and the back bends sideways toward a low
//     target on the right (roll (0.20 lowness + 0.15 e) * rightness).
//  2. Effort: the smallest e in [0, 1.5] for which the right shoulder is within
//     0.85 of the arm's length (0.476 m) of T: scanned upward in 24 steps for
//     the first sign change, then bisected (leaning helps forward/low targets
//     but eventually hurts high ones, so monotony is not assumed). Near
//     targets use no lean, far ones make the body lean toward them.
//  3. Right arm: analytic two-bone solve from the shoulder point to T, upper
//     arm 0.30 m, forearm 0.26 m, elbow swung toward a pole down, outward and
//     slightly back in the chest frame; the lower arm's frame has -y along the
//     forearm and x along the elbow hinge, so its site lands on T.
//  4. Other (left) arm in counter-motion: swings back (0.15 + 0.45 e + 0.25
//     forwardness rad) and out (0.12 + 0.25 lowness rad), elbow bent 0.35 +
//     0.4 e rad.
//  5. Legs: ankles stay planted at (+/-0.09, 0.05, 0) m; each leg is a
//     two-bone solve from the hip point to the ankle, knee toward +z.
// Every line link (torso, upper arms, thighs) is built at its exact length.
// The example's measured parameter is NOT T: it is the forward-kinematics
// position of the "right_hand" site in the finished pose, as a tracker would
// measure it (equal to T up to float rounding unless T is out of reach).

#include <cstdint>
#include <vector>

#include "interpose/motion/math.h"
#include "interpose/motion/pose.h"
#include "interpose/reach/reach_examples.h"

namespace interpose::reach {

struct ActorOptions {
  std::uint64_t seed = 1;
  std::uint32_t planes = 4;
  std::uint32_t lines_per_plane = 9;
  std::uint32_t samples_per_plane = 100;  // distributed over the lines, >= 2 per line
  // Nominal layout of the traced volume (hand positions, metres).
  float x_right = -0.50f;   // line end on the figure's right
  float x_left = 0.04f;     // line end on the figure's left
  float y_low = 0.82f;      // lowest line
  float y_high = 1.62f;     // highest line
  float z_near = 0.24f;     // first plane
  float z_far = 0.50f;      // last plane
  // Imperfections (see header comment).
  float spacing_variation = 0.35f;
  float jitter_m = 0.001f;
  float line_bow_m = 0.012f;
  float line_tilt_m = 0.015f;
  float plane_drift_m = 0.008f;
  float posture_noise_rad = 0.01f;
};

// Random perturbation of the posture rules (all zero: the noiseless actor).
struct PostureNoise {
  float back_bend = 0.0f;   // rad added to the back bend
  float chest_yaw = 0.0f;   // rad added to the chest yaw
  float knee_drop = 0.0f;   // metres added to the hips drop
  float other_arm = 0.0f;   // rad added to the other arm's swing
};

// The actor's full-body pose for a right-hand target (see header comment).
// Deterministic; allocation: one Pose.
motion::Pose reach_pose(const motion::Vec3& target, const PostureNoise& noise = {});

// The effort e the actor uses for a target (step 2 above): 0 for near targets.
float reach_effort(const motion::Vec3& target, const PostureNoise& noise = {});

// A whole capture session: examples plane-major, line-major, in tracing order,
// with the line structure filled in (planes[k][j]). Same options -> same
// session, bit for bit.
ReachExamples capture_reach_session(const ActorOptions& options = {});

}  // namespace interpose::reach
