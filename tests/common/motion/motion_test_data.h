#pragma once
// Random test data shared by the motion tests: unit quaternions, poses and
// skeletons from a seeded generator (reproducible failures).

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "interpose/motion/math.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/skeleton.h"

namespace interpose::motion::test_data {

inline constexpr float kPi = 3.14159265358979f;

inline Quat random_unit_quat(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (;;) {
    const Quat q(n(rng), n(rng), n(rng), n(rng));
    const float len2 = glm::dot(q, q);
    if (len2 > 1e-4f) return normalize_or_identity(q);
  }
}

inline Vec3 random_unit_vec(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    const float len = glm::length(v);
    if (len > 1e-3f) return v / len;
  }
}

// Rotation by `angle` radians about a random axis.
inline Quat random_rotation_of_angle(std::mt19937& rng, float angle) {
  return glm::angleAxis(angle, random_unit_vec(rng));
}

// base * (rotation of a random angle in [0, max_angle]).
inline Quat random_near(std::mt19937& rng, const Quat& base, float max_angle) {
  std::uniform_real_distribution<float> a(0.0f, max_angle);
  return normalize_or_identity(base * random_rotation_of_angle(rng, a(rng)));
}

inline Vec3 random_position(std::mt19937& rng, float extent = 2.0f) {
  std::uniform_real_distribution<float> d(-extent, extent);
  return {d(rng), d(rng), d(rng)};
}

inline bool coin(std::mt19937& rng) { return std::uniform_int_distribution<int>(0, 1)(rng) == 1; }

inline Pose random_pose(std::mt19937& rng, std::size_t segments) {
  Pose pose(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    pose.set_position(i, random_position(rng));
    pose.set_orientation(i, random_unit_quat(rng));
  }
  return pose;
}

// A random tree of `count` segments (parents precede children), mixing rigid
// and line links, with a few chains and branches.
inline Skeleton random_skeleton(std::mt19937& rng, std::size_t count) {
  std::vector<SegmentDef> segments;
  std::uniform_real_distribution<float> length(0.05f, 0.6f);
  for (std::size_t i = 0; i < count; ++i) {
    SegmentDef s;
    s.name = "segment_" + std::to_string(i);
    if (i == 0) {
      s.parent = -1;
    } else if (coin(rng)) {
      s.parent = static_cast<int>(i - 1);  // extend a chain
    } else {
      s.parent = std::uniform_int_distribution<int>(0, static_cast<int>(i - 1))(rng);  // branch
    }
    if (i > 0 && coin(rng)) {
      s.link = LinkKind::kLine;
      s.attach = random_position(rng, 0.2f);
      s.length = length(rng);
      s.rest_direction = random_unit_vec(rng);
    } else {
      s.link = LinkKind::kRigid;
      s.attach = i == 0 ? Vec3(0.0f) : random_position(rng, 0.4f);
    }
    segments.push_back(s);
  }
  std::string error;
  auto skeleton = Skeleton::Create(std::move(segments), {}, &error);
  if (!skeleton) throw std::runtime_error("random_skeleton: " + error);
  return std::move(*skeleton);
}

}  // namespace interpose::motion::test_data
