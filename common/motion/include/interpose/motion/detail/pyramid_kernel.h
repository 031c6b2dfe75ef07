#pragma once
// INTERNAL: the block-level arithmetic of the interpolation pyramid
// (pyramid.h), shared by PyramidJob (pyramid.cpp) and the runtime motion
// synthesis (common/synthesis), so that the series slerp, the shortest-arc
// rule, the output normalization and the instruction-set dispatch exist once.
// Not a stable API: everything here may change with pyramid.cpp.
//
// A pose block is 8 segments x 7 component rows (pose.h); Block holds one in
// 8-wide vectors. Every function is force-inlined, so it is compiled into the
// caller's instruction-set entry point (PathEntryPoints below): the same IEEE
// add/mul/div/sqrt in the same order on every path, no FMA (the project
// compiles with -ffp-contract=off), no approximate reciprocals, which is what
// makes every path and every machine bit-identical.
//
// Include only from a .cpp compiled with -fno-math-errno (sqrt must be the
// vector instruction, with no errno side path) and -Wno-psabi (8-float
// vectors passed by value between force-inlined functions); see
// common/motion/CMakeLists.txt. Bit reinterpretation goes through memcpy, not
// std::bit_cast: GCC 12's UBSan reports a false null load for bit_cast of
// vector types.

#include <cstddef>
#include <cstring>

#include "interpose/motion/grid.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/pyramid.h"

#define INTERPOSE_PYRAMID_INLINE [[gnu::always_inline]] inline
// For lambdas passed to reduce_block: written after the parameter list.
#define INTERPOSE_PYRAMID_LAMBDA __attribute__((always_inline))

namespace interpose::motion::detail {

using v8f = float __attribute__((vector_size(32)));
using v8i = int __attribute__((vector_size(32)));
static_assert(sizeof(v8f) == kLanes * sizeof(float), "one vector holds one component row of a block");

INTERPOSE_PYRAMID_INLINE v8f load_row(const float* block, std::size_t row) {
  v8f v;
  std::memcpy(&v, block + row * kLanes, sizeof v);
  return v;
}
INTERPOSE_PYRAMID_INLINE void store_row(float* block, std::size_t row, v8f v) {
  std::memcpy(block + row * kLanes, &v, sizeof v);
}
INTERPOSE_PYRAMID_INLINE v8f splat(float s) {
  v8f v;
  for (std::size_t i = 0; i < kLanes; ++i) v[i] = s;
  return v;
}
INTERPOSE_PYRAMID_INLINE v8i bits(v8f v) {
  v8i r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
INTERPOSE_PYRAMID_INLINE v8f from_bits(v8i v) {
  v8f r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
INTERPOSE_PYRAMID_INLINE v8i sign_bits(v8f v) { return bits(v) & static_cast<int>(0x80000000u); }
INTERPOSE_PYRAMID_INLINE v8f flip_sign(v8f v, v8i sign) { return from_bits(bits(v) ^ sign); }

// One 8-segment block: position rows x, y, z and quaternion rows x, y, z, w.
struct Block {
  v8f p[3];
  v8f q[4];
};

INTERPOSE_PYRAMID_INLINE Block load_block(const float* block) {
  Block b;
  for (std::size_t c = 0; c < 3; ++c) b.p[c] = load_row(block, kPx + c);
  for (std::size_t c = 0; c < 4; ++c) b.q[c] = load_row(block, kQx + c);
  return b;
}
INTERPOSE_PYRAMID_INLINE void store_block(float* block, const Block& b) {
  for (std::size_t c = 0; c < 3; ++c) store_row(block, kPx + c, b.p[c]);
  for (std::size_t c = 0; c < 4; ++c) store_row(block, kQx + c, b.q[c]);
}

INTERPOSE_PYRAMID_INLINE v8f dot4(const v8f* a, const v8f* b) {
  return (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]);
}

// One pyramid level's weights (PyramidWeights, one dimension) broadcast to
// vectors. Callers keep them in a local array that no store can alias, so
// the compiler may hold them in registers across a level.
struct Level {
  v8f u;
  v8f c0[PyramidWeights::kTerms];  // polynomial coefficients of the lower operand's weight
  v8f c1[PyramidWeights::kTerms];  // and of the upper operand's
};

INTERPOSE_PYRAMID_INLINE void broadcast_levels(const PyramidWeights& weights, Level* levels) {
  for (std::size_t d = 0; d < weights.dimensions; ++d) {
    levels[d].u = splat(weights.u[d]);
    for (std::size_t i = 0; i < PyramidWeights::kTerms; ++i) {
      levels[d].c0[i] = splat(weights.c0[d][i]);
      levels[d].c1[i] = splat(weights.c1[d][i]);
    }
  }
}

// Estrin's scheme for the 6-term weight polynomial: 5 multiplies and 5 adds
// as Horner (plus y^2 and y^4, shared by both weights), but a dependency
// chain of 3 steps instead of 5.
static_assert(PyramidWeights::kTerms == 6, "estrin() is written out for 6 terms");
INTERPOSE_PYRAMID_INLINE v8f estrin(const v8f* c, v8f y, v8f y2, v8f y4) {
  const v8f p01 = c[0] + c[1] * y, p23 = c[2] + c[3] * y, p45 = c[4] + c[5] * y;
  return (p01 + p23 * y2) + p45 * y4;
}

// The series slerp weights of the lower (w0) and upper (w1) operand for
// operands whose orientations have dot product `dot` (unit operands: cos of
// half the angle between them). Shortest arc: where dot < 0 the upper
// operand is used negated, i.e. y = |dot| - 1 in [-1, 0] and w1 negated.
struct SlerpWeights {
  v8f w0;
  v8f w1;
};
INTERPOSE_PYRAMID_INLINE SlerpWeights slerp_weights(v8f dot, const Level& level) {
  const v8i sign = sign_bits(dot);
  const v8f y = flip_sign(dot, sign) - 1.0f;
  const v8f y2 = y * y, y4 = y2 * y2;
  return {estrin(level.c0, y, y2, y4), flip_sign(estrin(level.c1, y, y2, y4), sign)};
}

// Orientation rows w0 a + w1 b (common/synthesis combines positions its own way).
INTERPOSE_PYRAMID_INLINE void combine_orientations(const v8f* a, const v8f* b, const SlerpWeights& w, v8f* out) {
  for (std::size_t c = 0; c < 4; ++c) out[c] = w.w0 * a[c] + w.w1 * b[c];
}

// Positions lerped with the level's coefficient, orientations w0 a + w1 b.
INTERPOSE_PYRAMID_INLINE Block combine(const Block& a, const Block& b, const SlerpWeights& w, const Level& level) {
  Block out;
  for (std::size_t c = 0; c < 3; ++c) out.p[c] = a.p[c] + level.u * (b.p[c] - a.p[c]);
  combine_orientations(a.q, b.q, w, out.q);
  return out;
}

// One pairwise interpolation of the pyramid: lerp of positions, series slerp
// of (unit) orientations along the shortest arc.
INTERPOSE_PYRAMID_INLINE Block interpolate(const Block& a, const Block& b, const Level& level) {
  return combine(a, b, slerp_weights(dot4(a.q, b.q), level), level);
}

// Normalizes the block's orientations (sqrt and divide, exact IEEE); returns
// their squared lengths before normalizing (callers may check them).
INTERPOSE_PYRAMID_INLINE v8f normalize_orientations(Block& b) {
  const v8f n2 = dot4(b.q, b.q);
  v8f norm;
  for (std::size_t l = 0; l < kLanes; ++l) norm[l] = __builtin_sqrtf(n2[l]);
  const v8f inv = 1.0f / norm;
  for (std::size_t c = 0; c < 4; ++c) b.q[c] = b.q[c] * inv;
  return n2;
}

// The pyramid of one block, dimension 0 first (grid.h corner order), given
// its first level: first_level(k) returns node k of level 0, i.e. corners 2k
// and 2k + 1 interpolated along dimension 0, k < 2^(p-1), so callers fuse
// what they need into it (corner checks, time blending). Levels 1 .. p-1 are
// interpolate() on the previous level's nodes, in place (node k reads nodes
// 2k and 2k + 1 >= k before it is written). Returns the unnormalized root.
// (Measured: unrolling per p, depth first, is 10-30% slower at p = 3..4.)
template <typename FirstLevel>
INTERPOSE_PYRAMID_INLINE Block reduce_block(std::size_t p, const Level* levels, FirstLevel&& first_level) {
  Block nodes[kMaxCorners / 2];
  std::size_t count = std::size_t{1} << (p - 1);
  for (std::size_t k = 0; k < count; ++k) nodes[k] = first_level(k);
  for (std::size_t d = 1; d < p; ++d) {
    count /= 2;
    for (std::size_t k = 0; k < count; ++k) nodes[k] = interpolate(nodes[2 * k], nodes[2 * k + 1], levels[d]);
  }
  return nodes[0];
}

// Instruction-set entry points of a force-inlined kernel `Impl`: the same
// source compiled for x86-64-v4 (AVX-512VL at 256 bits: 32 vector registers
// leave room for the levels' coefficients), x86-64-v3 (AVX2) and baseline
// x86-64 (SSE2). dispatched() is the path pyramid_dispatched_path() names.
template <auto Impl>
struct PathEntryPoints;

template <typename R, typename... Args, R (*Impl)(Args...)>
struct PathEntryPoints<Impl> {
  using Fn = R (*)(Args...);

  [[gnu::target("arch=x86-64-v4")]] static R x86_64_v4(Args... args) { return Impl(args...); }
  [[gnu::target("arch=x86-64-v3")]] static R x86_64_v3(Args... args) { return Impl(args...); }
  static R baseline(Args... args) { return Impl(args...); }

  // The entry point of `path`, whether or not this CPU runs it (check
  // pyramid_path_supported first).
  static Fn for_path(PyramidPath path) {
    switch (path) {
      case PyramidPath::kX86_64_V4: return &x86_64_v4;
      case PyramidPath::kX86_64_V3: return &x86_64_v3;
      case PyramidPath::kBaseline: break;
    }
    return &baseline;
  }
  static Fn dispatched() {
    static const Fn fn = for_path(pyramid_dispatched_path());
    return fn;
  }
};

}  // namespace interpose::motion::detail
