#include "interpose/synthesis/motion_window.h"

#include <cmath>

namespace interpose::synthesis {

namespace {

// The scalar pyramid: 2^p values in corner order, dimension 0 first, each
// pair combined as (1 - u) a + u b (exact at u = 0 and u = 1).
template <typename T>
T scalar_pyramid(std::array<T, motion::kMaxCorners>& v, const motion::GridLocation& location) {
  std::size_t count = location.corner_count();
  for (std::size_t d = 0; d < location.dimensions; ++d, count /= 2) {
    const float u = location.coefficient[d];
    for (std::size_t k = 0; k < count / 2; ++k) v[k] = (1.0f - u) * v[2 * k] + u * v[2 * k + 1];
  }
  return v[0];
}

// The same pyramid for rotations, each pair slerped (math.h) and exactly
// one operand at u = 0 or 1, so a node's own rotation is reproduced bit for
// bit.
motion::Quat rotation_pyramid(std::array<motion::Quat, motion::kMaxCorners>& v, const motion::GridLocation& location) {
  std::size_t count = location.corner_count();
  for (std::size_t d = 0; d < location.dimensions; ++d, count /= 2) {
    const float u = location.coefficient[d];
    for (std::size_t k = 0; k < count / 2; ++k)
      v[k] = u == 0.0f ? v[2 * k] : u == 1.0f ? v[2 * k + 1] : motion::slerp(v[2 * k], v[2 * k + 1], u);
  }
  return v[0];
}

}  // namespace

JobStatus MotionWindow::Compute(const motion::Database& database, std::size_t grid_index,
                                std::span<const float> parameters, MotionWindow* out) {
  if (out == nullptr) return JobStatus::Fail("MotionWindow::Compute: output is null");
  out->grid = nullptr;
  out->segment_count = 0;
  if (grid_index >= database.grids().size()) return JobStatus::Fail("MotionWindow::Compute: grid index out of range");
  const motion::MotionGrid& grid = database.grids()[grid_index];
  if (parameters.size() != grid.grid.dimensions())
    return JobStatus::Fail("MotionWindow::Compute: parameter count differs from the grid's dimension count");
  for (float value : parameters)
    if (!std::isfinite(value)) return JobStatus::Fail("MotionWindow::Compute: a parameter is not finite");
  motion::GridLocation location;
  if (const JobStatus s = grid.grid.Locate(parameters, &location); !s) return s;
  motion::PyramidWeights weights;
  if (const JobStatus s = motion::PyramidWeights::Compute(location.coefficients(), &weights); !s) return s;

  const std::size_t corners = location.corner_count();
  const std::size_t floats = database.floats_per_pose();
  std::array<float, motion::kMaxCorners> durations{};
  std::array<float, motion::kMaxCorners> key_times{};
  std::array<motion::Vec3, motion::kMaxCorners> displacements{};
  for (std::size_t c = 0; c < corners; ++c) {
    const std::uint32_t node = location.corner_nodes[c];
    out->corner_motion[c] = grid.poses.data() + static_cast<std::size_t>(node) * grid.sample_count * floats;
    durations[c] = grid.durations[node];
    key_times[c] = grid.key_times.empty() ? 0.0f : grid.key_times[node];
    displacements[c] = grid.cycle_displacements.empty() ? motion::Vec3(0.0f) : grid.cycle_displacements[node];
  }
  out->location = location;
  out->weights = weights;
  out->duration = scalar_pyramid(durations, location);
  out->has_key_time = !grid.key_times.empty();
  out->key_time = scalar_pyramid(key_times, location);
  out->cycle_displacement = scalar_pyramid(displacements, location);
  out->cycle_rotation = motion::Quat(1.0f, 0.0f, 0.0f, 0.0f);
  if (!grid.cycle_rotations.empty()) {  // only turning grids pay for it
    std::array<motion::Quat, motion::kMaxCorners> rotations;
    for (std::size_t c = 0; c < corners; ++c) rotations[c] = grid.cycle_rotations[location.corner_nodes[c]];
    out->cycle_rotation = rotation_pyramid(rotations, location);
  }
  out->floats_per_pose = floats;
  out->segment_count = database.skeleton().segment_count();
  out->grid = &grid;
  return JobStatus::Ok();
}

}  // namespace interpose::synthesis
