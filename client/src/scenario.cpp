#include "interpose/client/scenario.h"

#include <array>
#include <string>
#include <vector>

#include "interpose/wire/quantize.h"

namespace interpose::client {

namespace {

constexpr std::array<std::string_view, 6> kKinds = {"reach", "reach-motion", "walk", "write", "helix", "generic"};

}  // namespace

bool Scenario::Valid(std::string_view name) {
  if (name == "mixed") return true;
  for (std::string_view kind : kKinds)
    if (name == kind) return true;
  return false;
}

const char* Scenario::Names() {
  static const std::string names = [] {
    std::string out;
    for (std::string_view kind : kKinds) out.append(kind).append(" | ");
    return out + "mixed";
  }();
  return names.c_str();
}

pb::ParameterUpdate Scenario::next(const motion::Database& database) {
  const std::string_view kind = name_ == "mixed" ? kKinds[step_ % kKinds.size()] : std::string_view(name_);
  ++step_;
  return make(kind, database);
}

pb::ParameterUpdate Scenario::generic(const motion::Database& database, std::size_t grid) {
  pb::ParameterUpdate update;
  if (database.grids().empty()) {
    update.mutable_idle();
    return update;
  }
  const motion::MotionGrid& g = database.grids()[grid];
  std::vector<float> values;
  for (std::size_t d = 0; d < g.grid.dimensions(); ++d)
    values.push_back(std::uniform_real_distribution<float>(g.grid.axis(d).origin, g.grid.axis(d).last())(rng_));
  std::string error;
  *update.mutable_generic() = *wire::make_generic(static_cast<std::uint32_t>(grid), values, &error);
  return update;
}

pb::ParameterUpdate Scenario::make(std::string_view kind, const motion::Database& database) {
  pb::ParameterUpdate update;
  auto uniform = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng_); };
  auto mm = [&](float lo_m, float hi_m) { return static_cast<std::int32_t>(std::lround(uniform(lo_m, hi_m) * 1000.0f)); };
  // Targets inside a 3-D grid's box, shrunk by 5 % on each side.
  auto target_in = [&](const motion::MotionGrid& grid, std::int32_t* x, std::int32_t* y, std::int32_t* z) {
    std::int32_t* out[3] = {x, y, z};
    for (std::size_t d = 0; d < 3; ++d) {
      const motion::GridAxis& a = grid.grid.axis(d);
      const float margin = 0.05f * (a.last() - a.origin);
      *out[d] = mm(a.origin + margin, a.last() - margin);
    }
  };
  const motion::MotionGrid* reach = database.find_grid(wire::kReachGridName);
  const bool has_reach = reach && reach->grid.dimensions() == 3;
  if (kind == "reach" && has_reach) {
    pb::ReachPose* r = update.mutable_reach_pose();
    std::int32_t x, y, z;
    target_in(*reach, &x, &y, &z);
    r->set_x_mm(x), r->set_y_mm(y), r->set_z_mm(z);
    return update;
  }
  if (const motion::MotionGrid* grid = database.find_grid(wire::kReachMotionGridName);
      kind == "reach-motion" && grid && grid->grid.dimensions() == 3) {
    pb::ReachMotion* r = update.mutable_reach_motion();
    std::int32_t x, y, z;
    target_in(*grid, &x, &y, &z);
    r->set_x_mm(x), r->set_y_mm(y), r->set_z_mm(z);
    return update;
  }
  if (const motion::MotionGrid* grid = database.find_grid(wire::kWalkGridName); kind == "walk" && grid) {
    const motion::GridAxis& slope = grid->grid.axis(0);
    update.mutable_walk()->set_slope_cdeg(static_cast<std::int32_t>(std::lround(uniform(slope.origin, slope.last()) * 100.0f)));
    if (step_ % 2 == 0) update.mutable_anchor()->set_heading_cdeg(std::uniform_int_distribution<int>(-18000, 18000)(rng_));
    return update;
  }
  if (kind == "write" && has_reach) {
    static constexpr std::array<const char*, 6> kWords = {"HELLO", "MOTION", "GRID", "PYRAMID", "AVATAR", "42"};
    pb::Write* write = update.mutable_write();
    write->set_text(kWords[std::uniform_int_distribution<std::size_t>(0, kWords.size() - 1)(rng_)]);
    // A board in front of the figure, the text starting at the right hand's side.
    write->mutable_board()->set_x_mm(mm(-0.30f, -0.20f));
    write->mutable_board()->set_y_mm(mm(1.25f, 1.40f));
    write->mutable_board()->set_z_mm(mm(0.40f, 0.45f));
    write->set_letter_height_mm(static_cast<std::uint32_t>(mm(0.05f, 0.08f)));
    return update;
  }
  if (kind == "helix" && has_reach) {
    pb::Helix* helix = update.mutable_helix();
    helix->set_centre_x_mm(mm(-0.20f, -0.10f));
    helix->set_centre_y_mm(mm(1.10f, 1.30f));
    helix->set_centre_z_mm(mm(0.30f, 0.40f));
    helix->set_radius_mm(static_cast<std::uint32_t>(mm(0.06f, 0.12f)));
    helix->set_rise_mm_per_turn(mm(0.02f, 0.05f));
    helix->set_turns_cturn(std::uniform_int_distribution<std::uint32_t>(150, 250)(rng_));
    return update;
  }
  // generic, or any kind whose grid is missing.
  const std::size_t grids = database.grids().size();
  const std::size_t grid = kind == "generic" && grids > 0 ? std::uniform_int_distribution<std::size_t>(0, grids - 1)(rng_) : 0;
  return generic(database, grid);
}

}  // namespace interpose::client
