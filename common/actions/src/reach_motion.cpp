#include "interpose/actions/reach_motion.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "interpose/motion/kinematics.h"
#include "interpose/synthesis/motion_synthesis.h"

namespace interpose::actions {

namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

JobStatus check_pose(motion::PoseView pose, std::size_t segments, const char* null_msg, const char* size_msg) {
  if (pose.data == nullptr) return JobStatus::Fail(null_msg);
  if (pose.segment_count != segments) return JobStatus::Fail(size_msg);
  return JobStatus::Ok();
}

JobStatus enforce(const ReachMotionPlan& plan, motion::PoseView pose) {
  if (!plan.enforce_limb_lengths) return JobStatus::Ok();
  return motion::LimbLengthJob{plan.skeleton, pose}.Run();
}

const Quat kIdentity{1.0f, 0.0f, 0.0f, 0.0f};

// The rotation taking the direction of a onto that of b: (1 + u.v, u x v)
// normalized (sqrt only); identity when either is degenerate or they are
// opposite (not reached: corrections are small).
Quat from_to(const Vec3& a, const Vec3& b) {
  const float la = glm::length(a), lb = glm::length(b);
  if (!(la > 1e-9f) || !(lb > 1e-9f)) return kIdentity;
  const Vec3 u = a / la, v = b / lb;
  const float w = 1.0f + glm::dot(u, v);
  if (!(w > 1e-6f)) return kIdentity;
  return glm::normalize(Quat(w, glm::cross(u, v)));
}

// Identity -> q at weight w, normalized (q.w >= 0 for from_to's rotations).
Quat partial(const Quat& q, float w) {
  return glm::normalize(Quat((1.0f - w) + w * q.w, w * q.x, w * q.y, w * q.z));
}

// The shoulder point of a line-linked segment: its parent's origin plus the attach point.
Vec3 attach_point(const motion::Skeleton& skeleton, motion::PoseConstView pose, std::size_t segment) {
  const auto parent = static_cast<std::size_t>(skeleton.segment(segment).parent);
  return pose.position(parent) + pose.orientation(parent) * skeleton.segment(segment).attach;
}

bool in_subtree(const motion::Skeleton& skeleton, std::size_t segment, std::size_t root) {
  for (int s = static_cast<int>(segment); s >= 0; s = skeleton.segment(static_cast<std::size_t>(s)).parent)
    if (static_cast<std::size_t>(s) == root) return true;
  return false;
}

// Correction weight at t (header): minimum-jerk rise to 1 at the key instant, fall to 0 at the end.
float correction_weight(const ReachMotionPlan& plan, double t) {
  const double key = plan.key_seconds, end = plan.duration_seconds;
  if (!(t > 0.0) || !(t < end)) return 0.0f;
  const double s = t <= key ? t / key : (end - t) / (end - key);
  return static_cast<float>(s * s * s * (10.0 + s * (-15.0 + 6.0 * s)));
}

// Applies the plan's correction at weight w: the arm subtree bends about the
// elbow, then swings about the shoulder point, rotations taken from the
// parent's frame of this pose.
void apply_correction(const ReachMotionPlan& plan, float w, motion::PoseView pose) {
  if (!plan.corrected || !(w > 0.0f)) return;
  const motion::Skeleton& skeleton = *plan.skeleton;
  const std::size_t arm = plan.arm_segment;
  const Quat parent = pose.orientation(static_cast<std::size_t>(skeleton.segment(arm).parent));
  const Quat bend = parent * partial(plan.correction_bend, w) * glm::conjugate(parent);
  const Quat swing = parent * partial(plan.correction_swing, w) * glm::conjugate(parent);
  const Vec3 shoulder = attach_point(skeleton, pose, arm);
  const Vec3 elbow = pose.position(arm);
  for (std::size_t s = arm; s < pose.segment_count; ++s) {
    if (!in_subtree(skeleton, s, arm)) continue;
    const Vec3 bent = elbow + bend * (pose.position(s) - elbow);
    pose.set_position(s, shoulder + swing * (bent - shoulder));
    pose.set_orientation(s, glm::normalize(swing * (bend * pose.orientation(s))));
  }
}

// The two-link correction moving the site of key_pose onto goal (header):
// false when the site segment is not a line link (nothing to bend).
bool compute_correction(const ReachMotionSpace& space, motion::PoseConstView key_pose, const Vec3& goal,
                        ReachMotionPlan* plan) {
  const motion::Skeleton& skeleton = space.database->skeleton();
  const std::size_t arm = space.site_segment;
  const motion::SegmentDef& def = skeleton.segment(arm);
  if (def.link != motion::LinkKind::kLine || def.parent < 0) return false;
  const Vec3 shoulder = attach_point(skeleton, key_pose, arm);
  const Vec3 a = key_pose.position(arm) - shoulder;  // upper arm
  const Vec3 b = space.site_position(key_pose) - key_pose.position(arm);  // elbow -> hand
  const float l1 = glm::length(a), l2 = glm::length(b);
  if (!(l1 > 1e-6f) || !(l2 > 1e-6f)) return false;
  // Bend: b rotated in the plane of (a, b) to the elbow angle that puts the
  // hand at the goal's distance from the shoulder (clamped to the arm's span).
  const float span = std::clamp(glm::length(goal - shoulder), std::fabs(l1 - l2) + 1e-4f, l1 + l2 - 1e-4f);
  const Vec3 along = a / l1;
  const Vec3 across = b - glm::dot(b, along) * along;
  Quat bend = kIdentity;
  Vec3 bent = b;
  if (const float la = glm::length(across); la > 1e-6f * l2) {
    const float c = std::clamp((span * span - l1 * l1 - l2 * l2) / (2.0f * l1 * l2), -1.0f, 1.0f);
    bent = l2 * (c * along + std::sqrt(1.0f - c * c) * (across / la));
    bend = from_to(b, bent);
  }
  const Quat swing = from_to(a + bent, goal - shoulder);
  const Quat parent = key_pose.orientation(static_cast<std::size_t>(def.parent));
  plan->corrected = true;
  plan->arm_segment = arm;
  plan->correction_bend = glm::normalize(glm::conjugate(parent) * bend * parent);
  plan->correction_swing = glm::normalize(glm::conjugate(parent) * swing * parent);
  return true;
}

// What follows the window's frame at t: limb lengths, the key-residual correction.
JobStatus finish_frame(const ReachMotionPlan& plan, double t, motion::PoseView frame) {
  if (JobStatus s = enforce(plan, frame); !s) return s;
  apply_correction(plan, correction_weight(plan, t), frame);
  return JobStatus::Ok();
}

// The plan's pose at t.
JobStatus frame_at(const ReachMotionPlan& plan, double t, motion::PoseView output) {
  if (JobStatus s = synthesis::MotionFrameJob{&plan.window, t, output}.Run(); !s) return s;
  return finish_frame(plan, t, output);
}

JobStatus validate_plan(const ReachMotionPlan* plan, const char* null_msg) {
  if (plan == nullptr || !plan->valid()) return JobStatus::Fail(null_msg);
  return JobStatus::Ok();
}

}  // namespace

std::optional<ReachMotionSpace> ReachMotionSpace::Create(const motion::Database& database, std::string_view grid_name,
                                                         std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<ReachMotionSpace> {
    if (error) *error = "reach-motion grid '" + std::string(grid_name) + "': " + why;
    return std::nullopt;
  };
  const auto index = database.find_grid_index(grid_name);
  if (!index) return fail("not in the database");
  const motion::MotionGrid& grid = database.grids()[*index];
  if (grid.kind != motion::MotionKind::kFinite) return fail("must be a finite motion grid (kind kFinite)");
  if (grid.grid.dimensions() != 3)
    return fail("must be 3-dimensional (hand x, y, z), has " + std::to_string(grid.grid.dimensions()));
  if (grid.key_times.size() != grid.grid.node_count()) return fail("needs one key time per node");
  const auto site = database.skeleton().find_site(grid.parameter_site);
  if (!site) return fail("parameter_site '" + grid.parameter_site + "' is not a site of the skeleton");
  ReachMotionSpace space;
  space.database = &database;
  space.grid_index = *index;
  space.grid = &grid;
  space.site_segment = static_cast<std::size_t>(database.skeleton().sites()[*site].segment);
  space.site_offset = database.skeleton().sites()[*site].offset;
  return space;
}

Vec3 ReachMotionSpace::lower() const {
  return {grid->grid.axis(0).origin, grid->grid.axis(1).origin, grid->grid.axis(2).origin};
}
Vec3 ReachMotionSpace::upper() const {
  return {grid->grid.axis(0).last(), grid->grid.axis(1).last(), grid->grid.axis(2).last()};
}

JobStatus ReachMotionPlanJob::Validate() const {
  if (space == nullptr || space->database == nullptr || space->grid == nullptr)
    return JobStatus::Fail("ReachMotionPlanJob: space is not bound (use ReachMotionSpace::Create)");
  if (plan == nullptr) return JobStatus::Fail("ReachMotionPlanJob: plan is null");
  if (JobStatus s = check_pose(key_pose, space->segment_count(), "ReachMotionPlanJob: key_pose data is null",
                               "ReachMotionPlanJob: key_pose segment count differs from the skeleton's");
      !s)
    return s;
  if (!finite(target)) return JobStatus::Fail("ReachMotionPlanJob: target is not finite");
  if (!(options.tolerance_m > 0.0f) || !std::isfinite(options.tolerance_m))
    return JobStatus::Fail("ReachMotionPlanJob: tolerance_m must be finite and > 0");
  if (options.max_iterations > ReachMotionOptions::kMaxIterations)
    return JobStatus::Fail("ReachMotionPlanJob: max_iterations above kMaxIterations");
  return JobStatus::Ok();
}

JobStatus ReachMotionPlanJob::Run() const {
  if (plan != nullptr) plan->window = {};
  if (JobStatus s = Validate(); !s) return s;
  const Vec3 lo = space->lower(), hi = space->upper();
  ReachMotionPlan result;
  result.skeleton = &space->database->skeleton();
  result.enforce_limb_lengths = options.enforce_limb_lengths;
  result.target = target;
  Vec3 query = target;
  glm::mat3 jacobian(1.0f);
  Vec3 previous_query{0.0f}, previous_residual{0.0f};
  for (std::uint32_t iteration = 0;; ++iteration) {
    const std::array<float, 3> parameters{query.x, query.y, query.z};
    if (JobStatus s = synthesis::MotionWindow::Compute(*space->database, space->grid_index, parameters, &result.window);
        !s)
      return s;
    if (iteration == 0) result.outside_mask = result.window.location.outside_mask;
    result.duration_seconds = result.window.duration;
    result.key_seconds = static_cast<double>(result.window.key_time) * result.window.duration;
    if (JobStatus s = frame_at(result, result.key_seconds, key_pose); !s) return s;
    const Vec3 hand = space->site_position(key_pose);
    const Vec3 residual = hand - target;
    const float error = glm::length(residual);
    if (iteration == 0) result.direct_error_m = error;
    result.key_error_m = error;
    result.key_hand = hand;
    result.query = query;
    result.iterations = iteration;
    if (error <= options.tolerance_m || iteration >= options.max_iterations) break;
    if (iteration > 0) {
      const Vec3 dq = query - previous_query;
      const float dq2 = glm::dot(dq, dq);
      if (dq2 > 0.0f) {
        const glm::mat3 updated =
            jacobian + glm::outerProduct((residual - previous_residual) - jacobian * dq, dq) / dq2;
        const float det = glm::determinant(updated);
        if (det > 0.5f && det < 2.0f) jacobian = updated;
      }
    }
    previous_query = query;
    previous_residual = residual;
    query = glm::clamp(query - glm::inverse(jacobian) * residual, lo, hi);
  }
  result.refined_error_m = result.key_error_m;
  if (options.correct_key_residual && result.key_error_m > options.tolerance_m &&
      compute_correction(*space, key_pose, glm::clamp(target, lo, hi), &result)) {
    if (JobStatus s = frame_at(result, result.key_seconds, key_pose); !s) return s;
    result.key_hand = space->site_position(key_pose);
    result.key_error_m = glm::length(result.key_hand - target);
  }
  result.converged = result.key_error_m <= options.tolerance_m;
  *plan = result;
  return JobStatus::Ok();
}

JobStatus ReachMotionFrameJob::Validate() const {
  if (JobStatus s = validate_plan(plan, "ReachMotionFrameJob: plan is null or invalid"); !s) return s;
  if (!std::isfinite(t_seconds)) return JobStatus::Fail("ReachMotionFrameJob: t_seconds is not finite");
  return check_pose(output, plan->window.segment_count, "ReachMotionFrameJob: output data is null",
                    "ReachMotionFrameJob: output segment count differs from the plan's");
}

JobStatus ReachMotionFrameJob::Run() const {
  if (JobStatus s = Validate(); !s) return s;
  return frame_at(*plan, t_seconds, output);
}

std::size_t reach_motion_frame_count(const ReachMotionPlan& plan, double frame_rate_hz) {
  return synthesis::finite_motion_frame_count(plan.duration_seconds, frame_rate_hz);
}

JobStatus ReachMotionClipJob::Validate() const {
  if (JobStatus s = validate_plan(plan, "ReachMotionClipJob: plan is null or invalid"); !s) return s;
  if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz))
    return JobStatus::Fail("ReachMotionClipJob: frame_rate_hz must be finite and > 0");
  if (frame_count == 0) return JobStatus::Fail("ReachMotionClipJob: frame_count is 0");
  if (output.data() == nullptr || output.size() / plan->window.floats_per_pose < frame_count)
    return JobStatus::Fail("ReachMotionClipJob: output is null or smaller than frame_count poses");
  return JobStatus::Ok();
}

JobStatus ReachMotionClipJob::Run() const {
  if (JobStatus s = Validate(); !s) return s;
  if (JobStatus s = synthesis::MotionClipJob{&plan->window, frame_rate_hz, 0.0, frame_count, output}.Run(); !s)
    return s;
  if (!plan->enforce_limb_lengths && !plan->corrected) return JobStatus::Ok();
  for (std::size_t k = 0; k < frame_count; ++k) {
    const motion::PoseView frame{output.data() + k * plan->window.floats_per_pose, plan->window.segment_count};
    if (JobStatus s = finish_frame(*plan, static_cast<double>(k) / frame_rate_hz, frame); !s) return s;
  }
  return JobStatus::Ok();
}

JobStatus ReachMotionJob::Validate() const {
  if (space == nullptr || space->database == nullptr || space->grid == nullptr)
    return JobStatus::Fail("ReachMotionJob: space is not bound (use ReachMotionSpace::Create)");
  if (!std::isfinite(t_seconds)) return JobStatus::Fail("ReachMotionJob: t_seconds is not finite");
  if (JobStatus s = check_pose(output, space->segment_count(), "ReachMotionJob: output data is null",
                               "ReachMotionJob: output segment count differs from the skeleton's");
      !s)
    return s;
  if (JobStatus s = check_pose(scratch, space->segment_count(), "ReachMotionJob: scratch data is null",
                               "ReachMotionJob: scratch segment count differs from the skeleton's");
      !s)
    return s;
  if (output.data == scratch.data) return JobStatus::Fail("ReachMotionJob: output and scratch are the same buffer");
  ReachMotionPlan probe;
  return ReachMotionPlanJob{space, target, options, scratch, &probe}.Validate();
}

JobStatus ReachMotionJob::Run() const {
  if (JobStatus s = Validate(); !s) return s;
  ReachMotionPlan local;
  if (JobStatus s = ReachMotionPlanJob{space, target, options, scratch, &local}.Run(); !s) return s;
  if (plan != nullptr) *plan = local;
  return frame_at(local, t_seconds, output);
}

}  // namespace interpose::actions
