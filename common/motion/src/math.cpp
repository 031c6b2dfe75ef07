#include "interpose/motion/math.h"

#include <cmath>

namespace interpose::motion {

Vec3 lerp(const Vec3& a, const Vec3& b, float u) { return a + u * (b - a); }

Quat slerp(const Quat& q, const Quat& p_in, float u) {
  Quat p = p_in;
  float cos_theta = glm::dot(q, p);
  if (cos_theta < 0.0f) {  // shortest arc: p and -p are the same rotation
    p = -p;
    cos_theta = -cos_theta;
  }
  float wq;
  float wp;
  // Below ~1e-3 rad sin(theta) loses precision; the chord is exact there.
  if (cos_theta > 1.0f - 5e-7f) {
    wq = 1.0f - u;
    wp = u;
  } else {
    const float theta = std::acos(cos_theta);
    const float inv_sin = 1.0f / std::sin(theta);
    wq = std::sin((1.0f - u) * theta) * inv_sin;
    wp = std::sin(u * theta) * inv_sin;
  }
  return normalize_or_identity(Quat(wq * q.w + wp * p.w, wq * q.x + wp * p.x, wq * q.y + wp * p.y,
                                    wq * q.z + wp * p.z));
}

float rotation_angle_between(const Quat& a, const Quat& b) {
  // Relative rotation r = conj(a) * b; its angle is 2 atan2(|r.xyz|, |r.w|),
  // well conditioned at every angle (acos is not near 0).
  const Quat r = glm::conjugate(normalize_or_identity(a)) * normalize_or_identity(b);
  const float s = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  return 2.0f * std::atan2(s, std::fabs(r.w));
}

bool is_finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool is_finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

bool is_unit(const Quat& q) { return is_finite(q) && std::fabs(glm::dot(q, q) - 1.0f) <= kUnitQuatTolerance; }

Quat normalize_or_identity(const Quat& q) {
  const float n2 = glm::dot(q, q);
  if (!(n2 > 0.0f) || !std::isfinite(n2)) return Quat(1, 0, 0, 0);
  const float inv = 1.0f / std::sqrt(n2);
  return Quat(q.w * inv, q.x * inv, q.y * inv, q.z * inv);
}

}  // namespace interpose::motion
