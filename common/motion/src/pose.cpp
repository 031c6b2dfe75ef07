#include "interpose/motion/pose.h"

#include <algorithm>
#include <cmath>

namespace interpose::motion {

void PoseView::reset() const {
  const std::size_t blocks = block_count(segment_count);
  for (std::size_t b = 0; b < blocks; ++b) {
    float* block = data + b * kBlockFloats;
    std::fill(block, block + kQw * kLanes, 0.0f);
    std::fill(block + kQw * kLanes, block + kBlockFloats, 1.0f);
  }
}

Pose::Pose(std::size_t segment_count) : segment_count_(segment_count), storage_(pose_float_count(segment_count)) {
  view().reset();
}

const char* validate_pose(PoseConstView pose, std::size_t* bad_segment) {
  if (pose.data == nullptr) return "pose: null data";
  const std::size_t padded = block_count(pose.segment_count) * kLanes;
  for (std::size_t i = 0; i < padded; ++i) {
    if (bad_segment) *bad_segment = i;
    const Vec3 p = pose.position(i);
    const Quat q = pose.orientation(i);
    if (i >= pose.segment_count) {
      if (p != Vec3(0.0f) || q != Quat(1, 0, 0, 0)) return "pose: padding lane is not position 0 / identity";
      continue;
    }
    if (!is_finite(p)) return "pose: position is not finite";
    if (!is_finite(q)) return "pose: orientation is not finite";
    if (!is_unit(q)) return "pose: orientation is not a unit quaternion";
  }
  return nullptr;
}

}  // namespace interpose::motion
