#pragma once
// BVH export of any skeleton and sequence of absolute poses (for Blender or
// any BVH viewer).
//
// Output: the hierarchy in depth-first order from segment 0 (children in index
// order; frame columns follow that order, so re-importing a skeleton whose
// indices are not depth-first yields the same joints by name in another
// order). OFFSET = rest translation (attach, or attach + length * rest
// direction for line links) in output units; each skeleton site becomes an
// End Site of its segment. Root: OFFSET 0 0 0 and Xposition Yposition
// Zposition + three rotation channels, the positions being the world position
// (the same under the "offset + channels" and "channels replace offset"
// readings). Other segments: three rotation channels of the local rotation
// (parent-relative, kinematics.h) as Euler angles in degrees, Zrotation
// Xrotation Yrotation (R = Rz Rx Ry) or Zrotation Yrotation Xrotation; plus
// position channels when some frame's local translation differs from the rest
// translation by more than translation_tolerance (line links, or poses whose
// limbs are not at rest length). Those channels hold the full local
// translation and that joint's OFFSET is its frame-0 local translation, which
// is the reading Blender uses and convert.h's kAuto detects.
// Numbers are written in shortest round-trip float form (std::to_chars).
//
// Names: whitespace and braces in a segment name are replaced by '_'; an error
// if that makes two names equal. BVH End Sites have no names, so site names
// are not kept (re-import names them "<joint>_end", convert.h).

#include <filesystem>
#include <ostream>
#include <span>
#include <string>

#include "interpose/motion/pose.h"
#include "interpose/motion/skeleton.h"

namespace interpose::bvh {

enum class EulerOrder { kZXY, kZYX };

struct ExportOptions {
  EulerOrder order = EulerOrder::kZXY;
  float units_per_metre = 1.0f;              // 1 = metres (Blender's default scale), 100 = cm
  float translation_tolerance = 1e-5f;       // metres
};

// Writes BVH text. Fails (false, *error set) when: frame_time is not finite and
// > 0, units_per_metre not finite and > 0, a pose's segment count differs from
// the skeleton's, a pose has a non-finite position or non-unit orientation
// (names the frame and segment), or names collide after sanitizing. Zero poses
// give a valid file with "Frames: 0".
bool write_bvh(std::ostream& out, const motion::Skeleton& skeleton, std::span<const motion::Pose> poses,
               double frame_time, const ExportOptions& options, std::string* error);

// write_bvh into a file (created or truncated).
bool save_bvh(const std::filesystem::path& path, const motion::Skeleton& skeleton,
              std::span<const motion::Pose> poses, double frame_time, const ExportOptions& options,
              std::string* error);

// Euler angles (radians) of a rotation for the given order: for kZXY,
// q = Rz(a[0]) Rx(a[1]) Ry(a[2]); for kZYX, q = Rz(a[0]) Ry(a[1]) Rx(a[2]).
glm::dvec3 euler_angles(const motion::Quat& q, EulerOrder order);

}  // namespace interpose::bvh
