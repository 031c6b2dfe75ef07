#pragma once
// Shared test data: a database with the default static reach grid ("reach")
// and the default reach-motion grid ("reach_motion"), built once per process.
#include <stdexcept>
#include <string>

#include "interpose/actions/path_motion.h"
#include "interpose/actions/reach_motion.h"
#include "interpose/actions/reach_motion_builder.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/reach/reach_builder.h"

namespace interpose::actions::fixture {

struct ActionsData {
  motion::Database database;
  ReachMotionBuildReport report;
  ReachMotionSpace motion_space;
  reach::ReachSpace reach_space;
};

inline const ActionsData& actions_data() {
  static const ActionsData* data = [] {
    ReachMotionBuildReport report;
    std::vector<motion::MotionGrid> grids;
    grids.push_back(reach::build_default_reach_grid().grid);
    grids.push_back(build_default_reach_motion_grid(&report));
    std::string error;
    auto db = motion::Database::Create(motion::tracker_figure(), std::move(grids), &error);
    if (!db) throw std::runtime_error(error);
    auto* d = new ActionsData{std::move(*db), std::move(report), {}, {}};
    auto ms = ReachMotionSpace::Create(d->database, "reach_motion", &error);
    if (!ms) throw std::runtime_error(error);
    d->motion_space = *ms;
    auto rs = reach::ReachSpace::Create(d->database.skeleton(), *d->database.find_grid("reach"), &error);
    if (!rs) throw std::runtime_error(error);
    d->reach_space = *rs;
    return d;
  }();
  return *data;
}

}  // namespace interpose::actions::fixture
