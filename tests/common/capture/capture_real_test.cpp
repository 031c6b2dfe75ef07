// Gaits from the real capture in ../shared/mocap (skipped when absent): clip
// estimates against what the MANIFEST says of each take, messy-frame reports,
// and the three grids with plausibility at intermediate values. Each file is
// parsed once per test binary (static cache).
#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "capture_checks.h"
#include "interpose/capture/capture_gait.h"
#include "interpose_test_helpers.h"

namespace {

using namespace interpose;
using capture::testing::expect_plausible_midpoint;

#define REQUIRE_MOCAP()                                                                                  \
  do {                                                                                                   \
    if (!interpose::testing::shared_mocap_dir())                                                         \
      GTEST_SKIP() << "../shared/mocap (real motion capture) is absent; the synthetic capture tests "    \
                      "cover the same code";                                                             \
  } while (0)

const capture::CaptureClip& take(const std::string& file) {
  static std::map<std::string, std::unique_ptr<capture::CaptureClip>> cache;
  auto& slot = cache[file];
  if (!slot) {
    std::string error;
    auto loaded = capture::load_capture(*interpose::testing::shared_mocap_dir() / file, {}, &error);
    if (!loaded) throw std::runtime_error(error);
    slot = std::make_unique<capture::CaptureClip>(std::move(*loaded));
  }
  return *slot;
}

const capture::ClipAnalysis& analysis(const std::string& file) {
  static std::map<std::string, capture::ClipAnalysis> cache;
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, capture::analyze_clip(take(file))).first;
  return it->second;
}

std::vector<capture::CaptureClip> takes(std::initializer_list<const char*> files) {
  std::vector<capture::CaptureClip> out;
  for (const char* f : files) out.push_back(take(f));
  return out;
}

const char* kNormal = "cmu_007_01_walk_iclone.bvh";
const char* kSlow = "cmu_007_04_slow-walk_iclone.bvh";
const char* kBrisk = "cmu_007_12_brisk-walk_iclone.bvh";
const char* kStraight = "bandai2_walk_normal_001.bvh";
const char* kLeft = "bandai2_walk-turn-left_normal_001.bvh";
const char* kRight = "bandai2_walk-turn-right_normal_001.bvh";
const char* kLevel = "cmu_074_01_walk-level-stiff.bvh";
const char* kSlope1 = "cmu_074_14_walk-up-slope-1.bvh";
const char* kSlope2 = "cmu_074_16_walk-up-slope-2.bvh";
const char* kSlope3 = "cmu_074_18_walk-up-slope-3.bvh";

TEST(CaptureReal, FeetFoundPerRig) {
  REQUIRE_MOCAP();
  EXPECT_EQ(take(kSlow).feet.left, "CC_Base_L_Foot");
  EXPECT_EQ(take(kStraight).feet.right, "Foot_R");
  EXPECT_EQ(take(kLevel).feet.left, "lFoot");
  EXPECT_EQ(take("cmu_131_01_start-walk-stop.bvh").feet.left, "LeftAnkle");
}

TEST(CaptureReal, Cmu007SpeedsOrderedSlowNormalBrisk) {
  REQUIRE_MOCAP();
  for (const char* f : {kSlow, kNormal, kBrisk}) ASSERT_FALSE(analysis(f).rejected) << analysis(f).reject_reason;
  const double slow = analysis(kSlow).speed_m_s, normal = analysis(kNormal).speed_m_s, brisk = analysis(kBrisk).speed_m_s;
  EXPECT_LT(slow, normal);
  EXPECT_LT(normal, brisk);
  EXPECT_GT(slow, 0.5);
  EXPECT_LT(brisk, 3.0);
  // Faster walks have shorter cycles here.
  EXPECT_GT(analysis(kSlow).cycle_duration_s, analysis(kBrisk).cycle_duration_s);
  for (const char* f : {kSlow, kNormal, kBrisk}) EXPECT_NEAR(analysis(f).slope_deg, 0.0, 3.0) << f;
}

TEST(CaptureReal, Cmu007FrameZeroJumpsAreTrimmedAndReported) {
  REQUIRE_MOCAP();
  for (const char* f : {kSlow, kBrisk}) {
    const capture::ClipAnalysis& a = analysis(f);
    ASSERT_FALSE(a.rejected) << a.reject_reason;
    ASSERT_FALSE(a.issues.empty()) << f;
    const capture::ClipIssue& jump = a.issues.front();
    EXPECT_EQ(jump.kind, capture::IssueKind::kRootJump) << f;
    EXPECT_TRUE(jump.trimmed);
    EXPECT_NE(jump.message.find(f), std::string::npos) << jump.message;
    EXPECT_NE(jump.message.find("between frames 0 and 1"), std::string::npos) << jump.message;
    EXPECT_GE(a.first_frame, 1u);
  }
  for (const capture::ClipIssue& i : analysis(kNormal).issues) EXPECT_NE(i.kind, capture::IssueKind::kRootJump) << i.message;
  // 007_01 carries an extra RL_BoneRoot; re-rooted it is the 007_04 rig.
  ASSERT_EQ(take(kNormal).dropped_segments.size(), 1u);
  EXPECT_EQ(take(kNormal).dropped_segments[0], "RL_BoneRoot");
  EXPECT_EQ(take(kNormal).skeleton.segment_count(), take(kSlow).skeleton.segment_count());
}

TEST(CaptureReal, BandaiTurnSigns) {
  REQUIRE_MOCAP();
  EXPECT_GT(analysis(kLeft).turn_rate_deg_s, 20.0);
  EXPECT_LT(analysis(kRight).turn_rate_deg_s, -20.0);
  EXPECT_NEAR(analysis(kStraight).turn_rate_deg_s, 0.0, 5.0);
  for (const char* f : {kStraight, kLeft, kRight}) {
    EXPECT_NEAR(analysis(f).slope_deg, 0.0, 2.0) << f;
    EXPECT_GT(analysis(f).speed_m_s, 0.7) << f;
    EXPECT_LT(analysis(f).speed_m_s, 1.6) << f;
  }
}

TEST(CaptureReal, Cmu74SlopesOrderedNearTheManifestFigures) {
  REQUIRE_MOCAP();
  const double level = analysis(kLevel).slope_deg, s1 = analysis(kSlope1).slope_deg;
  const double s2 = analysis(kSlope2).slope_deg, s3 = analysis(kSlope3).slope_deg;
  EXPECT_LT(level, s1);
  EXPECT_LT(s1, s2);
  EXPECT_LT(s2, s3);
  // MANIFEST (from the root alone): ~0, 7, 10, 13 degrees.
  EXPECT_NEAR(level, 0.0, 2.0);
  EXPECT_NEAR(s1, 7.0, 3.0);
  EXPECT_NEAR(s2, 10.0, 3.0);
  EXPECT_NEAR(s3, 13.0, 3.0);
  EXPECT_NEAR(analysis(kSlope1).root_slope_deg, 7.0, 2.0);
  EXPECT_NEAR(analysis(kSlope3).root_slope_deg, 13.0, 2.0);
  // Standing at the start (~1.2-1.3 s at 120 fps) is not part of the walk.
  // The first frames swing the right arm out of the first pose faster than
  // any limb moves in the walk: reported and trimmed, never used.
  for (const char* f : {kSlope1, kSlope2, kSlope3}) {
    EXPECT_GT(analysis(f).first_frame, 90u) << f;
    bool standing = false, arm = false;
    for (const capture::ClipIssue& i : analysis(f).issues) {
      standing |= i.kind == capture::IssueKind::kStanding && i.trimmed;
      arm |= i.kind == capture::IssueKind::kSegmentJump && i.trimmed && i.frame < 5;
    }
    EXPECT_TRUE(standing) << f;
    EXPECT_TRUE(arm) << f;
  }
  EXPECT_GE(analysis(kLevel).first_frame, 4u);
}

TEST(CaptureReal, Cmu131StartWalkStopSectionIsTheWalk) {
  REQUIRE_MOCAP();
  const capture::ClipAnalysis& a = analysis("cmu_131_01_start-walk-stop.bvh");
  ASSERT_FALSE(a.rejected) << a.reject_reason;
  EXPECT_GT(a.first_frame, 60u);
  EXPECT_LT(a.last_frame, a.source_frames - 60);
  EXPECT_GT(a.speed_m_s, 0.4);
}

TEST(CaptureReal, SpeedGridFromCmu007) {
  REQUIRE_MOCAP();
  const auto t = takes({kSlow, kNormal, kBrisk});
  std::string error;
  capture::CaptureGaitReport report;
  const auto db = capture::build_speed_gait(t, {}, &report, &error);
  ASSERT_TRUE(db) << error;
  EXPECT_EQ(db->skeleton().segment_count(), 100u);
  ASSERT_FALSE(report.clips[0].trims.empty());  // the frame-0 jump, reported in the build too
  EXPECT_NE(report.clips[0].trims[0].find("jumps"), std::string::npos);
  expect_plausible_midpoint(*db, report, t, 0, 1);
  expect_plausible_midpoint(*db, report, t, 1, 2);
  for (double e : capture::testing::reanalysis_errors(*db, report, t)) EXPECT_LE(e, 0.02);
}

TEST(CaptureReal, TurnGridFromBandai) {
  REQUIRE_MOCAP();
  const auto t = takes({kRight, kStraight, kLeft});
  std::string error;
  capture::CaptureGaitReport report;
  const auto db = capture::build_turn_gait(t, {}, &report, &error);
  ASSERT_TRUE(db) << error;
  EXPECT_EQ(db->skeleton().segment_count(), 21u);  // joint_Root dropped
  expect_plausible_midpoint(*db, report, t, 0, 1);
  expect_plausible_midpoint(*db, report, t, 1, 2);
  for (double e : capture::testing::reanalysis_errors(*db, report, t)) EXPECT_LE(e, 2.0);
}

TEST(CaptureReal, SlopeGridFromCmu74) {
  REQUIRE_MOCAP();
  const auto t = takes({kLevel, kSlope1, kSlope2, kSlope3});
  std::string error;
  capture::CaptureGaitReport report;
  const auto db = capture::build_slope_gait(t, {}, &report, &error);
  ASSERT_TRUE(db) << error;
  const auto& g = db->grids()[0];
  EXPECT_LT(g.cycle_displacements.front().y, g.cycle_displacements.back().y);  // climbs more uphill
  expect_plausible_midpoint(*db, report, t, 0, 1);
  expect_plausible_midpoint(*db, report, t, 1, 2);
  expect_plausible_midpoint(*db, report, t, 2, 3);
  // Labels from the cut cycles: played at a label, the grid re-analyses to it.
  const auto errors = capture::testing::reanalysis_errors(*db, report, t);
  ASSERT_EQ(errors.size(), t.size());
  for (std::size_t i = 0; i < errors.size(); ++i) EXPECT_LE(errors[i], 0.5) << report.clips[i].file;
}

TEST(CaptureReal, MixedRigsAreRejected) {
  REQUIRE_MOCAP();
  const auto t = takes({kStraight, kSlope1});
  std::string error;
  EXPECT_FALSE(capture::build_slope_gait(t, {}, nullptr, &error));
  EXPECT_NE(error.find(kSlope1), std::string::npos) << error;
  EXPECT_NE(error.find("share a skeleton"), std::string::npos) << error;
}

}  // namespace
