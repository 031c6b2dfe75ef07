#include "interpose/bvh/discontinuity.h"

#include <algorithm>

namespace interpose::bvh {

std::vector<PositionJump> find_position_jumps(std::span<const motion::Pose> poses, double frame_time,
                                              const JumpOptions& options) {
  std::vector<PositionJump> jumps;
  if (poses.size() < 2 || !(frame_time > 0.0)) return jumps;
  for (const motion::Pose& p : poses)
    if (options.segment >= p.segment_count()) return jumps;
  std::vector<float> steps(poses.size() - 1);
  for (std::size_t f = 1; f < poses.size(); ++f)
    steps[f - 1] = glm::length(poses[f].position(options.segment) - poses[f - 1].position(options.segment));
  std::vector<float> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const float median = sorted[sorted.size() / 2];
  const float speed_limit = static_cast<float>(options.max_speed * frame_time);
  const float median_limit = options.median_factor * median;
  for (std::size_t f = 1; f < poses.size(); ++f)
    if (steps[f - 1] > speed_limit && steps[f - 1] > median_limit) jumps.push_back({f, steps[f - 1]});
  return jumps;
}

}  // namespace interpose::bvh
