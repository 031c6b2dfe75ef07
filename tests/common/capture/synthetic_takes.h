#pragma once
// Synthetic walking takes with known speed, turn rate and slope, made from
// the built-in walker (motions/synthetic_walker.h), for the capture tests
// that must not depend on ../shared/mocap.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "interpose/capture/capture_clip.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/motions/synthetic_walker.h"

namespace interpose::capture::testing {

// The walker's nominal speed on a slope, m/s along the ground's horizontal:
// two steps per cycle.
inline double walker_speed(double slope_deg) {
  const motions::WalkerGait g = motions::walker_gait(slope_deg);
  return 2.0 * g.step_length_m / g.cycle_seconds;
}

// Bends a straight +z walk onto a circular arc turning at omega (rad/s,
// positive = left, towards +x): a point at distance s along z (from the first
// frame's root) and lateral offset x goes to the arc of radius r = v / omega
// through the origin, and every orientation turns with the arc's heading s / r.
inline void bend_walk(motions::Clip& clip, double omega_rad_s, double speed_m_s) {
  if (omega_rad_s == 0.0) return;
  const double r = speed_m_s / omega_rad_s;
  const float z0 = clip.frame(0).position(0).z;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const motion::PoseView pose = clip.frame(f);
    for (std::size_t s = 0; s < clip.segment_count; ++s) {
      const motion::Vec3 p = pose.position(s);
      const double theta = (p.z - z0) / r;
      const double radius = r - p.x;
      pose.set_position(s, motion::Vec3(static_cast<float>(r - radius * std::cos(theta)), p.y,
                                        static_cast<float>(z0 + radius * std::sin(theta))));
      const motion::Quat turn = glm::angleAxis(static_cast<float>(theta), motion::Vec3(0.0f, 1.0f, 0.0f));
      pose.set_orientation(s, glm::normalize(turn * pose.orientation(s)));
    }
  }
}

// Raises a level +z walk over a hill: every point at distance s along z
// (from the first frame's root) rises by tan(slope) x the length of [s0, s]
// within [begin, end] x the root's whole travel, so the walk climbs at
// `slope_deg` between those fractions of its travel and is level elsewhere
// (a stance foot, whose z does not change, stays put). A whole-take estimate
// then averages the hill with the level parts; a cycle cut mid-hill does not.
inline void raise_hill(motions::Clip& clip, double begin, double end, double slope_deg) {
  const float z0 = clip.frame(0).position(0).z;
  const double travel = clip.frame(clip.frame_count() - 1).position(0).z - z0;
  const double rise_per_m = std::tan(slope_deg * std::numbers::pi / 180.0);
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const motion::PoseView pose = clip.frame(f);
    for (std::size_t s = 0; s < clip.segment_count; ++s) {
      motion::Vec3 p = pose.position(s);
      const double along = std::clamp((p.z - z0) / travel, begin, end) - begin;
      p.y += static_cast<float>(rise_per_m * along * travel);
      pose.set_position(s, p);
    }
  }
}

struct TakeSpec {
  double slope_deg = 0.0;
  double turn_deg_s = 0.0;
  double time_scale = 1.0;  // > 1 plays the take faster (relabelled frame rate)
  double seconds = 5.0;
  std::uint32_t seed = 1;
};

inline motions::Clip synthetic_take_clip(const TakeSpec& spec) {
  motions::Clip clip = motions::synthesize_walk({spec.slope_deg, spec.seconds, 60.0, spec.seed});
  bend_walk(clip, spec.turn_deg_s * std::numbers::pi / 180.0 / spec.time_scale, walker_speed(spec.slope_deg));
  clip.frame_rate_hz *= spec.time_scale;
  return clip;
}

inline CaptureClip synthetic_take(const std::string& name, const TakeSpec& spec) {
  motions::Clip clip = synthetic_take_clip(spec);
  clip.name = name;
  std::string error;
  auto take = make_capture(name, motion::tracker_figure(), clip, {}, &error);
  if (!take) throw std::runtime_error(error);
  return std::move(*take);
}

}  // namespace interpose::capture::testing
