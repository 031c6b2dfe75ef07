#pragma once
// Scalar interpolation primitives of the paper: lerp for positions (eq. 1) and
// slerp for orientations (eq. 2). These are the exact reference versions used
// by the offline builders and by tests; the vectorized run-time pyramid
// (pyramid.h) is checked against them.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace interpose::motion {

using Vec3 = glm::vec3;  // metres unless a header says otherwise
using Quat = glm::quat;  // unit quaternion, glm storage (x, y, z, w); ctor takes (w, x, y, z)

// Tolerance on |q|^2 - 1 for a quaternion to count as unit (about 5e-4 on |q|).
inline constexpr float kUnitQuatTolerance = 1e-3f;

// c = (1 - u) a + u b. u is not clamped: u outside [0, 1] extrapolates.
Vec3 lerp(const Vec3& a, const Vec3& b, float u);

// Spherical linear interpolation from q (u = 0) to p (u = 1) along the shortest
// arc: p is negated first when q.p < 0, so q and -q give the same rotation.
// Nearly equal inputs (angle below ~1e-3 rad) fall back to normalized lerp,
// which is exact to float precision there and cannot divide by sin(0).
// Inputs must be unit; the result is unit length.
Quat slerp(const Quat& q, const Quat& p, float u);

// Angle in radians of the rotation that takes a to b (0 .. pi), sign-agnostic.
float rotation_angle_between(const Quat& a, const Quat& b);

bool is_finite(const Vec3& v);
bool is_finite(const Quat& q);
// Finite and |q|^2 within kUnitQuatTolerance of 1.
bool is_unit(const Quat& q);

// q / |q|; identity for a zero-length or non-finite input.
Quat normalize_or_identity(const Quat& q);

}  // namespace interpose::motion
