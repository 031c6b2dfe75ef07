#pragma once
// Domain assertions shared by every test: quaternion equality up to sign,
// vector closeness, pose comparison, and locating ../shared test data.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "interpose/motion/math.h"
#include "interpose/motion/pose.h"

namespace interpose::testing {

// q and -q are the same rotation: compares the rotation angle between them.
inline ::testing::AssertionResult QuatNear(const motion::Quat& a, const motion::Quat& b, float max_angle_rad) {
  const float angle = motion::rotation_angle_between(a, b);
  if (angle <= max_angle_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "rotations differ by " << angle << " rad (> " << max_angle_rad
                                       << "): (" << a.w << ", " << a.x << ", " << a.y << ", " << a.z << ") vs ("
                                       << b.w << ", " << b.x << ", " << b.y << ", " << b.z << ")";
}

inline ::testing::AssertionResult VecNear(const motion::Vec3& a, const motion::Vec3& b, float max_distance) {
  const float d = glm::length(a - b);
  if (d <= max_distance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "points differ by " << d << " (> " << max_distance << "): (" << a.x << ", "
                                       << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")";
}

// Every segment's position within max_distance and orientation within max_angle_rad.
inline ::testing::AssertionResult PoseNear(motion::PoseConstView a, motion::PoseConstView b, float max_distance,
                                           float max_angle_rad) {
  if (a.segment_count != b.segment_count)
    return ::testing::AssertionFailure() << "segment counts differ: " << a.segment_count << " vs " << b.segment_count;
  for (std::size_t i = 0; i < a.segment_count; ++i) {
    if (auto r = VecNear(a.position(i), b.position(i), max_distance); !r) return r << " at segment " << i;
    if (auto r = QuatNear(a.orientation(i), b.orientation(i), max_angle_rad); !r) return r << " at segment " << i;
  }
  return ::testing::AssertionSuccess();
}

// ../shared/mocap next to the project root, or nullopt (tests then GTEST_SKIP
// with a clear message: the feature must also be covered without it).
inline std::optional<std::filesystem::path> shared_mocap_dir() {
  const std::filesystem::path dir = std::filesystem::path(INTERPOSE_SOURCE_DIR) / ".." / "shared" / "mocap";
  if (std::filesystem::is_directory(dir)) return dir;
  return std::nullopt;
}

}  // namespace interpose::testing
