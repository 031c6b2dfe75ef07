#pragma once
// The generated protocol and database messages (proto/*.proto) and the
// constants both ends agree on.

#include <cstdint>

#include "database.pb.h"
#include "protocol.pb.h"

namespace interpose::wire {

// Sent in Hello and Welcome; a server closes a client whose version differs.
// 2: Anchor on every update (walk heading moved there), Helix in 3-D.
// 3: every accepted update returns to its sender with its sequence; an
//    Error names the sequence of the update it rejects.
inline constexpr std::uint32_t kProtocolVersion = 3;

// Name of the database grid that ReachPose / ReachMotion targets address: a
// 3-dimensional grid over a site's position (x, y, z in metres).
inline constexpr const char* kReachGridName = "reach";
// The grid ReachMotion targets address (3-D over the hand position at the
// key instant) and the one Walk addresses (a 1-D cycle grid over the slope,
// degrees).
inline constexpr const char* kReachMotionGridName = "reach_motion";
inline constexpr const char* kWalkGridName = "walk";

}  // namespace interpose::wire
