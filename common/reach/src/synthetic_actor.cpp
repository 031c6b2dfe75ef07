#include "interpose/reach/synthetic_actor.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "interpose/motion/tracker_figure.h"

namespace interpose::reach {

using motion::Pose;
using motion::Vec3;
using motion::Quat;
using namespace motion::tracker;

namespace {

const Vec3 kX(1.0f, 0.0f, 0.0f);
const Vec3 kY(0.0f, 1.0f, 0.0f);
const Vec3 kZ(0.0f, 0.0f, 1.0f);

constexpr float kAnkleHeight = kHipsHeight - kThighLength - kShinLength;  // 0.05 m
constexpr float kComfortableReach = 0.85f * (kUpperArmLength + kLowerArmLength);
constexpr float kMaxEffort = 1.5f;

float clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }
float smoothstep(float v) {
  const float t = clamp01(v);
  return t * t * (3.0f - 2.0f * t);
}

// Orientation whose frame has the given y axis (unit) and x axis as close as
// possible to `x_hint` (orthogonalized against y).
Quat frame_from_y(const Vec3& y_axis, const Vec3& x_hint) {
  Vec3 x = x_hint - glm::dot(x_hint, y_axis) * y_axis;
  const float len = glm::length(x);
  if (len < 1e-6f) {
    // Hint parallel to y: any perpendicular will do (unreachable for the actor's targets).
    x = glm::normalize(glm::cross(y_axis, std::fabs(y_axis.z) < 0.9f ? kZ : kX));
  } else {
    x /= len;
  }
  const Vec3 z = glm::cross(x, y_axis);
  return motion::normalize_or_identity(glm::quat_cast(glm::mat3(x, y_axis, z)));
}

// Two-bone solve: returns the middle joint for a chain root -> middle -> end
// with lengths a and b, bent toward `pole`. *end_out gets the reachable end
// (the target itself unless it is too far or too near).
Vec3 two_bone(const Vec3& root, const Vec3& target, float a, float b, const Vec3& pole, Vec3* end_out) {
  const Vec3 v = target - root;
  const float d = glm::length(v);
  const Vec3 n = d > 1e-6f ? v / d : -kY;
  const float dc = std::clamp(d, std::fabs(a - b) + 1e-3f, a + b - 1e-4f);
  const float cos_alpha = std::clamp((a * a + dc * dc - b * b) / (2.0f * a * dc), -1.0f, 1.0f);
  const float sin_alpha = std::sqrt(std::max(0.0f, 1.0f - cos_alpha * cos_alpha));
  Vec3 m = pole - glm::dot(pole, n) * n;
  const float ml = glm::length(m);
  m = ml > 1e-6f ? m / ml : glm::normalize(glm::cross(n, std::fabs(n.x) < 0.9f ? kX : kZ));
  *end_out = root + n * dc;
  return root + a * (cos_alpha * n + sin_alpha * m);
}

struct Body {
  Vec3 hips_position;
  Quat hips_rotation;
  Vec3 chest_position;
  Quat chest_rotation;
  Vec3 right_shoulder;
};

struct Rules {
  float lowness, rightness, forwardness;
};

Rules rules_for(const Vec3& t) {
  return {smoothstep((1.25f - t.y) / 0.5f), smoothstep(-t.x / 0.5f), clamp01((t.z - 0.2f) / 0.3f)};
}

Body body_for(const Vec3& t, float effort, const PostureNoise& noise) {
  const Rules r = rules_for(t);
  const float drop = 0.03f + 0.16f * r.lowness + 0.05f * effort + noise.knee_drop;
  const float back_shift = 0.03f * r.lowness + 0.03f * r.forwardness + 0.06f * effort;
  const float pelvis_pitch = 0.10f * r.lowness + 0.15f * effort;
  const float back_bend = 0.05f + 0.30f * r.lowness + 0.20f * r.forwardness + 0.45f * effort + noise.back_bend;
  const float yaw = std::clamp(0.35f * std::atan2(t.x + kShoulderHalfWidth, t.z) + 0.25f * effort + noise.chest_yaw,
                               -0.6f, 0.6f);
  const float roll = (0.20f * r.lowness + 0.15f * effort) * r.rightness;
  Body body;
  body.hips_rotation = glm::angleAxis(0.4f * yaw, kY) * glm::angleAxis(pelvis_pitch, kX);
  body.hips_position = Vec3(0.0f, kHipsHeight - drop, -back_shift);
  const Quat chest_relative = glm::angleAxis(0.6f * yaw, kY) * glm::angleAxis(back_bend, kX) * glm::angleAxis(roll, kZ);
  body.chest_rotation = motion::normalize_or_identity(body.hips_rotation * chest_relative);
  body.chest_position = body.hips_position + body.chest_rotation * Vec3(0.0f, kTorsoLength, 0.0f);
  body.right_shoulder = body.chest_position + body.chest_rotation * Vec3(-kShoulderHalfWidth, kShoulderHeight, 0.0f);
  return body;
}

}  // namespace

float reach_effort(const Vec3& target, const PostureNoise& noise) {
  auto excess = [&](float e) { return glm::length(target - body_for(target, e, noise).right_shoulder) - kComfortableReach; };
  // The first effort that brings the shoulder close enough. Leaning moves the
  // shoulder toward forward and low targets but eventually away from high
  // ones, so the excess is scanned upward for its first sign change (then
  // bisected) rather than assumed monotone; a target that no effort brings in
  // reach gets the effort of the closest approach.
  constexpr int kScan = 24;
  float previous_e = 0.0f;
  float previous_f = excess(0.0f);
  if (previous_f <= 0.0f) return 0.0f;
  float best_e = 0.0f, best_f = previous_f;
  for (int i = 1; i <= kScan; ++i) {
    const float e = kMaxEffort * static_cast<float>(i) / kScan;
    const float f = excess(e);
    if (f <= 0.0f) {
      float lo = previous_e, hi = e;
      for (int it = 0; it < 30; ++it) {
        const float mid = 0.5f * (lo + hi);
        (excess(mid) > 0.0f ? lo : hi) = mid;
      }
      return hi;
    }
    if (f < best_f) best_e = e, best_f = f;
    previous_e = e, previous_f = f;
  }
  return best_e;
}

Pose reach_pose(const Vec3& target, const PostureNoise& noise) {
  const float effort = reach_effort(target, noise);
  const Rules r = rules_for(target);
  const Body body = body_for(target, effort, noise);
  Pose pose(kSegmentCount);
  pose.set_position(kHips, body.hips_position);
  pose.set_orientation(kHips, motion::normalize_or_identity(body.hips_rotation));
  pose.set_position(kChest, body.chest_position);
  pose.set_orientation(kChest, body.chest_rotation);

  // Right arm: analytic two-bone solve, elbow toward down / out / back.
  const Vec3 pole = body.chest_rotation * glm::normalize(Vec3(-0.5f, -0.8f, -0.25f));
  Vec3 hand;
  const Vec3 elbow = two_bone(body.right_shoulder, target, kUpperArmLength, kLowerArmLength, pole, &hand);
  const Vec3 forearm = glm::normalize(hand - elbow);
  const Vec3 upper = glm::normalize(elbow - body.right_shoulder);
  Vec3 hinge = glm::cross(upper, forearm);
  if (glm::length(hinge) < 1e-6f) hinge = body.chest_rotation * kX;
  const float twist = 0.3f * (target.y - 1.2f);
  pose.set_position(kRightLowerArm, elbow);
  pose.set_orientation(kRightLowerArm,
                       motion::normalize_or_identity(frame_from_y(-forearm, glm::normalize(hinge)) *
                                                     glm::angleAxis(twist, kY)));

  // Left arm: counter-motion (swing back, out; elbow bent).
  const float swing = 0.15f + 0.45f * effort + 0.25f * r.forwardness + noise.other_arm;
  const float abduct = 0.12f + 0.25f * r.lowness;
  const float elbow_bend = 0.35f + 0.4f * effort;
  const Quat upper_left = body.chest_rotation * glm::angleAxis(abduct, kZ) * glm::angleAxis(swing, kX);
  const Vec3 left_shoulder = body.chest_position + body.chest_rotation * Vec3(kShoulderHalfWidth, kShoulderHeight, 0.0f);
  pose.set_position(kLeftLowerArm, left_shoulder + kUpperArmLength * (upper_left * -kY));
  pose.set_orientation(kLeftLowerArm, motion::normalize_or_identity(upper_left * glm::angleAxis(-elbow_bend, kX)));

  // Legs: planted ankles, knees forward.
  const Vec3 hips_x = body.hips_rotation * kX;
  for (const auto& [segment, side] : {std::pair{kLeftLowerLeg, kHipHalfWidth}, std::pair{kRightLowerLeg, -kHipHalfWidth}}) {
    const Vec3 hip = body.hips_position + body.hips_rotation * Vec3(side, 0.0f, 0.0f);
    const Vec3 ankle(side, kAnkleHeight, 0.0f);
    Vec3 reached;
    const Vec3 knee = two_bone(hip, ankle, kThighLength, kShinLength, kZ, &reached);
    pose.set_position(segment, knee);
    pose.set_orientation(segment, frame_from_y(glm::normalize(knee - reached), hips_x));
  }
  return pose;
}

ReachExamples capture_reach_session(const ActorOptions& o) {
  boost::random::mt19937 rng(static_cast<std::uint32_t>(o.seed ^ (o.seed >> 32)));
  auto uniform = [&](float half_width) {
    return boost::random::uniform_real_distribution<float>(-half_width, half_width)(rng);
  };
  auto gauss = [&](float sigma) {
    return sigma > 0.0f ? boost::random::normal_distribution<float>(0.0f, sigma)(rng) : 0.0f;
  };
  // Draw order is fixed (function arguments have no evaluation order).
  auto uniform3 = [&](float half_width) {
    const float x = uniform(half_width);
    const float y = uniform(half_width);
    return Vec3(x, y, uniform(half_width));
  };
  auto gauss3 = [&](float sigma) {
    const float x = gauss(sigma);
    const float y = gauss(sigma);
    return Vec3(x, y, gauss(sigma));
  };
  ReachExamples session;
  session.skeleton = &motion::tracker_figure();
  session.site = "right_hand";
  session.planes.resize(o.planes);
  const std::uint32_t lines = std::max<std::uint32_t>(o.lines_per_plane, 2);
  for (std::uint32_t k = 0; k < o.planes; ++k) {
    const float z_plane = o.planes > 1 ? o.z_near + (o.z_far - o.z_near) * static_cast<float>(k) / static_cast<float>(o.planes - 1) : o.z_near;
    const Vec3 drift = uniform3(o.plane_drift_m);
    session.planes[k].resize(lines);
    for (std::uint32_t j = 0; j < lines; ++j) {
      const std::uint32_t samples = std::max<std::uint32_t>(
          2, o.samples_per_plane / lines + (j < o.samples_per_plane % lines ? 1u : 0u));
      const float y_line = o.y_low + (o.y_high - o.y_low) * static_cast<float>(j) / static_cast<float>(lines - 1);
      const float tilt_y = uniform(o.line_tilt_m), tilt_z = uniform(o.line_tilt_m);
      const float bow_y = uniform(o.line_bow_m), bow_z = uniform(o.line_bow_m);
      const float x_start = o.x_right + uniform(0.005f), x_end = o.x_left + uniform(0.005f);
      // Uneven spacing: random step weights normalized to cover the line.
      std::vector<float> s(samples, 0.0f);
      for (std::uint32_t i = 1; i < samples; ++i) s[i] = s[i - 1] + 1.0f + uniform(o.spacing_variation);
      for (float& v : s) v /= s.back();
      std::vector<std::uint32_t>& line = session.planes[k][j];
      for (std::uint32_t step = 0; step < samples; ++step) {
        const std::uint32_t i = (j % 2 == 0) ? step : samples - 1 - step;  // boustrophedon
        const float u = s[i];
        const float bow = std::sin(std::numbers::pi_v<float> * u);
        Vec3 target(x_start + (x_end - x_start) * u, y_line + tilt_y * (u - 0.5f) + bow_y * bow,
                    z_plane + tilt_z * (u - 0.5f) + bow_z * bow);
        target += drift;
        target += gauss3(o.jitter_m);
        PostureNoise noise;
        noise.back_bend = gauss(o.posture_noise_rad);
        noise.chest_yaw = gauss(o.posture_noise_rad);
        noise.knee_drop = gauss(0.3f * o.posture_noise_rad);
        noise.other_arm = gauss(o.posture_noise_rad);
        line.push_back(static_cast<std::uint32_t>(session.examples.size()));
        session.examples.push_back({reach_pose(target, noise), session.skeleton});
      }
    }
  }
  return session;
}

}  // namespace interpose::reach
