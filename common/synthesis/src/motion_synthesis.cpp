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

// Time blend of one block of one corner motion (samples a and b), for the
// first pyramid level. b is first shifted by the corner's cycle displacement
// (zero in the padding lanes) when kShift (the wrap interval of a cycle).
// Positions are linear in the samples, so the time lerp and the first
// level's lerp along dimension 0 are one weighted sum: the corner returns
// w_a a + w_b b with its dimension-0 weight folded in ((1 - u0) or u0 times
// (1 - alpha) and alpha), and the first level adds the pair: 7 operations
// per component of a pair where time lerps and the core's lerp took 9; the
// upper levels lerp as the core does. Orientations, left unnormalized for
// the first level to absorb: nlerp along the shortest arc,
//   q = n / m,   n = (1 - alpha) a + s alpha b,   s = sign(a.b),
// (the sign flip applied once, to alpha: 3 operations per component where
// a + alpha (s b - a) took 4),
// returned as n and inv_length ~ 1 / m. For unit a, b the length is exactly
// m = sqrt(1 - x) with x = 2 alpha (1 - alpha) (1 - |a.b|); 1 / m is the
// series 1 + x / 2 + 3 x^2 / 8 (truncation error 5 x^3 / 16 + ...):
// neighbouring samples are close, so x is small (x <= 0.017 for samples 30
// degrees apart, length error 2e-6), and it costs three multiplies and adds
// instead of a square root and a division. Whatever length error remains only
// scales the operands of the next pyramid level; the pyramid output is
// renormalized. An exact sample time (alpha = 0) does not come here: it is
// the static pyramid on that sample (exact_sample_block).
struct BlendedCorner {
  Block n;
  v8f inv_length;
};

// The next cycle's start as seen from this cycle (the wrap interval's second
// sample): rotation rows x, y, z, w (identity in the padding lanes, read only
// when the grid has cycle rotations) and displacement rows (zero there).
struct NextCycle {
  v8f rotation[4];
  v8f displacement[3];
};

// b <- r * b + d: positions rotated (v + w t + r x t, t = 2 r x v) then
// displaced, orientations premultiplied by r.
INTERPOSE_PYRAMID_INLINE void rotate_block(const v8f* r, Block& b) {
  const v8f* v = b.p;
  const v8f t0 = 2.0f * (r[1] * v[2] - r[2] * v[1]);
  const v8f t1 = 2.0f * (r[2] * v[0] - r[0] * v[2]);
  const v8f t2 = 2.0f * (r[0] * v[1] - r[1] * v[0]);
  const v8f p0 = v[0] + r[3] * t0 + (r[1] * t2 - r[2] * t1);
  const v8f p1 = v[1] + r[3] * t1 + (r[2] * t0 - r[0] * t2);
  const v8f p2 = v[2] + r[3] * t2 + (r[0] * t1 - r[1] * t0);
  const v8f* q = b.q;
  const v8f qx = r[3] * q[0] + r[0] * q[3] + r[1] * q[2] - r[2] * q[1];
  const v8f qy = r[3] * q[1] - r[0] * q[2] + r[1] * q[3] + r[2] * q[0];
  const v8f qz = r[3] * q[2] + r[0] * q[1] - r[1] * q[0] + r[2] * q[3];
  const v8f qw = r[3] * q[3] - r[0] * q[0] - r[1] * q[1] - r[2] * q[2];
  b.p[0] = p0, b.p[1] = p1, b.p[2] = p2;
  b.q[0] = qx, b.q[1] = qy, b.q[2] = qz, b.q[3] = qw;
}

// What one frame needs besides the window: the two samples around the
// instant, the blend factor between them and the weights derived from it,
// broadcast.
struct TimeBlend {
  std::size_t offset0 = 0;  // float offset of sample index0 in a corner's motion
  std::size_t offset1 = 0;  // and of index1
  v8f alpha;
  v8f beta;     // 1 - alpha
  v8f series1;  // k / 2 with k = 2 alpha (1 - alpha)
  v8f series2;  // 3 k^2 / 8
  // Position weights of the samples of a dimension-0 lower (2k) and upper
  // (2k + 1) corner: (1 - u0) (1 - alpha), (1 - u0) alpha, u0 (1 - alpha), u0 alpha.
  v8f lower0, lower1, upper0, upper1;
};

template <bool kShift, bool kRotate>
INTERPOSE_PYRAMID_INLINE BlendedCorner time_blend(const float* a_data, const float* b_data, const TimeBlend& blend,
                                                  v8f position_a, v8f position_b, const NextCycle& next) {
  const Block a = motion::detail::load_block(a_data);
  Block b = motion::detail::load_block(b_data);
  if constexpr (kRotate) rotate_block(next.rotation, b);
  if constexpr (kShift)
    for (std::size_t c = 0; c < 3; ++c) b.p[c] += next.displacement[c];
  BlendedCorner out;
  for (std::size_t c = 0; c < 3; ++c) out.n.p[c] = position_a * a.p[c] + position_b * b.p[c];
  const v8f dot = motion::detail::dot4(a.q, b.q);
  const v8i sign = motion::detail::sign_bits(dot);
  const v8f signed_alpha = motion::detail::flip_sign(blend.alpha, sign);
  for (std::size_t c = 0; c < 4; ++c) out.n.q[c] = blend.beta * a.q[c] + signed_alpha * b.q[c];
  // x = k z with k = 2 alpha (1 - alpha), z = 1 - |a.b|:
  // 1 + x / 2 + 3 x^2 / 8 = 1 + z (k / 2 + (3 k^2 / 8) z).
  const v8f z = 1.0f - motion::detail::flip_sign(dot, sign);
  out.inv_length = 1.0f + z * (blend.series1 + z * blend.series2);
  return out;
}

// The motion core's pairwise interpolation (slerp_weights + combine) of two
// time-blended corners, their normalization folded in: the operands are
// n_a / m_a and n_b / m_b, so their dot product is (n_a . n_b) / (m_a m_b)
// and the weights w0 / m_a, w1 / m_b apply to n_a, n_b. Two multiplies per
// corner instead of scaling its four components. Positions: the pair's
// weighted sum (see time_blend).
INTERPOSE_PYRAMID_INLINE Block interpolate_blended(const BlendedCorner& a, const BlendedCorner& b, const Level& level) {
  const v8f dot = motion::detail::dot4(a.n.q, b.n.q) * (a.inv_length * b.inv_length);
  motion::detail::SlerpWeights w = motion::detail::slerp_weights(dot, level);
  w.w0 = w.w0 * a.inv_length;
  w.w1 = w.w1 * b.inv_length;
  Block out;
  for (std::size_t c = 0; c < 3; ++c) out.p[c] = a.n.p[c] + b.n.p[c];
  motion::detail::combine_orientations(a.n.q, b.n.q, w, out.q);
  return out;
}

// The corner's next-cycle transform in the block's active lanes; the padding
// lanes get the identity (they stay neutral).
template <bool kRotate>
INTERPOSE_PYRAMID_INLINE void next_cycle_rows(const motion::MotionGrid& grid, std::uint32_t node, std::size_t active,
                                              NextCycle& next) {
  const motion::Vec3 d = grid.cycle_displacements.empty() ? motion::Vec3(0.0f) : grid.cycle_displacements[node];
  for (std::size_t c = 0; c < 3; ++c) next.displacement[c] = v8f{};
  for (std::size_t l = 0; l < active; ++l)
    next.displacement[0][l] = d.x, next.displacement[1][l] = d.y, next.displacement[2][l] = d.z;
  if constexpr (kRotate) {
    const motion::Quat r = grid.cycle_rotations[node];
    for (std::size_t c = 0; c < 3; ++c) next.rotation[c] = v8f{};
    next.rotation[3] = motion::detail::splat(1.0f);
    for (std::size_t l = 0; l < active; ++l)
      next.rotation[0][l] = r.x, next.rotation[1][l] = r.y, next.rotation[2][l] = r.z, next.rotation[3][l] = r.w;
  }
}

// The motion core's pyramid (detail/pyramid_kernel.h) of one block whose
// first level time-blends each corner motion, then interpolates each corner
// pair along dimension 0 with the core's pairwise arithmetic. The corners are samples
// of a Database (validated by Database::Create), so the core's raw-corner
// checks are not repeated.
template <bool kShift, bool kRotate>
INTERPOSE_PYRAMID_INLINE Block frame_block(const MotionWindow& window, const Level* levels, const TimeBlend& blend,
                                           std::size_t blk) {
  const std::size_t block_offset = blk * kBlockFloats;
  const std::size_t blocks = motion::block_count(window.segment_count);
  const std::size_t active = blk + 1 == blocks ? window.segment_count - blk * kLanes : kLanes;
  return motion::detail::reduce_block(window.weights.dimensions, levels, [&](std::size_t k) INTERPOSE_PYRAMID_LAMBDA {
    NextCycle next[2];  // read only when kShift
    if constexpr (kShift)
      for (std::size_t side = 0; side < 2; ++side)
        next_cycle_rows<kRotate>(*window.grid, window.location.corner_nodes[2 * k + side], active, next[side]);
    const float* a = window.corner_motion[2 * k] + block_offset;
    const float* b = window.corner_motion[2 * k + 1] + block_offset;
    const BlendedCorner ta =
        time_blend<kShift, kRotate>(a + blend.offset0, a + blend.offset1, blend, blend.lower0, blend.lower1, next[0]);
    const BlendedCorner tb =
        time_blend<kShift, kRotate>(b + blend.offset0, b + blend.offset1, blend, blend.upper0, blend.upper1, next[1]);
    return interpolate_blended(ta, tb, levels[0]);
  });
}

// At an exact sample time the frame is the static pyramid on that sample of
// the corner motions: PyramidJob's arithmetic (without its input checks), bit
// for bit (tested), and no time blend to pay for.
INTERPOSE_PYRAMID_INLINE Block exact_sample_block(const MotionWindow& window, const Level* levels, std::size_t offset) {
  return motion::detail::reduce_block(window.weights.dimensions, levels, [&](std::size_t k) INTERPOSE_PYRAMID_LAMBDA {
    return motion::detail::interpolate(motion::detail::load_block(window.corner_motion[2 * k] + offset),
                                       motion::detail::load_block(window.corner_motion[2 * k + 1] + offset), levels[0]);
  });
}

// One frame, block by block (8 segments at a time, so all intermediate data
// stays in registers or L1). Compiled into one entry point per instruction
// set (motion::detail::PathEntryPoints), the same paths as PyramidJob.
INTERPOSE_PYRAMID_INLINE void synthesize_impl(const MotionWindow& window, double normalized_time,
                                              motion::PoseView output) {
  const motion::MotionGrid& grid = *window.grid;
  const motion::SampleLookup at = motion::lookup_sample(normalized_time, grid.sample_count, grid.sample_policy());
  if (at.alpha == 0.0f) {
    Level levels[motion::kMaxGridDimensions];
    motion::detail::broadcast_levels(window.weights, levels);
    for (std::size_t blk = 0; blk < motion::block_count(window.segment_count); ++blk) {
      Block root = exact_sample_block(window, levels, at.index0 * window.floats_per_pose + blk * kBlockFloats);
      motion::detail::normalize_orientations(root);
      motion::detail::store_block(output.data + blk * kBlockFloats, root);
    }
    return;
  }
  TimeBlend blend;
  blend.offset0 = at.index0 * window.floats_per_pose;
  blend.offset1 = at.index1 * window.floats_per_pose;
  blend.alpha = motion::detail::splat(at.alpha);
  blend.beta = motion::detail::splat(1.0f - at.alpha);
  const float k = 2.0f * at.alpha * (1.0f - at.alpha);
  blend.series1 = motion::detail::splat(0.5f * k);
  blend.series2 = motion::detail::splat(0.375f * k * k);
  const float u0 = window.weights.u[0];
  blend.lower0 = motion::detail::splat((1.0f - u0) * (1.0f - at.alpha));
  blend.lower1 = motion::detail::splat((1.0f - u0) * at.alpha);
  blend.upper0 = motion::detail::splat(u0 * (1.0f - at.alpha));
  blend.upper1 = motion::detail::splat(u0 * at.alpha);
  // The wrap interval of a cycle blends towards sample 0 of the next cycle.
  const bool shift_next = grid.kind == motion::MotionKind::kCycle && at.index1 < at.index0 &&
                          !(grid.cycle_displacements.empty() && grid.cycle_rotations.empty());
  const bool rotate_next = shift_next && !grid.cycle_rotations.empty();
  Level levels[motion::kMaxGridDimensions];
  motion::detail::broadcast_levels(window.weights, levels);
  const std::size_t blocks = motion::block_count(window.segment_count);
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    Block root = !shift_next ? frame_block<false, false>(window, levels, blend, blk)
                 : rotate_next ? frame_block<true, true>(window, levels, blend, blk)
                               : frame_block<true, false>(window, levels, blend, blk);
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
