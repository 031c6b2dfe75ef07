#include "interpose/synthesis/motion_synthesis.h"

#include <array>
#include <cmath>
#include <cstring>

#include "interpose/motion/pyramid.h"
#include "interpose/motion/sample_lookup.h"

namespace interpose::synthesis {

namespace {

using motion::kBlockFloats;
using motion::kLanes;
using motion::kPx;
using motion::kPz;
using motion::kQw;
using motion::kQx;

using v8f = float __attribute__((vector_size(32)));
using v8i = int __attribute__((vector_size(32)));

[[gnu::always_inline]] inline v8f load(const float* p) {
  v8f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(float* p, v8f v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline v8f splat(float s) {
  v8f v;
  for (std::size_t i = 0; i < kLanes; ++i) v[i] = s;
  return v;
}

// One 8-segment block held in registers: position rows x, y, z and
// quaternion rows x, y, z, w (pose.h component order).
struct Block {
  v8f p[3];
  v8f q[4];
};

[[gnu::always_inline]] inline Block load_block(const float* data) {
  Block b;
  for (std::size_t c = 0; c < 3; ++c) b.p[c] = load(data + (kPx + c) * kLanes);
  for (std::size_t c = 0; c < 4; ++c) b.q[c] = load(data + (kQx + c) * kLanes);
  return b;
}

// Bit reinterpretation by memcpy (not std::bit_cast: GCC 12's UBSan reports a
// false null load for bit_cast of vector types).
[[gnu::always_inline]] inline v8i bits_of(v8f v) {
  v8i r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
[[gnu::always_inline]] inline v8f float_of(v8i v) {
  v8f r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
[[gnu::always_inline]] inline v8f flip_sign(v8f v, v8i sign) { return float_of(bits_of(v) ^ sign); }

[[gnu::always_inline]] inline v8f dot4(const v8f* a, const v8f* b) {
  return (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]);
}

// Time blend of one block of one corner motion. Positions: a + alpha (b - a),
// b first shifted by the corner's cycle displacement in the active lanes when
// kShift (the wrap interval of a cycle). Orientations: nlerp along the
// shortest arc,
//   q = ((1 - alpha) a + alpha s b) / m,   s = sign(a.b),
// where for unit a, b the length is exactly m = sqrt(1 - x) with
// x = 2 alpha (1 - alpha) (1 - |a.b|). 1 / m is evaluated as the series
// 1 + x / 2 + 3 x^2 / 8 (truncation error 5 x^3 / 16 + ...): neighbouring
// samples are close, so x is small (x <= 0.017 for samples 30 degrees apart,
// length error 2e-6), and it costs three multiplies and adds instead of a
// square root and a division. Whatever length error remains only scales the
// operands of the next pyramid level; the pyramid output is renormalized.
// At alpha = 0 the result is a, bit for bit.
template <bool kShift>
[[gnu::always_inline]] inline Block time_blend(const float* a_data, const float* b_data, v8f alpha,
                                               v8f one_minus_alpha, v8f blend_k, const v8f* shift) {
  const Block a = load_block(a_data);
  Block b = load_block(b_data);
  if constexpr (kShift)
    for (std::size_t c = 0; c < 3; ++c) b.p[c] += shift[c];
  Block out;
  for (std::size_t c = 0; c < 3; ++c) out.p[c] = a.p[c] + alpha * (b.p[c] - a.p[c]);
  const v8f dot = dot4(a.q, b.q);
  const v8i sign = bits_of(dot) & static_cast<int>(0x80000000u);
  const v8f x = blend_k * (1.0f - flip_sign(dot, sign));
  const v8f inv_length = 1.0f + x * (0.5f + x * 0.375f);
  const v8f wa = one_minus_alpha * inv_length;
  const v8f wb = flip_sign(alpha * inv_length, sign);
  for (std::size_t c = 0; c < 4; ++c) out.q[c] = wa * a.q[c] + wb * b.q[c];
  return out;
}

// The pose pyramid's pairwise interpolation, written with the same IEEE
// operations in the same order as the motion core's (pyramid.cpp: lerp of
// positions, Estrin evaluation of the series weights in y = |cos th| - 1,
// shortest-arc sign folded into the upper weight), so a frame at an exact
// sample time equals PyramidJob on those samples bit for bit (tested). The
// inputs are time-blended samples of a Database (validated by
// Database::Create), so the core's raw-corner checks are not repeated.
constexpr std::size_t kTerms = motion::PyramidWeights::kTerms;
static_assert(kTerms == 6, "estrin() mirrors the motion core's 6-term series");

struct Level {
  v8f u;
  v8f c0[kTerms];
  v8f c1[kTerms];
};

[[gnu::always_inline]] inline v8f estrin(const v8f* c, v8f y, v8f y2, v8f y4) {
  const v8f p01 = c[0] + c[1] * y, p23 = c[2] + c[3] * y, p45 = c[4] + c[5] * y;
  return (p01 + p23 * y2) + p45 * y4;
}

[[gnu::always_inline]] inline Block slerp(const Block& a, const Block& b, const Level& level) {
  const v8f dot = dot4(a.q, b.q);
  const v8i sign = bits_of(dot) & static_cast<int>(0x80000000u);
  const v8f y = flip_sign(dot, sign) - 1.0f;
  const v8f y2 = y * y, y4 = y2 * y2;
  const v8f w0 = estrin(level.c0, y, y2, y4);
  const v8f w1 = flip_sign(estrin(level.c1, y, y2, y4), sign);
  Block out;
  for (std::size_t c = 0; c < 3; ++c) out.p[c] = a.p[c] + level.u * (b.p[c] - a.p[c]);
  for (std::size_t c = 0; c < 4; ++c) out.q[c] = w0 * a.q[c] + w1 * b.q[c];
  return out;
}

[[gnu::always_inline]] inline void finish_store(float* data, const Block& b) {
  const v8f n2 = dot4(b.q, b.q);
  v8f norm;
  for (std::size_t l = 0; l < kLanes; ++l) norm[l] = __builtin_sqrtf(n2[l]);
  const v8f inv = 1.0f / norm;
  for (std::size_t c = 0; c < 3; ++c) store(data + (kPx + c) * kLanes, b.p[c]);
  for (std::size_t c = 0; c < 4; ++c) store(data + (kQx + c) * kLanes, b.q[c] * inv);
}

// Level 0 of one block: time-blend the two corners of each pair, then
// interpolate the pair along dimension 0.
template <bool kShift>
[[gnu::always_inline]] inline void level0(const MotionWindow& window, const Level& level, std::size_t block_offset,
                                          std::size_t offset0, std::size_t offset1, v8f alpha, v8f one_minus_alpha,
                                          v8f blend_k, std::size_t active, Block* results) {
  const std::size_t pairs = window.location.corner_count() / 2;
  v8f shift[2][3];  // read only when kShift
  for (std::size_t k = 0; k < pairs; ++k) {
    if constexpr (kShift) {
      for (std::size_t side = 0; side < 2; ++side) {
        const motion::Vec3 d = window.grid->cycle_displacements[window.location.corner_nodes[2 * k + side]];
        for (v8f& row : shift[side]) row = v8f{};
        for (std::size_t l = 0; l < active; ++l) shift[side][0][l] = d.x, shift[side][1][l] = d.y, shift[side][2][l] = d.z;
      }
    }
    const float* a = window.corner_motion[2 * k] + block_offset;
    const float* b = window.corner_motion[2 * k + 1] + block_offset;
    const Block ta = time_blend<kShift>(a + offset0, a + offset1, alpha, one_minus_alpha, blend_k, shift[0]);
    const Block tb = time_blend<kShift>(b + offset0, b + offset1, alpha, one_minus_alpha, blend_k, shift[1]);
    results[k] = slerp(ta, tb, level);
  }
}

// Time blend of every corner, then the pose pyramid, block by block (8
// segments at a time, so all intermediate data stays in registers or L1).
// Inlined into entry points for x86-64-v4 (AVX-512VL at 256 bits: 32
// registers), x86-64-v3 (AVX2) and baseline x86-64, with identical arithmetic.
[[gnu::always_inline]] inline void synthesize_impl(const MotionWindow& window, double normalized_time,
                                                   motion::PoseView output) {
  const motion::MotionGrid& grid = *window.grid;
  const motion::SampleLookup at = motion::lookup_sample(normalized_time, grid.sample_count, grid.sample_policy());
  const std::size_t floats = window.floats_per_pose;
  const std::size_t offset0 = at.index0 * floats;
  const std::size_t offset1 = at.index1 * floats;
  // The wrap interval of a cycle blends towards sample 0 of the next cycle.
  const bool shift_next = grid.kind == motion::MotionKind::kCycle && at.index1 < at.index0 &&
                          !grid.cycle_displacements.empty();
  const std::size_t p = window.weights.dimensions;
  const std::size_t blocks = motion::block_count(window.segment_count);
  // Weights broadcast once per frame into locals no store can alias.
  Level levels[motion::kMaxGridDimensions];
  for (std::size_t d = 0; d < p; ++d) {
    levels[d].u = splat(window.weights.u[d]);
    for (std::size_t i = 0; i < kTerms; ++i) {
      levels[d].c0[i] = splat(window.weights.c0[d][i]);
      levels[d].c1[i] = splat(window.weights.c1[d][i]);
    }
  }
  const v8f alpha = splat(at.alpha);
  const v8f one_minus_alpha = splat(1.0f - at.alpha);
  const v8f blend_k = splat(2.0f * at.alpha * (1.0f - at.alpha));
  Block level[motion::kMaxCorners / 2];
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t block_offset = blk * kBlockFloats;
    const std::size_t active = blk + 1 == blocks ? window.segment_count - blk * kLanes : kLanes;
    if (shift_next)
      level0<true>(window, levels[0], block_offset, offset0, offset1, alpha, one_minus_alpha, blend_k, active, level);
    else
      level0<false>(window, levels[0], block_offset, offset0, offset1, alpha, one_minus_alpha, blend_k, active, level);
    std::size_t count = window.location.corner_count() / 2;
    for (std::size_t d = 1; d < p; ++d, count /= 2)
      for (std::size_t k = 0; k < count / 2; ++k) level[k] = slerp(level[2 * k], level[2 * k + 1], levels[d]);
    finish_store(output.data + block_offset, level[0]);
  }
}

[[gnu::target("arch=x86-64-v4")]] void synthesize_x86_64_v4(const MotionWindow& window, double normalized_time,
                                                              motion::PoseView output) {
  synthesize_impl(window, normalized_time, output);
}

[[gnu::target("arch=x86-64-v3")]] void synthesize_x86_64_v3(const MotionWindow& window, double normalized_time,
                                                              motion::PoseView output) {
  synthesize_impl(window, normalized_time, output);
}

void synthesize_baseline(const MotionWindow& window, double normalized_time, motion::PoseView output) {
  synthesize_impl(window, normalized_time, output);
}

using SynthesizeFn = void (*)(const MotionWindow&, double, motion::PoseView);

// Chosen once per process from the CPU's features.
SynthesizeFn dispatched_synthesize() {
  static const SynthesizeFn fn = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v4")) return &synthesize_x86_64_v4;
    return __builtin_cpu_supports("x86-64-v3") ? &synthesize_x86_64_v3 : &synthesize_baseline;
  }();
  return fn;
}

void synthesize(const MotionWindow& window, double normalized_time, motion::PoseView output) {
  dispatched_synthesize()(window, normalized_time, output);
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
  __builtin_cpu_init();
  SynthesizeFn fn = &synthesize_baseline;
  if (path == SynthesisPath::kX86_64_V3) {
    if (!__builtin_cpu_supports("x86-64-v3")) return JobStatus::Fail("synthesis: this CPU lacks x86-64-v3");
    fn = &synthesize_x86_64_v3;
  } else if (path == SynthesisPath::kX86_64_V4) {
    if (!__builtin_cpu_supports("x86-64-v4")) return JobStatus::Fail("synthesis: this CPU lacks x86-64-v4");
    fn = &synthesize_x86_64_v4;
  }
  const double normalized = job.window->duration > 0.0f ? job.time_seconds / job.window->duration : 0.0;
  fn(*job.window, normalized, job.output);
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
