// PyramidWeights and PyramidJob: node values, linear reproduction, continuity,
// agreement with a scalar reference pyramid (math.h slerp/lerp) for p = 1..6,
// the series-slerp error bound over the whole angle range, bit-identical
// dispatch paths, and rejection of every invalid input.

#include "interpose/motion/pyramid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "interpose_test_helpers.h"
#include "motion_test_data.h"

namespace interpose::motion {
namespace {

using interpose::testing::QuatNear;
using interpose::testing::VecNear;
using test_data::kPi;

constexpr float kDeg = kPi / 180.0f;
// The quality bar: within 0.01 degree of exact slerp.
constexpr float kMaxOrientationError = 0.01f * kDeg;

struct ReferencePose {
  std::vector<Vec3> positions;
  std::vector<Quat> orientations;
  // Per segment, the smallest |q.p| met by any of its pairwise slerps, i.e. how
  // close it came to the 180 degree case where the shortest arc is ambiguous.
  std::vector<float> min_abs_dot;
};

// The scalar pyramid, straight from the paper: level by level with math.h
// lerp / slerp (exact, normalized at every level).
ReferencePose reference_pyramid(const std::vector<Pose>& corners, std::span<const float> u) {
  const std::size_t n = corners[0].segment_count();
  ReferencePose out;
  for (std::size_t s = 0; s < n; ++s) {
    float min_abs_dot = 1.0f;
    std::vector<Vec3> p;
    std::vector<Quat> q;
    for (const Pose& c : corners) p.push_back(c.position(s)), q.push_back(c.orientation(s));
    for (std::size_t d = 0; d < u.size(); ++d) {
      const std::size_t half = p.size() / 2;
      for (std::size_t k = 0; k < half; ++k) {
        min_abs_dot = std::min(min_abs_dot, std::fabs(glm::dot(q[2 * k], q[2 * k + 1])));
        p[k] = lerp(p[2 * k], p[2 * k + 1], u[d]);
        q[k] = slerp(q[2 * k], q[2 * k + 1], u[d]);
      }
      p.resize(half), q.resize(half);
    }
    out.positions.push_back(p[0]);
    out.orientations.push_back(q[0]);
    out.min_abs_dot.push_back(min_abs_dot);
  }
  return out;
}

std::vector<PoseConstView> views(const std::vector<Pose>& poses) {
  std::vector<PoseConstView> v;
  for (const Pose& p : poses) v.push_back(p);
  return v;
}

JobStatus run_pyramid(const std::vector<Pose>& corners, std::span<const float> u, Pose& out) {
  PyramidWeights weights;
  if (const JobStatus s = PyramidWeights::Compute(u, &weights); !s) return s;
  const auto corner_views = views(corners);
  const PyramidJob job{corner_views, &weights, out.view()};
  return job.Run();
}

enum class CornerKind {
  kClustered,   // within 60 degrees of a common orientation (realistic)
  kUnrelated,   // independent random rotations (worst case)
  kNear180,     // pairs 170-179.9 degrees apart along dimension 0
};

// 2^p random corners; every quaternion's sign is random (q / -q mixes).
std::vector<Pose> random_corners(std::mt19937& rng, std::size_t p, std::size_t segments, CornerKind kind) {
  const std::size_t count = std::size_t{1} << p;
  std::vector<Pose> corners(count, Pose(segments));
  std::vector<Quat> base(segments);
  for (auto& b : base) b = test_data::random_unit_quat(rng);
  std::uniform_real_distribution<float> wide(170.0f * kDeg, 179.9f * kDeg);
  for (std::size_t c = 0; c < count; ++c) {
    for (std::size_t s = 0; s < segments; ++s) {
      Quat q;
      switch (kind) {
        case CornerKind::kClustered: q = test_data::random_near(rng, base[s], 60.0f * kDeg); break;
        case CornerKind::kUnrelated: q = test_data::random_unit_quat(rng); break;
        case CornerKind::kNear180:
          q = c % 2 == 0 ? test_data::random_near(rng, base[s], 20.0f * kDeg)
                         : normalize_or_identity(corners[c - 1].orientation(s) *
                                                 test_data::random_rotation_of_angle(rng, wide(rng)));
          break;
      }
      corners[c].set_orientation(s, test_data::coin(rng) ? q : -q);
      corners[c].set_position(s, test_data::random_position(rng));
    }
  }
  return corners;
}

std::vector<float> random_coefficients(std::mt19937& rng, std::size_t p) {
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  std::vector<float> u(p);
  for (float& x : u) x = d(rng);
  return u;
}

// The weight polynomials approximate sin(t th) / sin(th) over the whole range
// y = cos(th) - 1 in [-1, 0], for the lower (t = 1 - u) and upper (t = u) operand.
TEST(PyramidWeights, ComputeGivesTheSlerpWeightPolynomials) {
  for (const float u : {0.0f, 0.1f, 0.25f, 0.5f, 0.77f, 1.0f}) {
    const float coefficients[2] = {0.5f, u};
    PyramidWeights w;
    ASSERT_TRUE(PyramidWeights::Compute(coefficients, &w));
    EXPECT_EQ(w.dimensions, 2u);
    EXPECT_EQ(w.u[1], u);
    for (int i = 0; i <= 100; ++i) {
      const double y = -i / 100.0;
      const double th = std::acos(1.0 + y);
      auto exact = [&](double t) { return th < 1e-9 ? t : std::sin(t * th) / std::sin(th); };
      double w0 = 0.0, w1 = 0.0;
      for (std::size_t k = PyramidWeights::kTerms; k-- > 0;) {
        w0 = w0 * y + w.c0[1][k];
        w1 = w1 * y + w.c1[1][k];
      }
      EXPECT_NEAR(w0, exact(1.0 - u), 1e-5) << "u " << u << " y " << y;
      EXPECT_NEAR(w1, exact(u), 1e-5) << "u " << u << " y " << y;
    }
  }
  // u = 0: the upper operand has exactly zero weight.
  const float zero[1] = {0.0f};
  PyramidWeights w;
  ASSERT_TRUE(PyramidWeights::Compute(zero, &w));
  for (const float c : w.c1[0]) EXPECT_EQ(c, 0.0f);
}

TEST(PyramidWeights, RejectsBadCoefficients) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  PyramidWeights w;
  for (const float bad : {nan, inf, -inf, -0.01f, 1.01f, -1e-30f}) {
    const float u[2] = {0.5f, bad};
    const JobStatus s = PyramidWeights::Compute(u, &w);
    EXPECT_FALSE(s) << bad;
    if (!s) {
      EXPECT_NE(std::string(s.error).find("coefficient"), std::string::npos);
    }
  }
  EXPECT_FALSE(PyramidWeights::Compute(std::span<const float>{}, &w)) << "p = 0";
  const float seven[7] = {};
  EXPECT_FALSE(PyramidWeights::Compute(seven, &w)) << "p = 7";
  const float one[1] = {0.5f};
  EXPECT_FALSE(PyramidWeights::Compute(one, nullptr));
  EXPECT_TRUE(PyramidWeights::Compute(one, &w));
}

TEST(Pyramid, ReproducesNodeValuesAtNodes) {
  std::mt19937 rng(31);
  for (std::size_t p = 1; p <= kMaxGridDimensions; ++p) {
    const auto corners = random_corners(rng, p, 31, CornerKind::kUnrelated);
    for (std::size_t c = 0; c < corners.size(); ++c) {
      std::vector<float> u(p);
      for (std::size_t d = 0; d < p; ++d) u[d] = (c >> d) & 1 ? 1.0f : 0.0f;
      Pose out(31);
      ASSERT_TRUE(run_pyramid(corners, u, out));
      for (std::size_t s = 0; s < 31; ++s) {
        ASSERT_TRUE(VecNear(out.position(s), corners[c].position(s), 1e-6f)) << "p " << p << " corner " << c;
        ASSERT_TRUE(QuatNear(out.orientation(s), corners[c].orientation(s), 1e-6f)) << "p " << p << " corner " << c;
      }
    }
  }
}

TEST(Pyramid, ReproducesFunctionsLinearInTheParametersForPositions) {
  std::mt19937 rng(32);
  for (std::size_t p = 1; p <= kMaxGridDimensions; ++p) {
    for (int trial = 0; trial < 20; ++trial) {
      // position(t) = a + sum_d t_d * b_d per segment; corners sit at t in {0, 1}^p.
      const std::size_t segments = 13;
      std::vector<Vec3> a(segments), b(segments * p);
      for (auto& v : a) v = test_data::random_position(rng);
      for (auto& v : b) v = test_data::random_position(rng);
      auto corners = random_corners(rng, p, segments, CornerKind::kClustered);
      for (std::size_t c = 0; c < corners.size(); ++c)
        for (std::size_t s = 0; s < segments; ++s) {
          Vec3 v = a[s];
          for (std::size_t d = 0; d < p; ++d)
            if ((c >> d) & 1) v += b[s * p + d];
          corners[c].set_position(s, v);
        }
      const auto u = random_coefficients(rng, p);
      Pose out(segments);
      ASSERT_TRUE(run_pyramid(corners, u, out));
      for (std::size_t s = 0; s < segments; ++s) {
        Vec3 expected = a[s];
        for (std::size_t d = 0; d < p; ++d) expected += u[d] * b[s * p + d];
        // Float rounding only: a few ulps of the ~2 m magnitudes involved per level.
        EXPECT_TRUE(VecNear(out.position(s), expected, 2e-6f * static_cast<float>(p + 1)))
            << "p " << p << " segment " << s;
      }
    }
  }
}

TEST(Pyramid, MatchesTheScalarReferenceForEveryDimensionCount) {
  std::mt19937 rng(33);
  for (std::size_t p = 1; p <= kMaxGridDimensions; ++p) {
    for (const CornerKind kind : {CornerKind::kClustered, CornerKind::kUnrelated, CornerKind::kNear180}) {
      int compared = 0;
      int ambiguous = 0;
      float worst = 0.0f;
      for (int trial = 0; trial < 40; ++trial) {
        const std::size_t segments = trial % 2 ? 31 : 6;
        const auto corners = random_corners(rng, p, segments, kind);
        auto u = random_coefficients(rng, p);
        if (trial % 8 == 3) u[trial % p] = 0.0f;  // cover the cell faces too
        if (trial % 8 == 5) u[trial % p] = 1.0f;
        Pose out(segments);
        ASSERT_TRUE(run_pyramid(corners, u, out));
        const ReferencePose ref = reference_pyramid(corners, u);
        for (std::size_t s = 0; s < segments; ++s) {
          ASSERT_TRUE(VecNear(out.position(s), ref.positions[s], 1e-5f));
          const Quat q = out.orientation(s);
          ASSERT_NEAR(glm::dot(q, q), 1.0f, 2e-6f) << "output unit";
          // Two rotations 180 degrees apart have two shortest arcs; within the
          // rounding of that case either answer is right, so such segments are
          // not compared (and counted: they must stay rare).
          if (ref.min_abs_dot[s] < 1e-4f) {
            ++ambiguous;
            continue;
          }
          ++compared;
          worst = std::max(worst, rotation_angle_between(q, ref.orientations[s]));
          ASSERT_TRUE(QuatNear(q, ref.orientations[s], kMaxOrientationError))
              << "p " << p << " kind " << static_cast<int>(kind) << " trial " << trial << " segment " << s;
        }
      }
      // P(|q.p| < 1e-4) is about 1.3e-4 per slerp for unrelated rotations, 63
      // slerps per segment at p = 6: expect about 1% of segments, allow 2%.
      EXPECT_LE(ambiguous, compared / 50) << "p " << p;
      std::printf("p %zu corners %s: max error %.2g degrees over %d segments (%d ambiguous skipped)\n", p,
                  kind == CornerKind::kClustered ? "clustered" : kind == CornerKind::kUnrelated ? "unrelated" : "near-180",
                  worst / kDeg, compared, ambiguous);
    }
  }
}

// Exact slerp in double precision (ground truth for the series error bound).
glm::dquat exact_slerp(const glm::dquat& a, glm::dquat b, double t) {
  double c = glm::dot(a, b);
  if (c < 0) b = -b, c = -c;
  if (c > 1.0 - 1e-15) return glm::normalize(a * (1 - t) + b * t);
  const double th = std::acos(c);
  return (a * (std::sin((1 - t) * th)) + b * std::sin(t * th)) / std::sin(th);
}

// The series slerp bound, densely over the whole angle range: relative
// rotations 0 .. 180 degrees (quaternion angles 0 .. 90) and u in [0, 1].
TEST(Pyramid, SeriesSlerpErrorBoundOverTheWholeAngleRange) {
  std::mt19937 rng(34);
  double worst = 0.0;
  double worst_angle = 0.0;
  constexpr int kAngles = 1800;
  constexpr int kUs = 41;
  constexpr std::size_t kSegments = 8;
  std::vector<Pose> corners(2, Pose(kSegments));
  std::vector<glm::dquat> a(kSegments), b(kSegments);
  std::vector<float> angles(kSegments);
  for (int step = 0; step < kAngles; step += static_cast<int>(kSegments)) {
    for (std::size_t s = 0; s < kSegments; ++s) {
      // 0 .. 179.95 degrees of relative rotation.
      angles[s] = static_cast<float>(step + static_cast<int>(s)) * (179.95f / (kAngles - 1)) * kDeg;
      const Quat qa = test_data::random_unit_quat(rng);
      const Quat qb = normalize_or_identity(qa * test_data::random_rotation_of_angle(rng, angles[s]));
      corners[0].set_orientation(s, qa);
      corners[1].set_orientation(s, test_data::coin(rng) ? qb : -qb);
      // The ground truth from the float inputs actually used.
      const Quat fa = corners[0].orientation(s), fb = corners[1].orientation(s);
      a[s] = glm::dquat(fa.w, fa.x, fa.y, fa.z);
      b[s] = glm::dquat(fb.w, fb.x, fb.y, fb.z);
    }
    for (int k = 0; k < kUs; ++k) {
      const float u[1] = {static_cast<float>(k) / (kUs - 1)};
      Pose out(kSegments);
      ASSERT_TRUE(run_pyramid(corners, u, out));
      for (std::size_t s = 0; s < kSegments; ++s) {
        const glm::dquat truth = exact_slerp(a[s], b[s], u[0]);
        const Quat o = out.orientation(s);
        const glm::dquat got(o.w, o.x, o.y, o.z);
        const glm::dquat rel = glm::conjugate(truth) * got;
        const double err = 2.0 * std::atan2(std::sqrt(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z), std::fabs(rel.w));
        if (err > worst) worst = err, worst_angle = angles[s];
      }
    }
  }
  RecordProperty("max_error_degrees", std::to_string(worst / kDeg));
  std::printf("series slerp: max error %.3g degrees (at a %.2f degree rotation)\n", worst / kDeg, worst_angle / kDeg);
  EXPECT_LT(worst, kMaxOrientationError / 10) << "keep a 10x margin under the 0.01 degree bar";
}

TEST(Pyramid, IsContinuousAcrossCellBoundaries) {
  std::mt19937 rng(35);
  // 3 nodes per dimension: two cells meet at node 1 in every dimension.
  for (std::size_t p = 1; p <= 3; ++p) {
    std::size_t nodes = 1;
    for (std::size_t d = 0; d < p; ++d) nodes *= 3;
    const std::size_t segments = 9;
    std::vector<Pose> node_poses;
    std::vector<Quat> base(segments);
    for (auto& q : base) q = test_data::random_unit_quat(rng);
    for (std::size_t n = 0; n < nodes; ++n) {
      Pose pose(segments);
      for (std::size_t s = 0; s < segments; ++s) {
        const Quat q = test_data::random_near(rng, base[s], 90.0f * kDeg);
        pose.set_orientation(s, test_data::coin(rng) ? q : -q);
        pose.set_position(s, test_data::random_position(rng));
      }
      node_poses.push_back(pose);
    }
    // Evaluates the pyramid at parameter t in [0, 2]^p, choosing the cell in
    // dimension `boundary_dim` explicitly (lower or upper) at the boundary t = 1.
    auto evaluate = [&](std::vector<float> t, std::size_t boundary_dim, bool upper_cell) {
      std::vector<Pose> corners;
      std::vector<std::uint32_t> cell(p);
      std::vector<float> u(p);
      for (std::size_t d = 0; d < p; ++d) {
        cell[d] = d == boundary_dim ? (upper_cell ? 1 : 0) : (t[d] >= 1.0f ? 1 : 0);
        u[d] = t[d] - static_cast<float>(cell[d]);
      }
      for (std::size_t c = 0; c < (std::size_t{1} << p); ++c) {
        std::size_t flat = 0, stride = 1;
        for (std::size_t d = 0; d < p; ++d, stride *= 3) flat += (cell[d] + ((c >> d) & 1)) * stride;
        corners.push_back(node_poses[flat]);
      }
      Pose out(segments);
      EXPECT_TRUE(run_pyramid(corners, u, out));
      return out;
    };
    for (int trial = 0; trial < 30; ++trial) {
      for (std::size_t d = 0; d < p; ++d) {
        std::vector<float> t(p);
        for (auto& x : t) x = std::uniform_real_distribution<float>(0.0f, 2.0f)(rng);
        t[d] = 1.0f;
        const Pose lower = evaluate(t, d, false);  // u_d = 1 in cell 0
        const Pose upper = evaluate(t, d, true);   // u_d = 0 in cell 1
        ASSERT_TRUE(interpose::testing::PoseNear(lower, upper, 2e-6f, 1e-5f)) << "p " << p << " dim " << d;
        // And a small step either side stays close (no jump).
        t[d] = 1.0f - 1e-3f;
        const Pose before = evaluate(t, d, false);
        t[d] = 1.0f + 1e-3f;
        const Pose after = evaluate(t, d, true);
        ASSERT_TRUE(interpose::testing::PoseNear(before, after, 0.03f, 0.02f)) << "p " << p << " dim " << d;
      }
    }
  }
}

const char* path_name(PyramidPath path) {
  switch (path) {
    case PyramidPath::kX86_64_V4: return "x86-64-v4 (AVX-512VL, 256-bit)";
    case PyramidPath::kX86_64_V3: return "x86-64-v3 (AVX2)";
    case PyramidPath::kBaseline: break;
  }
  return "baseline x86-64 (SSE2)";
}

TEST(Pyramid, EveryCodePathIsBitIdentical) {
  std::mt19937 rng(36);
  const PyramidPath all[] = {PyramidPath::kBaseline, PyramidPath::kX86_64_V3, PyramidPath::kX86_64_V4};
  std::vector<PyramidPath> paths;
  for (const PyramidPath path : all) {
    if (pyramid_path_supported(path)) {
      paths.push_back(path);
    } else {
      std::printf("note: this CPU cannot run %s; not compared\n", path_name(path));
      EXPECT_FALSE(run_pyramid_on_path_for_testing(PyramidJob{}, path)) << "an unsupported path is refused";
    }
  }
  ASSERT_EQ(paths.front(), PyramidPath::kBaseline) << "the baseline path runs everywhere";
  std::printf("dispatched path: %s\n", path_name(pyramid_dispatched_path()));
  EXPECT_EQ(pyramid_dispatched_path(), paths.back()) << "Run uses the widest path the CPU supports";
  for (std::size_t p = 1; p <= kMaxGridDimensions; ++p) {
    for (const std::size_t segments : {1u, 6u, 8u, 31u, 64u}) {
      for (int trial = 0; trial < 10; ++trial) {
        const auto kind = static_cast<CornerKind>(trial % 3);
        const auto corners = random_corners(rng, p, segments, kind);
        const auto corner_views = views(corners);
        const auto u = random_coefficients(rng, p);
        PyramidWeights weights;
        ASSERT_TRUE(PyramidWeights::Compute(u, &weights));
        Pose dispatched(segments), baseline(segments);
        ASSERT_TRUE((PyramidJob{corner_views, &weights, dispatched.view()}.Run()));
        ASSERT_TRUE(run_pyramid_baseline_for_testing(PyramidJob{corner_views, &weights, baseline.view()}));
        const auto b = baseline.view().floats();
        const auto a = dispatched.view().floats();
        ASSERT_EQ(a.size(), b.size());
        ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size_bytes()), 0) << "p " << p << " segments " << segments;
        for (const PyramidPath path : paths) {
          Pose on_path(segments);
          ASSERT_TRUE(run_pyramid_on_path_for_testing(PyramidJob{corner_views, &weights, on_path.view()}, path));
          const auto c = on_path.view().floats();
          ASSERT_EQ(std::memcmp(c.data(), b.data(), c.size_bytes()), 0)
              << path_name(path) << " p " << p << " segments " << segments;
        }
      }
    }
  }
  // The baseline hook applies the same checks as Run.
  const std::vector<Pose> two(2, Pose(4));
  auto corner_views = views(two);
  Pose out(4);
  EXPECT_FALSE(run_pyramid_baseline_for_testing(PyramidJob{corner_views, nullptr, out.view()}));
  std::vector<Pose> bad = two;
  bad[1].set_orientation(2, Quat(2.0f, 0.0f, 0.0f, 0.0f));
  corner_views = views(bad);
  const float u[1] = {0.5f};
  PyramidWeights weights;
  ASSERT_TRUE(PyramidWeights::Compute(u, &weights));
  EXPECT_FALSE(run_pyramid_baseline_for_testing(PyramidJob{corner_views, &weights, out.view()}));
}

TEST(Pyramid, OutputPaddingLanesStayNeutral) {
  std::mt19937 rng(37);
  const auto corners = random_corners(rng, 3, 11, CornerKind::kUnrelated);
  const auto u = random_coefficients(rng, 3);
  Pose out(11);
  ASSERT_TRUE(run_pyramid(corners, u, out));
  EXPECT_EQ(validate_pose(out), nullptr);
}

// --- invalid input: every case is rejected ---------------------------------

class PyramidJobRejects : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(38);
    corners_ = random_corners(rng, 3, 10, CornerKind::kClustered);
    const float u[3] = {0.2f, 0.5f, 0.7f};
    ASSERT_TRUE(PyramidWeights::Compute(u, &weights_));
    out_ = Pose(10);
  }
  void expect_rejected(const PyramidJob& job, const char* substring) {
    const JobStatus status = job.Run();
    ASSERT_FALSE(status) << substring;
    EXPECT_NE(std::string(status.error).find(substring), std::string::npos)
        << "'" << status.error << "' should mention '" << substring << "'";
  }
  std::vector<Pose> corners_;
  PyramidWeights weights_;
  Pose out_;
};

TEST_F(PyramidJobRejects, NothingWhenValid) {
  const auto v = views(corners_);
  EXPECT_TRUE((PyramidJob{v, &weights_, out_.view()}.Validate()));
  EXPECT_TRUE((PyramidJob{v, &weights_, out_.view()}.Run()));
}

TEST_F(PyramidJobRejects, NullWeights) {
  const auto v = views(corners_);
  expect_rejected(PyramidJob{v, nullptr, out_.view()}, "weights are null");
}

TEST_F(PyramidJobRejects, WrongCornerCount) {
  auto v = views(corners_);
  v.pop_back();
  expect_rejected(PyramidJob{v, &weights_, out_.view()}, "corner count");
  v.push_back(corners_[0]);
  v.push_back(corners_[1]);
  expect_rejected(PyramidJob{v, &weights_, out_.view()}, "corner count");
  expect_rejected(PyramidJob{{}, &weights_, out_.view()}, "corner count");
}

TEST_F(PyramidJobRejects, WeightsWithBadDimensionCount) {
  const auto v = views(corners_);
  PyramidWeights broken = weights_;
  broken.dimensions = 0;
  expect_rejected(PyramidJob{v, &broken, out_.view()}, "dimension count");
  broken.dimensions = 7;
  expect_rejected(PyramidJob{v, &broken, out_.view()}, "dimension count");
}

TEST_F(PyramidJobRejects, MismatchedSegmentCounts) {
  auto v = views(corners_);
  const Pose other(9);
  v[5] = other;
  expect_rejected(PyramidJob{v, &weights_, out_.view()}, "segment count");
  Pose bigger_out(11);
  expect_rejected(PyramidJob{views(corners_), &weights_, bigger_out.view()}, "segment count");
}

TEST_F(PyramidJobRejects, NullData) {
  auto v = views(corners_);
  v[3].data = nullptr;
  expect_rejected(PyramidJob{v, &weights_, out_.view()}, "data is null");
  expect_rejected(PyramidJob{views(corners_), &weights_, PoseView{nullptr, 10}}, "output data is null");
  PoseView empty = out_.view();
  empty.segment_count = 0;
  auto empties = views(corners_);
  for (auto& c : empties) c.segment_count = 0;
  expect_rejected(PyramidJob{empties, &weights_, empty}, "no segments");
}

TEST_F(PyramidJobRejects, OutputAliasingACorner) {
  const auto v = views(corners_);
  for (std::size_t c = 0; c < v.size(); ++c) {
    const PoseView alias{const_cast<float*>(v[c].data), 10};
    expect_rejected(PyramidJob{v, &weights_, alias}, "overlaps");
  }
  // Partial overlap: an output that starts inside a corner's storage.
  std::vector<float> storage(pose_float_count(10) * 2, 0.0f);
  PoseView first{storage.data(), 10};
  first.reset();
  auto w = views(corners_);
  w[2].data = storage.data();
  PoseView shifted{storage.data() + kBlockFloats, 10};
  expect_rejected(PyramidJob{w, &weights_, shifted}, "overlaps");
}

TEST_F(PyramidJobRejects, NonUnitOrNaNCornerOrientation) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // Every corner and segments in every lane position of both blocks.
  for (std::size_t c = 0; c < corners_.size(); ++c) {
    for (const std::size_t s : {0u, 5u, 7u, 8u, 9u}) {
      for (const Quat bad : {Quat(1.01f, 0, 0, 0), Quat(0.5f, 0, 0, 0), Quat(0, 0, 0, 0), Quat(nan, 0, 0, 0),
                             Quat(1, inf, 0, 0)}) {
        std::vector<Pose> corners = corners_;
        corners[c].set_orientation(s, bad);
        expect_rejected(PyramidJob{views(corners), &weights_, out_.view()}, "non-unit orientation");
      }
    }
  }
}

TEST_F(PyramidJobRejects, NonFiniteCornerPosition) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t c = 0; c < corners_.size(); ++c) {
    for (const std::size_t s : {0u, 7u, 9u}) {
      for (const Vec3 bad : {Vec3(nan, 0, 0), Vec3(0, nan, 0), Vec3(0, 0, inf), Vec3(-inf, 0, 0)}) {
        std::vector<Pose> corners = corners_;
        corners[c].set_position(s, bad);
        expect_rejected(PyramidJob{views(corners), &weights_, out_.view()}, "non-finite position");
      }
    }
  }
  // Also when the coefficient gives that corner zero weight.
  const float u[3] = {0.0f, 0.0f, 0.0f};
  PyramidWeights zero;
  ASSERT_TRUE(PyramidWeights::Compute(u, &zero));
  std::vector<Pose> corners = corners_;
  corners[7].set_position(1, Vec3(nan, 0, 0));
  expect_rejected(PyramidJob{views(corners), &zero, out_.view()}, "non-finite position");
}

}  // namespace
}  // namespace interpose::motion
