#pragma once
// An example motion as captured or generated: absolute poses (pose.h layout)
// at a constant frame rate, and the uniform time resampling of paper section 4
// (Fig. 4): every example of a set is resampled to the same number of samples
// with a uniform time scaling, so its natural timing survives as its duration.
//
// Offline code: allocates freely; errors are returned as text naming the clip
// and the frame.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "interpose/motion/pose.h"

namespace interpose::motions {

struct Clip {
  std::string name;              // for error messages ("walk_+7.5deg", a BVH file name)
  std::size_t segment_count = 0;
  double frame_rate_hz = 0.0;    // > 0
  std::vector<float> poses;      // frame-major, pose_float_count(segment_count) floats per frame

  std::size_t floats_per_pose() const { return motion::pose_float_count(segment_count); }
  std::size_t frame_count() const { return segment_count ? poses.size() / floats_per_pose() : 0; }
  // Seconds from the first to the last frame.
  double duration() const { return frame_count() > 1 ? (frame_count() - 1) / frame_rate_hz : 0.0; }
  motion::PoseConstView frame(std::size_t i) const { return {poses.data() + i * floats_per_pose(), segment_count}; }
  motion::PoseView frame(std::size_t i) { return {poses.data() + i * floats_per_pose(), segment_count}; }
  // Appends one frame (resets it to the neutral pose) and returns it.
  motion::PoseView append_frame();
};

// Empty when the clip is usable: segments > 0, finite frame rate > 0, at least
// one frame, a whole number of poses, every pose valid (validate_pose). Else a
// message naming the clip, frame and segment.
std::string validate_clip(const Clip& clip);

// The pose at `seconds` (clamped to [0, duration]): exact lerp of positions
// and slerp of orientations (math.h) between the two neighbouring frames; a
// time on a frame copies that frame exactly.
void sample_clip(const Clip& clip, double seconds, motion::PoseView out);

// Samples of [start, start + span] at `count` uniformly spaced instants:
// with include_end (finite motions) instant k is start + k span / (count - 1),
// so the first and last samples are the clip's poses at start and at
// start + span; without it (cycles) instant k is start + k span / count.
// Writes count poses, frame-major, to out (resized).
void resample_span(const Clip& clip, double start, double span, std::uint32_t count, bool include_end,
                   std::vector<float>& out);

// A finite example resampled to `count` samples with a uniform time scaling:
// the samples of the whole clip, its duration kept.
struct ResampledMotion {
  std::vector<float> poses;  // count poses
  std::uint32_t sample_count = 0;
  float duration = 0.0f;     // seconds, the clip's own
};
std::optional<ResampledMotion> resample_uniform(const Clip& clip, std::uint32_t count, std::string* error);

// The paper's uniform sample count: the longest example's frame count.
std::uint32_t longest_frame_count(std::span<const Clip> clips);

}  // namespace interpose::motions
