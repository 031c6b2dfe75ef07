#include "interpose/wire/quantize.h"

#include <cmath>
#include <limits>

namespace interpose::wire {

std::optional<std::int32_t> quantize(double value, double scale, const char* what, std::string* error) {
  const double scaled = std::round(value * scale);
  if (!std::isfinite(value)) {
    if (error) *error = std::string(what) + " is not finite";
    return std::nullopt;
  }
  if (scaled < static_cast<double>(std::numeric_limits<std::int32_t>::min()) ||
      scaled > static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
    if (error) *error = std::string(what) + " = " + std::to_string(value) + " does not fit the wire's 32-bit range";
    return std::nullopt;
  }
  return static_cast<std::int32_t>(scaled);
}

std::optional<pb::ReachPose> make_reach_pose(const motion::Vec3& target_m, std::string* error) {
  const auto x = quantize(target_m.x, 1000.0, "reach target x", error);
  const auto y = quantize(target_m.y, 1000.0, "reach target y", error);
  const auto z = quantize(target_m.z, 1000.0, "reach target z", error);
  if (!x || !y || !z) return std::nullopt;
  pb::ReachPose pose;
  pose.set_x_mm(*x);
  pose.set_y_mm(*y);
  pose.set_z_mm(*z);
  return pose;
}

motion::Vec3 reach_target(const pb::ReachPose& pose) {
  return {metres_from_mm(pose.x_mm()), metres_from_mm(pose.y_mm()), metres_from_mm(pose.z_mm())};
}

std::optional<pb::Generic> make_generic(std::uint32_t grid, std::span<const float> values, std::string* error) {
  pb::Generic generic;
  generic.set_grid(grid);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string what = "generic parameter " + std::to_string(i);
    const auto q = quantize(values[i], 1000.0, what.c_str(), error);
    if (!q) return std::nullopt;
    generic.add_values(*q);
  }
  return generic;
}

pb::Anchor carried_anchor(const pb::ParameterUpdate& previous) {
  pb::Anchor anchor = previous.anchor();
  anchor.set_phase_q16(0);
  return anchor;
}

void carry_anchor(const pb::ParameterUpdate& previous, pb::ParameterUpdate* next) {
  if (!next->has_anchor() && previous.has_anchor()) *next->mutable_anchor() = carried_anchor(previous);
}

void generic_values(const pb::Generic& generic, std::span<float> out) {
  for (std::size_t i = 0; i < out.size() && i < static_cast<std::size_t>(generic.values_size()); ++i)
    out[i] = value_from_milli(generic.values(static_cast<int>(i)));
}

}  // namespace interpose::wire
