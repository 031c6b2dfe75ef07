#pragma once
// A small synthetic database for the server's default start, the demo and the
// network tests, built from the tracker figure (tracker_figure.h) without any
// capture: it stands in until a database built from real capture is loaded
// (interpose-server --database FILE). Its poses are analytic, not captured:
//  - "reach" (static poses, 3-D over the right_hand site position in metres):
//    the right arm placed by a two-bone solution towards each node's target,
//    the rest of the body at rest;
//  - "wave" (a cycle of `wave_samples` samples, 1-D over the amplitude in
//    degrees [10, 60]): the right arm raised and swinging about z.
// Every pose passes Database::Create's checks.

#include <cstdint>

#include "interpose/motion/database.h"

namespace interpose::server {

motion::Database make_demo_database(std::uint32_t reach_nodes_per_axis = 3, std::uint32_t wave_samples = 16);

}  // namespace interpose::server
