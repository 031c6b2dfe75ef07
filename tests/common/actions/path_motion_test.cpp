// Helical path and chalkboard writing (actions/path_motion.h).
#include "interpose/actions/path_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "actions_fixture.h"
#include "interpose_test_helpers.h"

namespace interpose::actions {
namespace {

using fixture::actions_data;
using motion::Vec3;

struct PathRun {
  PathMotionPlan plan;
  std::vector<PathFrameInfo> frames;
  std::vector<motion::Pose> poses;
  double path_max_error = 0, path_mean_error = 0, outside_fraction = 0, max_step = 0;
};

PathRun run_helix(const Helix& helix, double rate = 120.0) {
  const auto& d = actions_data();
  PathRun run;
  motion::Pose scratch(6);
  EXPECT_TRUE((HelixPlanJob{&d.motion_space, helix, {}, scratch.view(), &run.plan}.Run()));
  const auto n = static_cast<std::size_t>(std::floor(run.plan.duration_seconds * rate)) + 1;
  std::size_t on_path = 0, outside = 0;
  for (std::size_t k = 0; k < n; ++k) {
    motion::Pose pose(6);
    PathFrameInfo info;
    const auto s = HelixFrameJob{&run.plan, &d.reach_space, helix, k / rate, pose.view(), scratch.view(), &info}.Run();
    EXPECT_TRUE(s) << s.error;
    if (info.phase == PathPhase::kPath) {
      ++on_path;
      outside += info.outside_mask ? 1 : 0;
      run.path_max_error = std::max<double>(run.path_max_error, info.error_m);
      run.path_mean_error += info.error_m;
    }
    if (!run.frames.empty()) run.max_step = std::max<double>(run.max_step, glm::length(info.hand - run.frames.back().hand));
    run.frames.push_back(info);
    run.poses.push_back(std::move(pose));
  }
  run.path_mean_error /= static_cast<double>(std::max<std::size_t>(on_path, 1));
  run.outside_fraction = static_cast<double>(outside) / static_cast<double>(std::max<std::size_t>(on_path, 1));
  return run;
}

TEST(Helix, DeterministicSineAndCosineMatchLibm) {
  double worst = 0.0;
  for (int i = -2000; i <= 2000; ++i) {
    const double turn = i * 0.001237;
    double s = 0, c = 0;
    sincos_turns(turn, &s, &c);
    worst = std::max({worst, std::fabs(s - std::sin(2.0 * M_PI * turn)), std::fabs(c - std::cos(2.0 * M_PI * turn))});
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(Helix, PointsLieOnTheHelix) {
  Helix h;
  h.centre = Vec3(-0.2f, 1.2f, 0.37f);
  h.radius = 0.1f;
  h.pitch = 0.04f;
  h.turns = 2.0f;
  const Vec3 axis(0.0f, 0.0f, 1.0f);
  for (double s = 0.0; s <= 1.0; s += 0.01) {
    const Vec3 p = h.point(s);
    const Vec3 rel = p - h.centre;
    const Vec3 radial = rel - glm::dot(rel, axis) * axis;
    EXPECT_NEAR(glm::length(radial), 0.1f, 1e-6f);
    EXPECT_NEAR(glm::dot(rel, axis), 0.04 * 2.0 * (s - 0.5), 1e-6);
  }
  EXPECT_NEAR(h.length(), 2.0 * std::sqrt(std::pow(2 * M_PI * static_cast<double>(0.1f), 2) + static_cast<double>(0.04f) * 0.04f), 1e-9);
  h.radius = 0.0f;
  EXPECT_NE(h.validate(), nullptr);
}

TEST(Helix, InReachHelixIsFollowedWithinAFewMillimetres) {
  Helix h;
  h.centre = Vec3(-0.22f, 1.2f, 0.37f);
  h.radius = 0.12f;
  h.pitch = 0.04f;
  h.turns = 2.0f;
  const PathRun run = run_helix(h);
  std::printf("in-reach helix: duration %.2f s (path %.2f s), hand-to-path max %.3f mm mean %.3f mm, outside %.1f%%, "
              "largest hand step at 120 Hz %.1f mm\n",
              run.plan.duration_seconds, run.plan.path_seconds, run.path_max_error * 1e3, run.path_mean_error * 1e3,
              run.outside_fraction * 100, run.max_step * 1e3);
  EXPECT_EQ(run.outside_fraction, 0.0);
  EXPECT_LT(run.path_max_error, 0.003);
  // Starts and ends at rest, no jump at the phase boundaries.
  const motion::Pose rest = rest_pose();
  EXPECT_TRUE(interpose::testing::PoseNear(run.poses.front(), rest, 1e-4f, 1e-3f));
  EXPECT_TRUE(interpose::testing::PoseNear(run.poses.back(), rest, 2e-3f, 1e-2f));
  // No pop: the hand is slow where the phases meet (the reach motion holds
  // its key pose, the path is slow), and never jumps anywhere.
  EXPECT_LT(run.max_step, 0.02) << "hand moved more than 2 cm in one 120 Hz frame";
  for (std::size_t k = 1; k < run.frames.size(); ++k)
    if (run.frames[k].phase != run.frames[k - 1].phase && run.frames[k - 1].phase != PathPhase::kBefore) {
      for (std::size_t j = std::max<std::size_t>(k, 3) - 2; j < std::min(k + 3, run.frames.size()); ++j)
        EXPECT_LT(glm::length(run.frames[j].hand - run.frames[j - 1].hand), 0.005f) << "frame " << j;
    }
}

TEST(Helix, OutOfReachPartIsPulledInAndReported) {
  Helix h;
  h.centre = Vec3(-0.42f, 1.25f, 0.40f);  // the right part lies beyond the grid's x range
  h.radius = 0.18f;
  h.pitch = 0.03f;
  h.turns = 1.5f;
  const PathRun run = run_helix(h);
  std::printf("out-of-reach helix: hand-to-path max %.1f mm mean %.1f mm, outside the grid %.1f%% of the path\n",
              run.path_max_error * 1e3, run.path_mean_error * 1e3, run.outside_fraction * 100);
  EXPECT_GT(run.outside_fraction, 0.1);
  EXPECT_GT(run.path_max_error, 0.05);
  // The hand stays near the grid box (the "D"): never far beyond its faces.
  const Vec3 lo = actions_data().reach_space.lower();
  for (const PathFrameInfo& f : run.frames)
    if (f.phase == PathPhase::kPath) {
      EXPECT_GT(f.hand.x, lo.x - 0.01f);
      if (!f.outside_mask) {
        EXPECT_LT(f.error_m, 0.003f);
      }
    }
}

TEST(Helix, StatelessJobEqualsPlanPlusFrame) {
  const auto& d = actions_data();
  Helix h;
  h.centre = Vec3(-0.2f, 1.2f, 0.37f);
  motion::Pose scratch(6), a(6), b(6);
  PathMotionPlan plan;
  ASSERT_TRUE((HelixPlanJob{&d.motion_space, h, {}, scratch.view(), &plan}.Run()));
  for (double t : {0.0, 0.5, plan.path_start_seconds + 0.7, plan.duration_seconds - 0.1}) {
    ASSERT_TRUE((HelixFrameJob{&plan, &d.reach_space, h, t, a.view(), scratch.view(), nullptr}.Run()));
    ASSERT_TRUE((HelixJob{&d.motion_space, &d.reach_space, h, {}, t, b.view(), scratch.view(), nullptr, nullptr}.Run()));
    EXPECT_EQ(std::memcmp(a.view().data, b.view().data, motion::pose_float_count(6) * sizeof(float)), 0) << t;
  }
}

TEST(Helix, ValidateRejectsBadJobs) {
  const auto& d = actions_data();
  motion::Pose scratch(6), out(6), small(5);
  PathMotionPlan plan;
  Helix h;
  EXPECT_FALSE((HelixPlanJob{nullptr, h, {}, scratch.view(), &plan}.Validate()));
  EXPECT_FALSE((HelixPlanJob{&d.motion_space, h, {}, small.view(), &plan}.Validate()));
  Helix bad = h;
  bad.turns = 0.0f;
  EXPECT_FALSE((HelixPlanJob{&d.motion_space, bad, {}, scratch.view(), &plan}.Validate()));
  PathMotionOptions options;
  options.helix_speed_m_s = 0.0;
  EXPECT_FALSE((HelixPlanJob{&d.motion_space, h, options, scratch.view(), &plan}.Validate()));
  options = {};
  options.blend_seconds = -1.0;
  EXPECT_FALSE((HelixPlanJob{&d.motion_space, h, options, scratch.view(), &plan}.Validate()));
  EXPECT_FALSE((HelixFrameJob{&plan, &d.reach_space, h, 0.0, out.view(), scratch.view(), nullptr}.Validate()))
      << "invalid plan";
  ASSERT_TRUE((HelixPlanJob{&d.motion_space, h, {}, scratch.view(), &plan}.Run()));
  EXPECT_TRUE((HelixFrameJob{&plan, &d.reach_space, h, 0.0, out.view(), scratch.view(), nullptr}.Validate()));
  EXPECT_FALSE((HelixFrameJob{&plan, nullptr, h, 0.0, out.view(), scratch.view(), nullptr}.Validate()));
  EXPECT_FALSE((HelixFrameJob{&plan, &d.reach_space, h, NAN, out.view(), scratch.view(), nullptr}.Validate()));
  EXPECT_FALSE((HelixFrameJob{&plan, &d.reach_space, h, 0.0, out.view(), out.view(), nullptr}.Validate()));
  EXPECT_FALSE((HelixFrameJob{&plan, &d.reach_space, h, 0.0, small.view(), scratch.view(), nullptr}.Validate()));
}

writing::HandPath layout(const std::string& text) {
  writing::Board board;
  board.origin = Vec3(-0.10f, 1.12f, 0.42f);
  board.right = Vec3(-1.0f, 0.0f, 0.0f);  // the figure's left to its right
  board.up = Vec3(0.0f, 1.0f, 0.0f);      // normal = right x up = -z, toward the figure
  writing::LayoutOptions options;
  options.letter_height = 0.08f;
  std::string error;
  auto path = writing::layout_text(text, board, options, &error);
  EXPECT_TRUE(path) << error;
  return std::move(*path);
}

TEST(Writing, PenDownHandStaysOnThePathAndPenUpLeavesTheBoard) {
  const auto& d = actions_data();
  const writing::HandPath path = layout("HI 42");
  motion::Pose scratch(6), pose(6);
  PathMotionPlan plan;
  ASSERT_TRUE((WritingPlanJob{&d.motion_space, &path, {}, scratch.view(), &plan}.Run()));
  const Vec3 origin(-0.10f, 1.12f, 0.42f), normal(0.0f, 0.0f, -1.0f);
  const double rate = 120.0;
  double pen_max = 0.0, pen_sum = 0.0;
  std::size_t pen_frames = 0, lifted_frames = 0;
  for (std::size_t k = 0; k / rate <= plan.duration_seconds; ++k) {
    PathFrameInfo info;
    ASSERT_TRUE((WritingFrameJob{&plan, &d.reach_space, &path, k / rate, pose.view(), scratch.view(), &info}.Run()));
    if (info.phase != PathPhase::kPath) continue;
    ASSERT_EQ(info.outside_mask, 0u);
    if (info.pen_down) {
      pen_max = std::max<double>(pen_max, info.error_m);
      pen_sum += info.error_m;
      ++pen_frames;
      EXPECT_LT(std::fabs(glm::dot(info.hand - origin, normal)), 1e-3f) << "pen-down hand off the board";
    } else if (glm::dot(info.target - origin, normal) > 0.02f) {
      // Well into a pen-up lift: the hand is off the board on the writer's side.
      ++lifted_frames;
      EXPECT_GT(glm::dot(info.hand - origin, normal), 0.015f);
    }
  }
  std::printf("writing 'HI 42': %.2f s, %zu pen-down frames at 120 Hz, hand-to-path max %.4f mm mean %.4f mm\n",
              plan.duration_seconds, pen_frames, pen_max * 1e3, pen_sum / pen_frames * 1e3);
  EXPECT_GT(pen_frames, 100u);
  EXPECT_GT(lifted_frames, 10u);
  EXPECT_LT(pen_max, 1e-3);
}

TEST(Writing, StartTimeDelaysTheActionAndStatelessJobMatches) {
  const auto& d = actions_data();
  const writing::HandPath path = layout("A");
  PathMotionOptions options;
  options.start_seconds = 2.0;
  motion::Pose scratch(6), a(6), b(6);
  PathMotionPlan plan;
  ASSERT_TRUE((WritingPlanJob{&d.motion_space, &path, options, scratch.view(), &plan}.Run()));
  PathFrameInfo info;
  ASSERT_TRUE((WritingFrameJob{&plan, &d.reach_space, &path, 1.0, a.view(), scratch.view(), &info}.Run()));
  EXPECT_EQ(info.phase, PathPhase::kBefore);
  EXPECT_TRUE(interpose::testing::PoseNear(a, rest_pose(), 1e-4f, 1e-3f));
  const double t = 2.0 + plan.path_start_seconds + 0.5 * plan.path_seconds;
  ASSERT_TRUE((WritingFrameJob{&plan, &d.reach_space, &path, t, a.view(), scratch.view(), &info}.Run()));
  EXPECT_EQ(info.phase, PathPhase::kPath);
  ASSERT_TRUE((WritingJob{&d.motion_space, &d.reach_space, &path, options, t, b.view(), scratch.view(), nullptr, nullptr}.Run()));
  EXPECT_EQ(std::memcmp(a.view().data, b.view().data, motion::pose_float_count(6) * sizeof(float)), 0);
  // Validation.
  EXPECT_FALSE((WritingPlanJob{&d.motion_space, nullptr, {}, scratch.view(), &plan}.Validate()));
  writing::HandPath empty;
  EXPECT_FALSE((WritingFrameJob{&plan, &d.reach_space, &empty, 0.0, a.view(), scratch.view(), nullptr}.Validate()));
}

}  // namespace
}  // namespace interpose::actions
