// Capture gait grids from synthetic takes (no ../shared needed): build,
// skeleton checks, rejected takes, and the plausibility of synthesis at
// intermediate values.
#include "interpose/capture/capture_gait.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "capture_checks.h"
#include "interpose/motion/tracker_figure.h"
#include "synthetic_takes.h"

namespace {

using namespace interpose;
using capture::testing::expect_plausible_midpoint;
using capture::testing::synthetic_take;

std::vector<capture::CaptureClip> speed_takes() {
  return {synthetic_take("slow", {0.0, 0.0, 0.8, 5.0, 1}), synthetic_take("normal", {0.0, 0.0, 1.0, 5.0, 2}),
          synthetic_take("brisk", {0.0, 0.0, 1.3, 5.0, 3})};
}

TEST(CaptureGait, SpeedGridFromSyntheticTakesIsPlausibleBetweenTakes) {
  const auto takes = speed_takes();
  std::string error;
  capture::CaptureGaitReport report;
  const auto db = capture::build_speed_gait(takes, {}, &report, &error);
  ASSERT_TRUE(db) << error;
  ASSERT_EQ(db->grids().size(), 1u);
  EXPECT_EQ(db->grids()[0].name, "walk_speed");
  EXPECT_EQ(db->grids()[0].parameter_names[0], "speed_m_s");
  EXPECT_EQ(db->grids()[0].kind, motion::MotionKind::kCycle);
  ASSERT_EQ(report.clips.size(), 3u);
  // Parameters are the estimates, ordered as the takes' speeds; durations fall with speed.
  EXPECT_LT(report.clips[0].parameter, report.clips[1].parameter);
  EXPECT_LT(report.clips[1].parameter, report.clips[2].parameter);
  EXPECT_GT(report.clips[0].cycle_duration_s, report.clips[1].cycle_duration_s);
  EXPECT_GT(report.clips[1].cycle_duration_s, report.clips[2].cycle_duration_s);
  for (const auto& c : report.clips) {
    EXPECT_NEAR(c.step_length_m, motions::walker_gait(0.0).step_length_m, 0.03) << c.file;
    EXPECT_LT(c.seam_position_after_m, 1e-4) << c.file;
  }
  expect_plausible_midpoint(*db, report, takes, 0, 1);
  expect_plausible_midpoint(*db, report, takes, 1, 2);
}

TEST(CaptureGait, TurnGridAlignsHeadingsAndKeepsTheTurnSign) {
  const std::vector<capture::CaptureClip> takes = {synthetic_take("right", {0.0, -30.0, 1.0, 5.0, 1}),
                                                   synthetic_take("straight", {0.0, 0.0, 1.0, 5.0, 2}),
                                                   synthetic_take("left", {0.0, 30.0, 1.0, 5.0, 3})};
  std::string error;
  capture::CaptureGaitReport report;
  const auto db = capture::build_turn_gait(takes, {}, &report, &error);
  ASSERT_TRUE(db) << error;
  EXPECT_LT(report.clips[0].parameter, -20.0f);
  EXPECT_NEAR(report.clips[1].parameter, 0.0f, 2.0f);
  EXPECT_GT(report.clips[2].parameter, 20.0f);
  // Per-cycle rotations with the turn's sign; playback turns at the take's rate.
  const auto& g = db->grids()[0];
  ASSERT_EQ(g.cycle_rotations.size(), g.grid.node_count());
  const auto yaw = [](const motion::Quat& q) { return 2.0 * std::atan2(q.y, q.w) * 180.0 / std::numbers::pi; };
  EXPECT_LT(yaw(g.cycle_rotations.front()), -10.0);
  EXPECT_GT(yaw(g.cycle_rotations.back()), 10.0);
  for (std::size_t i : {0u, 2u}) {
    const float p = report.clips[i].parameter;
    const auto played = capture::play_gait(*db, p, p, 4.0, 60.0, &error);
    ASSERT_TRUE(played) << error;
    auto replay = capture::make_capture("replay", db->skeleton(), *played, takes[0].feet, &error);
    ASSERT_TRUE(replay) << error;
    const capture::ClipAnalysis a = capture::analyze_clip(*replay);
    ASSERT_FALSE(a.rejected) << a.reject_reason;
    EXPECT_NEAR(a.turn_rate_deg_s, p, 0.15 * std::abs(p)) << report.clips[i].file;
  }
  // Straightened instead: straight cycles, the turn removed.
  capture::CaptureGaitOptions straighten;
  straighten.straighten_turns = true;
  capture::CaptureGaitReport straight_report;
  const auto straight = capture::build_turn_gait(takes, straighten, &straight_report, &error);
  ASSERT_TRUE(straight) << error;
  EXPECT_NEAR(straight_report.clips[0].straightened_deg_s, report.clips[0].parameter, 1e-3);
  for (std::size_t node = 0; node < straight->grids()[0].grid.node_count(); ++node) {
    const motion::Vec3 d = straight->grids()[0].cycle_displacements[node];
    EXPECT_NEAR(d.x, 0.0f, 0.02f * d.z) << "node " << node;
  }
  expect_plausible_midpoint(*db, report, takes, 0, 1);
  expect_plausible_midpoint(*db, report, takes, 1, 2);
}

TEST(CaptureGait, SlopeGridFromSyntheticTakes) {
  const std::vector<capture::CaptureClip> takes = {synthetic_take("level", {0.0, 0.0, 1.0, 5.0, 1}),
                                                   synthetic_take("up7", {7.0, 0.0, 1.0, 5.0, 2}),
                                                   synthetic_take("up13", {13.0, 0.0, 1.0, 5.0, 3})};
  std::string error;
  capture::CaptureGaitReport report;
  const auto db = capture::build_slope_gait(takes, {}, &report, &error);
  ASSERT_TRUE(db) << error;
  EXPECT_NEAR(report.clips[1].parameter, 7.0f, 1.0f);
  EXPECT_NEAR(report.clips[2].parameter, 13.0f, 1.0f);
  // The displacement climbs with the slope.
  const auto& g = db->grids()[0];
  EXPECT_LT(g.cycle_displacements.front().y, g.cycle_displacements.back().y);
  EXPECT_GT(g.cycle_displacements.back().y, 0.1f);
  expect_plausible_midpoint(*db, report, takes, 0, 1);
}

// Labels are measured on the cut cycles: the grid played at a take's label
// re-analyses to that label, for every family.
TEST(CaptureGait, PlayedAtALabelTheGridReanalysesToTheLabel) {
  const std::vector<capture::CaptureClip> slopes = {synthetic_take("level", {0.0, 0.0, 1.0, 5.0, 1}),
                                                    synthetic_take("up7", {7.0, 0.0, 1.0, 5.0, 2}),
                                                    synthetic_take("up13", {13.0, 0.0, 1.0, 5.0, 3})};
  const std::vector<capture::CaptureClip> turns = {synthetic_take("right", {0.0, -30.0, 1.0, 5.0, 1}),
                                                   synthetic_take("straight", {0.0, 0.0, 1.0, 5.0, 2}),
                                                   synthetic_take("left", {0.0, 30.0, 1.0, 5.0, 3})};
  struct Case {
    capture::GaitFamily family;
    const std::vector<capture::CaptureClip>* takes;
    double tolerance;
  };
  const auto speeds = speed_takes();
  for (const Case& c : {Case{capture::GaitFamily::kSlope, &slopes, 0.1}, Case{capture::GaitFamily::kTurn, &turns, 1.0},
                        Case{capture::GaitFamily::kSpeed, &speeds, 0.01}}) {
    SCOPED_TRACE(capture::gait_family_name(c.family));
    std::string error;
    capture::CaptureGaitReport report;
    const auto db = capture::build_capture_gait(c.family, *c.takes, {}, &report, &error);
    ASSERT_TRUE(db) << error;
    const auto errors = capture::testing::reanalysis_errors(*db, report, *c.takes);
    ASSERT_EQ(errors.size(), c.takes->size());
    for (std::size_t i = 0; i < errors.size(); ++i) EXPECT_LE(errors[i], c.tolerance) << report.clips[i].file;
  }
}

// A take that climbs only mid-way (a hill over 35-70 % of its travel, level
// before and after, like the CMU 74 ramps after standing): its whole-take
// slope averages the level parts in, the cycle the builder cuts mid-take
// climbs the hill. The label is the cycle's, and the grid played at it
// re-analyses to the label, not to the take's estimate.
TEST(CaptureGait, SlopeLabelsComeFromTheCutCycleNotTheWholeTake) {
  std::vector<capture::CaptureClip> takes = {synthetic_take("level", {0.0, 0.0, 1.0, 5.0, 1}),
                                             synthetic_take("up13", {13.0, 0.0, 1.0, 5.0, 3})};
  motions::Clip hill = capture::testing::synthetic_take_clip({0.0, 0.0, 1.0, 5.0, 2});
  capture::testing::raise_hill(hill, 0.35, 0.70, 10.0);
  hill.name = "hill";
  std::string error;
  auto hill_take = capture::make_capture("hill", motion::tracker_figure(), hill, {}, &error);
  ASSERT_TRUE(hill_take) << error;
  takes.insert(takes.begin() + 1, std::move(*hill_take));
  capture::CaptureGaitReport report;
  const auto db = capture::build_slope_gait(takes, {}, &report, &error);
  ASSERT_TRUE(db) << error;
  const capture::CaptureClipReport& h = report.clips[1];
  std::printf("hill take: whole-take slope %.2f deg, cut cycle %.2f deg\n", h.take_parameter, h.parameter);
  EXPECT_NEAR(h.parameter, 10.0f, 1.0f) << "the cycle is cut on the hill";
  EXPECT_LT(h.take_parameter, h.parameter - 2.0f) << "the whole take averages the level parts in";
  const auto errors = capture::testing::reanalysis_errors(*db, report, takes);
  ASSERT_EQ(errors.size(), takes.size());
  for (std::size_t i = 0; i < errors.size(); ++i) EXPECT_LE(errors[i], 0.2) << report.clips[i].file;
}

TEST(CaptureGait, RejectsMismatchedSkeletonsRejectedTakesAndEqualParameters) {
  std::string error;
  auto takes = speed_takes();
  // Rename one joint of the second take: no longer the same skeleton.
  {
    std::vector<motion::SegmentDef> segments(takes[1].skeleton.segments().begin(), takes[1].skeleton.segments().end());
    segments[2].name = "renamed_joint";
    std::vector<motion::SiteDef> sites(takes[1].skeleton.sites().begin(), takes[1].skeleton.sites().end());
    auto renamed = motion::Skeleton::Create(segments, sites, &error);
    ASSERT_TRUE(renamed) << error;
    auto bad = takes;
    bad[1].skeleton = *renamed;
    EXPECT_FALSE(capture::build_speed_gait(bad, {}, nullptr, &error));
    EXPECT_NE(error.find("normal"), std::string::npos) << error;
    EXPECT_NE(error.find("share a skeleton"), std::string::npos) << error;
  }
  // A longer bone than the first take's.
  {
    std::vector<motion::SegmentDef> segments(takes[2].skeleton.segments().begin(), takes[2].skeleton.segments().end());
    segments[1].attach.y += 0.05f;
    std::vector<motion::SiteDef> sites(takes[2].skeleton.sites().begin(), takes[2].skeleton.sites().end());
    auto longer = motion::Skeleton::Create(segments, sites, &error);
    ASSERT_TRUE(longer) << error;
    auto bad = takes;
    bad[2].skeleton = *longer;
    EXPECT_FALSE(capture::build_speed_gait(bad, {}, nullptr, &error));
    EXPECT_NE(error.find("brisk"), std::string::npos) << error;
    EXPECT_NE(error.find("rest translation"), std::string::npos) << error;
  }
  // A take with a jump inside is rejected by name, never used.
  {
    auto bad = takes;
    for (std::size_t f = 150; f < bad[0].clip.frame_count(); ++f)
      for (std::size_t s = 0; s < bad[0].clip.segment_count; ++s)
        bad[0].clip.frame(f).set_position(s, bad[0].clip.frame(f).position(s) + motion::Vec3(1.0f, 0.0f, 0.0f));
    EXPECT_FALSE(capture::build_speed_gait(bad, {}, nullptr, &error));
    EXPECT_NE(error.find("rejected take: slow: frame 150"), std::string::npos) << error;
  }
  // The same take twice: equal estimates.
  {
    const std::vector<capture::CaptureClip> twice = {takes[0], takes[0]};
    EXPECT_FALSE(capture::build_speed_gait(twice, {}, nullptr, &error));
    EXPECT_NE(error.find("same estimated"), std::string::npos) << error;
  }
  EXPECT_FALSE(capture::build_speed_gait(std::span(takes).first(1), {}, nullptr, &error));
  EXPECT_NE(error.find("at least 2"), std::string::npos) << error;
}

TEST(CaptureGait, FamilyNamesParseBack) {
  for (auto f : {capture::GaitFamily::kSpeed, capture::GaitFamily::kTurn, capture::GaitFamily::kSlope})
    EXPECT_EQ(capture::parse_gait_family(capture::gait_family_name(f)), f);
  EXPECT_FALSE(capture::parse_gait_family("height"));
}

}  // namespace

namespace {

TEST(CaptureGait, TurnHeadingStraightensAndRestoresATurningWalk) {
  using namespace interpose;
  const auto turning = capture::testing::synthetic_take("turn", {0.0, 35.0, 1.0, 5.0, 6});
  const capture::ClipAnalysis before = capture::analyze_clip(turning);
  ASSERT_FALSE(before.rejected) << before.reject_reason;
  capture::CaptureClip straight = turning;
  const double rate = before.turn_rate_deg_s * std::numbers::pi / 180.0;
  capture::turn_heading(straight.clip, -rate, 0.0);
  const capture::ClipAnalysis after = capture::analyze_clip(straight);
  ASSERT_FALSE(after.rejected) << after.reject_reason;
  EXPECT_NEAR(after.turn_rate_deg_s, 0.0, 1.5);
  EXPECT_NEAR(after.speed_m_s, before.speed_m_s, 0.02 * before.speed_m_s);
  capture::turn_heading(straight.clip, rate, 0.0);
  double worst = 0.0;
  for (std::size_t f = 0; f < turning.clip.frame_count(); ++f)
    for (std::size_t s = 0; s < turning.clip.segment_count; ++s)
      worst = std::max<double>(worst, glm::length(straight.clip.frame(f).position(s) - turning.clip.frame(f).position(s)));
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
