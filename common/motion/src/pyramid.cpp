#include "interpose/motion/pyramid.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "interpose/motion/detail/pyramid_kernel.h"

namespace interpose::motion {

namespace {

// The slerp weight sin(t th) / sin(th) as a polynomial of degree kTerms - 1 in
// y = cos(th) - 1, y in [-1, 0] (th = half the rotation angle, after the
// shortest-arc flip). Eberly's series ("A Fast and Accurate Algorithm for
// Computing SLERP", 2011) gives its Taylor-like expansion
//   b_0 = t, b_i = b_{i-1} (t^2 u_i - v_i), u_i = 1 / (i (2i + 1)), v_i = i / (2i + 1),
// which converges only like 2^-i at y = -1. Chebyshev economization on [-1, 0]
// (expand the long series in Chebyshev polynomials of x = 2y + 1, drop the
// terms of degree >= kTerms, convert back to powers of y) gives a near-minimax
// polynomial converging ~5.8x per term: 6 terms are within 0.0004 degree of
// exact slerp where 8 terms of the series itself were 0.0019 degree.
// Economization is linear, and b_i(t) = t P_i(t^2) with P_i a polynomial, so
// each coefficient is t Q_k(t^2) with a fixed table Q, built at compile time
// with + * / only
// (deterministic). Q_k is kept to degree 5 in t^2: the first dropped
// coefficient is below 1e-6, and the measured slerp error does not change.
constexpr std::size_t kTerms = PyramidWeights::kTerms;
constexpr int kSeriesTerms = 28;  // terms of Eberly's series economized (tail < 1e-8 at y = -1)
constexpr int kTableDegree = 6;   // terms of Q_k in t^2 kept

struct EconomizedTable {
  double q[kTerms][kTableDegree];
};

constexpr EconomizedTable make_economized_table() {
  constexpr int n = static_cast<int>(kTerms);
  constexpr int N = kSeriesTerms;
  double binomial[N + 1][N + 1] = {};
  for (int i = 0; i <= N; ++i) {
    binomial[i][0] = 1.0;
    for (int j = 1; j <= i; ++j) binomial[i][j] = binomial[i - 1][j - 1] + (j < i ? binomial[i - 1][j] : 0.0);
  }
  double pow2[2 * N + 2] = {};  // pow2[e + N] = 2^e
  pow2[N] = 1.0;
  for (int e = 1; e <= N + 1; ++e) pow2[N + e] = pow2[N + e - 1] * 2.0;
  for (int e = 1; e <= N; ++e) pow2[N - e] = pow2[N - e + 1] / 2.0;
  // Chebyshev T_k(x) in powers of x.
  double chebyshev[N][N] = {};
  chebyshev[0][0] = 1.0;
  chebyshev[1][1] = 1.0;
  for (int k = 2; k < N; ++k)
    for (int m = 0; m < N; ++m) chebyshev[k][m] = (m > 0 ? 2.0 * chebyshev[k - 1][m - 1] : 0.0) - chebyshev[k - 2][m];
  // economized[k][i]: coefficient of y^k in the economization of y^i.
  double economized[n][N] = {};
  for (int i = 0; i < N; ++i) {
    double in_chebyshev[N] = {};
    for (int j = 0; j <= i; ++j) {  // y^i = 2^-i sum_j C(i, j) (-1)^(i-j) x^j
      const double xj = binomial[i][j] * ((i - j) % 2 ? -1.0 : 1.0) * pow2[N - i];
      for (int k = j; k >= 0; k -= 2) {  // x^j = 2^(1-j) sum_k C(j, (j-k)/2) T_k, halved for k = 0
        double c = binomial[j][(j - k) / 2] * pow2[N + 1 - j];
        if (k == 0) c /= 2.0;
        in_chebyshev[k] += xj * c;
      }
    }
    double in_x[N] = {};
    for (int k = 0; k < n; ++k)
      for (int m = 0; m <= k; ++m) in_x[m] += in_chebyshev[k] * chebyshev[k][m];
    for (int m = 0; m < n; ++m)  // x^m = (2y + 1)^m
      for (int l = 0; l <= m; ++l) economized[l][i] += in_x[m] * binomial[m][l] * pow2[N + l];
  }
  // P_i(s) with b_i(t) = t P_i(t^2).
  double series[N][N] = {};
  series[0][0] = 1.0;
  for (int i = 1; i < N; ++i) {
    const double u = 1.0 / (i * (2.0 * i + 1.0));
    const double v = static_cast<double>(i) / (2.0 * i + 1.0);
    for (int m = 0; m <= i; ++m) series[i][m] = (m > 0 ? u * series[i - 1][m - 1] : 0.0) - v * series[i - 1][m];
  }
  EconomizedTable table{};
  for (int k = 0; k < n; ++k)
    for (int m = 0; m < kTableDegree; ++m) {
      double sum = 0.0;
      for (int i = 0; i < N; ++i) sum += economized[k][i] * series[i][m];
      table.q[k][m] = sum;
    }
  return table;
}

constexpr EconomizedTable kEconomized = make_economized_table();

// Coefficients (powers of y) of the weight sin(t th) / sin(th).
void weight_coefficients(double t, std::array<float, kTerms>& out) {
  const double s = t * t;
  for (std::size_t k = 0; k < kTerms; ++k) {
    double q = kEconomized.q[k][kTableDegree - 1];
    for (int m = kTableDegree - 1; m-- > 0;) q = q * s + kEconomized.q[k][m];
    out[k] = static_cast<float>(t * q);
  }
}

using detail::Block;
using detail::Level;
using detail::v8f;
using detail::v8i;

INTERPOSE_PYRAMID_INLINE v8i max_int(v8i a, v8i b) { return a > b ? a : b; }

// Input checks accumulated over a whole Run, tested once at the end: the
// largest |(|q|^2 - 1)| of the corner quaternions and the largest |position|
// of the output, as the integer bits of non-negative floats (which order like
// the floats and put NaN above infinity).
struct Checks {
  v8i quat_deviation{};
  v8i position_magnitude{};
  v8i zero_norm{};
};

INTERPOSE_PYRAMID_INLINE Block load_checked_corner(const float* block, Checks& checks) {
  const Block b = detail::load_block(block);
  const v8f deviation = detail::dot4(b.q, b.q) - 1.0f;
  checks.quat_deviation = max_int(checks.quat_deviation, detail::bits(deviation) & 0x7fffffff);
  return b;
}

INTERPOSE_PYRAMID_INLINE bool passed(const Checks& checks) {
  const v8i bad = (checks.quat_deviation > std::bit_cast<int>(kUnitQuatTolerance)) |
                  (checks.position_magnitude >= 0x7f800000) | checks.zero_norm;
  int any = 0;
  for (std::size_t l = 0; l < kLanes; ++l) any |= bad[l];
  return any == 0;
}

// The whole pose, block by block, with the shared kernel: level 0 reads and
// checks the raw corners (unit orientations); the root is normalized, and
// its positions checked finite (a non-finite corner position propagates to
// the output whatever its weight) and its length non-zero. Compiled into one
// entry point per instruction-set path (detail::PathEntryPoints).
INTERPOSE_PYRAMID_INLINE bool run_pyramid_impl(const PoseConstView* corners, const PyramidWeights& weights,
                                               PoseView output) {
  const std::size_t p = weights.dimensions;
  const std::size_t blocks = block_count(output.segment_count);
  Level levels[kMaxGridDimensions];
  detail::broadcast_levels(weights, levels);
  Checks checks;
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t offset = blk * kBlockFloats;
    Block root = detail::reduce_block(p, levels, [&](std::size_t k) INTERPOSE_PYRAMID_LAMBDA {
      const Block a = load_checked_corner(corners[2 * k].data + offset, checks);
      const Block b = load_checked_corner(corners[2 * k + 1].data + offset, checks);
      return detail::interpolate(a, b, levels[0]);
    });
    const v8f n2 = detail::normalize_orientations(root);
    detail::store_block(output.data + offset, root);
    for (std::size_t c = 0; c < 3; ++c)
      checks.position_magnitude = max_int(checks.position_magnitude, detail::bits(root.p[c]) & 0x7fffffff);
    checks.zero_norm |= ~(n2 > 0.0f);
  }
  return passed(checks);
}

using PyramidEntryPoints = detail::PathEntryPoints<&run_pyramid_impl>;
using RunPyramidFn = PyramidEntryPoints::Fn;

// Feature names both GCC and clang accept (clang 14, used for the fuzz build,
// has no ISA-level names such as "x86-64-v3"). Every CPU with AVX2, FMA and
// BMI1/2 also has the rest of x86-64-v3 (F16C, LZCNT, MOVBE); likewise the
// AVX-512 F/BW/DQ/VL set for x86-64-v4.
bool cpu_supports(PyramidPath path) {
  __builtin_cpu_init();
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  switch (path) {
    case PyramidPath::kX86_64_V4:
      return v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
    case PyramidPath::kX86_64_V3: return v3;
    case PyramidPath::kBaseline: return true;
  }
  return false;
}

// Chosen once per process from the CPU's features: the widest path it runs.
PyramidPath best_path() {
  static const PyramidPath path = cpu_supports(PyramidPath::kX86_64_V4)   ? PyramidPath::kX86_64_V4
                                  : cpu_supports(PyramidPath::kX86_64_V3) ? PyramidPath::kX86_64_V3
                                                                          : PyramidPath::kBaseline;
  return path;
}

JobStatus run_on(const PyramidJob& job, RunPyramidFn fn) {
  if (const JobStatus status = job.Validate(); !status) return status;
  if (!fn(job.corners.data(), *job.weights, job.output))
    return JobStatus::Fail("PyramidJob: a corner has a non-unit orientation or a non-finite position");
  return JobStatus::Ok();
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
    weight_coefficients(1.0 - static_cast<double>(coefficients[d]), out->c0[d]);
    weight_coefficients(static_cast<double>(coefficients[d]), out->c1[d]);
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

JobStatus PyramidJob::Run() const { return run_on(*this, PyramidEntryPoints::dispatched()); }

PyramidPath pyramid_dispatched_path() { return best_path(); }

bool pyramid_path_supported(PyramidPath path) { return cpu_supports(path); }

JobStatus run_pyramid_on_path_for_testing(const PyramidJob& job, PyramidPath path) {
  if (!cpu_supports(path)) return JobStatus::Fail("PyramidJob: this CPU cannot run the requested code path");
  return run_on(job, PyramidEntryPoints::for_path(path));
}

JobStatus run_pyramid_baseline_for_testing(const PyramidJob& job) {
  return run_on(job, PyramidEntryPoints::for_path(PyramidPath::kBaseline));
}

}  // namespace interpose::motion
