#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "interpose/motion/kinematics.h"
#include "interpose_test_helpers.h"
#include "reach_fixture.h"

namespace interpose::reach {
namespace {

using ::testing::HasSubstr;
using testing::PoseNear;
using testing::VecNear;

constexpr std::size_t kSegments = motion::tracker::kSegmentCount;

ReachOutcome run(const Vec3& target, bool limbs, std::uint32_t iterations, motion::Pose& pose, float tolerance = 1e-4f) {
  ReachOutcome outcome;
  const ReachJob job{&test::default_space(), target, limbs, iterations, tolerance, pose.view(), &outcome};
  const motion::JobStatus status = job.Run();
  EXPECT_TRUE(status.ok()) << status.error;
  return outcome;
}

TEST(ReachSpace, RejectsGridsThatAreNotReachGrids) {
  std::string error;
  motion::MotionGrid grid = test::default_build().grid;
  grid.parameter_site = "nose";
  EXPECT_FALSE(ReachSpace::Create(motion::tracker_figure(), grid, &error).has_value());
  EXPECT_THAT(error, HasSubstr("nose"));
  grid = test::default_build().grid;
  grid.poses.pop_back();
  EXPECT_FALSE(ReachSpace::Create(motion::tracker_figure(), grid, &error).has_value());
  EXPECT_THAT(error, HasSubstr("pose array"));
  grid = test::default_build().grid;
  grid.kind = motion::MotionKind::kCycle;
  EXPECT_FALSE(ReachSpace::Create(motion::tracker_figure(), grid, &error).has_value());
  EXPECT_THAT(error, HasSubstr("static"));
}

TEST(ReachJob, ValidateRejectsBadJobs) {
  motion::Pose pose(kSegments);
  motion::Pose small(3);
  const ReachSpace& space = test::default_space();
  EXPECT_FALSE((ReachJob{nullptr, Vec3(0.0f), false, 0, 1e-4f, pose.view(), nullptr}.Run().ok()));
  EXPECT_FALSE((ReachJob{&space, Vec3(0.0f), false, 0, 1e-4f, small.view(), nullptr}.Run().ok()));
  EXPECT_FALSE((ReachJob{&space, Vec3(NAN, 0.0f, 0.0f), false, 0, 1e-4f, pose.view(), nullptr}.Run().ok()));
  EXPECT_FALSE((ReachJob{&space, Vec3(-0.2f, 1.2f, 0.3f), false, 4, 0.0f, pose.view(), nullptr}.Run().ok()));
  EXPECT_FALSE((ReachJob{&space, Vec3(-0.2f, 1.2f, 0.3f), false, 1000, 1e-4f, pose.view(), nullptr}.Run().ok()));
  EXPECT_TRUE((ReachJob{&space, Vec3(-0.2f, 1.2f, 0.3f), false, 4, 1e-4f, pose.view(), nullptr}.Run().ok()));
}

TEST(ReachJob, QueryAtANodeReturnsTheNodePose) {
  const ReachSpace& space = test::default_space();
  motion::Pose pose(kSegments);
  for (std::uint32_t node : {0u, 37u, 500u, space.grid->grid.node_count() - 1}) {
    std::array<float, 3> g{};
    space.grid->grid.node_parameter(node, g);
    const ReachOutcome outcome = run(Vec3(g[0], g[1], g[2]), false, 0, pose);
    EXPECT_FALSE(outcome.clamped());
    EXPECT_TRUE(PoseNear(pose, space.node_pose(node), 1e-5f, 1e-4f)) << "node " << node;
  }
}

TEST(ReachJob, DirectRefinedAndLimbLengthAccuracyOverRandomTargets) {
  const std::vector<Vec3> targets = test::random_targets(test::default_space(), 1000, 5);
  motion::Pose pose(kSegments);
  std::vector<float> direct, refined, limb_raw, limb_enforced, refined_enforced;
  std::uint32_t most_iterations = 0;
  for (const Vec3& t : targets) {
    ReachOutcome o = run(t, false, 0, pose);
    EXPECT_FALSE(o.clamped());
    EXPECT_TRUE(VecNear(o.hand, test::site_of(pose), 1e-6f));
    direct.push_back(o.hand_error_m);
    limb_raw.push_back(max_relative_limb_length_error(motion::tracker_figure(), pose));
    o = run(t, false, 4, pose);
    refined.push_back(o.hand_error_m);
    most_iterations = std::max(most_iterations, o.iterations);
    EXPECT_EQ(o.converged, o.hand_error_m <= 1e-4f);
    o = run(t, true, 0, pose);
    limb_enforced.push_back(max_relative_limb_length_error(motion::tracker_figure(), pose));
    o = run(t, true, 4, pose);
    refined_enforced.push_back(o.hand_error_m);
    EXPECT_LE(o.iterations, 4u);
    EXPECT_LE(max_relative_limb_length_error(motion::tracker_figure(), pose), 1e-5f);
  }
  EXPECT_LE(test::quantile(direct, 0.95), 0.010f);
  EXPECT_LE(test::quantile(refined, 0.99), 1e-4f);
  EXPECT_LE(most_iterations, 4u);
  EXPECT_LT(test::quantile(refined, 0.5), test::quantile(direct, 0.5) / 10.0f);
  // Interpolated line links are not at rest length; enforcement makes them exact.
  EXPECT_GT(test::quantile(limb_raw, 0.5), 1e-4f);
  EXPECT_LE(*std::max_element(limb_enforced.begin(), limb_enforced.end()), 1e-5f);
  EXPECT_LE(test::quantile(refined_enforced, 0.99), 1e-4f);
}

TEST(ReachJob, OutsideTargetsAreClampedFlaggedAndRefinementStopsAtItsBound) {
  const ReachSpace& space = test::default_space();
  motion::Pose pose(kSegments);
  const Vec3 inside = 0.5f * (space.lower() + space.upper());
  const Vec3 outside(space.upper().x + 0.05f, inside.y, space.lower().z - 0.03f);
  ReachOutcome o = run(outside, false, 0, pose);
  EXPECT_TRUE(o.clamped());
  EXPECT_EQ(o.outside_mask, 0b101u);
  // The pose is the one for the clamped point; its error shows the miss.
  const Vec3 clamped = glm::clamp(outside, space.lower(), space.upper());
  motion::Pose at_clamped(kSegments);
  run(clamped, false, 0, at_clamped);
  EXPECT_TRUE(PoseNear(pose, at_clamped, 1e-6f, 1e-6f));
  EXPECT_NEAR(o.hand_error_m, glm::length(outside - clamped), 0.005f);
  o = run(outside, false, 6, pose);
  EXPECT_TRUE(o.clamped());
  EXPECT_EQ(o.iterations, 6u);
  EXPECT_FALSE(o.converged);
  EXPECT_GT(o.hand_error_m, 0.03f);
  o = run(inside, false, 6, pose);
  EXPECT_FALSE(o.clamped());
  EXPECT_TRUE(o.converged);
  EXPECT_LE(o.iterations, 4u);
}

TEST(ReachJob, JointsMoveContinuouslyAlongAStraightPathAcrossManyCells) {
  const ReachSpace& space = test::default_space();
  const Vec3 lo = space.lower(), hi = space.upper();
  const Vec3 a = lo + 0.03f * (hi - lo), b = hi - 0.05f * (hi - lo);
  constexpr int kSteps = 2000;
  const float step_length = glm::length(b - a) / kSteps;
  motion::Pose previous(kSegments), pose(kSegments);
  run(a, false, 0, previous);
  std::vector<float> border_steps, inner_steps;
  std::array<std::uint32_t, 3> previous_cell{};
  int cells_crossed = 0;
  for (int i = 1; i <= kSteps; ++i) {
    const Vec3 t = a + (b - a) * (static_cast<float>(i) / kSteps);
    run(t, false, 0, pose);
    float step = 0.0f;
    for (std::size_t s = 0; s < kSegments; ++s) {
      step = std::max(step, glm::length(pose.position(s) - previous.position(s)));
      step = std::max(step, 0.5f * motion::rotation_angle_between(pose.orientation(s), previous.orientation(s)));
    }
    std::array<std::uint32_t, 3> cell{};
    for (int d = 0; d < 3; ++d)
      cell[d] = static_cast<std::uint32_t>((t[d] - space.grid->grid.axis(d).origin) / space.grid->grid.axis(d).spacing);
    const bool border = i > 1 && cell != previous_cell;
    cells_crossed += border ? 1 : 0;
    (border ? border_steps : inner_steps).push_back(step);
    previous_cell = cell;
    std::swap(previous, pose);
  }
  EXPECT_GE(cells_crossed, 20);
  const float inner_max = *std::max_element(inner_steps.begin(), inner_steps.end());
  const float border_max = *std::max_element(border_steps.begin(), border_steps.end());
  // Lipschitz: no joint moves more than a few times the target's step.
  EXPECT_LE(inner_max, 5.0f * step_length);
  EXPECT_LE(border_max, 5.0f * step_length);
  // No jump at cell borders beyond what happens inside cells.
  EXPECT_LE(border_max, 1.5f * inner_max);
}

TEST(ReachJob, LowTargetInheritsKneeBendOfNearbyLowExamples) {
  const ReachExamples& session = test::default_session();
  motion::Pose pose(kSegments);
  const Vec3 lo = test::default_space().lower(), hi = test::default_space().upper();
  for (const Vec3 target : {Vec3(-0.25f, lo.y + 0.02f, 0.5f * (lo.z + hi.z)), Vec3(-0.05f, hi.y - 0.02f, lo.z + 0.02f)}) {
    run(target, false, 0, pose);
    // Mean knee flexion of the 6 examples nearest the target.
    std::vector<std::pair<float, std::size_t>> by_distance;
    for (std::size_t e = 0; e < session.examples.size(); ++e)
      by_distance.push_back({glm::length(test::site_of(session.examples[e].pose) - target), e});
    std::sort(by_distance.begin(), by_distance.end());
    float nearby = 0.0f;
    for (int i = 0; i < 6; ++i) nearby += test::knee_angle(session.examples[by_distance[i].second].pose, motion::tracker::kLeftLowerLeg) / 6.0f;
    const float synthesized = test::knee_angle(pose, motion::tracker::kLeftLowerLeg);
    EXPECT_NEAR(synthesized, nearby, 0.1f + 0.15f * nearby) << "target y " << target.y;
  }
  // And low really means bent compared with high.
  motion::Pose high(kSegments);
  run(Vec3(-0.25f, hi.y - 0.02f, 0.5f * (lo.z + hi.z)), false, 0, high);
  run(Vec3(-0.25f, lo.y + 0.02f, 0.5f * (lo.z + hi.z)), false, 0, pose);
  EXPECT_GT(test::knee_angle(pose, motion::tracker::kLeftLowerLeg), test::knee_angle(high, motion::tracker::kLeftLowerLeg) + 0.3f);
}

TEST(NearestExample, ReturnsTheExactNearestExampleAsCaptured) {
  std::string error;
  const auto examples = build_example_grid(test::default_session(), "reach_examples", &error);
  ASSERT_TRUE(examples.has_value()) << error;
  const auto index = ExampleIndex::Create(test::default_space(), *examples, &error);
  ASSERT_TRUE(index.has_value()) << error;
  EXPECT_LT(index->candidate_total(), test::default_space().grid->grid.node_count() * examples->grid.node_count() / 4);
  motion::Pose pose(kSegments);
  const ReachExamples& session = test::default_session();
  for (const Vec3& t : test::random_targets(test::default_space(), 300, 9)) {
    std::uint32_t chosen = 0;
    ReachOutcome outcome;
    const NearestExampleJob job{&*index, t, pose.view(), &chosen, &outcome};
    ASSERT_TRUE(job.Run().ok());
    std::size_t brute = 0;
    float best = 1e9f;
    for (std::size_t e = 0; e < session.examples.size(); ++e) {
      const float d = glm::length(test::site_of(session.examples[e].pose) - t);
      if (d < best) best = d, brute = e;
    }
    EXPECT_NEAR(outcome.hand_error_m, best, 1e-6f);
    EXPECT_EQ(chosen, brute);
    const auto f = session.examples[chosen].pose.view().floats();
    EXPECT_TRUE(std::equal(f.begin(), f.end(), pose.view().data));
    EXPECT_FALSE(outcome.clamped());
  }
  ReachOutcome outcome;
  const NearestExampleJob outside{&*index, Vec3(5.0f, 1.2f, 0.3f), pose.view(), nullptr, &outcome};
  ASSERT_TRUE(outside.Run().ok());
  EXPECT_EQ(outcome.outside_mask, 1u);
  EXPECT_FALSE((NearestExampleJob{&*index, Vec3(NAN), pose.view(), nullptr, nullptr}.Run().ok()));
}

}  // namespace
}  // namespace interpose::reach
