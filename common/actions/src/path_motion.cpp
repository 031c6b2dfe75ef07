#include "interpose/actions/path_motion.h"

#include <algorithm>
#include <cmath>

#include "interpose/motion/kinematics.h"

namespace interpose::actions {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

glm::dvec3 to_d(const Vec3& v) { return {v.x, v.y, v.z}; }

glm::dvec3 unit(const glm::dvec3& v) { return v / std::sqrt(glm::dot(v, v)); }

float smoothstep01(double x) {
  const double w = std::clamp(x, 0.0, 1.0);
  return static_cast<float>(w * w * (3.0 - 2.0 * w));
}

// output <- normalized-lerp blend of output (weight 1 - w) and other (weight w).
void blend_into(motion::PoseView output, motion::PoseConstView other, float w) {
  const float a = 1.0f - w;
  for (std::size_t i = 0; i < output.segment_count; ++i) {
    output.set_position(i, a * output.position(i) + w * other.position(i));
    const motion::Quat p = output.orientation(i);
    motion::Quat q = other.orientation(i);
    if (p.x * q.x + p.y * q.y + p.z * q.z + p.w * q.w < 0.0f) q = -q;
    const motion::Quat m(a * p.w + w * q.w, a * p.x + w * q.x, a * p.y + w * q.y, a * p.z + w * q.z);
    const float inv = 1.0f / std::sqrt(m.x * m.x + m.y * m.y + m.z * m.z + m.w * m.w);
    output.set_orientation(i, motion::Quat(m.w * inv, m.x * inv, m.y * inv, m.z * inv));
  }
}

struct PathTarget {
  Vec3 position{0.0f};
  bool pen_down = false;
};

JobStatus validate_hand_path(const writing::HandPath* path) {
  if (path == nullptr || path->points.size() < 2) return JobStatus::Fail("writing: hand path is null or has < 2 points");
  if (!(path->duration > 0.0) || !std::isfinite(path->duration))
    return JobStatus::Fail("writing: hand path duration must be finite and > 0");
  return JobStatus::Ok();
}

// All that distinguishes the helix jobs from the writing jobs: the path, a
// helix or a laid-out hand path. Every job below is one piece of code over it.
struct PathSource {
  const Helix* helix = nullptr;
  const writing::HandPath* hand = nullptr;

  JobStatus validate() const {
    if (helix != nullptr) {
      if (const char* why = helix->validate()) return JobStatus::Fail(why);
      return JobStatus::Ok();
    }
    return validate_hand_path(hand);
  }
  Vec3 start() const { return helix != nullptr ? helix->point(0.0) : hand->points.front().position; }
  Vec3 end() const { return helix != nullptr ? helix->point(1.0) : hand->points.back().position; }
  // Path time: helix arc length at the helix speed; the hand path's own duration.
  double seconds(const PathMotionOptions& options) const {
    return helix != nullptr ? helix->length() / options.helix_speed_m_s : hand->duration;
  }
  // The target tau seconds into the path.
  PathTarget at(double tau, double path_seconds) const {
    if (helix != nullptr) return {helix->point(path_seconds > 0.0 ? tau / path_seconds : 0.0), false};
    const writing::HandSample s = writing::sample_path(*hand, tau);
    return {s.position, s.pen_down};
  }
};

JobStatus check_pose(motion::PoseView pose, std::size_t segments, const char* null_msg, const char* size_msg) {
  if (pose.data == nullptr) return JobStatus::Fail(null_msg);
  if (pose.segment_count != segments) return JobStatus::Fail(size_msg);
  return JobStatus::Ok();
}

JobStatus validate_options(const PathMotionOptions& o) {
  if (o.max_iterations > reach::ReachJob::kMaxIterations)
    return JobStatus::Fail("path motion: max_iterations above reach::ReachJob::kMaxIterations");
  if (!(o.tolerance_m > 0.0f) || !std::isfinite(o.tolerance_m))
    return JobStatus::Fail("path motion: tolerance_m must be finite and > 0");
  if (!(o.blend_seconds >= 0.0) || !std::isfinite(o.blend_seconds))
    return JobStatus::Fail("path motion: blend_seconds must be finite and >= 0");
  if (!(o.helix_speed_m_s > 0.0) || !std::isfinite(o.helix_speed_m_s))
    return JobStatus::Fail("path motion: helix_speed_m_s must be finite and > 0");
  if (!std::isfinite(o.start_seconds)) return JobStatus::Fail("path motion: start_seconds is not finite");
  if (!(o.reach_motion.tolerance_m > 0.0f) || !std::isfinite(o.reach_motion.tolerance_m))
    return JobStatus::Fail("path motion: reach_motion.tolerance_m must be finite and > 0");
  if (o.reach_motion.max_iterations > ReachMotionOptions::kMaxIterations)
    return JobStatus::Fail("path motion: reach_motion.max_iterations above kMaxIterations");
  return JobStatus::Ok();
}

JobStatus validate_plan_inputs(const ReachMotionSpace* space, motion::PoseView scratch, const PathMotionPlan* plan,
                               const PathMotionOptions& options) {
  if (space == nullptr || space->database == nullptr || space->grid == nullptr)
    return JobStatus::Fail("path motion plan: reach-motion space is not bound (use ReachMotionSpace::Create)");
  if (plan == nullptr) return JobStatus::Fail("path motion plan: plan is null");
  if (JobStatus s = check_pose(scratch, space->segment_count(), "path motion plan: scratch data is null",
                               "path motion plan: scratch segment count differs from the skeleton's");
      !s)
    return s;
  return validate_options(options);
}

JobStatus plan_path(const ReachMotionSpace& space, const Vec3& start, const Vec3& end, double path_seconds,
                    const PathMotionOptions& options, motion::PoseView scratch, PathMotionPlan* plan) {
  PathMotionPlan result;
  if (JobStatus s = ReachMotionPlanJob{&space, start, options.reach_motion, scratch, &result.approach}.Run(); !s)
    return s;
  if (JobStatus s = ReachMotionPlanJob{&space, end, options.reach_motion, scratch, &result.departure}.Run(); !s)
    return s;
  result.enforce_limb_lengths = options.enforce_limb_lengths;
  result.max_iterations = options.max_iterations;
  result.tolerance_m = options.tolerance_m;
  result.start_seconds = options.start_seconds;
  result.blend_seconds = std::min(options.blend_seconds, result.approach.key_seconds);
  result.path_start_seconds = result.approach.key_seconds;
  result.path_seconds = path_seconds;
  result.path_end_seconds = result.path_start_seconds + path_seconds;
  result.duration_seconds =
      result.path_end_seconds + (result.departure.duration_seconds - result.departure.key_seconds);
  *plan = result;
  return JobStatus::Ok();
}

JobStatus validate_frame_inputs(const PathMotionPlan* plan, const reach::ReachSpace* reach, double t,
                                motion::PoseView output, motion::PoseView scratch) {
  if (plan == nullptr || !plan->valid()) return JobStatus::Fail("path motion frame: plan is null or invalid");
  if (reach == nullptr || reach->skeleton == nullptr || reach->grid == nullptr)
    return JobStatus::Fail("path motion frame: static reach space is not bound (use reach::ReachSpace::Create)");
  if (reach->skeleton->segment_count() != plan->approach.window.segment_count)
    return JobStatus::Fail("path motion frame: static reach skeleton differs from the plan's");
  if (!std::isfinite(t)) return JobStatus::Fail("path motion frame: t_seconds is not finite");
  const std::size_t n = plan->approach.window.segment_count;
  if (JobStatus s = check_pose(output, n, "path motion frame: output data is null",
                               "path motion frame: output segment count differs from the skeleton's");
      !s)
    return s;
  if (JobStatus s = check_pose(scratch, n, "path motion frame: scratch data is null",
                               "path motion frame: scratch segment count differs from the skeleton's");
      !s)
    return s;
  if (output.data == scratch.data) return JobStatus::Fail("path motion frame: output and scratch are the same buffer");
  return JobStatus::Ok();
}

JobStatus static_reach(const PathMotionPlan& plan, const reach::ReachSpace& space, const Vec3& target,
                       motion::PoseView output, reach::ReachOutcome* outcome) {
  return reach::ReachJob{&space,      target, plan.enforce_limb_lengths, plan.max_iterations, plan.tolerance_m,
                         output, outcome}
      .Run();
}

JobStatus path_frame(const PathMotionPlan& plan, const reach::ReachSpace& space, const PathSource& source,
                     double t_seconds, motion::PoseView output, motion::PoseView scratch, PathFrameInfo* info) {
  const double t = t_seconds - plan.start_seconds;
  PathFrameInfo frame;
  const motion::Skeleton& skeleton = *space.skeleton;
  if (t < plan.path_start_seconds) {
    frame.phase = t < 0.0 ? PathPhase::kBefore : PathPhase::kApproach;
    frame.target = source.at(0.0, plan.path_seconds).position;
    if (JobStatus s = ReachMotionFrameJob{&plan.approach, t, output}.Run(); !s) return s;
    const double blend_start = plan.path_start_seconds - plan.blend_seconds;
    if (plan.blend_seconds > 0.0 && t > blend_start) {
      if (JobStatus s = static_reach(plan, space, frame.target, scratch, nullptr); !s) return s;
      blend_into(output, scratch, smoothstep01((t - blend_start) / plan.blend_seconds));
      if (JobStatus s = motion::LimbLengthJob{&skeleton, output}.Run(); !s) return s;
    }
  } else if (t <= plan.path_end_seconds) {
    frame.phase = PathPhase::kPath;
    const PathTarget target = source.at(t - plan.path_start_seconds, plan.path_seconds);
    frame.target = target.position;
    frame.pen_down = target.pen_down;
    reach::ReachOutcome outcome;
    if (JobStatus s = static_reach(plan, space, target.position, output, &outcome); !s) return s;
    frame.outside_mask = outcome.outside_mask;
  } else {
    frame.phase = PathPhase::kReturn;
    frame.target = source.at(plan.path_seconds, plan.path_seconds).position;
    const double since = t - plan.path_end_seconds;
    if (JobStatus s = ReachMotionFrameJob{&plan.departure, plan.departure.key_seconds + since, output}.Run(); !s)
      return s;
    if (plan.blend_seconds > 0.0 && since < plan.blend_seconds) {
      if (JobStatus s = static_reach(plan, space, frame.target, scratch, nullptr); !s) return s;
      blend_into(output, scratch, 1.0f - smoothstep01(since / plan.blend_seconds));
      if (JobStatus s = motion::LimbLengthJob{&skeleton, output}.Run(); !s) return s;
    }
  }
  frame.hand = space.site_position(output);
  frame.error_m = glm::length(frame.hand - frame.target);
  if (info != nullptr) *info = frame;
  return JobStatus::Ok();
}

// Plan jobs (HelixPlanJob, WritingPlanJob).
JobStatus validate_plan_job(const ReachMotionSpace* space, const PathSource& source, const PathMotionOptions& options,
                            motion::PoseView scratch, const PathMotionPlan* plan) {
  if (JobStatus s = validate_plan_inputs(space, scratch, plan, options); !s) return s;
  return source.validate();
}

JobStatus run_plan_job(const ReachMotionSpace* space, const PathSource& source, const PathMotionOptions& options,
                       motion::PoseView scratch, PathMotionPlan* plan) {
  if (plan != nullptr) *plan = {};
  if (JobStatus s = validate_plan_job(space, source, options, scratch, plan); !s) return s;
  return plan_path(*space, source.start(), source.end(), source.seconds(options), options, scratch, plan);
}

// Frame jobs (HelixFrameJob, WritingFrameJob).
JobStatus validate_frame_job(const PathMotionPlan* plan, const reach::ReachSpace* reach, const PathSource& source,
                             double t, motion::PoseView output, motion::PoseView scratch) {
  if (JobStatus s = validate_frame_inputs(plan, reach, t, output, scratch); !s) return s;
  return source.validate();
}

JobStatus run_frame_job(const PathMotionPlan* plan, const reach::ReachSpace* reach, const PathSource& source,
                        double t, motion::PoseView output, motion::PoseView scratch, PathFrameInfo* info) {
  if (JobStatus s = validate_frame_job(plan, reach, source, t, output, scratch); !s) return s;
  return path_frame(*plan, *reach, source, t, output, scratch, info);
}

// Stateless jobs (HelixJob, WritingJob): plan + frame in one call. Their
// messages name the job (static strings).
struct StatelessMessages {
  const char* reach_unbound;
  const char* time_not_finite;
  const char* output_null;
  const char* output_size;
  const char* aliased;
};
constexpr StatelessMessages kHelixJobMessages{
    "HelixJob: static reach space is not bound", "HelixJob: t_seconds is not finite", "HelixJob: output data is null",
    "HelixJob: output segment count differs from the skeleton's", "HelixJob: output and scratch are the same buffer"};
constexpr StatelessMessages kWritingJobMessages{
    "WritingJob: static reach space is not bound", "WritingJob: t_seconds is not finite",
    "WritingJob: output data is null", "WritingJob: output segment count differs from the skeleton's",
    "WritingJob: output and scratch are the same buffer"};

JobStatus validate_stateless(const ReachMotionSpace* space, const reach::ReachSpace* reach, const PathSource& source,
                             const PathMotionOptions& options, double t, motion::PoseView output,
                             motion::PoseView scratch, const StatelessMessages& m) {
  PathMotionPlan probe;
  if (JobStatus s = validate_plan_job(space, source, options, scratch, &probe); !s) return s;
  if (reach == nullptr || reach->skeleton == nullptr) return JobStatus::Fail(m.reach_unbound);
  if (!std::isfinite(t)) return JobStatus::Fail(m.time_not_finite);
  if (JobStatus s = check_pose(output, space->segment_count(), m.output_null, m.output_size); !s) return s;
  if (output.data == scratch.data) return JobStatus::Fail(m.aliased);
  return JobStatus::Ok();
}

JobStatus run_stateless(const ReachMotionSpace* space, const reach::ReachSpace* reach, const PathSource& source,
                        const PathMotionOptions& options, double t, motion::PoseView output, motion::PoseView scratch,
                        PathFrameInfo* info, PathMotionPlan* plan, const StatelessMessages& m) {
  if (JobStatus s = validate_stateless(space, reach, source, options, t, output, scratch, m); !s) return s;
  PathMotionPlan local;
  if (JobStatus s = run_plan_job(space, source, options, scratch, &local); !s) return s;
  if (plan != nullptr) *plan = local;
  return run_frame_job(&local, reach, source, t, output, scratch, info);
}

}  // namespace

void sincos_turns(double turn, double* sine, double* cosine) {
  const double f = turn - std::floor(turn);  // [0, 1)
  const double q = std::floor(f * 4.0 + 0.5);  // nearest quarter, 0..4
  const double r = (f * 4.0 - q) * (0.5 * kPi);  // [-pi/4, pi/4]
  const double r2 = r * r;
  const double s =
      r * (1.0 - r2 / 6.0 * (1.0 - r2 / 20.0 * (1.0 - r2 / 42.0 * (1.0 - r2 / 72.0 * (1.0 - r2 / 110.0 * (1.0 - r2 / 156.0))))));
  const double c =
      1.0 - r2 / 2.0 *
                (1.0 - r2 / 12.0 *
                           (1.0 - r2 / 30.0 * (1.0 - r2 / 56.0 * (1.0 - r2 / 90.0 * (1.0 - r2 / 132.0 * (1.0 - r2 / 182.0))))));
  switch (static_cast<int>(q) & 3) {
    case 0: *sine = s, *cosine = c; break;
    case 1: *sine = c, *cosine = -s; break;
    case 2: *sine = -s, *cosine = -c; break;
    default: *sine = -c, *cosine = s; break;
  }
}

const char* Helix::validate() const {
  if (!finite(centre)) return "helix: centre is not finite";
  if (!finite(axis) || !(glm::dot(axis, axis) > 1e-12f)) return "helix: axis must be finite and non-zero";
  if (!(radius > 0.0f) || !std::isfinite(radius)) return "helix: radius must be finite and > 0";
  if (!(pitch >= 0.0f) || !std::isfinite(pitch)) return "helix: pitch must be finite and >= 0";
  if (!(turns > 0.0f) || !std::isfinite(turns)) return "helix: turns must be finite and > 0";
  if (!std::isfinite(start_turn)) return "helix: start_turn is not finite";
  return nullptr;
}

Vec3 Helix::point(double s) const {
  const double k = std::clamp(s, 0.0, 1.0);
  const glm::dvec3 a = unit(to_d(axis));
  const glm::dvec3 up(0.0, 1.0, 0.0);
  glm::dvec3 c = glm::cross(a, up);
  if (glm::dot(c, c) < 1e-12) c = glm::cross(a, glm::dvec3(1.0, 0.0, 0.0));
  const glm::dvec3 u = unit(c);
  const glm::dvec3 v = glm::cross(a, u);
  double sine = 0.0, cosine = 1.0;
  sincos_turns(static_cast<double>(start_turn) + static_cast<double>(turns) * k, &sine, &cosine);
  const double r = radius;
  const glm::dvec3 p = to_d(centre) + (r * cosine) * u + (r * sine) * v +
                       (static_cast<double>(pitch) * static_cast<double>(turns) * (k - 0.5)) * a;
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

double Helix::length() const {
  const double circumference = 2.0 * kPi * radius;
  return turns * std::sqrt(circumference * circumference + static_cast<double>(pitch) * pitch);
}

// --- helix and writing: the shared code above, over their path source -------

JobStatus HelixPlanJob::Validate() const {
  return validate_plan_job(motion_space, PathSource{&helix, nullptr}, options, scratch, plan);
}
JobStatus HelixPlanJob::Run() const {
  return run_plan_job(motion_space, PathSource{&helix, nullptr}, options, scratch, plan);
}

JobStatus HelixFrameJob::Validate() const {
  return validate_frame_job(plan, reach_space, PathSource{&helix, nullptr}, t_seconds, output, scratch);
}
JobStatus HelixFrameJob::Run() const {
  return run_frame_job(plan, reach_space, PathSource{&helix, nullptr}, t_seconds, output, scratch, info);
}

JobStatus HelixJob::Validate() const {
  return validate_stateless(motion_space, reach_space, PathSource{&helix, nullptr}, options, t_seconds, output, scratch,
                            kHelixJobMessages);
}
JobStatus HelixJob::Run() const {
  return run_stateless(motion_space, reach_space, PathSource{&helix, nullptr}, options, t_seconds, output, scratch,
                       info, plan, kHelixJobMessages);
}

JobStatus WritingPlanJob::Validate() const {
  return validate_plan_job(motion_space, PathSource{nullptr, path}, options, scratch, plan);
}
JobStatus WritingPlanJob::Run() const {
  return run_plan_job(motion_space, PathSource{nullptr, path}, options, scratch, plan);
}

JobStatus WritingFrameJob::Validate() const {
  return validate_frame_job(plan, reach_space, PathSource{nullptr, path}, t_seconds, output, scratch);
}
JobStatus WritingFrameJob::Run() const {
  return run_frame_job(plan, reach_space, PathSource{nullptr, path}, t_seconds, output, scratch, info);
}

JobStatus WritingJob::Validate() const {
  return validate_stateless(motion_space, reach_space, PathSource{nullptr, path}, options, t_seconds, output, scratch,
                            kWritingJobMessages);
}
JobStatus WritingJob::Run() const {
  return run_stateless(motion_space, reach_space, PathSource{nullptr, path}, options, t_seconds, output, scratch, info,
                       plan, kWritingJobMessages);
}

}  // namespace interpose::actions
