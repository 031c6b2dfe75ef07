#pragma once
// Absolute pose storage: per segment a world position (metres) and a world
// orientation (unit quaternion), laid out for SIMD.
//
// Layout ("array of structure of arrays", as ozz's SoaTransform): segments are
// grouped in blocks of kLanes; a block stores 7 component rows of kLanes floats
//   [px x8][py x8][pz x8][qx x8][qy x8][qz x8][qw x8]
// so one 8-wide load fetches one component of eight segments. A pose of n
// segments takes pose_float_count(n) floats. Padding lanes past n hold position
// 0 and the identity quaternion, so vector code may process them blindly.

#include <cstddef>
#include <span>
#include <vector>

#include "interpose/motion/math.h"

namespace interpose::motion {

inline constexpr std::size_t kLanes = 8;
inline constexpr std::size_t kComponents = 7;  // px py pz qx qy qz qw
inline constexpr std::size_t kBlockFloats = kLanes * kComponents;

enum Component : std::size_t { kPx = 0, kPy, kPz, kQx, kQy, kQz, kQw };

constexpr std::size_t block_count(std::size_t segments) { return (segments + kLanes - 1) / kLanes; }
constexpr std::size_t pose_float_count(std::size_t segments) { return block_count(segments) * kBlockFloats; }
constexpr std::size_t float_index(std::size_t segment, Component c) {
  return (segment / kLanes) * kBlockFloats + c * kLanes + segment % kLanes;
}

// Non-owning read-only view over one pose (pose_float_count(segment_count) floats).
struct PoseConstView {
  const float* data = nullptr;
  std::size_t segment_count = 0;

  Vec3 position(std::size_t i) const {
    return {data[float_index(i, kPx)], data[float_index(i, kPy)], data[float_index(i, kPz)]};
  }
  Quat orientation(std::size_t i) const {
    return Quat(data[float_index(i, kQw)], data[float_index(i, kQx)], data[float_index(i, kQy)],
                data[float_index(i, kQz)]);
  }
  std::span<const float> floats() const { return {data, pose_float_count(segment_count)}; }
};

// Non-owning writable view.
struct PoseView {
  float* data = nullptr;
  std::size_t segment_count = 0;

  operator PoseConstView() const { return {data, segment_count}; }
  Vec3 position(std::size_t i) const { return PoseConstView(*this).position(i); }
  Quat orientation(std::size_t i) const { return PoseConstView(*this).orientation(i); }
  void set_position(std::size_t i, const Vec3& p) const {
    data[float_index(i, kPx)] = p.x;
    data[float_index(i, kPy)] = p.y;
    data[float_index(i, kPz)] = p.z;
  }
  void set_orientation(std::size_t i, const Quat& q) const {
    data[float_index(i, kQx)] = q.x;
    data[float_index(i, kQy)] = q.y;
    data[float_index(i, kQz)] = q.z;
    data[float_index(i, kQw)] = q.w;
  }
  std::span<float> floats() const { return {data, pose_float_count(segment_count)}; }
  // Every segment (and padding lane) to position 0, identity orientation.
  void reset() const;
};

// Owning pose; initialized to all positions 0 and identity orientations.
class Pose {
 public:
  Pose() = default;
  explicit Pose(std::size_t segment_count);

  std::size_t segment_count() const { return segment_count_; }
  PoseView view() { return {storage_.data(), segment_count_}; }
  PoseConstView view() const { return {storage_.data(), segment_count_}; }
  operator PoseConstView() const { return view(); }

  Vec3 position(std::size_t i) const { return view().position(i); }
  Quat orientation(std::size_t i) const { return view().orientation(i); }
  void set_position(std::size_t i, const Vec3& p) { view().set_position(i, p); }
  void set_orientation(std::size_t i, const Quat& q) { view().set_orientation(i, q); }

 private:
  std::size_t segment_count_ = 0;
  std::vector<float> storage_;
};

// World position of a point given in segment `segment`'s frame.
inline Vec3 transform_point(PoseConstView pose, std::size_t segment, const Vec3& local) {
  return pose.position(segment) + pose.orientation(segment) * local;
}

// Checks every segment: finite positions, unit orientations; padding lanes are
// position 0 / identity. Returns nullptr or a static message; *bad_segment gets
// the first offending segment index.
const char* validate_pose(PoseConstView pose, std::size_t* bad_segment = nullptr);

}  // namespace interpose::motion
