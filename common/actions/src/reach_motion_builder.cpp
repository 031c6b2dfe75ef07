#include "interpose/actions/reach_motion_builder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include "interpose/motion/kinematics.h"
#include "interpose/motion/tracker_figure.h"

namespace interpose::actions {

using motion::Pose;
using motion::Vec3;

namespace {

double minimum_jerk(double t) {
  const double s = std::clamp(t, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

Pose rest_pose() {
  const motion::Skeleton& skeleton = motion::tracker_figure();
  Pose pose(skeleton.segment_count());
  motion::LocalPose local = motion::rest_local_pose(skeleton);
  local.translations[motion::tracker::kHips] = Vec3(0.0f, motion::tracker::kHipsHeight, 0.0f);  // standing on y = 0
  motion::to_absolute(skeleton, local, pose.view());
  return pose;
}

Vec3 right_hand(motion::PoseConstView pose) {
  const motion::Skeleton& skeleton = motion::tracker_figure();
  const motion::SiteDef& site = skeleton.sites()[*skeleton.find_site("right_hand")];
  return motion::transform_point(pose, static_cast<std::size_t>(site.segment), site.offset);
}

ReachTiming natural_timing(const Vec3& goal, double hold_seconds) {
  static const Vec3 rest_hand = right_hand(rest_pose());
  const double distance = glm::length(goal - rest_hand);
  ReachTiming timing;
  timing.reach_seconds = 0.35 + 0.18 * std::log2(1.0 + distance / 0.05);
  timing.hold_seconds = hold_seconds;
  timing.return_seconds = 0.9 * timing.reach_seconds;
  return timing;
}

std::optional<RecordedReach> record_reach(const Vec3& goal, const ReachTiming& timing,
                                          const reach::PostureNoise& noise, double frame_rate_hz,
                                          std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<RecordedReach> {
    if (error) *error = "record_reach: " + why;
    return std::nullopt;
  };
  if (!finite(goal)) return fail("goal is not finite");
  if (!(timing.reach_seconds > 0.0) || !(timing.return_seconds > 0.0) || !(timing.hold_seconds >= 0.0) ||
      !std::isfinite(timing.reach_seconds + timing.return_seconds + timing.hold_seconds))
    return fail("reach and return times must be finite and > 0, hold >= 0");
  if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz)) return fail("frame rate must be finite and > 0");

  const motion::Skeleton& skeleton = motion::tracker_figure();
  // Stretch the take to a whole number of frames.
  const double natural = timing.reach_seconds + timing.hold_seconds + timing.return_seconds;
  const auto frames = static_cast<std::size_t>(std::llround(natural * frame_rate_hz)) + 1;
  if (frames < 3) return fail("take shorter than 3 frames");
  const double stretch = (static_cast<double>(frames - 1) / frame_rate_hz) / natural;
  RecordedReach out;
  out.goal = goal;
  out.timing = {timing.reach_seconds * stretch, timing.hold_seconds * stretch, timing.return_seconds * stretch};
  out.key_seconds = out.timing.reach_seconds + 0.5 * out.timing.hold_seconds;

  const Pose rest = rest_pose();
  const Pose key = reach::reach_pose(goal, noise);
  motion::LocalPose rest_local, key_local, blend(skeleton.segment_count());
  motion::to_local(skeleton, rest, rest_local);
  motion::to_local(skeleton, key, key_local);

  out.clip.name = "reach_to_(" + std::to_string(goal.x) + "," + std::to_string(goal.y) + "," + std::to_string(goal.z) + ")";
  out.clip.segment_count = skeleton.segment_count();
  out.clip.frame_rate_hz = frame_rate_hz;
  const double hold_end = out.timing.reach_seconds + out.timing.hold_seconds;
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / frame_rate_hz;
    double s;
    if (f == frames - 1) {
      s = 0.0;  // exactly back at rest
    } else if (t <= out.timing.reach_seconds) {
      s = minimum_jerk(t / out.timing.reach_seconds);
    } else if (t <= hold_end) {
      s = 1.0;
    } else {
      s = 1.0 - minimum_jerk((t - hold_end) / out.timing.return_seconds);
    }
    const motion::PoseView frame = out.clip.append_frame();
    if (s == 0.0 || s == 1.0) {
      std::copy_n((s == 0.0 ? rest : key).view().data, motion::pose_float_count(skeleton.segment_count()), frame.data);
      continue;
    }
    const float u = static_cast<float>(s);
    for (std::size_t i = 0; i < skeleton.segment_count(); ++i) {
      blend.rotations[i] = motion::slerp(rest_local.rotations[i], key_local.rotations[i], u);
      blend.translations[i] = motion::lerp(rest_local.translations[i], key_local.translations[i], u);
    }
    motion::to_absolute(skeleton, blend, frame);
    if (const auto st = motion::LimbLengthJob{&skeleton, frame}.Run(); !st) return fail(st.error);
  }
  Pose at_key(skeleton.segment_count());
  motions::sample_clip(out.clip, out.key_seconds, at_key.view());
  out.key_hand = right_hand(at_key);
  return out;
}

std::optional<std::vector<RecordedReach>> record_reach_session(const ReachMotionSessionOptions& options,
                                                               std::string* error) {
  if (!(options.duration_variation >= 0.0 && options.duration_variation <= 0.5)) {
    if (error) *error = "record_reach_session: duration_variation must be in [0, 0.5]";
    return std::nullopt;
  }
  std::string grid_error;
  const auto grid = motion::RegularGrid::Create(options.axes, &grid_error);
  if (!grid) {
    if (error) *error = "record_reach_session: " + grid_error;
    return std::nullopt;
  }
  boost::random::mt19937_64 rng(options.seed);
  boost::random::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto noise_value = [&] { return static_cast<float>(unit(rng)) * options.posture_noise_rad; };
  std::vector<RecordedReach> reaches;
  for (std::uint32_t node = 0; node < grid->node_count(); ++node) {
    std::array<float, 3> p{};
    grid->node_parameter(node, p);
    const Vec3 goal(p[0], p[1], p[2]);
    ReachTiming timing = natural_timing(goal, options.hold_seconds);
    timing.reach_seconds *= 1.0 + options.duration_variation * unit(rng);
    timing.hold_seconds *= 1.0 + options.duration_variation * unit(rng);
    timing.return_seconds *= 1.0 + options.duration_variation * unit(rng);
    reach::PostureNoise noise;
    noise.back_bend = noise_value();
    noise.chest_yaw = noise_value();
    noise.knee_drop = 0.1f * noise_value();  // radians -> a few millimetres
    noise.other_arm = noise_value();
    auto recorded = record_reach(goal, timing, noise, options.frame_rate_hz, error);
    if (!recorded) return std::nullopt;
    reaches.push_back(std::move(*recorded));
  }
  return reaches;
}

std::optional<motion::MotionGrid> build_reach_motion_grid(const motion::Skeleton& skeleton,
                                                          std::span<const RecordedReach> reaches,
                                                          const std::array<motion::GridAxis, 3>& axes,
                                                          const ReachMotionGridOptions& options,
                                                          ReachMotionBuildReport* report, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<motion::MotionGrid> {
    if (error) *error = "reach-motion grid '" + options.name + "': " + why;
    return std::nullopt;
  };
  std::string grid_error;
  auto grid = motion::RegularGrid::Create(axes, &grid_error);
  if (!grid) return fail(grid_error);
  if (reaches.size() != grid->node_count())
    return fail("needs one reach per node: " + std::to_string(grid->node_count()) + " nodes, " +
                std::to_string(reaches.size()) + " reaches");
  const auto site = skeleton.find_site("right_hand");
  if (!site) return fail("the skeleton has no 'right_hand' site");
  const motion::SiteDef& hand_site = skeleton.sites()[*site];

  ReachMotionBuildReport local;
  std::vector<motions::Clip> clips;
  for (std::size_t i = 0; i < reaches.size(); ++i) {
    const RecordedReach& r = reaches[i];
    const std::string which = "reach " + std::to_string(i) + " ('" + r.clip.name + "')";
    if (r.clip.segment_count != skeleton.segment_count())
      return fail(which + ": segment count " + std::to_string(r.clip.segment_count) + " differs from the skeleton's " +
                  std::to_string(skeleton.segment_count()));
    if (std::string why = motions::validate_clip(r.clip); !why.empty()) return fail(which + ": " + why);
    if (r.clip.frame_count() < 2) return fail(which + ": needs at least 2 frames");
    if (!(r.key_seconds >= 0.0 && r.key_seconds <= r.clip.duration()))
      return fail(which + ": key instant " + std::to_string(r.key_seconds) + " s is outside the clip (0 .. " +
                  std::to_string(r.clip.duration()) + " s)");
    // Measure the key hand ourselves (never trust the recorded field).
    Pose at_key(skeleton.segment_count());
    motions::sample_clip(r.clip, r.key_seconds, at_key.view());
    const Vec3 hand = motion::transform_point(at_key, static_cast<std::size_t>(hand_site.segment), hand_site.offset);
    std::array<float, 3> node{};
    grid->node_parameter(static_cast<std::uint32_t>(i), node);
    const float residual = glm::length(hand - Vec3(node[0], node[1], node[2]));
    if (!(residual <= options.node_tolerance_m))
      return fail(which + ": key-pose hand (" + std::to_string(hand.x) + ", " + std::to_string(hand.y) + ", " +
                  std::to_string(hand.z) + ") is " + std::to_string(residual * 1e3f) + " mm from its node (" +
                  std::to_string(node[0]) + ", " + std::to_string(node[1]) + ", " + std::to_string(node[2]) +
                  "), tolerance " + std::to_string(options.node_tolerance_m * 1e3f) + " mm");
    local.node_residual_m.push_back(residual);
    local.max_node_residual_m = std::max(local.max_node_residual_m, residual);
    local.frame_counts.push_back(r.clip.frame_count());
    clips.push_back(r.clip);
  }
  const std::uint32_t count = options.sample_count ? options.sample_count : motions::longest_frame_count(clips);
  if (count < 2) return fail("sample_count must be >= 2");

  motion::MotionGrid out{.name = options.name,
                         .parameter_names = {"hand_x_m", "hand_y_m", "hand_z_m"},
                         .parameter_site = "right_hand",
                         .grid = *grid,
                         .kind = motion::MotionKind::kFinite,
                         .sample_count = count,
                         .durations = {},
                         .key_times = {},
                         .cycle_displacements = {},
                         .poses = {}};
  for (std::size_t i = 0; i < clips.size(); ++i) {
    auto resampled = motions::resample_uniform(clips[i], count, error);
    if (!resampled) return std::nullopt;
    out.durations.push_back(resampled->duration);
    out.key_times.push_back(static_cast<float>(reaches[i].key_seconds / clips[i].duration()));
    out.poses.insert(out.poses.end(), resampled->poses.begin(), resampled->poses.end());
  }
  local.sample_count = count;
  local.durations = out.durations;
  local.key_times = out.key_times;
  if (report) *report = std::move(local);
  return out;
}

motion::MotionGrid build_default_reach_motion_grid(ReachMotionBuildReport* report) {
  std::string error;
  const ReachMotionSessionOptions session;
  auto reaches = record_reach_session(session, &error);
  if (!reaches) throw std::logic_error("default reach-motion session: " + error);
  auto grid = build_reach_motion_grid(motion::tracker_figure(), *reaches, session.axes, {}, report, &error);
  if (!grid) throw std::logic_error("default reach-motion grid: " + error);
  return std::move(*grid);
}

}  // namespace interpose::actions
