#pragma once
// The interpolation window of one motion synthesis (paper section 4): for a
// parameter vector, the 2^p corner motions of the enclosing grid cell, their
// pyramid weights, and the interpolated scalars of the motion (duration, key
// instant, cycle displacement and rotation). It is computed once per parameter vector and
// reused for every time sample of the motion, as the paper prescribes.
//
// Scalars are interpolated by the same pyramid as the poses (grid.h corner
// order, dimension 0 first), 2^p - 1 lerps each, in the form (1 - u) a + u b,
// which is exact at both ends: at a grid node the duration, key time and
// displacement are the node's own values bit for bit.
//
// Ownership: the window points into the Database it was computed from (which
// must outlive it and is immutable). It owns nothing and is trivially
// copyable; Compute never allocates, so it may run every frame (gait playback
// recomputes it whenever the slope changes).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "interpose/motion/database.h"
#include "interpose/motion/grid.h"
#include "interpose/motion/pyramid.h"
#include "interpose/motion/status.h"

namespace interpose::synthesis {

using motion::JobStatus;

struct MotionWindow {
  const motion::MotionGrid* grid = nullptr;  // in the Database passed to Compute
  std::size_t segment_count = 0;
  std::size_t floats_per_pose = 0;
  motion::GridLocation location;             // clamp policy: location.outside() tells the caller
  motion::PyramidWeights weights;
  // First float of sample 0 of each corner's motion, grid corner order.
  std::array<const float*, motion::kMaxCorners> corner_motion{};

  float duration = 0.0f;                     // seconds (0 for static poses)
  bool has_key_time = false;
  float key_time = 0.0f;                     // normalized [0, 1]; valid when has_key_time
  motion::Vec3 cycle_displacement{0.0f};     // metres per cycle (0 when the grid stores none)
  // Rotation of the root frame per cycle (MotionGrid::cycle_rotations;
  // identity when the grid stores none): the same pyramid order, each pair
  // combined by math.h slerp, and exactly a node's own value at u = 0 or 1.
  motion::Quat cycle_rotation{1.0f, 0.0f, 0.0f, 0.0f};

  std::uint32_t sample_count() const { return grid ? grid->sample_count : 0; }
  motion::SamplePolicy sample_policy() const { return grid ? grid->sample_policy() : motion::SamplePolicy::kClamp; }
  bool valid() const { return grid != nullptr && segment_count > 0; }

  // Locates `parameters` (one value per grid dimension, in the grid's units)
  // in grid `grid_index` of `database`. Fails, leaving *out invalid, on a null
  // output, a grid index out of range, a wrong parameter count or a
  // non-finite parameter. Parameters outside the grid are clamped (see
  // location.outside_mask), never extrapolated.
  static JobStatus Compute(const motion::Database& database, std::size_t grid_index,
                           std::span<const float> parameters, MotionWindow* out);
};

}  // namespace interpose::synthesis
