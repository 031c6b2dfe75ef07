#include "interpose/catalog/default_database.h"

#include <chrono>
#include <exception>

#include "interpose/actions/reach_motion_builder.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/motions/synthetic_walker.h"

namespace interpose::catalog {

std::optional<motion::Database> build_default_database(DefaultDatabaseReport* report, std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<motion::MotionGrid> grids;
  DefaultDatabaseReport local;
  try {
    reach::ReachBuild reach = reach::build_default_reach_grid();
    local.reach = std::move(reach.report);
    grids.push_back(std::move(reach.grid));
    grids.push_back(reach::build_default_example_grid());
  } catch (const std::exception& e) {
    if (error) *error = std::string("default database: reach: ") + e.what();
    return std::nullopt;
  }
  // The gait builder assembles its own single-grid database; take its grid.
  std::string gait_error;
  auto gait = motions::synthetic_gait_database(&local.walk, &gait_error);
  if (!gait) {
    if (error) *error = "default database: walk: " + gait_error;
    return std::nullopt;
  }
  const motion::MotionGrid* walk = gait->find_grid(motions::kWalkGridName);
  if (walk == nullptr) {
    if (error) *error = "default database: walk: gait database has no grid 'walk'";
    return std::nullopt;
  }
  grids.push_back(*walk);
  grids.back().name = kWalkGrid;
  try {
    grids.push_back(actions::build_default_reach_motion_grid());
    grids.back().name = kReachMotionGrid;
  } catch (const std::exception& e) {
    if (error) *error = std::string("default database: reach motion: ") + e.what();
    return std::nullopt;
  }

  auto database = motion::Database::Create(motion::tracker_figure(), std::move(grids), error);
  local.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (database && report) *report = std::move(local);
  return database;
}

}  // namespace interpose::catalog
