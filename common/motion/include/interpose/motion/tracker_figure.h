#pragma once
// The paper's six-segment tracker figure (Fig. 1): hips, chest, two lower arms,
// two lower legs, each with an absolute position (its centre of rotation) and
// orientation, as magnetic trackers report them. Upper arms, thighs and the
// torso have no orientation of their own: they are line links from shoulder /
// hip / waist points to the child's origin, with fixed lengths.
//
// Frame: metres, y up, x to the figure's left, z forward (the figure faces +z).
// Rest pose: standing, arms hanging, hips centre 0.95 m above the floor at the
// origin of x and z.

#include "interpose/motion/skeleton.h"

namespace interpose::motion {

namespace tracker {
// Segment indices of tracker_figure().
inline constexpr std::size_t kHips = 0;
inline constexpr std::size_t kChest = 1;
inline constexpr std::size_t kLeftLowerArm = 2;
inline constexpr std::size_t kRightLowerArm = 3;
inline constexpr std::size_t kLeftLowerLeg = 4;
inline constexpr std::size_t kRightLowerLeg = 5;
inline constexpr std::size_t kSegmentCount = 6;

// Dimensions, metres.
inline constexpr float kHipsHeight = 0.95f;
inline constexpr float kTorsoLength = 0.30f;     // waist point -> chest origin (sternum centre)
inline constexpr float kShoulderHalfWidth = 0.18f;
inline constexpr float kShoulderHeight = 0.20f;  // above chest origin
inline constexpr float kUpperArmLength = 0.30f;
inline constexpr float kLowerArmLength = 0.26f;  // elbow -> hand site (wrist/palm)
inline constexpr float kHipHalfWidth = 0.09f;
inline constexpr float kThighLength = 0.45f;
inline constexpr float kShinLength = 0.45f;      // knee -> ankle site
}  // namespace tracker

// Sites: "right_hand", "left_hand" (lower-arm frames), "right_foot",
// "left_foot" (lower-leg frames), "head" (chest frame).
const Skeleton& tracker_figure();

}  // namespace interpose::motion
