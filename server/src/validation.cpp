#include "interpose/server/validation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interpose/wire/protocol.h"
#include "interpose/writing/layout.h"

namespace interpose::server {
namespace {

// Integer range [lo, hi] (in 1/scale units) whose dequantized floats
// (q / scale, one IEEE division as in wire/quantize.h) lie inside [origin, last].
struct IntRange {
  std::int64_t lo, hi;
};
IntRange axis_range(const motion::GridAxis& axis, double scale) {
  const float fscale = static_cast<float>(scale);
  auto dequantized = [&](std::int64_t q) { return static_cast<float>(q) / fscale; };
  std::int64_t lo = std::llround(static_cast<double>(axis.origin) * scale);
  while (dequantized(lo) < axis.origin) ++lo;
  std::int64_t hi = std::llround(static_cast<double>(axis.last()) * scale);
  while (dequantized(hi) > axis.last()) --hi;
  return {lo, hi};
}

// The clamp of v into range; on change appends a warning naming what.
std::int64_t clamped(std::int64_t v, IntRange range, const std::string& what, const char* unit,
                     std::vector<ValidationWarning>* warnings) {
  const std::int64_t c = std::clamp(v, range.lo, range.hi);
  if (c != v)
    warnings->push_back({pb::WARNING_PARAMETER_CLAMPED, what + " = " + std::to_string(v) + " " + unit +
                                                            " is outside [" + std::to_string(range.lo) + ", " +
                                                            std::to_string(range.hi) + "]; clamped to " +
                                                            std::to_string(c)});
  return c;
}

// Clamps one integer field of a generated message in place, by its getter and setter.
template <typename Message, typename T>
void clamp_field(Message* message, T (Message::*get)() const, void (Message::*set)(T), IntRange range,
                 const std::string& what, const char* unit, std::vector<ValidationWarning>* warnings) {
  const std::int64_t v = (message->*get)();
  if (const std::int64_t c = clamped(v, range, what, unit, warnings); c != v) (message->*set)(static_cast<T>(c));
}

// Clamps a hand target to the box of grid `grid_name` (dimensions 0, 1, 2:
// hand x, y, z in metres), the grid the client synthesizes this kind from
// (client/src/synthesis.cpp: reach_pose from kReachGridName, reach_motion from
// kReachMotionGridName), so every client plays back the clamped target.
template <typename Target>
std::string validate_reach(const motion::Database& database, const char* kind, const char* grid_name, Target* target,
                           std::vector<ValidationWarning>* warnings) {
  const motion::MotionGrid* grid = database.find_grid(grid_name);
  if (!grid || grid->grid.dimensions() != 3)
    return std::string(kind) + ": the database has no 3-dimensional '" + grid_name + "' grid";
  const std::string of_grid = " (grid '" + std::string(grid_name) + "')";
  clamp_field(target, &Target::x_mm, &Target::set_x_mm, axis_range(grid->grid.axis(0), 1000.0),
              std::string(kind) + " x" + of_grid, "mm", warnings);
  clamp_field(target, &Target::y_mm, &Target::set_y_mm, axis_range(grid->grid.axis(1), 1000.0),
              std::string(kind) + " y" + of_grid, "mm", warnings);
  clamp_field(target, &Target::z_mm, &Target::set_z_mm, axis_range(grid->grid.axis(2), 1000.0),
              std::string(kind) + " z" + of_grid, "mm", warnings);
  return {};
}

}  // namespace

ValidationResult validate_update(const motion::Database& database, const ServerConfig& config,
                                 std::uint32_t avatar, std::uint64_t now_ms, pb::ParameterUpdate* update) {
  ValidationResult result;
  auto& warnings = result.warnings;
  if (update->avatar() != 0 && update->avatar() != avatar)
    warnings.push_back({pb::WARNING_AVATAR_ID_OVERWRITTEN, "avatar id " + std::to_string(update->avatar()) +
                                                               " in the update ignored; this session is avatar " +
                                                               std::to_string(avatar)});
  update->set_avatar(avatar);

  if (update->start_ms() == 0) {
    update->set_start_ms(now_ms);
  } else {
    const std::uint64_t lo = now_ms > config.max_start_lag_ms ? now_ms - config.max_start_lag_ms : 0;
    const std::uint64_t hi = now_ms + config.max_start_lead_ms;
    const std::uint64_t clamped = std::clamp<std::uint64_t>(update->start_ms(), lo, hi);
    if (clamped != update->start_ms()) {
      warnings.push_back({pb::WARNING_START_TIME_CLAMPED, "start_ms " + std::to_string(update->start_ms()) +
                                                              " is outside [" + std::to_string(lo) + ", " +
                                                              std::to_string(hi) + "] (server now " +
                                                              std::to_string(now_ms) + "); clamped"});
      update->set_start_ms(clamped);
    }
  }

  const IntRange coordinate{-config.max_coordinate_mm, config.max_coordinate_mm};
  constexpr IntRange kHeading{-18000, 18000};
  if (update->has_anchor()) {
    pb::Anchor* anchor = update->mutable_anchor();
    clamp_field(anchor, &pb::Anchor::x_mm, &pb::Anchor::set_x_mm, coordinate, "anchor x", "mm", &warnings);
    clamp_field(anchor, &pb::Anchor::y_mm, &pb::Anchor::set_y_mm, coordinate, "anchor y", "mm", &warnings);
    clamp_field(anchor, &pb::Anchor::z_mm, &pb::Anchor::set_z_mm, coordinate, "anchor z", "mm", &warnings);
    clamp_field(anchor, &pb::Anchor::heading_cdeg, &pb::Anchor::set_heading_cdeg, kHeading, "anchor heading", "cdeg",
                &warnings);
    if (anchor->phase_q16() > 0xffffu) {
      result.error = "anchor phase_q16 = " + std::to_string(anchor->phase_q16()) + " is outside [0, 65535]";
      return result;
    }
  }
  switch (update->kind_case()) {
    case pb::ParameterUpdate::kReachPose:
      result.error =
          validate_reach(database, "reach_pose", wire::kReachGridName, update->mutable_reach_pose(), &warnings);
      break;
    case pb::ParameterUpdate::kReachMotion:
      result.error = validate_reach(database, "reach_motion", wire::kReachMotionGridName,
                                    update->mutable_reach_motion(), &warnings);
      break;
    case pb::ParameterUpdate::kWalk: {
      IntRange slope_range{-config.max_slope_cdeg, config.max_slope_cdeg};
      if (const motion::MotionGrid* grid = database.find_grid(wire::kWalkGridName); grid && grid->grid.dimensions() >= 1)
        slope_range = axis_range(grid->grid.axis(0), 100.0);  // walk grid dimension 0: slope in degrees
      clamp_field(update->mutable_walk(), &pb::Walk::slope_cdeg, &pb::Walk::set_slope_cdeg, slope_range, "walk slope",
                  "cdeg", &warnings);
      break;
    }
    case pb::ParameterUpdate::kWrite: {
      pb::Write* write = update->mutable_write();
      if (write->text().empty()) {
        result.error = "write: empty text";
        break;
      }
      if (write->text().size() > config.max_text_length) {
        result.error = "write: text of " + std::to_string(write->text().size()) + " bytes exceeds " +
                       std::to_string(config.max_text_length);
        break;
      }
      // The rule of writing::layout_text, so an accepted Write never fails to lay out on a client.
      if (std::string why = writing::text_error(write->text()); !why.empty()) {
        result.error = "write: " + why;
        break;
      }
      pb::BoardPose* board = write->mutable_board();
      using B = pb::BoardPose;
      clamp_field(board, &B::x_mm, &B::set_x_mm, coordinate, "write board x", "mm", &warnings);
      clamp_field(board, &B::y_mm, &B::set_y_mm, coordinate, "write board y", "mm", &warnings);
      clamp_field(board, &B::z_mm, &B::set_z_mm, coordinate, "write board z", "mm", &warnings);
      clamp_field(board, &B::heading_cdeg, &B::set_heading_cdeg, kHeading, "write board heading", "cdeg", &warnings);
      clamp_field(board, &B::tilt_cdeg, &B::set_tilt_cdeg, {-9000, 9000}, "write board tilt", "cdeg", &warnings);
      clamp_field(write, &pb::Write::letter_height_mm, &pb::Write::set_letter_height_mm, {1, config.max_letter_height_mm},
                  "write letter height", "mm", &warnings);
      break;
    }
    case pb::ParameterUpdate::kHelix: {
      pb::Helix* helix = update->mutable_helix();
      using H = pb::Helix;
      clamp_field(helix, &H::centre_x_mm, &H::set_centre_x_mm, coordinate, "helix centre x", "mm", &warnings);
      clamp_field(helix, &H::centre_y_mm, &H::set_centre_y_mm, coordinate, "helix centre y", "mm", &warnings);
      clamp_field(helix, &H::centre_z_mm, &H::set_centre_z_mm, coordinate, "helix centre z", "mm", &warnings);
      clamp_field(helix, &H::axis_heading_cdeg, &H::set_axis_heading_cdeg, kHeading, "helix axis heading", "cdeg",
                  &warnings);
      clamp_field(helix, &H::turns_cturn, &H::set_turns_cturn, {1, kMaxHelixTurnsCturn}, "helix turns", "cturn",
                  &warnings);
      clamp_field(helix, &H::radius_mm, &H::set_radius_mm, {1, config.max_coordinate_mm}, "helix radius", "mm",
                  &warnings);
      clamp_field(helix, &H::rise_mm_per_turn, &H::set_rise_mm_per_turn, coordinate, "helix rise per turn", "mm",
                  &warnings);
      break;
    }
    case pb::ParameterUpdate::kIdle:
      break;
    case pb::ParameterUpdate::kGeneric: {
      pb::Generic* generic = update->mutable_generic();
      if (generic->grid() >= database.grids().size()) {
        result.error = "generic: grid " + std::to_string(generic->grid()) + " does not exist (the database has " +
                       std::to_string(database.grids().size()) + ")";
        break;
      }
      const motion::MotionGrid& grid = database.grids()[generic->grid()];
      if (static_cast<std::size_t>(generic->values_size()) != grid.grid.dimensions()) {
        result.error = "generic: grid " + std::to_string(generic->grid()) + " '" + grid.name + "' takes " +
                       std::to_string(grid.grid.dimensions()) + " values, got " +
                       std::to_string(generic->values_size());
        break;
      }
      for (int d = 0; d < generic->values_size(); ++d) {
        const std::int64_t c =
            clamped(generic->values(d), axis_range(grid.grid.axis(static_cast<std::size_t>(d)), 1000.0),
                    "generic grid '" + grid.name + "' parameter '" + grid.parameter_names[static_cast<std::size_t>(d)] + "'",
                    "milli-units", &warnings);
        generic->set_values(d, static_cast<std::int32_t>(c));
      }
      break;
    }
    case pb::ParameterUpdate::KIND_NOT_SET:
      result.error = "update carries no parameter kind";
      break;
  }
  return result;
}

}  // namespace interpose::server
