#pragma once
// BVH (Biovision hierarchy) parsing into a raw clip: exactly what the file
// says, in file units, before any interpretation (see convert.h for that).
//
// Accepted input: "HIERARCHY", one ROOT with nested JOINTs and End Sites, each
// joint with an OFFSET and an optional CHANNELS list of 0..6 distinct names
// from {X,Y,Z}position / {X,Y,Z}rotation in any order; then "MOTION",
// "Frames: N", "Frame Time: T" and N lines of values, one frame per line.
// Line ends may be LF, CRLF or lone CR, mixed freely; spaces, tabs and blank
// lines anywhere; a leading UTF-8 byte order mark is skipped. Numbers are
// parsed with std::from_chars (a leading '+' is accepted).
//
// Rejected, with "file:line: what was expected, got what": missing or
// truncated hierarchy, unbalanced braces, a JOINT without '{', a missing
// OFFSET, bad or duplicate channel names, a CHANNELS count that disagrees with
// the names given, duplicate joint names, missing MOTION / Frames / Frame Time,
// Frame Time <= 0 or non-finite, a frame line with fewer or more values than
// the channels declare, fewer or more frame lines than Frames says,
// non-numeric or non-finite values, and sizes over ParseLimits.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "interpose/motion/math.h"

namespace interpose::bvh {

enum class Channel : std::uint8_t { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

// "Xposition" ... "Zrotation".
std::string_view channel_name(Channel c);
constexpr bool is_position(Channel c) { return c <= Channel::kZposition; }
// 0 = X, 1 = Y, 2 = Z.
constexpr int channel_axis(Channel c) { return static_cast<int>(c) % 3; }

struct RawJoint {
  std::string name;
  int parent = -1;                // earlier joint index; -1 only for joint 0 (the ROOT)
  motion::Vec3 offset{0.0f};      // OFFSET, file units, parent frame
  std::vector<Channel> channels;  // in file order (0..6 distinct channels)
  std::size_t first_value = 0;    // column of channels[0] within a frame
  std::size_t line = 0;           // 1-based line of the ROOT/JOINT keyword
};

struct RawEndSite {
  int joint = 0;                  // the joint whose block holds the End Site
  motion::Vec3 offset{0.0f};      // file units, joint frame
  std::size_t line = 0;
};

struct RawClip {
  std::string source;             // file name used in messages
  std::vector<RawJoint> joints;   // file (depth-first) order: parents precede children
  std::vector<RawEndSite> end_sites;
  std::size_t channel_count = 0;  // values per frame (sum of joint channel counts)
  std::size_t frame_count = 0;
  double frame_time = 0.0;        // seconds, > 0 and finite
  std::vector<float> values;      // frame-major: frame_count * channel_count, all finite

  // f < frame_count, joint < joints.size(), k < that joint's channel count.
  std::span<const float> frame(std::size_t f) const {
    return std::span<const float>(values).subspan(f * channel_count, channel_count);
  }
  float value(std::size_t f, std::size_t joint, std::size_t k) const {
    return values[f * channel_count + joints[joint].first_value + k];
  }
};

struct ParseLimits {
  std::size_t max_joints = 4096;         // ROOT + JOINTs (End Sites counted separately, same cap)
  std::size_t max_values = 50'000'000;   // Frames x channels (200 MB of floats)
};

struct ParseError {
  std::string file;
  std::size_t line = 0;  // 1-based; 0 when not tied to a line (e.g. unreadable file)
  std::string message;
  // "file:line: message" (or "file: message" without a line).
  std::string to_string() const;
};

// Parses BVH text. source_name appears in error messages. On failure returns
// nullopt and fills *error (if not null).
std::optional<RawClip> parse(std::string_view text, std::string_view source_name, ParseError* error,
                             const ParseLimits& limits = {});

// Reads a whole file and parses it; error messages use the file's name.
std::optional<RawClip> load(const std::filesystem::path& path, ParseError* error, const ParseLimits& limits = {});

}  // namespace interpose::bvh
