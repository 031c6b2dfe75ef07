#pragma once
// Shared fixtures of the reach tests: the default session and grid, built once.

#include <random>

#include "interpose/motion/tracker_figure.h"
#include "interpose/reach/reach_builder.h"
#include "interpose/reach/reach_query.h"
#include "interpose/reach/synthetic_actor.h"

namespace interpose::reach::test {

inline const ReachExamples& default_session() {
  static const ReachExamples session = capture_reach_session();
  return session;
}

inline const ReachBuild& default_build() {
  static const ReachBuild build = [] {
    std::string error;
    auto b = build_reach_grid(default_session(), ReachGridOptions{}, &error);
    if (!b) throw std::runtime_error(error);
    return std::move(*b);
  }();
  return build;
}

inline const ReachSpace& default_space() {
  static const ReachSpace space = [] {
    std::string error;
    auto s = ReachSpace::Create(motion::tracker_figure(), default_build().grid, &error);
    if (!s) throw std::runtime_error(error);
    return *s;
  }();
  return space;
}

inline Vec3 site_of(const motion::PoseConstView pose, const char* site = "right_hand") {
  const motion::Skeleton& skeleton = motion::tracker_figure();
  const motion::SiteDef& s = skeleton.sites()[*skeleton.find_site(site)];
  return motion::transform_point(pose, static_cast<std::size_t>(s.segment), s.offset);
}

// Uniform random targets inside the grid box.
inline std::vector<Vec3> random_targets(const ReachSpace& space, std::size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Vec3> targets;
  const Vec3 lo = space.lower(), hi = space.upper();
  for (std::size_t i = 0; i < count; ++i) {
    Vec3 t;
    for (int d = 0; d < 3; ++d) t[d] = std::uniform_real_distribution<float>(lo[d], hi[d])(rng);
    targets.push_back(t);
  }
  return targets;
}

inline float quantile(std::vector<float> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Knee flexion of a pose: angle between thigh (hip point -> knee) and shin (knee -> ankle).
inline float knee_angle(motion::PoseConstView pose, std::size_t leg) {
  const motion::Skeleton& skeleton = motion::tracker_figure();
  const Vec3 hip = motion::transform_point(pose, 0, skeleton.segment(leg).attach);
  const Vec3 knee = pose.position(leg);
  const Vec3 ankle = motion::transform_point(pose, leg, Vec3(0.0f, -motion::tracker::kShinLength, 0.0f));
  const Vec3 thigh = glm::normalize(knee - hip), shin = glm::normalize(ankle - knee);
  return std::acos(std::clamp(glm::dot(thigh, shin), -1.0f, 1.0f));
}

// Forward tilt of the chest: angle of its y axis from vertical, signed by z.
inline float chest_forward_tilt(motion::PoseConstView pose) {
  const Vec3 up = pose.orientation(motion::tracker::kChest) * Vec3(0.0f, 1.0f, 0.0f);
  return std::atan2(up.z, up.y);
}

}  // namespace interpose::reach::test
