#include "interpose/motion/grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace interpose::motion {

std::optional<RegularGrid> RegularGrid::Create(std::span<const GridAxis> axes, std::string* error) {
  auto fail = [&](std::string why) -> std::optional<RegularGrid> {
    if (error) *error = "grid: " + std::move(why);
    return std::nullopt;
  };
  if (axes.empty() || axes.size() > kMaxGridDimensions)
    return fail("dimension count " + std::to_string(axes.size()) + " outside [1, " +
                std::to_string(kMaxGridDimensions) + "]");
  RegularGrid grid;
  grid.dimensions_ = axes.size();
  std::uint64_t total = 1;
  for (std::size_t d = 0; d < axes.size(); ++d) {
    const GridAxis& a = axes[d];
    const std::string where = "axis " + std::to_string(d) + ": ";
    if (!std::isfinite(a.origin)) return fail(where + "origin is not finite");
    if (!std::isfinite(a.spacing) || !(a.spacing > 0.0f)) return fail(where + "spacing must be finite and > 0");
    if (a.nodes < 2) return fail(where + "needs at least 2 nodes, has " + std::to_string(a.nodes));
    if (!std::isfinite(a.last())) return fail(where + "last node is not finite");
    grid.axes_[d] = a;
    grid.strides_[d] = static_cast<std::uint32_t>(total);
    total *= a.nodes;
    if (total > std::numeric_limits<std::uint32_t>::max()) return fail("more than 2^32 - 1 nodes");
  }
  grid.node_count_ = static_cast<std::uint32_t>(total);
  return grid;
}

std::uint32_t RegularGrid::flat_index(std::span<const std::uint32_t> node) const {
  std::uint32_t flat = 0;
  for (std::size_t d = 0; d < dimensions_ && d < node.size(); ++d) flat += node[d] * strides_[d];
  return flat;
}

void RegularGrid::node_parameter(std::uint32_t flat, std::span<float> out) const {
  for (std::size_t d = 0; d < dimensions_ && d < out.size(); ++d) {
    const std::uint32_t i = (flat / strides_[d]) % axes_[d].nodes;
    out[d] = axes_[d].origin + axes_[d].spacing * static_cast<float>(i);
  }
}

JobStatus RegularGrid::Locate(std::span<const float> target, GridLocation* out) const {
  if (out == nullptr) return JobStatus::Fail("RegularGrid::Locate: output is null");
  if (target.size() != dimensions_) return JobStatus::Fail("RegularGrid::Locate: target dimension count differs from the grid's");
  out->dimensions = static_cast<std::uint32_t>(dimensions_);
  out->outside_mask = 0;
  out->base_node = 0;
  for (std::size_t d = 0; d < dimensions_; ++d) {
    if (!std::isfinite(target[d])) return JobStatus::Fail("RegularGrid::Locate: target coordinate is not finite");
    const GridAxis& a = axes_[d];
    // Double keeps (t - origin) / spacing exact enough that a target on a node
    // lands on it with u == 0 (or u == 1 on the last node).
    double position = (static_cast<double>(target[d]) - a.origin) / a.spacing;
    // A node parameter computed in float (origin + spacing * i) can miss the
    // node by a few ulps, which would give u = 0.9999999 instead of 0 or report
    // the last node as outside. Snap to the node within that rounding.
    const double nearest = std::nearbyint(position);
    const double magnitude = std::max({std::fabs(static_cast<double>(target[d])), std::fabs(static_cast<double>(a.origin)),
                                       std::fabs(static_cast<double>(a.last()))});
    if (std::fabs(position - nearest) * a.spacing <= 4.0 * std::numeric_limits<float>::epsilon() * magnitude)
      position = nearest;
    const double last_cell = a.nodes - 2;
    double cell;
    double u;
    if (position < 0.0) {
      out->outside_mask |= 1u << d;
      cell = 0.0, u = 0.0;
    } else if (position > last_cell + 1.0) {
      out->outside_mask |= 1u << d;
      cell = last_cell, u = 1.0;
    } else {
      cell = std::floor(position);
      if (cell > last_cell) cell = last_cell;  // exactly on the last node: last cell, u = 1
      u = position - cell;
    }
    out->cell[d] = static_cast<std::uint32_t>(cell);
    out->coefficient[d] = static_cast<float>(u);
    out->base_node += out->cell[d] * strides_[d];
  }
  const std::uint32_t corners = 1u << dimensions_;
  for (std::uint32_t c = 0; c < corners; ++c) {
    std::uint32_t node = out->base_node;
    for (std::size_t d = 0; d < dimensions_; ++d)
      if (c & (1u << d)) node += strides_[d];
    out->corner_nodes[c] = node;
  }
  return JobStatus::Ok();
}

}  // namespace interpose::motion
