#include "interpose/actions/reach_motion.h"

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

// The plan's pose at t: the window's frame, then limb lengths.
JobStatus frame_at(const ReachMotionPlan& plan, double t, motion::PoseView output) {
  if (JobStatus s = synthesis::MotionFrameJob{&plan.window, t, output}.Run(); !s) return s;
  return enforce(plan, output);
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
  if (!plan->enforce_limb_lengths) return JobStatus::Ok();
  for (std::size_t k = 0; k < frame_count; ++k) {
    const motion::PoseView frame{output.data() + k * plan->window.floats_per_pose, plan->window.segment_count};
    if (JobStatus s = enforce(*plan, frame); !s) return s;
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
