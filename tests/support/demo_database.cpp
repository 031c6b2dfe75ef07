#include "demo_database.h"

#include <cmath>
#include <cstdlib>
#include <numbers>

#include <algorithm>
#include <cstdio>

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/quaternion.hpp>

#include "interpose/motion/kinematics.h"
#include "interpose/motion/tracker_figure.h"

namespace interpose::test {
namespace {

using motion::Quat;
using motion::Vec3;

// Shortest rotation taking unit vector a onto unit vector b.
Quat rotation_between(const Vec3& a, const Vec3& b) { return glm::rotation(a, b); }

// Rest pose with the right arm's elbow and lower-arm orientation replaced.
void rest_pose(motion::PoseView out) {
  const motion::Skeleton& skeleton = motion::tracker_figure();
  motion::LocalPose local = motion::rest_local_pose(skeleton);
  local.translations[motion::tracker::kHips] = Vec3(0.0f, motion::tracker::kHipsHeight, 0.0f);
  motion::to_absolute(skeleton, local, out);
}

Vec3 right_shoulder(motion::PoseConstView pose) {
  return motion::transform_point(pose, motion::tracker::kChest,
                                 Vec3(-motion::tracker::kShoulderHalfWidth, motion::tracker::kShoulderHeight, 0.0f));
}

// Two-bone placement of the right arm so the hand site reaches `target`
// (or points at it when out of reach); the elbow bends downwards/outwards.
void place_right_arm(const Vec3& target, motion::PoseView pose) {
  using namespace motion::tracker;
  const Vec3 shoulder = right_shoulder(pose);
  const float a = kUpperArmLength, b = kLowerArmLength;
  Vec3 to_target = target - shoulder;
  float d = glm::length(to_target);
  const Vec3 dir = d > 1e-6f ? to_target / d : Vec3(0.0f, -1.0f, 0.0f);
  d = std::clamp(d, std::fabs(a - b) + 1e-3f, a + b - 1e-3f);
  // Law of cosines: distance along dir to the elbow's foot and its height.
  const float along = (a * a - b * b + d * d) / (2.0f * d);
  const float height = std::sqrt(std::max(0.0f, a * a - along * along));
  Vec3 bend = Vec3(-0.3f, -1.0f, 0.0f) - dir * glm::dot(Vec3(-0.3f, -1.0f, 0.0f), dir);
  if (glm::length(bend) < 1e-4f) bend = Vec3(0.0f, 0.0f, -1.0f) - dir * glm::dot(Vec3(0.0f, 0.0f, -1.0f), dir);
  bend = glm::normalize(bend);
  const Vec3 elbow = shoulder + dir * along + bend * height;
  const Vec3 hand = shoulder + dir * d;
  const Quat q = glm::normalize(rotation_between(Vec3(0.0f, -1.0f, 0.0f), glm::normalize(hand - elbow)));
  pose.set_position(kRightLowerArm, elbow);
  pose.set_orientation(kRightLowerArm, q);
}

}  // namespace

motion::Database make_demo_database(std::uint32_t reach_nodes_per_axis, std::uint32_t wave_samples) {
  const motion::Skeleton& skeleton = motion::tracker_figure();
  const std::size_t segments = skeleton.segment_count();
  const std::size_t floats = motion::pose_float_count(segments);
  std::vector<motion::MotionGrid> grids;
  std::string error;

  {  // reach
    const std::uint32_t n = std::max<std::uint32_t>(2, reach_nodes_per_axis);
    const motion::GridAxis axes[3] = {{-0.60f, 0.60f / static_cast<float>(n - 1), n},
                                      {0.80f, 0.80f / static_cast<float>(n - 1), n},
                                      {0.10f, 0.50f / static_cast<float>(n - 1), n}};
    auto grid = motion::RegularGrid::Create(axes, &error);
    if (!grid) std::abort();  // static definition
    motion::MotionGrid reach{.name = "reach",
                             .parameter_names = {"hand_x_m", "hand_y_m", "hand_z_m"},
                             .parameter_site = "right_hand",
                             .grid = *grid,
                             .kind = motion::MotionKind::kStaticPose,
                             .sample_count = 1,
                             .durations = std::vector<float>(grid->node_count(), 0.0f),
                             .key_times = {},
                             .cycle_displacements = {},
                             .poses = std::vector<float>(grid->node_count() * floats)};
    for (std::uint32_t node = 0; node < grid->node_count(); ++node) {
      float p[3];
      grid->node_parameter(node, p);
      motion::PoseView pose{reach.poses.data() + node * floats, segments};
      pose.reset();
      rest_pose(pose);
      place_right_arm(Vec3(p[0], p[1], p[2]), pose);
    }
    grids.push_back(std::move(reach));
  }
  {  // wave
    const std::uint32_t samples = std::max<std::uint32_t>(2, wave_samples);
    const motion::GridAxis axes[1] = {{10.0f, 25.0f, 3}};
    auto grid = motion::RegularGrid::Create(axes, &error);
    if (!grid) std::abort();
    motion::MotionGrid wave{.name = "wave",
                            .parameter_names = {"amplitude_deg"},
                            .parameter_site = {},
                            .grid = *grid,
                            .kind = motion::MotionKind::kCycle,
                            .sample_count = samples,
                            .durations = std::vector<float>(grid->node_count(), 1.2f),
                            .key_times = {},
                            .cycle_displacements = {},
                            .poses = std::vector<float>(grid->node_count() * samples * floats)};
    for (std::uint32_t node = 0; node < grid->node_count(); ++node) {
      float amplitude_deg = 0.0f;
      grid->node_parameter(node, {&amplitude_deg, 1});
      for (std::uint32_t s = 0; s < samples; ++s) {
        motion::PoseView pose{wave.poses.data() + (node * samples + s) * floats, segments};
        pose.reset();
        rest_pose(pose);
        const float phase = 2.0f * std::numbers::pi_v<float> * static_cast<float>(s) / static_cast<float>(samples);
        const float swing = glm::radians(amplitude_deg) * std::sin(phase);
        const Vec3 shoulder = right_shoulder(pose);
        const Vec3 up(-0.25f * std::sin(swing), 0.55f, 0.2f);
        place_right_arm(shoulder + up * std::cos(swing), pose);
      }
    }
    grids.push_back(std::move(wave));
  }
  auto database = motion::Database::Create(skeleton, std::move(grids), &error);
  if (!database) {
    std::fprintf(stderr, "demo database: %s\n", error.c_str());
    std::abort();  // a bug in this builder; covered by tests
  }
  return std::move(*database);
}

}  // namespace interpose::test
