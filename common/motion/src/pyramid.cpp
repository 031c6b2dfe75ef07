#include "interpose/motion/pyramid.h"

#include <bit>
#include <cmath>
#include <cstring>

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

using v8f = float __attribute__((vector_size(32)));
using v8i = int __attribute__((vector_size(32)));

#define INTERPOSE_INLINE [[gnu::always_inline]] inline

// One component row (8 segments) of a pose block.
INTERPOSE_INLINE v8f load_row(const float* block, std::size_t row) {
  v8f v;
  std::memcpy(&v, block + row * kLanes, sizeof v);
  return v;
}
INTERPOSE_INLINE void store_row(float* block, std::size_t row, v8f v) {
  std::memcpy(block + row * kLanes, &v, sizeof v);
}
INTERPOSE_INLINE v8f splat(float s) {
  v8f v;
  for (std::size_t i = 0; i < kLanes; ++i) v[i] = s;
  return v;
}
INTERPOSE_INLINE v8i bits(v8f v) { return reinterpret_cast<v8i>(v); }
INTERPOSE_INLINE v8f from_bits(v8i v) { return reinterpret_cast<v8f>(v); }
INTERPOSE_INLINE v8i max_int(v8i a, v8i b) { return a > b ? a : b; }

// Estrin's scheme for the kTerms = 6 polynomial: 5 multiplies and 5 adds as
// Horner (plus y^2 and y^4, shared by both weights), but a dependency chain of
// 3 steps instead of 5.
static_assert(kTerms == 6, "estrin() is written out for 6 terms");
INTERPOSE_INLINE v8f estrin(const v8f* c, v8f y, v8f y2, v8f y4) {
  const v8f p01 = c[0] + c[1] * y, p23 = c[2] + c[3] * y, p45 = c[4] + c[5] * y;
  return (p01 + p23 * y2) + p45 * y4;
}

// Input checks accumulated over a whole Run, tested once at the end: the
// largest |(|q|^2 - 1)| of the corner quaternions and the largest |position|
// of the output, as the integer bits of non-negative floats (which order like
// the floats and put NaN above infinity).
struct Checks {
  v8i quat_deviation{};
  v8i position_magnitude{};
  v8i zero_norm{};
};

INTERPOSE_INLINE void check_unit(v8f x, v8f y, v8f z, v8f w, Checks& checks) {
  const v8f deviation = ((x * x + y * y) + (z * z + w * w)) - 1.0f;
  checks.quat_deviation = max_int(checks.quat_deviation, bits(deviation) & 0x7fffffff);
}

// One pyramid level's weights, broadcast once per Run into a local array that
// no store of the pyramid can alias, so the compiler may keep them in
// registers across a level (the x86-64-v4 path has 32 of them).
struct Level {
  v8f u;
  v8f c0[kTerms];  // polynomial coefficients of the lower operand's weight
  v8f c1[kTerms];  // and of the upper operand's
};

// One pairwise interpolation of a block: lerp positions; series slerp of the
// orientations along the shortest arc. With kCheck (pyramid level 0, the raw
// corners) both operands' unit length is checked.
template <bool kCheck>
INTERPOSE_INLINE void interpolate(const float* a, const float* b, float* out, const Level& level, Checks& checks) {
  const v8f ax = load_row(a, kQx), ay = load_row(a, kQy), az = load_row(a, kQz), aw = load_row(a, kQw);
  const v8f bx = load_row(b, kQx), by = load_row(b, kQy), bz = load_row(b, kQz), bw = load_row(b, kQw);
  const v8f pa[3] = {load_row(a, kPx), load_row(a, kPy), load_row(a, kPz)};
  const v8f pb[3] = {load_row(b, kPx), load_row(b, kPy), load_row(b, kPz)};
  if constexpr (kCheck) {
    check_unit(ax, ay, az, aw, checks);
    check_unit(bx, by, bz, bw, checks);
  }
  const v8f dot = (ax * bx + ay * by) + (az * bz + aw * bw);
  // Shortest arc: where dot < 0 use -b, i.e. |dot| and a negated b weight.
  const v8i sign = bits(dot) & static_cast<int>(0x80000000u);
  const v8f y = from_bits(bits(dot) ^ sign) - 1.0f;  // cos(theta) - 1 in [-1, 0]
  const v8f y2 = y * y, y4 = y2 * y2;
  const v8f w0 = estrin(level.c0, y, y2, y4);
  const v8f w1 = from_bits(bits(estrin(level.c1, y, y2, y4)) ^ sign);
  // All loads happen before the first store: `out` may be `a` or `b`.
  for (std::size_t c = 0; c < 3; ++c) store_row(out, kPx + c, pa[c] + level.u * (pb[c] - pa[c]));
  store_row(out, kQx, w0 * ax + w1 * bx);
  store_row(out, kQy, w0 * ay + w1 * by);
  store_row(out, kQz, w0 * az + w1 * bz);
  store_row(out, kQw, w0 * aw + w1 * bw);
}

// Unit-length output orientations; output positions checked finite (a
// non-finite corner position propagates to the output whatever its weight).
INTERPOSE_INLINE void finish(float* out, Checks& checks) {
  const v8f qx = load_row(out, kQx), qy = load_row(out, kQy), qz = load_row(out, kQz), qw = load_row(out, kQw);
  const v8f n2 = (qx * qx + qy * qy) + (qz * qz + qw * qw);
  v8f norm;
  for (std::size_t l = 0; l < kLanes; ++l) norm[l] = __builtin_sqrtf(n2[l]);
  const v8f inv = 1.0f / norm;
  store_row(out, kQx, qx * inv);
  store_row(out, kQy, qy * inv);
  store_row(out, kQz, qz * inv);
  store_row(out, kQw, qw * inv);
  for (std::size_t c = kPx; c <= kPz; ++c)
    checks.position_magnitude = max_int(checks.position_magnitude, bits(load_row(out, c)) & 0x7fffffff);
  checks.zero_norm |= ~(n2 > 0.0f);
}

INTERPOSE_INLINE bool passed(const Checks& checks) {
  const v8i bad = (checks.quat_deviation > std::bit_cast<int>(kUnitQuatTolerance)) |
                  (checks.position_magnitude >= 0x7f800000) | checks.zero_norm;
  int any = 0;
  for (std::size_t l = 0; l < kLanes; ++l) any |= bad[l];
  return any == 0;
}

// The whole pose, block by block: level 0 reads the corners, level d reads
// level d - 1's nodes from scratch, the last level writes the output. Inlined
// into entry points compiled for x86-64-v4 (AVX-512VL, 256-bit vectors, 32
// registers), x86-64-v3 (AVX2) and baseline x86-64 (SSE2); every lane goes
// through the same IEEE operations in the same order on each, so their results
// are bit-identical.
INTERPOSE_INLINE bool run_pyramid_impl(const PoseConstView* corners, const PyramidWeights& weights, PoseView output) {
  const std::size_t p = weights.dimensions;
  const std::size_t blocks = block_count(output.segment_count);
  Level levels[kMaxGridDimensions];
  for (std::size_t d = 0; d < p; ++d) {
    levels[d].u = splat(weights.u[d]);
    for (std::size_t i = 0; i < kTerms; ++i) {
      levels[d].c0[i] = splat(weights.c0[d][i]);
      levels[d].c1[i] = splat(weights.c1[d][i]);
    }
  }
  Checks checks;
  alignas(32) float scratch[kMaxCorners / 2][kBlockFloats];
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t offset = blk * kBlockFloats;
    float* out = output.data + offset;
    std::size_t count = std::size_t{1} << (p - 1);
    for (std::size_t k = 0; k < count; ++k)
      interpolate<true>(corners[2 * k].data + offset, corners[2 * k + 1].data + offset, p == 1 ? out : scratch[k],
                        levels[0], checks);
    for (std::size_t d = 1; d < p; ++d) {
      count /= 2;
      // In place: node k reads nodes 2k and 2k + 1 (>= k) before writing k.
      for (std::size_t k = 0; k < count; ++k)
        interpolate<false>(scratch[2 * k], scratch[2 * k + 1], d + 1 == p ? out : scratch[k], levels[d], checks);
    }
    finish(out, checks);
  }
  return passed(checks);
}

[[gnu::target("arch=x86-64-v4")]] bool run_pyramid_x86_64_v4(const PoseConstView* corners,
                                                             const PyramidWeights& weights, PoseView output) {
  return run_pyramid_impl(corners, weights, output);
}

[[gnu::target("arch=x86-64-v3")]] bool run_pyramid_x86_64_v3(const PoseConstView* corners,
                                                             const PyramidWeights& weights, PoseView output) {
  return run_pyramid_impl(corners, weights, output);
}

bool run_pyramid_baseline(const PoseConstView* corners, const PyramidWeights& weights, PoseView output) {
  return run_pyramid_impl(corners, weights, output);
}

using RunPyramidFn = bool (*)(const PoseConstView*, const PyramidWeights&, PoseView);

bool cpu_supports(PyramidPath path) {
  __builtin_cpu_init();
  switch (path) {
    case PyramidPath::kX86_64_V4: return __builtin_cpu_supports("x86-64-v4");
    case PyramidPath::kX86_64_V3: return __builtin_cpu_supports("x86-64-v3");
    case PyramidPath::kBaseline: return true;
  }
  return false;
}

RunPyramidFn path_function(PyramidPath path) {
  switch (path) {
    case PyramidPath::kX86_64_V4: return &run_pyramid_x86_64_v4;
    case PyramidPath::kX86_64_V3: return &run_pyramid_x86_64_v3;
    case PyramidPath::kBaseline: break;
  }
  return &run_pyramid_baseline;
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

JobStatus PyramidJob::Run() const { return run_on(*this, path_function(best_path())); }

PyramidPath pyramid_dispatched_path() { return best_path(); }

bool pyramid_path_supported(PyramidPath path) { return cpu_supports(path); }

JobStatus run_pyramid_on_path_for_testing(const PyramidJob& job, PyramidPath path) {
  if (!cpu_supports(path)) return JobStatus::Fail("PyramidJob: this CPU cannot run the requested code path");
  return run_on(job, path_function(path));
}

JobStatus run_pyramid_baseline_for_testing(const PyramidJob& job) {
  return run_on(job, path_function(PyramidPath::kBaseline));
}

}  // namespace interpose::motion
