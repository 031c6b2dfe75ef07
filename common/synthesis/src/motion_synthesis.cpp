#include "interpose/synthesis/motion_synthesis.h"

#include <cmath>

#include "interpose/motion/detail/pyramid_kernel.h"
#include "interpose/motion/sample_lookup.h"

namespace interpose::synthesis {

namespace {

using motion::kBlockFloats;
using motion::kLanes;
using motion::detail::Block;
using motion::detail::Level;
using motion::detail::v8f;
using motion::detail::v8i;

// Time blend of one block of one corner motion, left unnormalized for the
// first pyramid level to absorb. Positions: a + alpha (b - a), b first
// shifted by the corner's cycle displacement (`shift`, zero in the padding
// lanes) when kShift (the wrap interval of a cycle). Orientations: nlerp
// along the shortest arc,
//   q = n / m,   n = a + alpha (s b - a),   s = sign(a.b),
// returned as n and inv_length ~ 1 / m. For unit a, b the length is exactly
// m = sqrt(1 - x) with x = 2 alpha (1 - alpha) (1 - |a.b|); 1 / m is the
// series 1 + x / 2 + 3 x^2 / 8 (truncation error 5 x^3 / 16 + ...):
// neighbouring samples are close, so x is small (x <= 0.017 for samples 30
// degrees apart, length error 2e-6), and it costs three multiplies and adds
// instead of a square root and a division. Whatever length error remains only
// scales the operands of the next pyramid level; the pyramid output is
// renormalized. At alpha = 0, n is a and inv_length 1, bit for bit.
struct BlendedCorner {
  Block n;
  v8f inv_length;
};

template <bool kShift>
INTERPOSE_PYRAMID_INLINE BlendedCorner time_blend(const float* a_data, const float* b_data, v8f alpha, v8f blend_k,
                                                  const v8f* shift) {
  const Block a = motion::detail::load_block(a_data);
  Block b = motion::detail::load_block(b_data);
  if constexpr (kShift)
    for (std::size_t c = 0; c < 3; ++c) b.p[c] += shift[c];
  BlendedCorner out;
  for (std::size_t c = 0; c < 3; ++c) out.n.p[c] = a.p[c] + alpha * (b.p[c] - a.p[c]);
  const v8f dot = motion::detail::dot4(a.q, b.q);
  const v8i sign = motion::detail::sign_bits(dot);
  for (std::size_t c = 0; c < 4; ++c) out.n.q[c] = a.q[c] + alpha * (motion::detail::flip_sign(b.q[c], sign) - a.q[c]);
  const v8f x = blend_k * (1.0f - motion::detail::flip_sign(dot, sign));
  out.inv_length = 1.0f + x * (0.5f + x * 0.375f);
  return out;
}

// The motion core's pairwise interpolation (slerp_weights + combine) of two
// time-blended corners, their normalization folded in: the operands are
// n_a / m_a and n_b / m_b, so their dot product is (n_a . n_b) / (m_a m_b)
// and the weights w0 / m_a, w1 / m_b apply to n_a, n_b. Two multiplies per
// corner instead of scaling its four components. At alpha = 0 (both
// inv_length exactly 1) this is the core's interpolate() bit for bit.
INTERPOSE_PYRAMID_INLINE Block interpolate_blended(const BlendedCorner& a, const BlendedCorner& b, const Level& level) {
  const v8f dot = motion::detail::dot4(a.n.q, b.n.q) * (a.inv_length * b.inv_length);
  motion::detail::SlerpWeights w = motion::detail::slerp_weights(dot, level);
  w.w0 = w.w0 * a.inv_length;
  w.w1 = w.w1 * b.inv_length;
  return motion::detail::combine(a.n, b.n, w, level);
}

// What one frame needs besides the window: the two samples around the
// instant and the blend factor between them, broadcast.
struct TimeBlend {
  std::size_t offset0 = 0;  // float offset of sample index0 in a corner's motion
  std::size_t offset1 = 0;  // and of index1
  v8f alpha;
  v8f blend_k;  // 2 alpha (1 - alpha)
};

// The corner's cycle displacement in the block's active lanes, zero in the
// padding lanes (they stay neutral).
INTERPOSE_PYRAMID_INLINE void displacement_rows(const motion::Vec3& d, std::size_t active, v8f* rows) {
  for (std::size_t c = 0; c < 3; ++c) rows[c] = v8f{};
  for (std::size_t l = 0; l < active; ++l) rows[0][l] = d.x, rows[1][l] = d.y, rows[2][l] = d.z;
}

// The motion core's pyramid (detail/pyramid_kernel.h) of one block whose
// first level time-blends each corner motion, then interpolates each corner
// pair along dimension 0 with the core's pairwise arithmetic. At an
// exact sample time (alpha 0) the blend is the identity and the frame equals
// PyramidJob on those samples bit for bit (tested). The corners are samples
// of a Database (validated by Database::Create), so the core's raw-corner
// checks are not repeated.
template <bool kShift>
INTERPOSE_PYRAMID_INLINE Block frame_block(const MotionWindow& window, const Level* levels, const TimeBlend& blend,
                                           std::size_t blk) {
  const std::size_t block_offset = blk * kBlockFloats;
  const std::size_t blocks = motion::block_count(window.segment_count);
  const std::size_t active = blk + 1 == blocks ? window.segment_count - blk * kLanes : kLanes;
  return motion::detail::reduce_block(window.weights.dimensions, levels, [&](std::size_t k) INTERPOSE_PYRAMID_LAMBDA {
    v8f shift[2][3];  // read only when kShift
    if constexpr (kShift)
      for (std::size_t side = 0; side < 2; ++side)
        displacement_rows(window.grid->cycle_displacements[window.location.corner_nodes[2 * k + side]], active,
                          shift[side]);
    const float* a = window.corner_motion[2 * k] + block_offset;
    const float* b = window.corner_motion[2 * k + 1] + block_offset;
    const BlendedCorner ta = time_blend<kShift>(a + blend.offset0, a + blend.offset1, blend.alpha, blend.blend_k, shift[0]);
    const BlendedCorner tb = time_blend<kShift>(b + blend.offset0, b + blend.offset1, blend.alpha, blend.blend_k, shift[1]);
    return interpolate_blended(ta, tb, levels[0]);
  });
}

// One frame, block by block (8 segments at a time, so all intermediate data
// stays in registers or L1). Compiled into one entry point per instruction
// set (motion::detail::PathEntryPoints), the same paths as PyramidJob.
INTERPOSE_PYRAMID_INLINE void synthesize_impl(const MotionWindow& window, double normalized_time,
                                              motion::PoseView output) {
  const motion::MotionGrid& grid = *window.grid;
  const motion::SampleLookup at = motion::lookup_sample(normalized_time, grid.sample_count, grid.sample_policy());
  TimeBlend blend;
  blend.offset0 = at.index0 * window.floats_per_pose;
  blend.offset1 = at.index1 * window.floats_per_pose;
  blend.alpha = motion::detail::splat(at.alpha);
  blend.blend_k = motion::detail::splat(2.0f * at.alpha * (1.0f - at.alpha));
  // The wrap interval of a cycle blends towards sample 0 of the next cycle.
  const bool shift_next = grid.kind == motion::MotionKind::kCycle && at.index1 < at.index0 &&
                          !grid.cycle_displacements.empty();
  Level levels[motion::kMaxGridDimensions];
  motion::detail::broadcast_levels(window.weights, levels);
  const std::size_t blocks = motion::block_count(window.segment_count);
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    Block root = shift_next ? frame_block<true>(window, levels, blend, blk) : frame_block<false>(window, levels, blend, blk);
    motion::detail::normalize_orientations(root);
    motion::detail::store_block(output.data + blk * kBlockFloats, root);
  }
}

using SynthesisEntryPoints = motion::detail::PathEntryPoints<&synthesize_impl>;

void synthesize(const MotionWindow& window, double normalized_time, motion::PoseView output) {
  SynthesisEntryPoints::dispatched()(window, normalized_time, output);
}

JobStatus validate_window(const MotionWindow* window) {
  if (window == nullptr) return JobStatus::Fail("synthesis: window is null");
  if (!window->valid()) return JobStatus::Fail("synthesis: window is not computed (use MotionWindow::Compute)");
  return JobStatus::Ok();
}

bool overlaps_grid(const MotionWindow& window, const float* data, std::size_t count) {
  const std::vector<float>& poses = window.grid->poses;
  const float* begin = poses.data();
  const float* end = begin + poses.size();
  return data < end && begin < data + count;
}

JobStatus validate_output(const MotionWindow& window, motion::PoseView output) {
  if (output.data == nullptr) return JobStatus::Fail("synthesis: output pose data is null");
  if (output.segment_count != window.segment_count)
    return JobStatus::Fail("synthesis: output segment count differs from the window's");
  if (overlaps_grid(window, output.data, window.floats_per_pose))
    return JobStatus::Fail("synthesis: output overlaps the grid's pose storage");
  return JobStatus::Ok();
}

}  // namespace

JobStatus MotionFrameJob::Validate() const {
  if (const JobStatus s = validate_window(window); !s) return s;
  if (!std::isfinite(time_seconds)) return JobStatus::Fail("MotionFrameJob: time is not finite");
  return validate_output(*window, output);
}

JobStatus MotionFrameJob::Run() const {
  if (const JobStatus s = Validate(); !s) return s;
  // Static poses have duration 0 and one sample: every time is that sample.
  const double normalized = window->duration > 0.0f ? time_seconds / window->duration : 0.0;
  synthesize(*window, normalized, output);
  return JobStatus::Ok();
}

JobStatus MotionPhaseJob::Validate() const {
  if (const JobStatus s = validate_window(window); !s) return s;
  if (!std::isfinite(normalized_time)) return JobStatus::Fail("MotionPhaseJob: normalized time is not finite");
  return validate_output(*window, output);
}

JobStatus MotionPhaseJob::Run() const {
  if (const JobStatus s = Validate(); !s) return s;
  synthesize(*window, normalized_time, output);
  return JobStatus::Ok();
}

JobStatus run_motion_frame_on_path_for_testing(const MotionFrameJob& job, SynthesisPath path) {
  if (const JobStatus s = job.Validate(); !s) return s;
  if (!motion::pyramid_path_supported(path)) return JobStatus::Fail("synthesis: this CPU cannot run the requested code path");
  const double normalized = job.window->duration > 0.0f ? job.time_seconds / job.window->duration : 0.0;
  SynthesisEntryPoints::for_path(path)(*job.window, normalized, job.output);
  return JobStatus::Ok();
}

std::size_t finite_motion_frame_count(double duration_seconds, double frame_rate_hz) {
  if (!std::isfinite(duration_seconds) || duration_seconds < 0.0) return 0;
  if (!std::isfinite(frame_rate_hz) || !(frame_rate_hz > 0.0)) return 0;
  const double frames = std::floor(duration_seconds * frame_rate_hz + 1e-9);
  if (!(frames < 1e12)) return 0;
  return static_cast<std::size_t>(frames) + 1;
}

JobStatus MotionClipJob::Validate() const {
  if (const JobStatus s = validate_window(window); !s) return s;
  if (!std::isfinite(frame_rate_hz) || !(frame_rate_hz > 0.0))
    return JobStatus::Fail("MotionClipJob: frame rate must be finite and > 0");
  if (!std::isfinite(start_seconds)) return JobStatus::Fail("MotionClipJob: start time is not finite");
  if (frame_count == 0) return JobStatus::Fail("MotionClipJob: frame count is 0");
  if (output.data() == nullptr) return JobStatus::Fail("MotionClipJob: output is null");
  if (output.size() / window->floats_per_pose < frame_count)
    return JobStatus::Fail("MotionClipJob: output holds fewer than frame_count poses");
  if (overlaps_grid(*window, output.data(), frame_count * window->floats_per_pose))
    return JobStatus::Fail("MotionClipJob: output overlaps the grid's pose storage");
  return JobStatus::Ok();
}

JobStatus MotionClipJob::Run() const {
  if (const JobStatus s = Validate(); !s) return s;
  const std::size_t floats = window->floats_per_pose;
  for (std::size_t k = 0; k < frame_count; ++k) {
    // Same expressions as MotionFrameJob, so frame k is bit-identical to it.
    const double time = start_seconds + static_cast<double>(k) / frame_rate_hz;
    const double normalized = window->duration > 0.0f ? time / window->duration : 0.0;
    synthesize(*window, normalized, {output.data() + k * floats, window->segment_count});
  }
  return JobStatus::Ok();
}

}  // namespace interpose::synthesis
