#include "interpose/motions/gait_builder.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "interpose/motion/math.h"

namespace interpose::motions {

namespace {

using motion::PoseConstView;
using motion::PoseView;
using motion::Quat;
using motion::Vec3;

Vec3 point_at(PoseConstView pose, const BodyPoint& p) { return motion::transform_point(pose, p.segment, p.offset); }

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// The rigid motion that takes the cycle's start to its end (the pose one
// cycle earlier to the pose now): a shift by the displacement for a straight
// cycle, else the heading change about the root's start position.
struct NextCycleMap {
  bool turning = false;
  Vec3 displacement{0.0f};
  Quat turn{1.0f, 0.0f, 0.0f, 0.0f};
  Vec3 pivot{0.0f};   // root position at the cycle start
  Vec3 target{0.0f};  // and at its end

  Vec3 point(const Vec3& p) const { return turning ? turn * (p - pivot) + target : p + displacement; }
  Vec3 vector(const Vec3& v) const { return turning ? turn * v : v; }
  Quat orientation(const Quat& q) const { return turning ? turn * q : q; }
};

constexpr double kPi = 3.14159265358979323846;

double wrap_angle(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

// Heading (yaw about +y, radians; 0 facing +z, + towards +x) of the root
// segment's forward axis (local +z; local +x if +z is near vertical).
double root_heading(PoseConstView pose) {
  const Quat q = pose.orientation(0);
  Vec3 f = q * Vec3(0.0f, 0.0f, 1.0f);
  if (std::hypot(f.x, f.z) < 0.2f) {
    const Vec3 side = q * Vec3(1.0f, 0.0f, 0.0f);
    f = Vec3(-side.z, 0.0f, side.x);  // +x rotated by -90 degrees about +y is +z
  }
  return std::atan2(static_cast<double>(f.x), static_cast<double>(f.z));
}

Quat yaw(double angle) { return glm::angleAxis(static_cast<float>(angle), Vec3(0.0f, 1.0f, 0.0f)); }

struct Cut {
  double start = 0.0;
  double end = 0.0;
  std::vector<double> left, right;
};

bool fail(std::string* error, std::string why) {
  if (error) *error = std::move(why);
  return false;
}

bool find_cut(const motion::Skeleton& skeleton, const Clip& clip, const CycleOptions& options, Cut* cut,
              std::string* error) {
  const std::string where = "clip '" + clip.name + "': ";
  if (std::string why = validate_clip(clip); !why.empty()) return fail(error, why);
  if (clip.segment_count != skeleton.segment_count())
    return fail(error, where + "has " + std::to_string(clip.segment_count) + " segments, the skeleton " +
                           std::to_string(skeleton.segment_count()));
  if (clip.frame_count() < 4) return fail(error, where + "too short to hold a cycle");
  if (!(options.blend_fraction > 0.0 && options.blend_fraction < 1.0))
    return fail(error, where + "blend fraction must be in (0, 1)");
  if (!(options.contact_speed_fraction > 0.0 && options.contact_speed_fraction < 1.0))
    return fail(error, where + "contact speed fraction must be in (0, 1)");
  const auto left = find_body_point(skeleton, options.left_foot, error);
  if (!left) return false;
  const auto right = find_body_point(skeleton, options.right_foot, error);
  if (!right) return false;
  const Vec3 travel = clip.frame(clip.frame_count() - 1).position(0) - clip.frame(0).position(0);
  const double mean_speed = std::hypot(travel.x, travel.z) / clip.duration();
  if (!(mean_speed > 1e-3)) return fail(error, where + "the root does not move horizontally; not a walk");
  const double threshold = options.contact_speed_fraction * mean_speed;
  cut->left = touchdown_times(clip, *left, threshold);
  cut->right = touchdown_times(clip, *right, threshold);
  if (cut->left.size() < 2)
    return fail(error, where + "found " + std::to_string(cut->left.size()) + " touchdowns of '" + options.left_foot +
                           "', a cycle needs 2");
  // The cycle nearest the middle of the take whose blend window has data before it.
  const double middle = 0.5 * clip.duration();
  double best = -1.0;
  for (std::size_t i = 0; i + 1 < cut->left.size(); ++i) {
    const double start = cut->left[i], end = cut->left[i + 1];
    if (start - options.blend_fraction * (end - start) < 0.0) continue;
    const double distance = std::fabs(0.5 * (start + end) - middle);
    if (best < 0.0 || distance < best) best = distance, cut->start = start, cut->end = end;
  }
  if (best < 0.0)
    return fail(error, where + "no cycle has " + std::to_string(options.blend_fraction) +
                           " of a cycle of data before it for loop blending; record a longer take");
  return true;
}

void blended_pose(const Clip& clip, double t, double end, double period, double window, const NextCycleMap& next,
                  PoseView out, PoseView scratch) {
  sample_clip(clip, t, out);
  if (t <= end - window) return;
  const auto s = static_cast<float>(smoothstep((t - (end - window)) / window));
  sample_clip(clip, t - period, scratch);
  for (std::size_t seg = 0; seg < clip.segment_count; ++seg) {
    out.set_position(seg, motion::lerp(out.position(seg), next.point(scratch.position(seg)), s));
    out.set_orientation(seg, motion::slerp(out.orientation(seg), next.orientation(scratch.orientation(seg)), s));
  }
}

// Largest over segments of |a - next(b)|.
double max_position_difference(PoseConstView a, PoseConstView b, const NextCycleMap& next) {
  double worst = 0.0;
  for (std::size_t s = 0; s < a.segment_count; ++s)
    worst = std::max<double>(worst, glm::length(a.position(s) - next.point(b.position(s))));
  return worst;
}

// Largest over segments of |(a1 - a0) - next(b1 - b0)| / dt: the velocity jump between two steps.
double max_velocity_jump(PoseConstView a0, PoseConstView a1, PoseConstView b0, PoseConstView b1, double dt,
                         const NextCycleMap& next) {
  double worst = 0.0;
  for (std::size_t s = 0; s < a0.segment_count; ++s) {
    const Vec3 va = a1.position(s) - a0.position(s);
    const Vec3 vb = next.vector(b1.position(s) - b0.position(s));
    worst = std::max<double>(worst, glm::length(va - vb) / dt);
  }
  return worst;
}

}  // namespace

std::optional<BodyPoint> find_body_point(const motion::Skeleton& skeleton, const std::string& name,
                                         std::string* error) {
  if (const auto site = skeleton.find_site(name)) {
    const motion::SiteDef& def = skeleton.sites()[*site];
    return BodyPoint{static_cast<std::size_t>(def.segment), def.offset};
  }
  if (const auto segment = skeleton.find_segment(name)) return BodyPoint{*segment, Vec3(0.0f)};
  if (error) *error = "skeleton has no site or segment named '" + name + "' (foot point)";
  return std::nullopt;
}

std::vector<double> touchdown_times(const Clip& clip, const BodyPoint& foot, double speed_threshold,
                                    double release_factor) {
  const std::size_t frames = clip.frame_count();
  std::vector<double> speed(frames, 0.0);  // speed[i]: over frames i-1 -> i, at time (i - 0.5) / rate
  for (std::size_t i = 1; i < frames; ++i)
    speed[i] = glm::length(point_at(clip.frame(i), foot) - point_at(clip.frame(i - 1), foot)) * clip.frame_rate_hz;
  const double release = std::max(1.0, release_factor) * speed_threshold;
  std::vector<double> times;
  bool contact = frames > 1 && speed[1] < speed_threshold;
  for (std::size_t i = 2; i < frames; ++i) {
    if (contact) {
      contact = !(speed[i] > release);  // lift-off only above the release speed
      continue;
    }
    if (!(speed[i] < speed_threshold && speed[i - 1] >= speed_threshold)) continue;
    const double f = (speed[i - 1] - speed_threshold) / (speed[i - 1] - speed[i]);
    times.push_back((static_cast<double>(i) - 1.5 + f) / clip.frame_rate_hz);
    contact = true;
  }
  return times;
}

std::optional<CycleMotion> cut_cycle(const motion::Skeleton& skeleton, const Clip& clip, const CycleOptions& options,
                                     std::uint32_t sample_count, std::string* error) {
  Cut cut;
  if (!find_cut(skeleton, clip, options, &cut, error)) return std::nullopt;
  const double period = cut.end - cut.start;
  const double window = options.blend_fraction * period;
  const std::uint32_t n =
      sample_count ? sample_count : static_cast<std::uint32_t>(std::ceil(period * clip.frame_rate_hz - 1e-9));
  if (n < 4) {
    if (error) *error = "clip '" + clip.name + "': a cycle needs at least 4 samples";
    return std::nullopt;
  }
  const std::size_t segments = clip.segment_count;
  const std::size_t floats = clip.floats_per_pose();
  motion::Pose start_pose(segments), end_pose(segments), scratch(segments);
  sample_clip(clip, cut.start, start_pose.view());
  sample_clip(clip, cut.end, end_pose.view());
  const Vec3 displacement = end_pose.position(0) - start_pose.position(0);
  const double start_heading = root_heading(start_pose);
  double turn = wrap_angle(root_heading(end_pose) - start_heading);
  if (!(std::fabs(turn) * 180.0 / kPi >= options.straight_turn_deg)) turn = 0.0;
  NextCycleMap next;
  next.displacement = displacement;
  if (turn != 0.0) {
    next.turning = true;
    next.turn = yaw(turn);
    next.pivot = start_pose.position(0);
    next.target = end_pose.position(0);
  }

  CycleMotion result;
  result.sample_count = n;
  result.duration = static_cast<float>(period);
  result.displacement = displacement;
  result.poses.assign(static_cast<std::size_t>(n) * floats, 0.0f);
  for (std::uint32_t k = 0; k < n; ++k)
    blended_pose(clip, cut.start + period * k / n, cut.end, period, window, next,
                 {result.poses.data() + k * floats, segments}, scratch.view());

  CycleReport& r = result.report;
  r.clip = clip.name;
  r.left_touchdowns = cut.left;
  r.right_touchdowns = cut.right;
  r.start = cut.start;
  r.end = cut.end;
  r.duration = period;
  r.displacement = displacement;
  r.turn_deg = turn * 180.0 / kPi;
  for (double t : cut.right)
    if (t > cut.start && t < cut.end) r.right_touchdown_phase = (t - cut.start) / period;
  // Seam. Position: the end against the start shifted by the displacement.
  // Velocity: the velocity arriving at the end against the velocity with
  // which the take arrives at the cycle start (one cycle earlier): a seamless
  // loop arrives at its seam exactly as the take arrives at that phase.
  const double dt = period / n;
  motion::Pose before_end(segments), before_start(segments);
  sample_clip(clip, cut.end - dt, before_end.view());
  sample_clip(clip, cut.start - dt, before_start.view());
  r.seam_position_before = max_position_difference(end_pose, start_pose, next);
  r.seam_velocity_before = max_velocity_jump(before_end, end_pose, before_start, start_pose, dt, next);
  motion::Pose blended_end(segments);
  blended_pose(clip, cut.end, cut.end, period, window, next, blended_end.view(), scratch.view());
  const PoseConstView s0{result.poses.data(), segments};
  const PoseConstView last{result.poses.data() + (n - 1) * floats, segments};
  r.seam_position_after = max_position_difference(blended_end, s0, next);
  double worst = 0.0;
  for (std::size_t s = 0; s < segments; ++s) {
    const Vec3 into_seam = next.point(s0.position(s)) - last.position(s);
    const Vec3 into_start = next.vector(start_pose.position(s) - before_start.position(s));
    worst = std::max<double>(worst, glm::length(into_seam - into_start) / dt);
  }
  r.seam_velocity_after = worst;

  // Positions relative to the cycle start: root x, z and the lower foot's height.
  const auto left = find_body_point(skeleton, options.left_foot, nullptr);
  const auto right = find_body_point(skeleton, options.right_foot, nullptr);
  const float ground = std::min(point_at(s0, *left).y, point_at(s0, *right).y);
  const Vec3 origin(s0.position(0).x, ground, s0.position(0).z);
  result.heading_relative = options.heading_relative || next.turning;
  if (!result.heading_relative) {
    for (std::uint32_t k = 0; k < n; ++k) {
      const PoseView pose{result.poses.data() + k * floats, segments};
      for (std::size_t s = 0; s < segments; ++s) pose.set_position(s, pose.position(s) - origin);
    }
    return result;
  }
  // And relative to the start heading: the cycle starts facing +z.
  const Quat unturn = yaw(-start_heading);
  for (std::uint32_t k = 0; k < n; ++k) {
    const PoseView pose{result.poses.data() + k * floats, segments};
    for (std::size_t s = 0; s < segments; ++s) {
      pose.set_position(s, unturn * (pose.position(s) - origin));
      pose.set_orientation(s, motion::normalize_or_identity(unturn * pose.orientation(s)));
    }
  }
  result.displacement = unturn * displacement;
  result.rotation = next.turn;
  return result;
}

std::optional<GaitMeasures> measure_gait(const motion::Skeleton& skeleton, const Clip& clip,
                                         const CycleOptions& options, std::string* error) {
  Cut cut;
  if (!find_cut(skeleton, clip, options, &cut, error)) return std::nullopt;
  const auto left = find_body_point(skeleton, options.left_foot, error);
  const auto right = find_body_point(skeleton, options.right_foot, error);
  GaitMeasures m;
  const Vec3 start = clip.frame(0).position(0);
  const Vec3 end = clip.frame(clip.frame_count() - 1).position(0);
  m.speed_m_s = std::hypot(end.x - start.x, end.z - start.z) / clip.duration();
  // Walking direction: the root's overall horizontal travel.
  const double dx = (end.x - start.x), dz = (end.z - start.z);
  const double norm = std::hypot(dx, dz);
  std::vector<std::pair<double, double>> prints;  // (distance along the walk, height)
  motion::Pose pose(clip.segment_count);
  for (const auto& [times, foot] : {std::pair{&cut.left, *left}, std::pair{&cut.right, *right}})
    for (double t : *times) {
      sample_clip(clip, t + 0.5 / clip.frame_rate_hz, pose.view());  // just after landing: planted
      const Vec3 p = point_at(pose, foot);
      prints.push_back({((p.x - start.x) * dx + (p.z - start.z) * dz) / norm, p.y});
    }
  m.footprints = prints.size();
  if (prints.size() >= 2) {
    double mx = 0, my = 0;
    for (auto [x, y] : prints) mx += x, my += y;
    mx /= prints.size(), my /= prints.size();
    double sxy = 0, sxx = 0;
    for (auto [x, y] : prints) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
    if (sxx > 0.0) m.slope_deg = std::atan(sxy / sxx) * 180.0 / 3.14159265358979323846;
  }
  // Heading of the root's velocity over the first and the last left-foot cycle.
  auto heading = [&](double t0, double t1) {
    motion::Pose a(clip.segment_count), b(clip.segment_count);
    sample_clip(clip, t0, a.view());
    sample_clip(clip, t1, b.view());
    const Vec3 d = b.position(0) - a.position(0);
    return std::atan2(static_cast<double>(d.x), static_cast<double>(d.z));
  };
  const std::size_t n = cut.left.size();
  if (n >= 3) {
    const double first = heading(cut.left[0], cut.left[1]);
    const double last = heading(cut.left[n - 2], cut.left[n - 1]);
    double turn = last - first;
    while (turn > 3.14159265358979323846) turn -= 2.0 * 3.14159265358979323846;
    while (turn < -3.14159265358979323846) turn += 2.0 * 3.14159265358979323846;
    const double elapsed = 0.5 * (cut.left[n - 1] + cut.left[n - 2]) - 0.5 * (cut.left[1] + cut.left[0]);
    m.turn_rate_deg_s = turn * 180.0 / 3.14159265358979323846 / elapsed;
  }
  return m;
}

std::optional<motion::MotionGrid> build_gait_grid(const motion::Skeleton& skeleton,
                                                  std::span<const GaitExample> examples,
                                                  const GaitGridOptions& options, GaitGridReport* report,
                                                  std::string* error) {
  auto failed = [&](std::string why) -> std::optional<motion::MotionGrid> {
    if (error) *error = "gait grid '" + options.grid_name + "': " + std::move(why);
    return std::nullopt;
  };
  if (examples.size() < 2) return failed("needs at least 2 examples, has " + std::to_string(examples.size()));
  for (std::size_t i = 0; i < examples.size(); ++i) {
    if (examples[i].clip == nullptr) return failed("example " + std::to_string(i) + " has no clip");
    if (!std::isfinite(examples[i].parameter)) return failed("example " + std::to_string(i) + " parameter is not finite");
  }
  std::vector<std::size_t> order(examples.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return examples[a].parameter < examples[b].parameter; });
  for (std::size_t i = 1; i < order.size(); ++i)
    if (examples[order[i]].parameter == examples[order[i - 1]].parameter)
      return failed("examples " + std::to_string(order[i - 1]) + " and " + std::to_string(order[i]) +
                    " have the same parameter value " + std::to_string(examples[order[i]].parameter));
  // Pass 1: natural cycle lengths, for the uniform (longest) sample count.
  std::uint32_t n = options.sample_count;
  if (n == 0) {
    for (std::size_t i = 0; i < examples.size(); ++i) {
      std::string why;
      const auto cycle = cut_cycle(skeleton, *examples[i].clip, options.cycle, 0, &why);
      if (!cycle) return failed("example " + std::to_string(i) + ": " + why);
      n = std::max(n, cycle->sample_count);
    }
  }
  // Pass 2: every cycle at n samples; if any turns, every one relative to its
  // start heading (one frame convention for all nodes).
  std::vector<CycleMotion> cycles;
  CycleOptions cycle_options = options.cycle;
  for (int pass = 0; pass < 2; ++pass) {
    cycles.clear();
    bool any_turns = false;
    for (std::size_t i = 0; i < examples.size(); ++i) {
      std::string why;
      auto cycle = cut_cycle(skeleton, *examples[i].clip, cycle_options, n, &why);
      if (!cycle) return failed("example " + std::to_string(i) + ": " + why);
      any_turns = any_turns || cycle->report.turn_deg != 0.0;
      cycles.push_back(std::move(*cycle));
    }
    if (!any_turns || cycle_options.heading_relative) break;
    cycle_options.heading_relative = true;
  }
  const bool turning = cycle_options.heading_relative;
  // Regular grid over [min, max]; node values computed as RegularGrid does.
  const std::uint32_t nodes = options.grid_nodes ? options.grid_nodes : static_cast<std::uint32_t>(examples.size());
  if (nodes < 2) return failed("a grid needs at least 2 nodes");
  const float lo = examples[order.front()].parameter;
  const float hi = examples[order.back()].parameter;
  const motion::GridAxis axis{lo, (hi - lo) / static_cast<float>(nodes - 1), nodes};
  std::string grid_error;
  auto grid = motion::RegularGrid::Create(std::span<const motion::GridAxis>(&axis, 1), &grid_error);
  if (!grid) return failed(grid_error);

  const std::size_t segments = skeleton.segment_count();
  const std::size_t floats = motion::pose_float_count(segments);
  motion::MotionGrid out{options.grid_name, {options.parameter_name}, "", *grid, motion::MotionKind::kCycle, n,
                         {}, {}, {}, {}};
  out.poses.assign(static_cast<std::size_t>(nodes) * n * floats, 0.0f);
  GaitGridReport local_report;
  for (std::uint32_t j = 0; j < nodes; ++j) {
    const float v = j + 1 == nodes ? hi : axis.origin + axis.spacing * static_cast<float>(j);
    local_report.node_parameters.push_back(v);
    std::size_t i = 0;
    while (i + 2 < order.size() && examples[order[i + 1]].parameter <= v) ++i;
    const CycleMotion& a = cycles[order[i]];
    const CycleMotion& b = cycles[order[i + 1]];
    const float pa = examples[order[i]].parameter, pb = examples[order[i + 1]].parameter;
    const float u = std::clamp((v - pa) / (pb - pa), 0.0f, 1.0f);
    out.durations.push_back((1.0f - u) * a.duration + u * b.duration);
    out.cycle_displacements.push_back((1.0f - u) * a.displacement + u * b.displacement);
    if (turning)
      out.cycle_rotations.push_back(u == 0.0f ? a.rotation : u == 1.0f ? b.rotation : motion::slerp(a.rotation, b.rotation, u));
    float* node_poses = out.poses.data() + static_cast<std::size_t>(j) * n * floats;
    if (u == 0.0f || u == 1.0f) {
      const CycleMotion& src = u == 0.0f ? a : b;
      std::copy(src.poses.begin(), src.poses.end(), node_poses);
      continue;
    }
    for (std::uint32_t k = 0; k < n; ++k) {
      const PoseConstView pa_pose{a.poses.data() + k * floats, segments};
      const PoseConstView pb_pose{b.poses.data() + k * floats, segments};
      const PoseView dst{node_poses + k * floats, segments};
      dst.reset();
      for (std::size_t s = 0; s < segments; ++s) {
        dst.set_position(s, motion::lerp(pa_pose.position(s), pb_pose.position(s), u));
        dst.set_orientation(s, motion::slerp(pa_pose.orientation(s), pb_pose.orientation(s), u));
      }
    }
  }
  for (CycleMotion& c : cycles) local_report.cycles.push_back(std::move(c.report));
  if (report) *report = std::move(local_report);
  return out;
}

}  // namespace interpose::motions
