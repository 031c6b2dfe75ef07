// Scalar lerp / slerp (paper eq. 1, 2) and the quaternion helpers of math.h.

#include "interpose/motion/math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "interpose_test_helpers.h"
#include "motion_test_data.h"

namespace interpose::motion {
namespace {

using interpose::testing::QuatNear;
using interpose::testing::VecNear;
using test_data::kPi;

constexpr float kDeg = kPi / 180.0f;

float norm(const Quat& q) { return std::sqrt(glm::dot(q, q)); }

TEST(Lerp, EndpointsAndMidpoint) {
  const Vec3 a(1.0f, -2.0f, 3.0f);
  const Vec3 b(-4.0f, 6.0f, 0.5f);
  EXPECT_EQ(lerp(a, b, 0.0f), a);
  EXPECT_TRUE(VecNear(lerp(a, b, 1.0f), b, 1e-6f));
  EXPECT_TRUE(VecNear(lerp(a, b, 0.5f), Vec3(-1.5f, 2.0f, 1.75f), 1e-6f));
  EXPECT_TRUE(VecNear(lerp(a, b, 2.0f), Vec3(-9.0f, 14.0f, -2.0f), 1e-5f)) << "u outside [0, 1] extrapolates";
}

TEST(Slerp, EndpointsAtZeroAndOne) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Quat q = test_data::random_unit_quat(rng);
    Quat p = test_data::random_unit_quat(rng);
    if (glm::dot(q, p) < 0.0f) p = -p;  // same hemisphere: endpoints are returned with their sign
    const Quat at0 = slerp(q, p, 0.0f);
    const Quat at1 = slerp(q, p, 1.0f);
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(at0[c], q[c], 1e-6f) << "component " << c;
      EXPECT_NEAR(at1[c], p[c], 1e-6f) << "component " << c;
    }
    // Opposite hemisphere: the same rotations (p and -p are one rotation).
    EXPECT_TRUE(QuatNear(slerp(q, -p, 0.0f), q, 1e-5f));
    EXPECT_TRUE(QuatNear(slerp(q, -p, 1.0f), p, 1e-5f));
  }
}

TEST(Slerp, ResultIsUnit) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const Quat q = test_data::random_unit_quat(rng);
    const Quat p = i % 3 == 0 ? test_data::random_near(rng, q, 1e-3f) : test_data::random_unit_quat(rng);
    const Quat r = slerp(q, p, u(rng));
    ASSERT_TRUE(is_finite(r));
    EXPECT_NEAR(norm(r), 1.0f, 1e-6f);
  }
}

TEST(Slerp, MidpointOfNinetyDegreesIsFortyFive) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3 axis = test_data::random_unit_vec(rng);
    const Quat q = test_data::random_unit_quat(rng);
    const Quat p = q * glm::angleAxis(90.0f * kDeg, axis);
    const Quat mid = slerp(q, p, 0.5f);
    EXPECT_NEAR(rotation_angle_between(q, mid), 45.0f * kDeg, 1e-5f);
    EXPECT_NEAR(rotation_angle_between(mid, p), 45.0f * kDeg, 1e-5f);
    EXPECT_TRUE(QuatNear(mid, q * glm::angleAxis(45.0f * kDeg, axis), 1e-5f)) << "about the same axis";
  }
}

TEST(Slerp, QAndMinusQGiveTheSameRotation) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    const Quat q = test_data::random_unit_quat(rng);
    const Quat p = test_data::random_near(rng, q, 170.0f * kDeg);
    const float t = u(rng);
    const Quat r = slerp(q, p, t);
    EXPECT_TRUE(QuatNear(slerp(q, -p, t), r, 2e-5f));
    EXPECT_TRUE(QuatNear(slerp(-q, p, t), r, 2e-5f));
    EXPECT_TRUE(QuatNear(slerp(-q, -p, t), r, 2e-5f));
    // Shortest arc: the result lies on the arc, at t of the (<= 180 degree) rotation angle.
    const float angle = rotation_angle_between(q, p);
    EXPECT_NEAR(rotation_angle_between(q, r), t * angle, 5e-5f);
  }
}

TEST(Slerp, NearlyEqualQuaternionsGiveNoNaN) {
  std::mt19937 rng(5);
  const float angles[] = {0.0f, 1e-9f, 1e-7f, 1e-6f, 1e-5f, 1e-4f, 1e-3f, 2e-3f, 1e-2f};
  for (const float angle : angles) {
    for (int i = 0; i < 50; ++i) {
      const Quat q = test_data::random_unit_quat(rng);
      const Quat p = normalize_or_identity(q * test_data::random_rotation_of_angle(rng, angle));
      for (const float t : {0.0f, 0.25f, 0.5f, 0.9f, 1.0f}) {
        const Quat r = slerp(q, p, t);
        ASSERT_TRUE(is_finite(r)) << "angle " << angle << " t " << t;
        EXPECT_NEAR(norm(r), 1.0f, 1e-6f);
        EXPECT_TRUE(QuatNear(r, q, angle + 1e-4f));
        EXPECT_TRUE(QuatNear(r, p, angle + 1e-4f));
      }
    }
  }
  // Bit-identical inputs.
  const Quat q = normalize_or_identity(Quat(0.3f, -0.4f, 0.5f, 0.7f));
  const Quat r = slerp(q, q, 0.37f);
  ASSERT_TRUE(is_finite(r));
  EXPECT_TRUE(QuatNear(r, q, 1e-6f));
}

TEST(RotationAngleBetween, KnownAnglesSignAgnostic) {
  const Vec3 axis = glm::normalize(Vec3(1.0f, 2.0f, -0.5f));
  for (const float deg : {0.0f, 1e-3f, 10.0f, 90.0f, 179.0f, 180.0f}) {
    const Quat q = glm::angleAxis(0.7f, Vec3(0.0f, 1.0f, 0.0f));
    const Quat p = q * glm::angleAxis(deg * kDeg, axis);
    EXPECT_NEAR(rotation_angle_between(q, p), deg * kDeg, 2e-6f) << deg;
    EXPECT_NEAR(rotation_angle_between(q, -p), deg * kDeg, 2e-6f) << deg;
  }
}

TEST(QuatHelpers, UnitFiniteAndNormalize) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(is_unit(Quat(1, 0, 0, 0)));
  EXPECT_TRUE(is_unit(normalize_or_identity(Quat(1, 2, 3, 4))));
  EXPECT_FALSE(is_unit(Quat(1.01f, 0, 0, 0)));
  EXPECT_FALSE(is_unit(Quat(0, 0, 0, 0)));
  EXPECT_FALSE(is_unit(Quat(nan, 0, 0, 0)));
  EXPECT_FALSE(is_finite(Quat(1, 0, inf, 0)));
  EXPECT_FALSE(is_finite(Vec3(0, nan, 0)));
  EXPECT_TRUE(is_finite(Vec3(1, 2, 3)));
  EXPECT_EQ(normalize_or_identity(Quat(0, 0, 0, 0)), Quat(1, 0, 0, 0));
  EXPECT_EQ(normalize_or_identity(Quat(nan, 0, 0, 0)), Quat(1, 0, 0, 0));
  EXPECT_EQ(normalize_or_identity(Quat(inf, 0, 0, 0)), Quat(1, 0, 0, 0));
  const Quat n = normalize_or_identity(Quat(0, 0, 2, 0));
  EXPECT_EQ(n, Quat(0, 0, 1, 0));
}

}  // namespace
}  // namespace interpose::motion
