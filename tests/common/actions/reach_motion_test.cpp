// Reach-motion run time (actions/reach_motion.h): plans, frames, clips.
#include "interpose/actions/reach_motion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "actions_fixture.h"
#include "interpose_test_helpers.h"

namespace interpose::actions {
namespace {

using motion::Vec3;
using fixture::actions_data;

bool same_pose(motion::PoseConstView a, motion::PoseConstView b) {
  return std::memcmp(a.data, b.data, motion::pose_float_count(a.segment_count) * sizeof(float)) == 0;
}

ReachMotionPlan plan_for(const Vec3& target, ReachMotionOptions options = {}) {
  const auto& d = actions_data();
  motion::Pose key(6);
  ReachMotionPlan plan;
  const auto status = ReachMotionPlanJob{&d.motion_space, target, options, key.view(), &plan}.Run();
  EXPECT_TRUE(status) << status.error;
  return plan;
}

std::vector<Vec3> random_targets(std::size_t n, unsigned seed) {
  const auto& space = actions_data().motion_space;
  std::mt19937 rng(seed);
  std::vector<Vec3> out(n);
  for (Vec3& t : out)
    for (int k = 0; k < 3; ++k) t[k] = std::uniform_real_distribution<float>(space.lower()[k], space.upper()[k])(rng);
  return out;
}

TEST(ReachMotion, AtAGridNodeTheDirectMotionHitsTheNode) {
  const auto& d = actions_data();
  for (std::uint32_t node = 0; node < d.motion_space.grid->grid.node_count(); ++node) {
    std::array<float, 3> p{};
    d.motion_space.grid->grid.node_parameter(node, p);
    ReachMotionOptions direct;
    direct.max_iterations = 0;
    const ReachMotionPlan plan = plan_for({p[0], p[1], p[2]}, direct);
    EXPECT_LT(plan.key_error_m, 1e-4f) << node;
    EXPECT_EQ(plan.duration_seconds, d.motion_space.grid->durations[node]) << node;
  }
}

// Sparse data (paper Fig. 5a: 3 x 3 x 2 goals, 0.20-0.25 m apart): the
// direct motion misses by centimetres between nodes; iterative accuracy puts
// the hand on the target. Near the grid's near face (z = 0.25 m) the
// interpolated hand bulges away from the body, so targets within a few
// centimetres of that face would need a query point outside the grid: the
// refinement alone stalls there (refined_error_m), and the key-residual
// correction removes the rest (the face sweep below measures both).
TEST(ReachMotion, HitsTheTargetAtTheKeyInstant) {
  const auto targets = random_targets(400, 7);
  const Vec3 lo = actions_data().motion_space.lower(), hi = actions_data().motion_space.upper();
  // Interior: >= 5 cm from the near face, >= 1 cm from every other face.
  auto interior_target = [&](const Vec3& t) {
    return t.z >= lo.z + 0.05f && t.z <= hi.z - 0.01f && t.x >= lo.x + 0.01f && t.x <= hi.x - 0.01f &&
           t.y >= lo.y + 0.01f && t.y <= hi.y - 0.01f;
  };
  std::vector<float> direct, refined, interior, refinement_only;
  std::uint32_t worst_iterations = 0;
  std::size_t converged = 0;
  for (const Vec3& t : targets) {
    const ReachMotionPlan plan = plan_for(t);
    ASSERT_FALSE(plan.outside_mask);
    direct.push_back(plan.direct_error_m);
    refined.push_back(plan.key_error_m);
    refinement_only.push_back(plan.refined_error_m);
    if (interior_target(t)) {
      interior.push_back(plan.key_error_m);
      worst_iterations = std::max(worst_iterations, plan.iterations);
    }
    converged += plan.converged ? 1 : 0;
    EXPECT_LE(plan.key_error_m, plan.direct_error_m + 1e-6f);
    // The frame job at the key instant is the key pose: the hand is on the target.
    motion::Pose pose(6);
    ASSERT_TRUE((ReachMotionFrameJob{&plan, plan.key_seconds, pose.view()}.Run()));
    EXPECT_NEAR(glm::length(actions_data().motion_space.site_position(pose) - t), plan.key_error_m, 1e-7f);
    EXPECT_LT(reach::max_relative_limb_length_error(motion::tracker_figure(), pose), 1e-5f);
  }
  std::sort(direct.begin(), direct.end());
  std::sort(refined.begin(), refined.end());
  std::sort(interior.begin(), interior.end());
  std::sort(refinement_only.begin(), refinement_only.end());
  std::printf("key-instant hand error, %zu targets in the grid box: direct median %.2f mm, max %.2f mm; Broyden "
              "refinement alone (limbs enforced, <= 8 iterations) p95 %.3f mm, max %.2f mm; with the key-residual "
              "correction median %.4f mm, p95 %.4f mm, max %.4f mm, converged (0.01 mm) %.1f%%; "
              "%zu interior targets (>= 5 cm from the near face, 1 cm from the others): max %.4f mm, iterations max %u\n",
              targets.size(), direct[direct.size() / 2] * 1e3, direct.back() * 1e3,
              refinement_only[refinement_only.size() * 95 / 100] * 1e3, refinement_only.back() * 1e3,
              refined[refined.size() / 2] * 1e3, refined[refined.size() * 95 / 100] * 1e3, refined.back() * 1e3,
              100.0 * converged / targets.size(), interior.size(), interior.back() * 1e3, worst_iterations);
  EXPECT_GT(direct.back(), 0.01f) << "sparse data: the direct motion should miss by centimetres somewhere";
  EXPECT_LT(refined[refined.size() / 2], 1e-5f);
  EXPECT_LT(interior.back(), 1e-4f) << "refined key-instant error must be far below 1 mm in the interior";
  EXPECT_LT(refined.back(), 1e-4f);
}

// The whole grid box, faces, edges and corners included (11 x 11 x 11
// targets). Without the key-residual correction the clamped refinement stalls
// on the near (z = 0.25 m) and top (y = 1.45 m) faces, where the query would
// have to leave the grid (reach_motion.h): measured worst 37 mm. With it the
// hand meets every target at the key instant; limb lengths stay exact, and
// the corrected motion stays smooth (no frame-to-frame jump of the hand
// larger than the uncorrected motion's largest plus 2 mm at 120 Hz).
TEST(ReachMotion, HitsEveryTargetOfTheGridBoxIncludingItsFaces) {
  const auto& space = actions_data().motion_space;
  const Vec3 lo = space.lower(), hi = space.upper();
  constexpr int kSteps = 11;
  ReachMotionOptions uncorrected;
  uncorrected.correct_key_residual = false;
  float worst_before = 0.0f, worst_after = 0.0f, worst_step_growth = 0.0f;
  Vec3 worst_target(0.0f);
  std::size_t corrected = 0;
  motion::Pose pose(6), previous(6), plain(6), plain_previous(6);
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps; ++j)
      for (int k = 0; k < kSteps; ++k) {
        const Vec3 u(static_cast<float>(i) / (kSteps - 1), static_cast<float>(j) / (kSteps - 1),
                     static_cast<float>(k) / (kSteps - 1));
        const Vec3 t = lo + (hi - lo) * u;
        const ReachMotionPlan before = plan_for(t, uncorrected);
        const ReachMotionPlan after = plan_for(t);
        ASSERT_FALSE(after.outside_mask);
        EXPECT_FALSE(before.corrected);
        EXPECT_EQ(after.refined_error_m, before.key_error_m);
        worst_before = std::max(worst_before, before.key_error_m);
        if (after.key_error_m > worst_after) worst_after = after.key_error_m, worst_target = t;
        corrected += after.corrected ? 1 : 0;
        if (!after.corrected || (i + j + k) % 7 != 0) continue;
        // A sample of the corrected motions, frame by frame at 120 Hz.
        ASSERT_TRUE((ReachMotionFrameJob{&after, after.key_seconds, pose.view()}.Run()));
        EXPECT_NEAR(glm::length(space.site_position(pose) - t), after.key_error_m, 1e-7f);
        float step = 0.0f, plain_step = 0.0f;
        for (std::size_t f = 0; f < reach_motion_frame_count(after, 120.0); ++f) {
          const double time = static_cast<double>(f) / 120.0;
          ASSERT_TRUE((ReachMotionFrameJob{&after, time, pose.view()}.Run()));
          ReachMotionPlan off = after;
          off.corrected = false;
          ASSERT_TRUE((ReachMotionFrameJob{&off, time, plain.view()}.Run()));
          EXPECT_LT(reach::max_relative_limb_length_error(motion::tracker_figure(), pose), 1e-5f);
          if (f > 0) {
            step = std::max(step, glm::length(space.site_position(pose) - space.site_position(previous)));
            plain_step =
                std::max(plain_step, glm::length(space.site_position(plain) - space.site_position(plain_previous)));
          }
          std::swap(pose, previous);
          std::swap(plain, plain_previous);
        }
        worst_step_growth = std::max(worst_step_growth, step - plain_step);
      }
  std::printf("grid-box sweep, %d^3 targets (faces included): worst key-instant hand error without correction %.2f mm, "
              "with %.4f mm (at %.3f %.3f %.3f), %zu targets corrected; largest per-frame hand step growth %.3f mm\n",
              kSteps, worst_before * 1e3, worst_after * 1e3, worst_target.x, worst_target.y, worst_target.z, corrected,
              worst_step_growth * 1e3);
  EXPECT_GT(worst_before, 0.01f) << "the uncorrected refinement is known to stall on the faces";
  EXPECT_LT(worst_after, 1e-4f);
  EXPECT_LT(worst_step_growth, 2e-3f);
}

TEST(ReachMotion, StartsAndEndsAtRest) {
  const ReachMotionPlan plan = plan_for({-0.1f, 1.3f, 0.4f});
  const motion::Pose rest = rest_pose();
  motion::Pose pose(6);
  for (double t : {-1.0, 0.0, plan.duration_seconds, plan.duration_seconds + 3.0}) {
    ASSERT_TRUE((ReachMotionFrameJob{&plan, t, pose.view()}.Run()));
    EXPECT_TRUE(interpose::testing::PoseNear(pose, rest, 1e-4f, 1e-3f)) << t;
  }
  EXPECT_GT(plan.key_seconds, 0.2 * plan.duration_seconds);
  EXPECT_LT(plan.key_seconds, 0.8 * plan.duration_seconds);
}

TEST(ReachMotion, ClipIsBitIdenticalToFramesAndDurationScalesToAnyRate) {
  // An interior target and one on the near face (key-residual correction applied).
  for (const Vec3& target : {Vec3(-0.25f, 1.1f, 0.3f), Vec3(-0.08f, 1.3f, 0.25f)}) {
    const ReachMotionPlan plan = plan_for(target);
    EXPECT_EQ(plan.corrected, target.z == 0.25f);
    for (double rate : {24.0, 120.0}) {
      const std::size_t frames = reach_motion_frame_count(plan, rate);
      EXPECT_EQ(frames, static_cast<std::size_t>(std::floor(plan.duration_seconds * rate + 1e-9)) + 1);
      std::vector<float> clip(frames * motion::pose_float_count(6));
      ASSERT_TRUE((ReachMotionClipJob{&plan, rate, frames, clip}.Run()));
      motion::Pose pose(6);
      for (std::size_t k = 0; k < frames; ++k) {
        ASSERT_TRUE((ReachMotionFrameJob{&plan, static_cast<double>(k) / rate, pose.view()}.Run()));
        EXPECT_TRUE(same_pose(pose, motion::PoseConstView{clip.data() + k * motion::pose_float_count(6), 6})) << k;
      }
    }
  }
}

TEST(ReachMotion, StatelessJobEqualsPlanPlusFrame) {
  const auto& d = actions_data();
  const Vec3 target(-0.33f, 1.41f, 0.29f);
  const ReachMotionPlan plan = plan_for(target);
  motion::Pose a(6), b(6), scratch(6);
  ReachMotionPlan returned;
  for (double t : {0.1, plan.key_seconds, 1.3}) {
    ASSERT_TRUE((ReachMotionFrameJob{&plan, t, a.view()}.Run()));
    ASSERT_TRUE((ReachMotionJob{&d.motion_space, target, {}, t, b.view(), scratch.view(), &returned}.Run()));
    EXPECT_TRUE(same_pose(a, b)) << t;
    EXPECT_EQ(returned.key_seconds, plan.key_seconds);
  }
}

TEST(ReachMotion, TargetOutsideTheGridIsClampedAndReported) {
  const ReachMotionPlan plan = plan_for({0.4f, 1.2f, 0.35f});
  EXPECT_EQ(plan.outside_mask, 1u);
  EXPECT_FALSE(plan.converged);
  EXPECT_GT(plan.key_error_m, 0.2f);
}

TEST(ReachMotion, ValidateRejectsBadJobs) {
  const auto& d = actions_data();
  motion::Pose key(6), small(5);
  ReachMotionPlan plan;
  EXPECT_FALSE((ReachMotionPlanJob{nullptr, {}, {}, key.view(), &plan}.Validate()));
  EXPECT_FALSE((ReachMotionPlanJob{&d.motion_space, {}, {}, key.view(), nullptr}.Validate()));
  EXPECT_FALSE((ReachMotionPlanJob{&d.motion_space, {}, {}, small.view(), &plan}.Validate()));
  EXPECT_FALSE((ReachMotionPlanJob{&d.motion_space, Vec3(NAN), {}, key.view(), &plan}.Validate()));
  ReachMotionOptions bad;
  bad.tolerance_m = 0.0f;
  EXPECT_FALSE((ReachMotionPlanJob{&d.motion_space, {}, bad, key.view(), &plan}.Validate()));
  bad = {};
  bad.max_iterations = ReachMotionOptions::kMaxIterations + 1;
  const auto status = ReachMotionPlanJob{&d.motion_space, {}, bad, key.view(), &plan}.Run();
  EXPECT_FALSE(status);
  EXPECT_NE(std::string(status.error).find("max_iterations"), std::string::npos);
  EXPECT_FALSE(plan.valid());
  // Frames and clips need a valid plan, a finite time and room.
  EXPECT_FALSE((ReachMotionFrameJob{&plan, 0.0, key.view()}.Validate()));
  const ReachMotionPlan good = plan_for({-0.2f, 1.2f, 0.35f});
  EXPECT_TRUE((ReachMotionFrameJob{&good, 0.0, key.view()}.Validate()));
  EXPECT_FALSE((ReachMotionFrameJob{&good, NAN, key.view()}.Validate()));
  EXPECT_FALSE((ReachMotionFrameJob{&good, 0.0, small.view()}.Validate()));
  std::vector<float> clip(3 * motion::pose_float_count(6));
  EXPECT_FALSE((ReachMotionClipJob{&good, 60.0, 4, clip}.Validate()));
  EXPECT_FALSE((ReachMotionClipJob{&good, 0.0, 3, clip}.Validate()));
  EXPECT_FALSE((ReachMotionClipJob{&good, 60.0, 0, clip}.Validate()));
  EXPECT_TRUE((ReachMotionClipJob{&good, 60.0, 3, clip}.Validate()));
  EXPECT_FALSE((ReachMotionJob{&d.motion_space, {}, {}, 0.0, key.view(), key.view(), nullptr}.Validate()));
  // Spaces: wrong grid kind / missing grid.
  std::string error;
  EXPECT_FALSE(ReachMotionSpace::Create(d.database, "reach", &error));
  EXPECT_NE(error.find("kFinite"), std::string::npos) << error;
  EXPECT_FALSE(ReachMotionSpace::Create(d.database, "nope", &error));
  EXPECT_NE(error.find("not in the database"), std::string::npos) << error;
}

}  // namespace
}  // namespace interpose::actions
