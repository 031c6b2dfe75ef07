#include "interpose/motion/pyramid.h"

#include <bit>
#include <cmath>
#include <cstring>

namespace interpose::motion {

namespace {

// Eberly's series for sin(t th) / sin(th) in powers of y = cos(th) - 1:
//   b_0 = t, b_i = b_{i-1} (t^2 u_i - v_i), u_i = 1 / (i (2i + 1)), v_i = i / (2i + 1),
// with the last term scaled by mu to account for the truncated tail.
constexpr std::size_t kTerms = PyramidWeights::kTerms;
constexpr double kMu = 1.85298109240830;

void series_coefficients(double t, std::array<float, kTerms>& out) {
  double b = t;
  out[0] = static_cast<float>(b);
  for (std::size_t i = 1; i < kTerms; ++i) {
    double u = 1.0 / (i * (2.0 * i + 1.0));
    double v = static_cast<double>(i) / (2.0 * i + 1.0);
    if (i == kTerms - 1) u *= kMu, v *= kMu;
    b *= t * t * u - v;
    out[i] = static_cast<float>(b);
  }
}

using v8f = float __attribute__((vector_size(32)));
using v8i = int __attribute__((vector_size(32)));

[[gnu::always_inline]] inline v8f load(const float* p) {
  v8f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(float* p, v8f v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline v8f splat(float s) { return v8f{} + s; }

[[gnu::always_inline]] inline v8f horner(const std::array<float, kTerms>& c, v8f y) {
  v8f r = splat(c[kTerms - 1]);
  for (std::size_t i = kTerms - 1; i-- > 0;) r = r * y + c[i];
  return r;
}

struct DimensionWeights {
  float u;
  const std::array<float, kTerms>* c0;
  const std::array<float, kTerms>* c1;
};

// One pairwise interpolation of an 8-segment block: lerp positions, series
// slerp orientations (shortest arc). `bad` collects lanes whose inputs are not
// unit quaternions when `check` is set (first pyramid level: raw corners).
template <bool kCheck>
[[gnu::always_inline]] inline void interpolate_block(const float* a, const float* b, const DimensionWeights& w, float* out, v8i& bad) {
  const v8f u = splat(w.u);
  for (std::size_t c = kPx; c <= kPz; ++c) {
    const v8f pa = load(a + c * kLanes);
    const v8f pb = load(b + c * kLanes);
    store(out + c * kLanes, pa + u * (pb - pa));
  }
  const v8f ax = load(a + kQx * kLanes), ay = load(a + kQy * kLanes), az = load(a + kQz * kLanes),
            aw = load(a + kQw * kLanes);
  v8f bx = load(b + kQx * kLanes), by = load(b + kQy * kLanes), bz = load(b + kQz * kLanes),
      bw = load(b + kQw * kLanes);
  if constexpr (kCheck) {
    const v8f na = ax * ax + ay * ay + az * az + aw * aw - 1.0f;
    const v8f nb = bx * bx + by * by + bz * bz + bw * bw - 1.0f;
    const v8f tol = splat(kUnitQuatTolerance);
    // !(|n| <= tol) also flags NaN.
    bad |= ~((na <= tol) & (na >= -tol)) | ~((nb <= tol) & (nb >= -tol));
  }
  const v8f dot = ax * bx + ay * by + az * bz + aw * bw;
  // Shortest arc: where dot < 0, flip the sign bit of b and of dot.
  const v8i sign = std::bit_cast<v8i>(dot) & static_cast<int>(0x80000000u);
  const v8f x = std::bit_cast<v8f>(std::bit_cast<v8i>(dot) ^ sign);
  auto flip = [&sign](v8f v) { return std::bit_cast<v8f>(std::bit_cast<v8i>(v) ^ sign); };
  bx = flip(bx), by = flip(by), bz = flip(bz), bw = flip(bw);
  const v8f y = x - 1.0f;
  const v8f w0 = horner(*w.c0, y);
  const v8f w1 = horner(*w.c1, y);
  store(out + kQx * kLanes, w0 * ax + w1 * bx);
  store(out + kQy * kLanes, w0 * ay + w1 * by);
  store(out + kQz * kLanes, w0 * az + w1 * bz);
  store(out + kQw * kLanes, w0 * aw + w1 * bw);
}

[[gnu::always_inline]] inline void normalize_block(float* block, v8i& bad) {
  v8f q[4];
  for (std::size_t i = 0; i < 4; ++i) q[i] = load(block + (kQx + i) * kLanes);
  const v8f n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  v8f n;
  for (std::size_t l = 0; l < kLanes; ++l) n[l] = std::sqrt(n2[l]);
  const v8f inv = 1.0f / n;
  for (std::size_t i = 0; i < 4; ++i) store(block + (kQx + i) * kLanes, q[i] * inv);
  for (std::size_t c = kPx; c <= kPz; ++c) {
    const v8f p = load(block + c * kLanes);
    bad |= ~((p - p) == 0.0f);  // NaN or infinity
  }
  bad |= ~(n2 > 0.0f);
}

// The whole pyramid for every block. Inlined into two entry points compiled
// for x86-64-v3 (AVX2) and for baseline x86-64 (SSE2); the arithmetic is the
// same IEEE operations in the same order in both, so their results are
// bit-identical.
[[gnu::always_inline]] inline bool run_pyramid_impl(const PoseConstView* corners, const PyramidWeights& weights,
                                                    PoseView output) {
  const std::size_t p = weights.dimensions;
  const std::size_t blocks = block_count(output.segment_count);
  DimensionWeights dims[kMaxGridDimensions];
  for (std::size_t d = 0; d < p; ++d) dims[d] = {weights.u[d], &weights.c0[d], &weights.c1[d]};
  v8i bad{};
  alignas(32) float scratch[kMaxCorners / 2][kBlockFloats];
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t offset = blk * kBlockFloats;
    std::size_t count = std::size_t{1} << p;
    // Level 0 reads the corners (and checks them); the last level writes the output.
    float* level0_out = p == 1 ? output.data + offset : scratch[0];
    for (std::size_t k = 0; k < count / 2; ++k) {
      float* dst = p == 1 ? level0_out : scratch[k];
      interpolate_block<true>(corners[2 * k].data + offset, corners[2 * k + 1].data + offset, dims[0], dst, bad);
    }
    count /= 2;
    for (std::size_t d = 1; d < p; ++d, count /= 2) {
      const bool last = d + 1 == p;
      for (std::size_t k = 0; k < count / 2; ++k) {
        float* dst = last ? output.data + offset : scratch[k];
        interpolate_block<false>(scratch[2 * k], scratch[2 * k + 1], dims[d], dst, bad);
      }
    }
    normalize_block(output.data + offset, bad);
  }
  // Padding lanes are neutral in valid data and stay neutral; any flagged lane fails.
  v8i any = bad;
  int flagged = 0;
  for (std::size_t l = 0; l < kLanes; ++l) flagged |= any[l];
  return flagged == 0;
}

[[gnu::target("arch=x86-64-v3")]] bool run_pyramid_x86_64_v3(const PoseConstView* corners,
                                                             const PyramidWeights& weights, PoseView output) {
  return run_pyramid_impl(corners, weights, output);
}

bool run_pyramid_baseline(const PoseConstView* corners, const PyramidWeights& weights, PoseView output) {
  return run_pyramid_impl(corners, weights, output);
}

using RunPyramidFn = bool (*)(const PoseConstView*, const PyramidWeights&, PoseView);

// Chosen once per process from the CPU's features.
RunPyramidFn dispatched_run_pyramid() {
  static const RunPyramidFn fn = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("x86-64-v3") ? &run_pyramid_x86_64_v3 : &run_pyramid_baseline;
  }();
  return fn;
}

}  // namespace

JobStatus PyramidWeights::Compute(std::span<const float> coefficients, PyramidWeights* out) {
  if (out == nullptr) return JobStatus::Fail("PyramidWeights: output is null");
  if (coefficients.empty() || coefficients.size() > kMaxGridDimensions)
    return JobStatus::Fail("PyramidWeights: dimension count outside [1, kMaxGridDimensions]");
  for (float u : coefficients)
    if (!(u >= 0.0f && u <= 1.0f)) return JobStatus::Fail("PyramidWeights: coefficient is not a finite value in [0, 1]");
  out->dimensions = coefficients.size();
  for (std::size_t d = 0; d < coefficients.size(); ++d) {
    out->u[d] = coefficients[d];
    series_coefficients(1.0 - static_cast<double>(coefficients[d]), out->c0[d]);
    series_coefficients(static_cast<double>(coefficients[d]), out->c1[d]);
  }
  return JobStatus::Ok();
}

JobStatus PyramidJob::Validate() const {
  if (weights == nullptr) return JobStatus::Fail("PyramidJob: weights are null");
  const std::size_t p = weights->dimensions;
  if (p < 1 || p > kMaxGridDimensions) return JobStatus::Fail("PyramidJob: weights dimension count outside [1, 6]");
  if (corners.size() != (std::size_t{1} << p)) return JobStatus::Fail("PyramidJob: corner count is not 2^p");
  if (output.data == nullptr) return JobStatus::Fail("PyramidJob: output data is null");
  if (output.segment_count == 0) return JobStatus::Fail("PyramidJob: output has no segments");
  const std::size_t floats = pose_float_count(output.segment_count);
  for (const PoseConstView& c : corners) {
    if (c.data == nullptr) return JobStatus::Fail("PyramidJob: a corner's data is null");
    if (c.segment_count != output.segment_count)
      return JobStatus::Fail("PyramidJob: a corner's segment count differs from the output's");
    if (c.data < output.data + floats && output.data < c.data + floats)
      return JobStatus::Fail("PyramidJob: output overlaps a corner");
  }
  return JobStatus::Ok();
}

JobStatus PyramidJob::Run() const {
  if (const JobStatus status = Validate(); !status) return status;
  if (!dispatched_run_pyramid()(corners.data(), *weights, output))
    return JobStatus::Fail("PyramidJob: a corner has a non-unit orientation or a non-finite position");
  return JobStatus::Ok();
}

PyramidPath pyramid_dispatched_path() {
  return dispatched_run_pyramid() == &run_pyramid_x86_64_v3 ? PyramidPath::kX86_64_V3 : PyramidPath::kBaseline;
}

JobStatus run_pyramid_baseline_for_testing(const PyramidJob& job) {
  if (const JobStatus status = job.Validate(); !status) return status;
  if (!run_pyramid_baseline(job.corners.data(), *job.weights, job.output))
    return JobStatus::Fail("PyramidJob: a corner has a non-unit orientation or a non-finite position");
  return JobStatus::Ok();
}

}  // namespace interpose::motion
