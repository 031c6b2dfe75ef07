#pragma once
// Conversions between the absolute pose (world position + orientation per
// segment, pose.h) and the parent-relative local pose, and limb-length
// enforcement (the paper's "conversion to fixed limb lengths").

#include <vector>

#include "interpose/motion/pose.h"
#include "interpose/motion/skeleton.h"
#include "interpose/motion/status.h"

namespace interpose::motion {

// Parent-relative pose. For the root (segment 0) rotation and translation are
// in world space. For segment i > 0: rotation = inverse(parent world rotation) *
// world rotation, translation = inverse(parent world rotation) * (origin -
// parent origin). It holds any pose exactly (including ones whose limbs are not
// at rest length), so absolute -> local -> absolute round-trips.
struct LocalPose {
  std::vector<Quat> rotations;
  std::vector<Vec3> translations;

  explicit LocalPose(std::size_t segment_count = 0)
      : rotations(segment_count, Quat(1, 0, 0, 0)), translations(segment_count, Vec3(0.0f)) {}
};

// The rest pose: identity rotations and each segment's rest translation.
LocalPose rest_local_pose(const Skeleton& skeleton);

// Absolute -> local. Sizes must match the skeleton (LocalPose resized if not).
void to_local(const Skeleton& skeleton, PoseConstView absolute, LocalPose& local);

// Local -> absolute (forward kinematics). Orientations are renormalized.
void to_absolute(const Skeleton& skeleton, const LocalPose& local, PoseView absolute);

// Limb-length enforcement, in place and allocation-free. Orientations and the
// root position are kept; each other segment's local translation is replaced by
// the one its link allows (rigid: attach; line: attach + length * direction of
// the current translation from the attach point, or the rest direction when the
// current one is degenerate), then positions are rebuilt root to leaves. After
// Run every rigid offset and every line length is exact to float precision.
struct LimbLengthJob {
  const Skeleton* skeleton = nullptr;
  PoseView pose;  // in/out, skeleton->segment_count() segments

  JobStatus Validate() const;
  JobStatus Run() const;
};

}  // namespace interpose::motion
