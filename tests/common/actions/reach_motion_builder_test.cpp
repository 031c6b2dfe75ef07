// Reach-motion actor and grid builder (actions/reach_motion_builder.h).
#include "interpose/actions/reach_motion_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>

#include "actions_fixture.h"
#include "interpose/synthesis/motion_window.h"
#include "interpose_test_helpers.h"

namespace interpose::actions {
namespace {

using motion::Vec3;

bool same_pose(motion::PoseConstView a, motion::PoseConstView b) {
  return a.segment_count == b.segment_count &&
         std::memcmp(a.data, b.data, motion::pose_float_count(a.segment_count) * sizeof(float)) == 0;
}

std::vector<RecordedReach> default_session() {
  std::string error;
  auto s = record_reach_session({}, &error);
  EXPECT_TRUE(s) << error;
  return s ? std::move(*s) : std::vector<RecordedReach>{};
}

TEST(ReachMotionActor, ReachStartsAndEndsAtRestAndHitsTheGoalAtTheKeyInstant) {
  std::string error;
  const Vec3 goal(-0.2f, 1.2f, 0.35f);
  const ReachTiming timing = natural_timing(goal);
  auto r = record_reach(goal, timing, {}, 60.0, &error);
  ASSERT_TRUE(r) << error;
  const motion::Pose rest = rest_pose();
  EXPECT_TRUE(same_pose(r->clip.frame(0), rest));
  EXPECT_TRUE(same_pose(r->clip.frame(r->clip.frame_count() - 1), rest));
  EXPECT_LT(glm::length(r->key_hand - goal), 1e-5f);
  // Whole number of frames; the stretch to it changes the timing by less than a frame.
  const double natural = timing.reach_seconds + timing.hold_seconds + timing.return_seconds;
  EXPECT_NEAR(r->clip.duration(), natural, 0.5 / 60.0 + 1e-9);
  EXPECT_NEAR(r->timing.reach_seconds + r->timing.hold_seconds + r->timing.return_seconds, r->clip.duration(), 1e-9);
  // Ease-in: the hand barely moves in the first frame, much more mid-reach.
  const float first_step = glm::length(right_hand(r->clip.frame(1)) - right_hand(r->clip.frame(0)));
  const std::size_t mid = static_cast<std::size_t>(0.5 * r->timing.reach_seconds * 60.0);
  const float mid_step = glm::length(right_hand(r->clip.frame(mid + 1)) - right_hand(r->clip.frame(mid)));
  EXPECT_LT(first_step, 0.05f * mid_step);
  // Every frame obeys the skeleton; the figure stands on the floor and its
  // feet stay (nearly) planted: the ankles of rest and key pose coincide.
  const auto& skeleton = motion::tracker_figure();
  const auto foot = [&](motion::PoseConstView pose, const char* name) {
    const motion::SiteDef& s = skeleton.sites()[*skeleton.find_site(name)];
    return motion::transform_point(pose, static_cast<std::size_t>(s.segment), s.offset);
  };
  EXPECT_NEAR(foot(rest, "left_foot").y, 0.05f, 1e-5f);
  float slide = 0.0f;
  for (std::size_t f = 0; f < r->clip.frame_count(); ++f) {
    EXPECT_LT(reach::max_relative_limb_length_error(skeleton, r->clip.frame(f)), 1e-5f) << f;
    for (const char* name : {"left_foot", "right_foot"})
      slide = std::max(slide, glm::length(foot(r->clip.frame(f), name) - foot(rest, name)));
  }
  std::printf("largest foot displacement during the reach: %.1f mm\n", slide * 1e3f);
  EXPECT_LT(slide, 0.03f);
}

TEST(ReachMotionActor, FartherGoalsTakeLonger) {
  const Vec3 rest_hand = right_hand(rest_pose());
  const ReachTiming near = natural_timing(rest_hand + Vec3(0.0f, 0.1f, 0.15f));
  const ReachTiming far = natural_timing(rest_hand + Vec3(0.0f, 0.4f, 0.4f));
  EXPECT_GT(far.reach_seconds, near.reach_seconds + 0.1);
}

TEST(ReachMotionActor, RejectsBadInput) {
  std::string error;
  EXPECT_FALSE(record_reach(Vec3(NAN, 1.0f, 0.3f), {}, {}, 60.0, &error));
  EXPECT_NE(error.find("goal"), std::string::npos) << error;
  EXPECT_FALSE(record_reach(Vec3(0.0f, 1.0f, 0.3f), {0.0, 0.2, 0.5}, {}, 60.0, &error));
  EXPECT_FALSE(record_reach(Vec3(0.0f, 1.0f, 0.3f), {}, {}, 0.0, &error));
  EXPECT_NE(error.find("frame rate"), std::string::npos) << error;
}

TEST(ReachMotionActor, SessionHasOneReachPerNodeEachWithItsOwnTiming) {
  const auto session = default_session();
  ASSERT_EQ(session.size(), 18u);
  std::set<std::size_t> frame_counts;
  for (const auto& r : session) frame_counts.insert(r.clip.frame_count());
  EXPECT_GE(frame_counts.size(), 8u) << "reaches should have their own natural frame counts";
  std::string error;
  auto again = record_reach_session({}, &error);
  ASSERT_TRUE(again) << error;
  for (std::size_t i = 0; i < session.size(); ++i) EXPECT_EQ(session[i].clip.poses, (*again)[i].clip.poses) << i;
}

TEST(ReachMotionGridBuilder, UniformSampleCountIsTheLongestAndEndsAndDurationsArePreserved) {
  const auto session = default_session();
  ReachMotionBuildReport report;
  std::string error;
  const ReachMotionSessionOptions options;
  auto grid = build_reach_motion_grid(motion::tracker_figure(), session, options.axes, {}, &report, &error);
  ASSERT_TRUE(grid) << error;
  std::size_t longest = 0;
  for (const auto& r : session) longest = std::max(longest, r.clip.frame_count());
  EXPECT_EQ(grid->sample_count, longest);
  EXPECT_EQ(grid->kind, motion::MotionKind::kFinite);
  EXPECT_EQ(grid->parameter_site, "right_hand");
  ASSERT_EQ(grid->durations.size(), 18u);
  ASSERT_EQ(grid->key_times.size(), 18u);
  const std::size_t floats = motion::pose_float_count(motion::tracker::kSegmentCount);
  for (std::size_t i = 0; i < session.size(); ++i) {
    const motions::Clip& clip = session[i].clip;
    EXPECT_FLOAT_EQ(grid->durations[i], static_cast<float>(clip.duration())) << i;
    const float* first = grid->poses.data() + i * grid->sample_count * floats;
    const float* last = first + (grid->sample_count - 1) * floats;
    EXPECT_TRUE(same_pose({first, 6}, clip.frame(0))) << i;
    EXPECT_TRUE(same_pose({last, 6}, clip.frame(clip.frame_count() - 1))) << i;
    EXPECT_NEAR(grid->key_times[i], session[i].key_seconds / clip.duration(), 1e-6) << i;
    EXPECT_GT(grid->key_times[i], 0.2f);
    EXPECT_LT(grid->key_times[i], 0.8f);
  }
  EXPECT_LT(report.max_node_residual_m, 1e-4f);
  std::printf("reach-motion grid: %u samples, durations %.3f .. %.3f s, key times %.3f .. %.3f, max node residual %.2e m\n",
              grid->sample_count, *std::min_element(grid->durations.begin(), grid->durations.end()),
              *std::max_element(grid->durations.begin(), grid->durations.end()),
              *std::min_element(grid->key_times.begin(), grid->key_times.end()),
              *std::max_element(grid->key_times.begin(), grid->key_times.end()), report.max_node_residual_m);
}

TEST(ReachMotionGridBuilder, DurationAndKeyTimeInterpolationIsExactAtGridNodes) {
  const auto& data = fixture::actions_data();
  const motion::MotionGrid& grid = *data.motion_space.grid;
  for (std::uint32_t node = 0; node < grid.grid.node_count(); ++node) {
    std::array<float, 3> p{};
    grid.grid.node_parameter(node, p);
    synthesis::MotionWindow window;
    ASSERT_TRUE(synthesis::MotionWindow::Compute(data.database, data.motion_space.grid_index, p, &window));
    EXPECT_EQ(window.duration, grid.durations[node]) << node;
    EXPECT_EQ(window.key_time, grid.key_times[node]) << node;
  }
  // Between nodes the duration lies between the corners'.
  const std::array<float, 3> mid{-0.3f, 1.07f, 0.33f};
  synthesis::MotionWindow window;
  ASSERT_TRUE(synthesis::MotionWindow::Compute(data.database, data.motion_space.grid_index, mid, &window));
  float lo = 1e9f, hi = 0.0f;
  for (std::uint32_t c = 0; c < 8; ++c) {
    lo = std::min(lo, grid.durations[window.location.corner_nodes[c]]);
    hi = std::max(hi, grid.durations[window.location.corner_nodes[c]]);
  }
  EXPECT_GE(window.duration, lo);
  EXPECT_LE(window.duration, hi);
  EXPECT_LT(lo, hi);
}

TEST(ReachMotionGridBuilder, RejectsBadInput) {
  auto session = default_session();
  const ReachMotionSessionOptions options;
  std::string error;
  const auto& skeleton = motion::tracker_figure();
  // Wrong count.
  std::vector<RecordedReach> fewer(session.begin(), session.end() - 1);
  EXPECT_FALSE(build_reach_motion_grid(skeleton, fewer, options.axes, {}, nullptr, &error));
  EXPECT_NE(error.find("one reach per node"), std::string::npos) << error;
  // A reach whose key hand is not on its node.
  auto moved = session;
  std::string why;
  auto off = record_reach(moved[4].goal + Vec3(0.01f, 0.0f, 0.0f), moved[4].timing, {}, 60.0, &why);
  ASSERT_TRUE(off) << why;
  moved[4] = std::move(*off);
  EXPECT_FALSE(build_reach_motion_grid(skeleton, moved, options.axes, {}, nullptr, &error));
  EXPECT_NE(error.find("reach 4"), std::string::npos) << error;
  EXPECT_NE(error.find("from its node"), std::string::npos) << error;
  // Key instant outside the clip.
  auto late = session;
  late[2].key_seconds = late[2].clip.duration() + 0.5;
  EXPECT_FALSE(build_reach_motion_grid(skeleton, late, options.axes, {}, nullptr, &error));
  EXPECT_NE(error.find("outside the clip"), std::string::npos) << error;
  // Segment count mismatch.
  auto wrong = session;
  wrong[0].clip.segment_count = 5;
  EXPECT_FALSE(build_reach_motion_grid(skeleton, wrong, options.axes, {}, nullptr, &error));
  EXPECT_NE(error.find("segment count"), std::string::npos) << error;
  // A sample count below 2.
  ReachMotionGridOptions one;
  one.sample_count = 1;
  EXPECT_FALSE(build_reach_motion_grid(skeleton, session, options.axes, one, nullptr, &error));
}

TEST(ReachMotionGridBuilder, DefaultGridIsDeterministic) {
  const motion::MotionGrid a = build_default_reach_motion_grid();
  const motion::MotionGrid b = build_default_reach_motion_grid();
  EXPECT_EQ(a.poses, b.poses);
  EXPECT_EQ(a.durations, b.durations);
  EXPECT_EQ(a.key_times, b.key_times);
}

}  // namespace
}  // namespace interpose::actions
