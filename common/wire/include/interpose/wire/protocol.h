#pragma once
// The generated protocol and database messages (proto/*.proto) and the
// constants both ends agree on.

#include <cstdint>

#include "database.pb.h"
#include "protocol.pb.h"

namespace interpose::wire {

// Sent in Hello and Welcome; a server closes a client whose version differs.
inline constexpr std::uint32_t kProtocolVersion = 1;

// Name of the database grid that ReachPose / ReachMotion targets address: a
// 3-dimensional grid over a site's position (x, y, z in metres).
inline constexpr const char* kReachGridName = "reach";

}  // namespace interpose::wire
