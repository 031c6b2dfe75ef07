#pragma once
// A small synthetic database for tests, fuzzing and the network benchmark: a
// cheap fixture (two small analytic grids) where building the embedded default
// database (common/catalog) would cost far more. No product code uses it:
// interpose-server always serves the default database unless given a file. Built from the tracker figure
// (tracker_figure.h) without any capture; its poses are analytic:
//  - grid 0 "reach" (static poses, 3-D over the right_hand site position in
//    metres, x in [-0.6, 0], y in [0.8, 1.6], z in [0.1, 0.6]): the right arm
//    placed by a two-bone solution towards each node's target, the rest of
//    the body at rest;
//  - grid 1 "wave" (a cycle of `wave_samples` samples, 1-D over the amplitude
//    in degrees [10, 60]): the right arm raised and swinging about z.
// Every pose passes Database::Create's checks (a failure aborts: a bug here).
// Link interpose::test_demo_database.

#include <cstdint>

#include "interpose/motion/database.h"

namespace interpose::test {

motion::Database make_demo_database(std::uint32_t reach_nodes_per_axis = 3, std::uint32_t wave_samples = 16);

}  // namespace interpose::test
