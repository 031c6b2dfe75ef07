#include "interpose/client/synthesis.h"

#include <cmath>

#include "interpose/motion/pyramid.h"
#include "interpose/motion/sample_lookup.h"
#include "interpose/wire/quantize.h"

namespace interpose::client {

motion::JobStatus synthesize_grid(const motion::Database& database, std::size_t grid_index,
                                  std::span<const float> params, double elapsed_s, motion::PoseView out) {
  using motion::JobStatus;
  if (grid_index >= database.grids().size()) return JobStatus::Fail("synthesize_grid: grid index out of range");
  if (out.segment_count != database.skeleton().segment_count() || out.data == nullptr)
    return JobStatus::Fail("synthesize_grid: output pose does not match the skeleton");
  const motion::MotionGrid& grid = database.grids()[grid_index];
  motion::GridLocation location;
  if (JobStatus s = grid.grid.Locate(params, &location); !s) return s;
  const std::uint32_t p = location.dimensions;

  std::array<motion::PoseConstView, motion::kMaxCorners> corners;
  motion::PyramidWeights weights;
  if (grid.sample_count == 1) {
    for (std::uint32_t c = 0; c < location.corner_count(); ++c)
      corners[c] = database.node_pose(grid_index, location.corner_nodes[c], 0);
    if (JobStatus s = motion::PyramidWeights::Compute(location.coefficients(), &weights); !s) return s;
    return motion::PyramidJob{{corners.data(), location.corner_count()}, &weights, out}.Run();
  }

  if (p + 1 > motion::kMaxGridDimensions)
    return JobStatus::Fail("synthesize_grid: a motion grid may have at most 5 dimensions");
  if (!std::isfinite(elapsed_s)) return JobStatus::Fail("synthesize_grid: elapsed time is not finite");
  // Multilinear duration over the cell, dimension 0 first (same order as the
  // pyramid), so the timing is as deterministic as the poses.
  std::array<float, motion::kMaxCorners> durations;
  for (std::uint32_t c = 0; c < location.corner_count(); ++c) durations[c] = grid.durations[location.corner_nodes[c]];
  for (std::uint32_t d = 0, count = location.corner_count(); d < p; ++d, count /= 2) {
    const float u = location.coefficient[d];
    for (std::uint32_t i = 0; i < count / 2; ++i)
      durations[i] = (1.0f - u) * durations[2 * i] + u * durations[2 * i + 1];
  }
  const double duration = durations[0];
  if (!(duration > 0.0)) return JobStatus::Fail("synthesize_grid: interpolated duration is not positive");
  const motion::SampleLookup sample =
      motion::lookup_sample(elapsed_s / duration, grid.sample_count, grid.sample_policy());
  const std::uint32_t count = location.corner_count() * 2;
  for (std::uint32_t c = 0; c < count; ++c)
    corners[c] = database.node_pose(grid_index, location.corner_nodes[c >> 1], (c & 1) ? sample.index1 : sample.index0);
  std::array<float, motion::kMaxGridDimensions> coefficients{};
  coefficients[0] = sample.alpha;
  for (std::uint32_t d = 0; d < p; ++d) coefficients[d + 1] = location.coefficient[d];
  if (JobStatus s = motion::PyramidWeights::Compute({coefficients.data(), p + 1}, &weights); !s) return s;
  return motion::PyramidJob{{corners.data(), count}, &weights, out}.Run();
}

Synthesizer::Synthesizer(const motion::Database& database) : database_(database) {
  set_handler(pb::ParameterUpdate::kGeneric, [](const motion::Database& db, const pb::ParameterUpdate& update,
                                                double time_ms, motion::PoseView out) {
    const pb::Generic& generic = update.generic();
    if (generic.grid() >= db.grids().size()) return motion::JobStatus::Fail("generic: grid index out of range");
    std::array<float, motion::kMaxGridDimensions> values{};
    const std::size_t n = static_cast<std::size_t>(generic.values_size());
    if (n != db.grids()[generic.grid()].grid.dimensions() || n > values.size())
      return motion::JobStatus::Fail("generic: value count differs from the grid's dimensions");
    wire::generic_values(generic, {values.data(), n});
    const double elapsed_s = (time_ms - static_cast<double>(update.start_ms())) / 1000.0;
    return synthesize_grid(db, generic.grid(), {values.data(), n}, elapsed_s, out);
  });
  const auto reach = database.find_grid_index(wire::kReachGridName);
  if (reach && database.grids()[*reach].grid.dimensions() == 3) {
    const std::size_t grid = *reach;
    set_handler(pb::ParameterUpdate::kReachPose, [grid](const motion::Database& db, const pb::ParameterUpdate& update,
                                                        double, motion::PoseView out) {
      const motion::Vec3 target = wire::reach_target(update.reach_pose());
      const float params[3] = {target.x, target.y, target.z};
      return synthesize_grid(db, grid, params, 0.0, out);
    });
  }
}

void Synthesizer::set_handler(pb::ParameterUpdate::KindCase kind, Handler handler) {
  const auto index = static_cast<std::size_t>(kind);
  if (index < kKinds) handlers_[index] = std::move(handler);
}

bool Synthesizer::has_handler(pb::ParameterUpdate::KindCase kind) const {
  const auto index = static_cast<std::size_t>(kind);
  return index < kKinds && handlers_[index] != nullptr;
}

motion::JobStatus Synthesizer::synthesize(const pb::ParameterUpdate& update, double time_ms,
                                          motion::PoseView out) const {
  const auto index = static_cast<std::size_t>(update.kind_case());
  if (index >= kKinds || !handlers_[index]) {
    switch (update.kind_case()) {
      case pb::ParameterUpdate::kReachPose: return motion::JobStatus::Fail("synthesis: the database has no 3-D 'reach' grid");
      case pb::ParameterUpdate::kReachMotion: return motion::JobStatus::Fail("synthesis: no runtime for reach_motion yet");
      case pb::ParameterUpdate::kWalk: return motion::JobStatus::Fail("synthesis: no runtime for walk yet");
      case pb::ParameterUpdate::kWrite: return motion::JobStatus::Fail("synthesis: no runtime for write yet");
      case pb::ParameterUpdate::kHelix: return motion::JobStatus::Fail("synthesis: no runtime for helix yet");
      case pb::ParameterUpdate::kIdle: return motion::JobStatus::Fail("synthesis: no runtime for idle yet");
      default: return motion::JobStatus::Fail("synthesis: update carries no parameter kind");
    }
  }
  return handlers_[index](database_, update, time_ms, out);
}

}  // namespace interpose::client
