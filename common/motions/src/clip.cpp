#include "interpose/motions/clip.h"

#include <algorithm>
#include <cmath>

#include "interpose/motion/math.h"

namespace interpose::motions {

motion::PoseView Clip::append_frame() {
  poses.resize(poses.size() + floats_per_pose());
  const motion::PoseView view = frame(frame_count() - 1);
  view.reset();
  return view;
}

std::string validate_clip(const Clip& clip) {
  const std::string where = "clip '" + clip.name + "': ";
  if (clip.segment_count == 0) return where + "no segments";
  if (!std::isfinite(clip.frame_rate_hz) || !(clip.frame_rate_hz > 0.0)) return where + "frame rate must be finite and > 0";
  if (clip.poses.empty()) return where + "no frames";
  if (clip.poses.size() % clip.floats_per_pose() != 0) return where + "pose array is not a whole number of poses";
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    std::size_t bad = 0;
    if (const char* why = motion::validate_pose(clip.frame(f), &bad))
      return where + "frame " + std::to_string(f) + " segment " + std::to_string(bad) + ": " + why;
  }
  return {};
}

void sample_clip(const Clip& clip, double seconds, motion::PoseView out) {
  const std::size_t frames = clip.frame_count();
  const double position = std::clamp(seconds * clip.frame_rate_hz, 0.0, static_cast<double>(frames - 1));
  auto i0 = static_cast<std::size_t>(position);
  if (i0 >= frames - 1) i0 = frames - 1;
  const auto u = static_cast<float>(position - static_cast<double>(i0));
  const motion::PoseConstView a = clip.frame(i0);
  if (u == 0.0f || i0 + 1 >= frames) {
    std::copy(a.data, a.data + clip.floats_per_pose(), out.data);
    return;
  }
  const motion::PoseConstView b = clip.frame(i0 + 1);
  out.reset();
  for (std::size_t s = 0; s < clip.segment_count; ++s) {
    out.set_position(s, motion::lerp(a.position(s), b.position(s), u));
    out.set_orientation(s, motion::slerp(a.orientation(s), b.orientation(s), u));
  }
}

void resample_span(const Clip& clip, double start, double span, std::uint32_t count, bool include_end,
                   std::vector<float>& out) {
  const std::size_t floats = clip.floats_per_pose();
  out.assign(static_cast<std::size_t>(count) * floats, 0.0f);
  const double divisor = include_end ? std::max<double>(count - 1, 1) : static_cast<double>(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    // The last sample of a finite span is its end exactly (no rounding of k * span / divisor).
    const double t = include_end && k + 1 == count && count > 1 ? start + span : start + span * k / divisor;
    sample_clip(clip, t, {out.data() + k * floats, clip.segment_count});
  }
}

std::optional<ResampledMotion> resample_uniform(const Clip& clip, std::uint32_t count, std::string* error) {
  if (std::string why = validate_clip(clip); !why.empty()) {
    if (error) *error = why;
    return std::nullopt;
  }
  if (count < 2 || clip.frame_count() < 2) {
    if (error) *error = "clip '" + clip.name + "': resampling a motion needs at least 2 frames and 2 samples";
    return std::nullopt;
  }
  ResampledMotion result;
  result.sample_count = count;
  result.duration = static_cast<float>(clip.duration());
  resample_span(clip, 0.0, clip.duration(), count, true, result.poses);
  return result;
}

std::uint32_t longest_frame_count(std::span<const Clip> clips) {
  std::size_t longest = 0;
  for (const Clip& c : clips) longest = std::max(longest, c.frame_count());
  return static_cast<std::uint32_t>(longest);
}

}  // namespace interpose::motions
