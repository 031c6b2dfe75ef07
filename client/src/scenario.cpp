#include "interpose/client/scenario.h"

#include <array>
#include <vector>

#include "interpose/wire/quantize.h"

namespace interpose::client {

bool Scenario::Valid(const std::string& name) {
  return name == "reach" || name == "wave" || name == "walk" || name == "write" || name == "mixed";
}

pb::ParameterUpdate Scenario::next(const motion::Database& database) {
  static const std::array<const char*, 4> kMixed = {"reach", "walk", "wave", "write"};
  const std::string kind = name_ == "mixed" ? kMixed[step_ % kMixed.size()] : name_;
  ++step_;
  return make(kind, database);
}

pb::ParameterUpdate Scenario::make(const std::string& kind, const motion::Database& database) {
  pb::ParameterUpdate update;
  std::string error;
  auto in_axis = [&](const motion::GridAxis& axis) {
    return std::uniform_real_distribution<float>(axis.origin, axis.last())(rng_);
  };
  if (kind == "walk") {
    update.mutable_walk()->set_slope_cdeg(std::uniform_int_distribution<int>(-1000, 1000)(rng_));
    update.mutable_walk()->set_heading_cdeg(std::uniform_int_distribution<int>(-18000, 18000)(rng_));
    return update;
  }
  if (kind == "write") {
    static const std::array<const char*, 5> kWords = {"hello", "motion", "grid", "pyramid", "avatar"};
    pb::Write* write = update.mutable_write();
    write->set_text(kWords[std::uniform_int_distribution<std::size_t>(0, kWords.size() - 1)(rng_)]);
    write->mutable_board()->set_z_mm(600);
    write->mutable_board()->set_y_mm(1300);
    write->set_letter_height_mm(80);
    return update;
  }
  const motion::MotionGrid* reach = database.find_grid(wire::kReachGridName);
  if (kind == "reach" && reach && reach->grid.dimensions() == 3) {
    const motion::Vec3 target(in_axis(reach->grid.axis(0)), in_axis(reach->grid.axis(1)), in_axis(reach->grid.axis(2)));
    *update.mutable_reach_pose() = *wire::make_reach_pose(target, &error);
    return update;
  }
  // wave, or any kind whose grid is missing: a generic message.
  std::size_t grid = 0;
  if (auto wave = database.find_grid_index("wave"); wave) grid = *wave;
  if (database.grids().empty()) {
    update.mutable_idle();
    return update;
  }
  const motion::MotionGrid& g = database.grids()[grid];
  std::vector<float> values;
  for (std::size_t d = 0; d < g.grid.dimensions(); ++d) values.push_back(in_axis(g.grid.axis(d)));
  *update.mutable_generic() = *wire::make_generic(static_cast<std::uint32_t>(grid), values, &error);
  return update;
}

}  // namespace interpose::client
