#include <gtest/gtest.h>

#include <cmath>

#include "interpose_test_helpers.h"
#include "reach_fixture.h"

namespace interpose::reach {
namespace {

using motion::tracker::kChest;
using motion::tracker::kLeftLowerArm;
using motion::tracker::kLeftLowerLeg;
using motion::tracker::kRightLowerLeg;
using testing::VecNear;

TEST(SyntheticActor, SessionHasFourPlanesOfNineLinesAndAboutHundredSamplesPerPlane) {
  const ReachExamples& s = test::default_session();
  ASSERT_EQ(s.planes.size(), 4u);
  std::size_t total = 0;
  for (const auto& plane : s.planes) {
    ASSERT_EQ(plane.size(), 9u);
    std::size_t samples = 0;
    for (const auto& line : plane) samples += line.size();
    EXPECT_EQ(samples, 100u);
    total += samples;
  }
  EXPECT_EQ(total, s.examples.size());
  EXPECT_EQ(s.site, "right_hand");
}

TEST(SyntheticActor, SameSeedSameSessionBitForBitOtherSeedDiffers) {
  const ReachExamples a = capture_reach_session();
  const ReachExamples b = capture_reach_session();
  ActorOptions other;
  other.seed = 2;
  const ReachExamples c = capture_reach_session(other);
  ASSERT_EQ(a.examples.size(), b.examples.size());
  bool any_difference = false;
  for (std::size_t e = 0; e < a.examples.size(); ++e) {
    const auto fa = a.examples[e].pose.view().floats(), fb = b.examples[e].pose.view().floats();
    ASSERT_TRUE(std::equal(fa.begin(), fa.end(), fb.begin())) << "example " << e;
    const auto fc = c.examples[e].pose.view().floats();
    any_difference |= !std::equal(fa.begin(), fa.end(), fc.begin());
  }
  EXPECT_TRUE(any_difference);
}

TEST(SyntheticActor, PosePlacesHandOnTargetWithExactLimbsAndPlantedFeet) {
  const motion::Skeleton& skeleton = motion::tracker_figure();
  for (const Vec3 target : {Vec3(-0.2f, 1.2f, 0.3f), Vec3(-0.48f, 0.85f, 0.48f), Vec3(0.02f, 1.6f, 0.25f),
                            Vec3(-0.45f, 1.6f, 0.26f)}) {
    const motion::Pose pose = reach_pose(target);
    EXPECT_EQ(motion::validate_pose(pose), nullptr);
    EXPECT_TRUE(VecNear(test::site_of(pose), target, 1e-5f)) << "target " << target.x << " " << target.y << " " << target.z;
    EXPECT_LE(max_relative_limb_length_error(skeleton, pose), 1e-5f);
    EXPECT_NEAR(test::site_of(pose, "left_foot").y, 0.05f, 1e-4f);
    EXPECT_NEAR(test::site_of(pose, "right_foot").y, 0.05f, 1e-4f);
  }
}

TEST(SyntheticActor, ExampleParameterIsForwardKinematicsAndLinesCarryCaptureImperfections) {
  const ReachExamples& s = test::default_session();
  float max_step_ratio = 0.0f;
  float max_bow = 0.0f;
  for (std::size_t k = 0; k < s.planes.size(); ++k)
    for (std::size_t j = 0; j < s.planes[k].size(); ++j) {
      const auto& line = s.planes[k][j];
      std::vector<Vec3> hands;
      for (auto e : line) hands.push_back(test::site_of(s.examples[e].pose));
      // Boustrophedon: even lines run +x, odd lines -x.
      EXPECT_EQ(hands.back().x > hands.front().x, j % 2 == 0) << "plane " << k << " line " << j;
      float min_step = 1e9f, max_step = 0.0f;
      for (std::size_t i = 1; i < hands.size(); ++i) {
        const float step = std::fabs(hands[i].x - hands[i - 1].x);
        min_step = std::min(min_step, step), max_step = std::max(max_step, step);
      }
      max_step_ratio = std::max(max_step_ratio, max_step / min_step);
      // Deviation from the straight chord in y.
      for (const Vec3& h : hands) {
        const float u = (h.x - hands.front().x) / (hands.back().x - hands.front().x);
        max_bow = std::max(max_bow, std::fabs(h.y - (hands.front().y + u * (hands.back().y - hands.front().y))));
      }
    }
  EXPECT_GT(max_step_ratio, 1.3f) << "spacing along lines should be uneven";
  EXPECT_GT(max_bow, 0.003f) << "lines should not be straight";
  EXPECT_LT(max_bow, 0.05f);
}

TEST(SyntheticActor, PostureBendsKneesAndBackForLowTargetsLeansToFarOnesAndMovesTheOtherArm) {
  const motion::Pose high = reach_pose(Vec3(-0.2f, 1.5f, 0.26f));
  const motion::Pose low = reach_pose(Vec3(-0.2f, 0.86f, 0.26f));
  const motion::Pose near_pose = reach_pose(Vec3(-0.2f, 1.2f, 0.24f));
  const motion::Pose far_pose = reach_pose(Vec3(-0.2f, 1.2f, 0.50f));
  EXPECT_GT(test::knee_angle(low, kLeftLowerLeg), test::knee_angle(high, kLeftLowerLeg) + 0.3f);
  EXPECT_GT(test::knee_angle(low, kRightLowerLeg), test::knee_angle(high, kRightLowerLeg) + 0.3f);
  EXPECT_GT(test::chest_forward_tilt(low), test::chest_forward_tilt(high) + 0.2f);
  EXPECT_GT(test::chest_forward_tilt(far_pose), test::chest_forward_tilt(near_pose) + 0.1f);
  // Counter-motion: the left hand swings back (relative to the chest) as the right reaches far.
  const auto left_hand_back = [](const motion::Pose& p) {
    return (glm::conjugate(p.orientation(kChest)) * (test::site_of(p, "left_hand") - p.position(kChest))).z;
  };
  EXPECT_LT(left_hand_back(far_pose), left_hand_back(near_pose) - 0.02f);
  EXPECT_GT(reach_effort(Vec3(-0.45f, 0.86f, 0.50f)), reach_effort(Vec3(-0.2f, 1.3f, 0.26f)));
  (void)kLeftLowerArm;
}

}  // namespace
}  // namespace interpose::reach
