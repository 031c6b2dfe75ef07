#include "interpose/server/validation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interpose/wire/protocol.h"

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

// Clamps *value into range; on change appends a warning naming what.
void clamp_into(std::int32_t* value, IntRange range, const std::string& what, const char* unit,
                std::vector<ValidationWarning>* warnings) {
  const std::int64_t v = *value;
  const std::int64_t c = std::clamp(v, range.lo, range.hi);
  if (c == v) return;
  *value = static_cast<std::int32_t>(c);
  warnings->push_back({pb::WARNING_PARAMETER_CLAMPED, what + " = " + std::to_string(v) + " " + unit +
                                                          " is outside [" + std::to_string(range.lo) + ", " +
                                                          std::to_string(range.hi) + "]; clamped to " +
                                                          std::to_string(c)});
}

template <typename Target>
std::string validate_reach(const motion::Database& database, const char* kind, Target* target,
                           std::vector<ValidationWarning>* warnings) {
  const motion::MotionGrid* grid = database.find_grid(wire::kReachGridName);
  if (!grid || grid->grid.dimensions() != 3)
    return std::string(kind) + ": the database has no 3-dimensional '" + wire::kReachGridName + "' grid";
  std::int32_t x = target->x_mm(), y = target->y_mm(), z = target->z_mm();
  clamp_into(&x, axis_range(grid->grid.axis(0), 1000.0), std::string(kind) + " x", "mm", warnings);
  clamp_into(&y, axis_range(grid->grid.axis(1), 1000.0), std::string(kind) + " y", "mm", warnings);
  clamp_into(&z, axis_range(grid->grid.axis(2), 1000.0), std::string(kind) + " z", "mm", warnings);
  target->set_x_mm(x);
  target->set_y_mm(y);
  target->set_z_mm(z);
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
  if (update->has_anchor()) {
    pb::Anchor* anchor = update->mutable_anchor();
    std::int32_t v = anchor->x_mm();
    clamp_into(&v, coordinate, "anchor x", "mm", &warnings);
    anchor->set_x_mm(v);
    v = anchor->y_mm();
    clamp_into(&v, coordinate, "anchor y", "mm", &warnings);
    anchor->set_y_mm(v);
    v = anchor->z_mm();
    clamp_into(&v, coordinate, "anchor z", "mm", &warnings);
    anchor->set_z_mm(v);
    v = anchor->heading_cdeg();
    clamp_into(&v, {-18000, 18000}, "anchor heading", "cdeg", &warnings);
    anchor->set_heading_cdeg(v);
    if (anchor->phase_q16() > 0xffffu) {
      result.error = "anchor phase_q16 = " + std::to_string(anchor->phase_q16()) + " is outside [0, 65535]";
      return result;
    }
  }
  switch (update->kind_case()) {
    case pb::ParameterUpdate::kReachPose:
      result.error = validate_reach(database, "reach_pose", update->mutable_reach_pose(), &warnings);
      break;
    case pb::ParameterUpdate::kReachMotion:
      result.error = validate_reach(database, "reach_motion", update->mutable_reach_motion(), &warnings);
      break;
    case pb::ParameterUpdate::kWalk: {
      pb::Walk* walk = update->mutable_walk();
      std::int32_t slope = walk->slope_cdeg();
      IntRange slope_range{-config.max_slope_cdeg, config.max_slope_cdeg};
      if (const motion::MotionGrid* grid = database.find_grid("walk"); grid && grid->grid.dimensions() >= 1)
        slope_range = axis_range(grid->grid.axis(0), 100.0);  // walk grid dimension 0: slope in degrees
      clamp_into(&slope, slope_range, "walk slope", "cdeg", &warnings);
      walk->set_slope_cdeg(slope);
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
      for (const char c : write->text())
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
          result.error = "write: text holds a byte outside printable ASCII (" +
                         std::to_string(static_cast<unsigned char>(c)) + ")";
          break;
        }
      if (!result.error.empty()) break;
      pb::BoardPose* board = write->mutable_board();
      std::int32_t v = board->x_mm();
      clamp_into(&v, coordinate, "write board x", "mm", &warnings);
      board->set_x_mm(v);
      v = board->y_mm();
      clamp_into(&v, coordinate, "write board y", "mm", &warnings);
      board->set_y_mm(v);
      v = board->z_mm();
      clamp_into(&v, coordinate, "write board z", "mm", &warnings);
      board->set_z_mm(v);
      v = board->heading_cdeg();
      clamp_into(&v, {-18000, 18000}, "write board heading", "cdeg", &warnings);
      board->set_heading_cdeg(v);
      v = board->tilt_cdeg();
      clamp_into(&v, {-9000, 9000}, "write board tilt", "cdeg", &warnings);
      board->set_tilt_cdeg(v);
      const std::uint32_t h = write->letter_height_mm();
      const std::uint32_t hc = std::clamp<std::uint32_t>(h, 1, config.max_letter_height_mm);
      if (hc != h) {
        warnings.push_back({pb::WARNING_PARAMETER_CLAMPED, "write letter height " + std::to_string(h) +
                                                               " mm is outside [1, " +
                                                               std::to_string(config.max_letter_height_mm) +
                                                               "]; clamped"});
        write->set_letter_height_mm(hc);
      }
      break;
    }
    case pb::ParameterUpdate::kHelix: {
      pb::Helix* helix = update->mutable_helix();
      std::int32_t v = helix->centre_x_mm();
      clamp_into(&v, coordinate, "helix centre x", "mm", &warnings);
      helix->set_centre_x_mm(v);
      v = helix->centre_y_mm();
      clamp_into(&v, coordinate, "helix centre y", "mm", &warnings);
      helix->set_centre_y_mm(v);
      v = helix->centre_z_mm();
      clamp_into(&v, coordinate, "helix centre z", "mm", &warnings);
      helix->set_centre_z_mm(v);
      v = helix->axis_heading_cdeg();
      clamp_into(&v, {-18000, 18000}, "helix axis heading", "cdeg", &warnings);
      helix->set_axis_heading_cdeg(v);
      const std::uint32_t turns = helix->turns_cturn();
      const std::uint32_t turns_clamped = std::clamp<std::uint32_t>(turns, 1, kMaxHelixTurnsCturn);
      if (turns_clamped != turns) {
        warnings.push_back({pb::WARNING_PARAMETER_CLAMPED, "helix turns " + std::to_string(turns) +
                                                               " cturn is outside [1, " +
                                                               std::to_string(kMaxHelixTurnsCturn) + "]; clamped"});
        helix->set_turns_cturn(turns_clamped);
      }
      const std::uint32_t r = helix->radius_mm();
      const std::uint32_t rc = std::clamp<std::uint32_t>(r, 1, static_cast<std::uint32_t>(config.max_coordinate_mm));
      if (rc != r) {
        warnings.push_back({pb::WARNING_PARAMETER_CLAMPED,
                            "helix radius " + std::to_string(r) + " mm is outside [1, " +
                                std::to_string(config.max_coordinate_mm) + "]; clamped"});
        helix->set_radius_mm(rc);
      }
      v = helix->rise_mm_per_turn();
      clamp_into(&v, coordinate, "helix rise per turn", "mm", &warnings);
      helix->set_rise_mm_per_turn(v);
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
        std::int32_t v = generic->values(d);
        clamp_into(&v, axis_range(grid.grid.axis(static_cast<std::size_t>(d)), 1000.0),
                   "generic grid '" + grid.name + "' parameter '" + grid.parameter_names[static_cast<std::size_t>(d)] + "'",
                   "milli-units", &warnings);
        generic->set_values(d, v);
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
