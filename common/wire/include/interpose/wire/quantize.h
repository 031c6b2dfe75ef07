#pragma once
// Quantization of parameters for the wire (proto/protocol.proto): lengths in
// millimetres, angles in hundredths of a degree, generic grid parameters in
// thousandths of their unit. Quantizing fails, naming the value, when the
// input is not finite or does not fit a sint32; dequantizing is one IEEE
// division, so every client recovers the same float.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "interpose/motion/math.h"
#include "interpose/wire/protocol.h"

namespace interpose::wire {

// round(value * scale) as int32, or nullopt with *error naming `what`.
std::optional<std::int32_t> quantize(double value, double scale, const char* what, std::string* error);

inline float metres_from_mm(std::int32_t mm) { return static_cast<float>(mm) / 1000.0f; }
inline float degrees_from_cdeg(std::int32_t cdeg) { return static_cast<float>(cdeg) / 100.0f; }
inline float value_from_milli(std::int32_t milli) { return static_cast<float>(milli) / 1000.0f; }

// A ReachPose for a target in metres.
std::optional<pb::ReachPose> make_reach_pose(const motion::Vec3& target_m, std::string* error);
motion::Vec3 reach_target(const pb::ReachPose& pose);

// A Generic message for grid `grid` with one value per dimension (grid units).
std::optional<pb::Generic> make_generic(std::uint32_t grid, std::span<const float> values, std::string* error);
// Dequantized values of a Generic message.
void generic_values(const pb::Generic& generic, std::span<float> out);

// Anchors are sticky (protocol.proto): an update without one is played with
// the anchor of the avatar's previous update, its position and heading, the
// cycle phase restarting at 0 (none before the first update: the origin).
// Server (room snapshot) and clients (replicas) resolve it with this one
// function, in the relay order, so they agree.
pb::Anchor carried_anchor(const pb::ParameterUpdate& previous);
// Gives `next` the carried anchor when it has none and `previous` has one.
void carry_anchor(const pb::ParameterUpdate& previous, pb::ParameterUpdate* next);

}  // namespace interpose::wire
