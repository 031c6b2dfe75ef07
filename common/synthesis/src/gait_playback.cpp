#include "interpose/synthesis/gait_playback.h"

#include <cmath>

#include "interpose/synthesis/motion_synthesis.h"

namespace interpose::synthesis {

JobStatus GaitStepJob::Validate() const {
  if (window == nullptr) return JobStatus::Fail("GaitStepJob: window is null");
  if (!window->valid()) return JobStatus::Fail("GaitStepJob: window is not computed (use MotionWindow::Compute)");
  if (window->grid->kind != motion::MotionKind::kCycle) return JobStatus::Fail("GaitStepJob: the grid is not a cycle");
  if (!std::isfinite(dt_seconds) || dt_seconds < 0.0) return JobStatus::Fail("GaitStepJob: dt must be finite and >= 0");
  if (state == nullptr) return JobStatus::Fail("GaitStepJob: state is null");
  if (!(state->phase >= 0.0 && state->phase < 1.0)) return JobStatus::Fail("GaitStepJob: state phase outside [0, 1)");
  if (!motion::is_finite(state->root_offset)) return JobStatus::Fail("GaitStepJob: state root offset is not finite");
  // motion::is_unit, inline (NaN and infinity fail the comparison too): this runs every frame.
  if (!(std::fabs(glm::dot(state->root_rotation, state->root_rotation) - 1.0f) <= motion::kUnitQuatTolerance))
    return JobStatus::Fail("GaitStepJob: state root rotation is not a unit quaternion");
  if (output.data == nullptr) return JobStatus::Fail("GaitStepJob: output pose data is null");
  if (output.segment_count != window->segment_count)
    return JobStatus::Fail("GaitStepJob: output segment count differs from the window's");
  // The remaining output checks (overlap with the grid's storage) are the frame job's.
  return MotionPhaseJob{window, 0.0, output}.Validate();
}

namespace {

bool is_identity(const motion::Quat& q) { return q.w == 1.0f && q.x == 0.0f && q.y == 0.0f && q.z == 0.0f; }

}  // namespace

JobStatus GaitStepJob::Run() const {
  if (const JobStatus s = Validate(); !s) return s;
  // Advance in normalized time at the current parameters' cycle rate.
  double phase = state->phase + dt_seconds / window->duration;
  const double wraps = std::floor(phase);
  phase -= wraps;
  if (!(phase < 1.0)) phase = 0.0;  // phase just below an integer may round up to 1
  const bool turning = !window->grid->cycle_rotations.empty();
  if (turning && wraps > kMaxCyclesPerStep)
    return JobStatus::Fail("GaitStepJob: the step completes more than kMaxCyclesPerStep cycles of a turning gait");
  const MotionPhaseJob frame{window, phase, output};
  if (const JobStatus s = frame.Run(); !s) return s;
  motion::Vec3 offset = state->root_offset;
  motion::Quat rotation = state->root_rotation;
  if (!turning) {
    if (wraps > 0.0) {
      const motion::Vec3 advance = window->cycle_displacement * static_cast<float>(wraps);
      offset = offset + (is_identity(rotation) ? advance : rotation * advance);
    }
  } else {
    for (double w = 0.0; w < wraps; w += 1.0) {
      offset = offset + rotation * window->cycle_displacement;
      rotation = motion::normalize_or_identity(rotation * window->cycle_rotation);
    }
  }
  if (is_identity(rotation)) {
    for (std::size_t i = 0; i < output.segment_count; ++i) output.set_position(i, output.position(i) + offset);
  } else {
    for (std::size_t i = 0; i < output.segment_count; ++i) {
      output.set_position(i, rotation * output.position(i) + offset);
      output.set_orientation(i, rotation * output.orientation(i));
    }
  }
  state->phase = phase;
  state->root_offset = offset;
  state->root_rotation = rotation;
  state->completed_cycles += static_cast<std::uint64_t>(wraps);
  return JobStatus::Ok();
}

}  // namespace interpose::synthesis
