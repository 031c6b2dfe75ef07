// Clip analysis on synthetic takes with known speed, turn rate and slope, and
// messy-clip detection on injected faults (no ../shared needed).
#include "interpose/capture/capture_clip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "interpose/motion/tracker_figure.h"
#include "synthetic_takes.h"

namespace {

using namespace interpose;
using capture::testing::synthetic_take;
using capture::testing::synthetic_take_clip;
using capture::testing::TakeSpec;
using capture::testing::walker_speed;

bool has_issue(const capture::ClipAnalysis& a, capture::IssueKind kind) {
  for (const capture::ClipIssue& i : a.issues)
    if (i.kind == kind) return true;
  return false;
}

TEST(CaptureFeet, FindsEachRigsFeetAndHonoursOverrides) {
  auto skeleton_with = [](std::vector<std::string> names) {
    std::vector<motion::SegmentDef> segments;
    for (std::size_t i = 0; i < names.size(); ++i)
      segments.push_back({names[i], i == 0 ? -1 : 0, motion::LinkKind::kRigid, motion::Vec3(0.1f * i, 0, 0)});
    std::string error;
    auto s = motion::Skeleton::Create(std::move(segments), {}, &error);
    EXPECT_TRUE(s) << error;
    return std::move(*s);
  };
  std::string error;
  const struct {
    std::vector<std::string> names;
    std::string left, right;
  } rigs[] = {
      {{"Hips", "LeftUpLeg", "LeftFoot", "RightUpLeg", "RightFoot"}, "LeftFoot", "RightFoot"},
      {{"hip", "lThigh", "lFoot", "rThigh", "rFoot"}, "lFoot", "rFoot"},
      {{"CC_Base_Hip", "CC_Base_L_Foot", "CC_Base_R_Foot"}, "CC_Base_L_Foot", "CC_Base_R_Foot"},
      {{"Hips", "Foot_L", "Foot_R"}, "Foot_L", "Foot_R"},
      {{"Hips", "LeftAnkle", "RightAnkle"}, "LeftAnkle", "RightAnkle"},
      {{"pelvis", "foot.l_x", "foot.r_x", "l_ankle_bone", "r_ankle_bone"}, "l_ankle_bone", "r_ankle_bone"},
  };
  for (const auto& rig : rigs) {
    const auto feet = capture::find_feet(skeleton_with(rig.names), {}, &error);
    ASSERT_TRUE(feet) << error;
    EXPECT_EQ(feet->left, rig.left);
    EXPECT_EQ(feet->right, rig.right);
  }
  const auto tracker = capture::find_feet(motion::tracker_figure(), {}, &error);
  ASSERT_TRUE(tracker) << error;
  EXPECT_EQ(tracker->left, "left_foot");
  const auto given = capture::find_feet(motion::tracker_figure(), {"left_lower_leg", "right_lower_leg"}, &error);
  ASSERT_TRUE(given) << error;
  EXPECT_EQ(given->right, "right_lower_leg");
  EXPECT_FALSE(capture::find_feet(motion::tracker_figure(), {"left_toe", ""}, &error));
  EXPECT_NE(error.find("left_toe"), std::string::npos) << error;
  EXPECT_FALSE(capture::find_feet(skeleton_with({"a", "b", "c"}), {}, &error));
  EXPECT_NE(error.find("left foot"), std::string::npos) << error;
}

TEST(CaptureReroot, DropsPlaceholdersAboveTheBodyRoot) {
  // The tracker figure under a single-child placeholder (as iClone's RL_BoneRoot).
  const motion::Skeleton& figure = motion::tracker_figure();
  std::vector<motion::SegmentDef> segments{{"placeholder", -1, motion::LinkKind::kRigid, motion::Vec3(0.0f)}};
  for (const motion::SegmentDef& s : figure.segments()) {
    motion::SegmentDef d = s;
    d.parent += 1;
    segments.push_back(d);
  }
  std::vector<motion::SiteDef> sites;
  for (const motion::SiteDef& s : figure.sites()) sites.push_back({s.name, s.segment + 1, s.offset});
  std::string error;
  const auto wrapped = motion::Skeleton::Create(segments, sites, &error);
  ASSERT_TRUE(wrapped) << error;
  const motions::Clip walk = synthetic_take_clip({});
  motions::Clip clip;
  clip.name = "wrapped";
  clip.segment_count = wrapped->segment_count();
  clip.frame_rate_hz = walk.frame_rate_hz;
  for (std::size_t f = 0; f < walk.frame_count(); ++f) {
    const motion::PoseView p = clip.append_frame();
    for (std::size_t s = 0; s < walk.segment_count; ++s) {
      p.set_position(s + 1, walk.frame(f).position(s));
      p.set_orientation(s + 1, walk.frame(f).orientation(s));
    }
  }
  const auto take = capture::make_capture("wrapped", *wrapped, clip, {}, &error);
  ASSERT_TRUE(take) << error;
  EXPECT_EQ(take->skeleton, figure);
  ASSERT_EQ(take->dropped_segments.size(), 1u);
  EXPECT_EQ(take->dropped_segments[0], "placeholder");
  ASSERT_EQ(take->clip.frame_count(), walk.frame_count());
  EXPECT_EQ(take->clip.frame(17).position(3), walk.frame(17).position(3));
  EXPECT_FALSE(capture::reroot("x", *wrapped, clip, 99, &error));
}

TEST(CaptureAnalysis, EstimatesSpeedOfStraightAndSpedUpWalks) {
  for (double scale : {0.8, 1.0, 1.5}) {
    const auto take = synthetic_take("walk", {0.0, 0.0, scale, 5.0, 2});
    const capture::ClipAnalysis a = capture::analyze_clip(take);
    ASSERT_FALSE(a.rejected) << a.reject_reason;
    const double speed = walker_speed(0.0) * scale;
    EXPECT_NEAR(a.speed_m_s, speed, 0.03 * speed) << "time scale " << scale;
    EXPECT_NEAR(a.cycle_duration_s, motions::walker_gait(0.0).cycle_seconds / scale, 0.03) << "time scale " << scale;
    EXPECT_NEAR(a.step_length_m, motions::walker_gait(0.0).step_length_m, 0.03);
    EXPECT_NEAR(a.turn_rate_deg_s, 0.0, 1.0);
    EXPECT_NEAR(a.slope_deg, 0.0, 0.5);
    EXPECT_GE(a.cycles, 3u);
  }
}

TEST(CaptureAnalysis, EstimatesSlopeUpAndDown) {
  for (double slope : {-12.0, -5.0, 7.5, 15.0}) {
    const auto take = synthetic_take("slope", {slope, 0.0, 1.0, 5.0, 3});
    const capture::ClipAnalysis a = capture::analyze_clip(take);
    ASSERT_FALSE(a.rejected) << a.reject_reason;
    EXPECT_NEAR(a.slope_deg, slope, 1.0) << "slope " << slope;
    EXPECT_NEAR(a.root_slope_deg, slope, 1.5) << "slope " << slope;
    // Horizontal speed: the walker's step is measured along the ground.
    const double horizontal = walker_speed(slope) * std::cos(slope * std::numbers::pi / 180.0);
    EXPECT_NEAR(a.speed_m_s, horizontal, 0.05 * horizontal) << "slope " << slope;
  }
}

TEST(CaptureAnalysis, EstimatesTurnRateAndItsSign) {
  for (double turn : {-40.0, -15.0, 20.0, 45.0}) {
    const auto take = synthetic_take("turn", {0.0, turn, 1.0, 5.0, 4});
    const capture::ClipAnalysis a = capture::analyze_clip(take);
    ASSERT_FALSE(a.rejected) << a.reject_reason;
    EXPECT_NEAR(a.turn_rate_deg_s, turn, 0.1 * std::abs(turn)) << "turn " << turn;
    EXPECT_NEAR(a.slope_deg, 0.0, 0.5);
  }
}

TEST(CaptureAnalysis, TrimsAnInjectedFrameZeroRootJumpAndReportsIt) {
  auto take = synthetic_take("jumpy.bvh", {});
  const capture::ClipAnalysis clean = capture::analyze_clip(take);
  ASSERT_FALSE(clean.rejected);
  EXPECT_FALSE(has_issue(clean, capture::IssueKind::kRootJump));
  // Frame 0 teleported 2.1 m away (as the iClone 007_04 conversion).
  const motion::PoseView f0 = take.clip.frame(0);
  for (std::size_t s = 0; s < take.clip.segment_count; ++s) f0.set_position(s, f0.position(s) + motion::Vec3(2.1f, 0.0f, -0.3f));
  const capture::ClipAnalysis a = capture::analyze_clip(take);
  ASSERT_FALSE(a.rejected) << a.reject_reason;
  ASSERT_TRUE(has_issue(a, capture::IssueKind::kRootJump));
  const capture::ClipIssue& issue = a.issues.front();
  EXPECT_EQ(issue.kind, capture::IssueKind::kRootJump);
  EXPECT_TRUE(issue.trimmed);
  EXPECT_NE(issue.message.find("jumpy.bvh"), std::string::npos) << issue.message;
  EXPECT_NE(issue.message.find("frames 0..0 trimmed"), std::string::npos) << issue.message;
  EXPECT_GE(a.first_frame, 1u);
  EXPECT_NEAR(a.speed_m_s, clean.speed_m_s, 0.02 * clean.speed_m_s);
}

TEST(CaptureAnalysis, RejectsAJumpInsideTheTakeNamingTheFrame) {
  auto take = synthetic_take("mid_jump.bvh", {});
  for (std::size_t f = 120; f < take.clip.frame_count(); ++f)
    for (std::size_t s = 0; s < take.clip.segment_count; ++s)
      take.clip.frame(f).set_position(s, take.clip.frame(f).position(s) + motion::Vec3(0.0f, 0.0f, 1.5f));
  const capture::ClipAnalysis a = capture::analyze_clip(take);
  EXPECT_TRUE(a.rejected);
  EXPECT_NE(a.reject_reason.find("mid_jump.bvh: frame 120"), std::string::npos) << a.reject_reason;
  EXPECT_EQ(a.frames_used(), 0u);
}

TEST(CaptureAnalysis, TrimsNonFiniteEndFramesAndRejectsThemInside) {
  auto take = synthetic_take("nan.bvh", {});
  const std::size_t last = take.clip.frame_count() - 1;
  take.clip.frame(last).set_position(2, motion::Vec3(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f));
  const capture::ClipAnalysis a = capture::analyze_clip(take);
  ASSERT_FALSE(a.rejected) << a.reject_reason;
  ASSERT_TRUE(has_issue(a, capture::IssueKind::kInvalidPose));
  EXPECT_LT(a.last_frame, last);
  take.clip.frame(100).set_position(1, motion::Vec3(0.0f, std::numeric_limits<float>::infinity(), 0.0f));
  const capture::ClipAnalysis b = capture::analyze_clip(take);
  EXPECT_TRUE(b.rejected);
  EXPECT_NE(b.reject_reason.find("nan.bvh: frame 100"), std::string::npos) << b.reject_reason;
}

TEST(CaptureAnalysis, SkipsStandingAtTheStartAndRejectsShortWalks) {
  // One second standing (the first pose held), then the walk.
  const auto walk = synthetic_take("stand_walk.bvh", {});
  capture::CaptureClip take = walk;
  take.clip.poses.clear();
  for (int i = 0; i < 60; ++i) {
    const motion::PoseView p = take.clip.append_frame();
    std::copy(walk.clip.frame(0).data, walk.clip.frame(0).data + walk.clip.floats_per_pose(), p.data);
  }
  take.clip.poses.insert(take.clip.poses.end(), walk.clip.poses.begin(), walk.clip.poses.end());
  const capture::ClipAnalysis a = capture::analyze_clip(take);
  ASSERT_FALSE(a.rejected) << a.reject_reason;
  EXPECT_GE(a.first_frame, 45u);
  EXPECT_LE(a.first_frame, 75u);
  ASSERT_TRUE(has_issue(a, capture::IssueKind::kStanding));
  EXPECT_NEAR(a.speed_m_s, walker_speed(0.0), 0.05 * walker_speed(0.0));

  auto brief = synthetic_take("brief.bvh", {});
  brief.clip.poses.resize(40 * brief.clip.floats_per_pose());  // 0.65 s
  const capture::ClipAnalysis b = capture::analyze_clip(brief);
  EXPECT_TRUE(b.rejected);
  EXPECT_NE(b.reject_reason.find("brief.bvh"), std::string::npos);
  EXPECT_NE(b.reject_reason.find("shorter than"), std::string::npos) << b.reject_reason;

  capture::CaptureClip still = walk;
  still.clip.poses.clear();
  for (int i = 0; i < 120; ++i) {
    const motion::PoseView p = still.clip.append_frame();
    std::copy(walk.clip.frame(0).data, walk.clip.frame(0).data + walk.clip.floats_per_pose(), p.data);
  }
  const capture::ClipAnalysis c = capture::analyze_clip(still);
  EXPECT_TRUE(c.rejected);
  EXPECT_NE(c.reject_reason.find("not a walk"), std::string::npos) << c.reject_reason;
}

}  // namespace
