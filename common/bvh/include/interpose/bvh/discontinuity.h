#pragma once
// Detection of messy capture: frames where a segment (normally the root)
// teleports. Some clips (the iClone cmu_007_04 / 007_12 conversions) have a
// frame 0 near the origin and the real motion from frame 1 on; a gait builder
// must report and skip such frames rather than use them.

#include <cstddef>
#include <span>
#include <vector>

#include "interpose/motion/pose.h"

namespace interpose::bvh {

struct PositionJump {
  std::size_t frame = 0;   // the jump is between frame - 1 and frame (frame >= 1)
  float distance = 0.0f;   // metres moved in that one frame
};

struct JumpOptions {
  std::size_t segment = 0;       // which segment's world position to follow
  float max_speed = 12.0f;       // m/s; faster than a sprint counts as a jump...
  float median_factor = 10.0f;   // ...when also this many times the clip's median per-frame move
};

// Frames whose one-frame displacement d satisfies d > max_speed * frame_time
// and d > median_factor * (median displacement of the clip). Empty for a
// smooth clip or fewer than 2 poses. frame_time > 0 (seconds); the segment
// must exist in every pose (else the result is empty).
std::vector<PositionJump> find_position_jumps(std::span<const motion::Pose> poses, double frame_time,
                                              const JumpOptions& options = {});

}  // namespace interpose::bvh
