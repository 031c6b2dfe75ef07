#pragma once
// The embedded default database: what the demo, the server (unless given a
// file) and the command-line tool use. It is *built* at start from the
// built-in synthetic actors (no data files ship with the project), which is
// deterministic: the same build gives the same bytes on every machine, so the
// database's SHA-256 identifies it.
//
// Grids (all on motion::tracker_figure()):
//  - "reach"          static poses, 3-D over the right hand position (metres)
//  - "reach_examples" the captured examples themselves, 1-D over the example
//                     index, for the nearest-example mode
//  - "walk"           gait cycles, 1-D over the walking slope (degrees)
//  - "reach_motion"   whole reach motions (rest -> reach -> return), 3-D over
//                     the right hand position at the key instant (metres),
//                     3 x 3 x 2 goals (actions/reach_motion_builder.h)
//
// This is offline (builder) code: run-time code receives a motion::Database
// and never depends on this library.

#include <optional>
#include <string>

#include "interpose/motion/database.h"
#include "interpose/motions/gait_builder.h"
#include "interpose/reach/reach_builder.h"

namespace interpose::catalog {

inline constexpr const char* kReachGrid = "reach";
inline constexpr const char* kReachExamplesGrid = "reach_examples";
inline constexpr const char* kWalkGrid = "walk";
inline constexpr const char* kReachMotionGrid = "reach_motion";

struct DefaultDatabaseReport {
  reach::ReachBuildReport reach;
  motions::GaitGridReport walk;
  double build_seconds = 0.0;
};

// Builds the default database. Returns nullopt with *error set only if the
// built-in data were broken (covered by tests).
std::optional<motion::Database> build_default_database(DefaultDatabaseReport* report, std::string* error);

}  // namespace interpose::catalog
