#pragma once
// The interpolation pyramid (paper Fig. 2): 2^p corner poses and p coefficients
// are combined dimension by dimension (0, then 1, ...): 2^(p-1) interpolations
// along dimension 0, then 2^(p-2) along dimension 1, ..., one along p-1, i.e.
// exactly 2^p - 1 pairwise interpolations per degree of freedom. Positions are
// lerped; orientations are slerped along the shortest arc.
//
// Slerp here is vectorized and trig-free: sin(t th)/sin(th) as a polynomial of
// degree kTerms - 1 in (cos th - 1) whose coefficients depend only on t, so
// they are computed once per window (PyramidWeights) and shared by every
// segment and every time sample. The polynomial is the Chebyshev economization
// on [-1, 0] of Eberly's series ("A Fast and Accurate Algorithm for Computing
// SLERP", 2011), i.e. near-minimax. Error against exact slerp, measured and
// asserted by tests/common/motion/pyramid_test.cpp: one pairwise slerp is
// within 0.0005 degree at any angle; a whole pyramid against the scalar
// reference pyramid (math.h slerp at every level) within 0.01 degree for
// p = 1..6 at any angle, including near-180-degree rotations and q / -q
// mixes. Output orientations are normalized.
//
// Determinism: only IEEE add/mul/div/sqrt are used, with FP contraction off
// (no FMA) and no approximate reciprocals, each lane through the same
// operations in the same order, so every build and every dispatch path
// (AVX-512VL, AVX2 or baseline SSE2) gives bit-identical output: clients on
// different machines synthesize the same pose. The block-level arithmetic and
// the dispatch live in detail/pyramid_kernel.h (internal), which the runtime
// motion synthesis (common/synthesis) reuses, so both compute the pyramid with
// the same code.

#include <array>
#include <cstdint>
#include <span>

#include "interpose/motion/grid.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/status.h"

namespace interpose::motion {

// Per-dimension slerp weights for one set of coefficients: computed once per
// window, reused for every time sample of a motion.
struct PyramidWeights {
  static constexpr std::size_t kTerms = 6;
  std::size_t dimensions = 0;
  std::array<float, kMaxGridDimensions> u{};
  // Polynomial coefficients (in powers of cos(theta) - 1) of the weight of the
  // lower (c0) and upper (c1) operand, per dimension.
  std::array<std::array<float, kTerms>, kMaxGridDimensions> c0{};
  std::array<std::array<float, kTerms>, kMaxGridDimensions> c1{};

  // Fails on p out of [1, kMaxGridDimensions] or a coefficient that is not a
  // finite value in [0, 1].
  static JobStatus Compute(std::span<const float> coefficients, PyramidWeights* out);
};

// Inputs are non-owning; Run never allocates and writes only `output`.
struct PyramidJob {
  std::span<const PoseConstView> corners;  // 2^p poses, grid corner order (grid.h)
  const PyramidWeights* weights = nullptr; // p = weights->dimensions
  PoseView output;                         // same segment_count as every corner

  // Structural checks: weights present, corner count 2^p, matching segment
  // counts, non-null data, output not aliasing a corner.
  JobStatus Validate() const;
  // Validate(), then the pyramid. Also rejects (returning an error, output
  // unspecified) corner orientations that are not unit or positions that are
  // not finite: these checks are fused into the first level, so bad data is
  // never silently used.
  JobStatus Run() const;
};

// Test and benchmark hooks, not for production code. PyramidJob::Run picks,
// once per process, the widest code path the CPU runs: x86-64-v4 (AVX-512VL,
// still 8-wide, but 32 vector registers leave room for the series
// coefficients: measured 3-8% faster than AVX2, BENCHMARKS.md), x86-64-v3
// (AVX2) or baseline x86-64 (SSE2). The hooks let tests check that every path
// gives bit-identical poses, and benchmarks time each.
enum class PyramidPath : std::uint8_t { kBaseline = 0, kX86_64_V3 = 1, kX86_64_V4 = 2 };
// The path PyramidJob::Run uses on this machine.
PyramidPath pyramid_dispatched_path();
bool pyramid_path_supported(PyramidPath path);
// Exactly PyramidJob::Run (same checks, same result contract) but on the
// given path; fails if this CPU cannot run it.
JobStatus run_pyramid_on_path_for_testing(const PyramidJob& job, PyramidPath path);
// Same, always on the baseline path.
JobStatus run_pyramid_baseline_for_testing(const PyramidJob& job);

}  // namespace interpose::motion
