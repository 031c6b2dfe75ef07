#include "interpose/motion/database.h"

#include <cmath>
#include <unordered_set>

namespace interpose::motion {

std::optional<Database> Database::Create(Skeleton skeleton, std::vector<MotionGrid> grids, std::string* error) {
  auto fail = [&](std::string why) -> std::optional<Database> {
    if (error) *error = "database: " + std::move(why);
    return std::nullopt;
  };
  const std::size_t segments = skeleton.segment_count();
  const std::size_t floats = pose_float_count(segments);
  std::unordered_set<std::string> names;
  for (std::size_t g = 0; g < grids.size(); ++g) {
    const MotionGrid& m = grids[g];
    const std::string where = "grid " + std::to_string(g) + " '" + m.name + "': ";
    if (m.name.empty()) return fail("grid " + std::to_string(g) + " has an empty name");
    if (!names.insert(m.name).second) return fail(where + "duplicate grid name");
    if (m.grid.dimensions() == 0) return fail(where + "grid has no dimensions");
    if (m.parameter_names.size() != m.grid.dimensions())
      return fail(where + "needs one parameter name per dimension");
    if (!m.parameter_site.empty() && !skeleton.find_site(m.parameter_site))
      return fail(where + "parameter site '" + m.parameter_site + "' is not in the skeleton");
    if (m.sample_count == 0) return fail(where + "sample_count must be >= 1");
    if (m.kind == MotionKind::kStaticPose && m.sample_count != 1)
      return fail(where + "a static-pose grid has exactly 1 sample per node");
    if (m.kind != MotionKind::kStaticPose && m.kind != MotionKind::kFinite && m.kind != MotionKind::kCycle)
      return fail(where + "unknown motion kind");
    const std::size_t nodes = m.grid.node_count();
    if (m.durations.size() != nodes)
      return fail(where + "has " + std::to_string(m.durations.size()) + " durations for " + std::to_string(nodes) +
                  " nodes");
    if (!m.key_times.empty() && m.key_times.size() != nodes) return fail(where + "key_times must be empty or one per node");
    if (!m.cycle_displacements.empty() && m.cycle_displacements.size() != nodes)
      return fail(where + "cycle_displacements must be empty or one per node");
    if (!m.cycle_rotations.empty() && m.cycle_rotations.size() != nodes)
      return fail(where + "cycle_rotations must be empty or one per node (has " +
                  std::to_string(m.cycle_rotations.size()) + ", nodes " + std::to_string(nodes) + ")");
    const std::size_t expected = nodes * m.sample_count * floats;
    if (m.poses.size() != expected)
      return fail(where + "has " + std::to_string(m.poses.size()) + " pose floats, expected " +
                  std::to_string(expected));
    for (std::size_t n = 0; n < nodes; ++n) {
      const float d = m.durations[n];
      if (!std::isfinite(d) || d < 0.0f) return fail(where + "node " + std::to_string(n) + ": duration not finite and >= 0");
      if (m.sample_count > 1 && !(d > 0.0f)) return fail(where + "node " + std::to_string(n) + ": a motion needs a duration > 0");
      if (!m.key_times.empty() && !(m.key_times[n] >= 0.0f && m.key_times[n] <= 1.0f))
        return fail(where + "node " + std::to_string(n) + ": key time outside [0, 1]");
      if (!m.cycle_displacements.empty() && !is_finite(m.cycle_displacements[n]))
        return fail(where + "node " + std::to_string(n) + ": cycle displacement not finite");
      if (!m.cycle_rotations.empty() && !is_unit(m.cycle_rotations[n]))
        return fail(where + "node " + std::to_string(n) + ": cycle rotation is not a unit quaternion");
      for (std::uint32_t s = 0; s < m.sample_count; ++s) {
        const PoseConstView pose{m.poses.data() + (n * m.sample_count + s) * floats, segments};
        std::size_t bad = 0;
        if (const char* why = validate_pose(pose, &bad))
          return fail(where + "node " + std::to_string(n) + " sample " + std::to_string(s) + " segment " +
                      std::to_string(bad) + ": " + why);
      }
    }
  }
  return Database(std::move(skeleton), std::move(grids));
}

const MotionGrid* Database::find_grid(std::string_view name) const {
  const auto index = find_grid_index(name);
  return index ? &grids_[*index] : nullptr;
}

std::optional<std::size_t> Database::find_grid_index(std::string_view name) const {
  for (std::size_t i = 0; i < grids_.size(); ++i)
    if (grids_[i].name == name) return i;
  return std::nullopt;
}

PoseConstView Database::node_pose(std::size_t grid, std::uint32_t node, std::uint32_t sample) const {
  const MotionGrid& m = grids_[grid];
  return {m.poses.data() + (static_cast<std::size_t>(node) * m.sample_count + sample) * floats_per_pose(),
          skeleton_.segment_count()};
}

std::size_t Database::payload_bytes() const {
  std::size_t bytes = 0;
  for (const MotionGrid& m : grids_)
    bytes += sizeof(float) * (m.poses.size() + m.durations.size() + m.key_times.size()) +
             sizeof(Vec3) * m.cycle_displacements.size() + sizeof(Quat) * m.cycle_rotations.size();
  return bytes;
}

}  // namespace interpose::motion
