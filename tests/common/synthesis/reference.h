#pragma once
// Exact scalar reference for motion synthesis: slerp (math.h) of each corner's
// two neighbouring samples, then the scalar slerp/lerp pyramid in grid corner
// order. What the vectorized jobs are checked against.

#include <vector>

#include "interpose/motion/database.h"
#include "interpose/motion/math.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/sample_lookup.h"
#include "interpose/synthesis/motion_window.h"

namespace interpose::testing {

inline motion::Pose reference_frame(const synthesis::MotionWindow& w, double normalized) {
  using namespace motion;
  const MotionGrid& grid = *w.grid;
  const SampleLookup at = lookup_sample(normalized, grid.sample_count, grid.sample_policy());
  const bool shift = grid.kind == MotionKind::kCycle && at.index1 < at.index0 && !grid.cycle_displacements.empty();
  const std::size_t corners = w.location.corner_count();
  std::vector<std::vector<Vec3>> pos(corners, std::vector<Vec3>(w.segment_count));
  std::vector<std::vector<Quat>> rot(corners, std::vector<Quat>(w.segment_count));
  for (std::size_t c = 0; c < corners; ++c) {
    const PoseConstView a{w.corner_motion[c] + at.index0 * w.floats_per_pose, w.segment_count};
    const PoseConstView b{w.corner_motion[c] + at.index1 * w.floats_per_pose, w.segment_count};
    const Vec3 d = shift ? grid.cycle_displacements[w.location.corner_nodes[c]] : Vec3(0.0f);
    for (std::size_t s = 0; s < w.segment_count; ++s) {
      pos[c][s] = lerp(a.position(s), b.position(s) + d, at.alpha);
      rot[c][s] = slerp(a.orientation(s), b.orientation(s), at.alpha);
    }
  }
  std::size_t count = corners;
  for (std::size_t d = 0; d < w.location.dimensions; ++d, count /= 2)
    for (std::size_t k = 0; k < count / 2; ++k)
      for (std::size_t s = 0; s < w.segment_count; ++s) {
        pos[k][s] = lerp(pos[2 * k][s], pos[2 * k + 1][s], w.location.coefficient[d]);
        rot[k][s] = slerp(rot[2 * k][s], rot[2 * k + 1][s], w.location.coefficient[d]);
      }
  Pose out(w.segment_count);
  for (std::size_t s = 0; s < w.segment_count; ++s) out.set_position(s, pos[0][s]), out.set_orientation(s, rot[0][s]);
  return out;
}

}  // namespace interpose::testing
