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
  if (output.data == nullptr) return JobStatus::Fail("GaitStepJob: output pose data is null");
  if (output.segment_count != window->segment_count)
    return JobStatus::Fail("GaitStepJob: output segment count differs from the window's");
  // The remaining output checks (overlap with the grid's storage) are the frame job's.
  return MotionPhaseJob{window, 0.0, output}.Validate();
}

JobStatus GaitStepJob::Run() const {
  if (const JobStatus s = Validate(); !s) return s;
  // Advance in normalized time at the current parameters' cycle rate.
  double phase = state->phase + dt_seconds / window->duration;
  const double wraps = std::floor(phase);
  phase -= wraps;
  if (!(phase < 1.0)) phase = 0.0;  // phase just below an integer may round up to 1
  const MotionPhaseJob frame{window, phase, output};
  if (const JobStatus s = frame.Run(); !s) return s;
  const motion::Vec3 offset =
      wraps > 0.0 ? state->root_offset + window->cycle_displacement * static_cast<float>(wraps) : state->root_offset;
  for (std::size_t i = 0; i < output.segment_count; ++i) output.set_position(i, output.position(i) + offset);
  state->phase = phase;
  state->root_offset = offset;
  state->completed_cycles += static_cast<std::uint64_t>(wraps);
  return JobStatus::Ok();
}

}  // namespace interpose::synthesis
