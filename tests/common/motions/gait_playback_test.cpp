// Gait playback on the built-in synthetic gait grid: phase continuity across
// slope changes, root progression, and no pop during a slope sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_window.h"
#include "walker_gait_fixture.h"

namespace {

using namespace interpose;
using interpose::testing::walker_gait_set;

constexpr double kDt = 1.0 / 60.0;

// World positions of every segment origin and every site.
std::vector<motion::Vec3> joints(const motion::Skeleton& skeleton, motion::PoseConstView pose) {
  std::vector<motion::Vec3> out;
  for (std::size_t s = 0; s < skeleton.segment_count(); ++s) out.push_back(pose.position(s));
  for (const motion::SiteDef& site : skeleton.sites())
    out.push_back(motion::transform_point(pose, static_cast<std::size_t>(site.segment), site.offset));
  return out;
}

struct Playback {
  float largest_step = 0.0f;  // largest per-frame joint displacement, metres
  synthesis::GaitState state;
  std::vector<double> phases, durations;
};

// Plays `frames` frames at 60 Hz with the slope given per frame.
template <typename SlopeAt>
Playback play(std::size_t frames, SlopeAt slope_at) {
  const motion::Database& db = walker_gait_set().database;
  Playback p;
  synthesis::MotionWindow window;
  motion::Pose pose(6);
  std::vector<motion::Vec3> previous;
  for (std::size_t f = 0; f < frames; ++f) {
    const float slope = static_cast<float>(slope_at(f));
    EXPECT_TRUE(synthesis::MotionWindow::Compute(db, 0, {&slope, 1}, &window));
    const motion::JobStatus s = synthesis::GaitStepJob{&window, f == 0 ? 0.0 : kDt, &p.state, pose.view()}.Run();
    EXPECT_TRUE(s) << s.error;
    const auto now = joints(db.skeleton(), pose);
    if (!previous.empty())
      for (std::size_t j = 0; j < now.size(); ++j) p.largest_step = std::max(p.largest_step, glm::length(now[j] - previous[j]));
    previous = now;
    p.phases.push_back(p.state.phase);
    p.durations.push_back(window.duration);
  }
  return p;
}

TEST(GaitPlayback, NoPopDuringASlopeSweep) {
  // The data's own largest per-frame displacement: each example slope played alone.
  float data_largest = 0.0f;
  for (double slope : motions::kWalkerSlopesDeg) {
    const Playback p = play(200, [&](std::size_t) { return slope; });
    data_largest = std::max(data_largest, p.largest_step);
  }
  // Sweeps down-up and up-down across the whole grid over 8 s, and a fast one over 2 s.
  const Playback up = play(481, [](std::size_t f) { return -15.0 + 30.0 * f / 480.0; });
  const Playback down = play(481, [](std::size_t f) { return 15.0 - 30.0 * f / 480.0; });
  const Playback fast = play(121, [](std::size_t f) { return -15.0 + 30.0 * f / 120.0; });
  ::testing::Test::RecordProperty("data_largest_step_m", std::to_string(data_largest));
  ::testing::Test::RecordProperty("sweep_largest_step_m", std::to_string(std::max(up.largest_step, down.largest_step)));
  EXPECT_LE(up.largest_step, data_largest);
  EXPECT_LE(down.largest_step, data_largest);
  EXPECT_LE(fast.largest_step, data_largest);
  EXPECT_GT(data_largest, 0.01f);  // a swinging foot moves centimetres per frame
  EXPECT_GE(up.state.completed_cycles, 6u);
}

TEST(GaitPlayback, PhaseIsContinuousAcrossSlopeChanges) {
  // Slope jumps every 20 frames between the extremes and mid-cell values.
  const double pattern[] = {-15.0, 3.3, 15.0, -7.5, 11.0, -2.0};
  const Playback p = play(360, [&](std::size_t f) { return pattern[(f / 20) % 6]; });
  for (std::size_t f = 1; f < p.phases.size(); ++f) {
    double advance = p.phases[f] - p.phases[f - 1];
    if (advance < 0.0) advance += 1.0;  // a wrap
    EXPECT_NEAR(advance, kDt / p.durations[f], 1e-9) << "frame " << f;
  }
}

TEST(GaitPlayback, RootProgressesForwardAndClimbsUphill) {
  const motion::Database& db = walker_gait_set().database;
  for (float slope : {-15.0f, 0.0f, 7.5f, 12.0f}) {
    synthesis::MotionWindow window;
    ASSERT_TRUE(synthesis::MotionWindow::Compute(db, 0, {&slope, 1}, &window));
    synthesis::GaitState state;
    motion::Pose start(6), pose(6);
    ASSERT_TRUE((synthesis::GaitStepJob{&window, 0.0, &state, start.view()}.Run()));
    // Exactly three cycles later the figure is at the same phase, three displacements on.
    for (int i = 0; i < 3; ++i) ASSERT_TRUE((synthesis::GaitStepJob{&window, window.duration, &state, pose.view()}.Run()));
    EXPECT_EQ(state.completed_cycles, 3u);
    const motion::Vec3 moved = pose.position(0) - start.position(0);
    EXPECT_NEAR(moved.z, 3.0f * window.cycle_displacement.z, 1e-3f) << slope;
    EXPECT_NEAR(moved.y, 3.0f * window.cycle_displacement.y, 1e-3f) << slope;
    EXPECT_GT(moved.z, 3.0f);
    // Rise per metre forward follows the slope.
    EXPECT_NEAR(moved.y / moved.z, std::tan(slope * 3.14159265f / 180.0f), 0.01f) << slope;
  }
}

}  // namespace
