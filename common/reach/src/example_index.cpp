#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "interpose/reach/reach_query.h"

namespace interpose::reach {

using motion::JobStatus;

std::optional<ExampleIndex> ExampleIndex::Create(const ReachSpace& reach, const motion::MotionGrid& examples,
                                                 std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<ExampleIndex> {
    if (error) *error = "example index over '" + examples.name + "': " + why;
    return std::nullopt;
  };
  if (reach.skeleton == nullptr || reach.grid == nullptr) return fail("reach space is not bound");
  if (examples.kind != motion::MotionKind::kStaticPose || examples.sample_count != 1)
    return fail("examples must be static poses (kind kStaticPose, one sample per node)");
  if (examples.grid.dimensions() != 1) return fail("examples must be a 1-D grid over the example index");
  const std::uint32_t n = examples.grid.node_count();
  if (examples.poses.size() != static_cast<std::size_t>(n) * reach.floats_per_pose)
    return fail("pose array size does not match node_count * floats per pose of the skeleton");

  ExampleIndex index;
  index.reach_ = reach;
  index.examples_ = &examples;
  index.example_sites_.resize(n);
  for (std::uint32_t e = 0; e < n; ++e) {
    const motion::PoseConstView pose = index.example_pose(e);
    if (const char* why = motion::validate_pose(pose); why != nullptr)
      return fail("example " + std::to_string(e) + ": " + why);
    index.example_sites_[e] = reach.site_position(pose);
  }

  // Per cell: candidates within d0 + diagonal of the cell box (see header).
  const motion::RegularGrid& grid = reach.grid->grid;
  const Vec3 spacing(grid.axis(0).spacing, grid.axis(1).spacing, grid.axis(2).spacing);
  const float diagonal = glm::length(spacing);
  auto nearest_distance = [&](const Vec3& p) {
    float best = std::numeric_limits<float>::max();
    for (const Vec3& s : index.example_sites_) best = std::min(best, glm::length(s - p));
    return best;
  };
  index.cell_begin_.assign(grid.node_count() + 1, 0);
  std::array<std::uint32_t, 3> cells{grid.axis(0).nodes - 1, grid.axis(1).nodes - 1, grid.axis(2).nodes - 1};
  std::vector<std::vector<std::uint32_t>> per_node(grid.node_count());
  for (std::uint32_t k = 0; k < cells[2]; ++k)
    for (std::uint32_t j = 0; j < cells[1]; ++j)
      for (std::uint32_t i = 0; i < cells[0]; ++i) {
        const std::array<std::uint32_t, 3> node{i, j, k};
        const std::uint32_t base = grid.flat_index(node);
        const Vec3 lo(grid.axis(0).origin + spacing.x * static_cast<float>(i),
                      grid.axis(1).origin + spacing.y * static_cast<float>(j),
                      grid.axis(2).origin + spacing.z * static_cast<float>(k));
        const Vec3 hi = lo + spacing;
        float d0 = std::numeric_limits<float>::max();
        for (int c = 0; c < 8; ++c) {
          const Vec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
          d0 = std::min(d0, nearest_distance(corner));
        }
        const float radius = (d0 + diagonal) * 1.0001f + 1e-6f;
        for (std::uint32_t e = 0; e < n; ++e) {
          const Vec3 s = index.example_sites_[e];
          const Vec3 closest = glm::clamp(s, lo, hi);
          if (glm::length(s - closest) <= radius) per_node[base].push_back(e);
        }
      }
  for (std::uint32_t node = 0; node < grid.node_count(); ++node)
    index.cell_begin_[node + 1] = index.cell_begin_[node] + static_cast<std::uint32_t>(per_node[node].size());
  index.candidates_.reserve(index.cell_begin_.back());
  for (const auto& list : per_node) index.candidates_.insert(index.candidates_.end(), list.begin(), list.end());
  return index;
}

std::span<const std::uint32_t> ExampleIndex::cell_candidates(std::uint32_t base_node) const {
  return std::span<const std::uint32_t>(candidates_).subspan(cell_begin_[base_node],
                                                               cell_begin_[base_node + 1] - cell_begin_[base_node]);
}

JobStatus NearestExampleJob::Validate() const {
  if (index == nullptr) return JobStatus::Fail("NearestExampleJob: index is null");
  if (output.data == nullptr) return JobStatus::Fail("NearestExampleJob: output data is null");
  if (output.segment_count != index->reach().skeleton->segment_count())
    return JobStatus::Fail("NearestExampleJob: output segment count differs from the skeleton's");
  if (!std::isfinite(target.x) || !std::isfinite(target.y) || !std::isfinite(target.z))
    return JobStatus::Fail("NearestExampleJob: target is not finite");
  return JobStatus::Ok();
}

JobStatus NearestExampleJob::Run() const {
  if (JobStatus s = Validate(); !s) return s;
  const ReachSpace& space = index->reach();
  const std::array<float, 3> point{target.x, target.y, target.z};
  motion::GridLocation location;
  if (JobStatus s = space.grid->grid.Locate(point, &location); !s) return s;
  const Vec3 query = glm::clamp(target, space.lower(), space.upper());
  std::uint32_t best = 0;
  float best_distance = std::numeric_limits<float>::max();
  for (std::uint32_t e : index->cell_candidates(location.base_node)) {
    const float d = glm::length(index->example_site(e) - query);
    if (d < best_distance) best_distance = d, best = e;
  }
  const motion::PoseConstView pose = index->example_pose(best);
  std::memcpy(output.data, pose.data, space.floats_per_pose * sizeof(float));
  if (example) *example = best;
  if (outcome) {
    outcome->outside_mask = location.outside_mask;
    outcome->iterations = 0;
    outcome->hand = index->example_site(best);
    outcome->hand_error_m = glm::length(outcome->hand - target);
    outcome->converged = false;
  }
  return JobStatus::Ok();
}

}  // namespace interpose::reach
