#include "interpose/synthesis/gait_playback.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "interpose/synthesis/motion_synthesis.h"
#include "interpose_test_helpers.h"
#include "random_motion_grid.h"

namespace {

using namespace interpose;
using interpose::testing::RandomGridSpec;
using synthesis::GaitState;
using synthesis::GaitStepJob;
using synthesis::MotionWindow;

motion::Database cycle_database() {
  RandomGridSpec spec;
  spec.segments = 6;
  spec.dimensions = 1;
  spec.nodes_per_axis = 3;
  spec.sample_count = 24;
  spec.kind = motion::MotionKind::kCycle;
  spec.displacements = true;
  return interpose::testing::random_motion_database(spec);
}

MotionWindow window_at(const motion::Database& db, float slope) {
  MotionWindow w;
  const std::array<float, 1> p{slope};
  EXPECT_TRUE(MotionWindow::Compute(db, 0, p, &w));
  return w;
}

TEST(GaitStepJob, PhaseAdvancesAtTheInterpolatedRateAndIsKeptAcrossParameterChanges) {
  const motion::Database db = cycle_database();
  MotionWindow w = window_at(db, 0.25f);
  GaitState state;
  motion::Pose out(6);
  const double dt = 1.0 / 60.0;
  ASSERT_TRUE((GaitStepJob{&w, dt, &state, out.view()}.Run()));
  EXPECT_NEAR(state.phase, dt / w.duration, 1e-12);
  const double before = state.phase;
  // A parameter change alone (dt = 0) keeps the phase exactly.
  w = window_at(db, 1.75f);
  ASSERT_TRUE((GaitStepJob{&w, 0.0, &state, out.view()}.Run()));
  EXPECT_EQ(state.phase, before);
  // The next step advances at the new cycle's rate.
  ASSERT_TRUE((GaitStepJob{&w, dt, &state, out.view()}.Run()));
  EXPECT_NEAR(state.phase, before + dt / w.duration, 1e-12);
}

TEST(GaitStepJob, EachWrapAddsTheCycleDisplacementAndTheRootMovesContinuously) {
  const motion::Database db = cycle_database();
  const MotionWindow w = window_at(db, 1.0f);
  GaitState state;
  motion::Pose out(6), previous(6);
  const double dt = w.duration / 24.0 / 3.0;  // three frames per sample
  ASSERT_TRUE((GaitStepJob{&w, 0.0, &state, previous.view()}.Run()));
  float largest_step = 0.0f;
  for (int i = 0; i < 24 * 3 * 3 + 5; ++i) {  // a little over three cycles
    ASSERT_TRUE((GaitStepJob{&w, dt, &state, out.view()}.Run()));
    for (std::size_t s = 0; s < 6; ++s)
      largest_step = std::max(largest_step, glm::length(out.position(s) - previous.position(s)));
    std::memcpy(previous.view().data, out.view().data, out.view().floats().size_bytes());
  }
  EXPECT_EQ(state.completed_cycles, 3u);
  EXPECT_TRUE(interpose::testing::VecNear(state.root_offset, 3.0f * w.cycle_displacement, 1e-5f));
  // The test data progresses linearly by the displacement over the cycle, so
  // every frame steps |D| / 72; without the shifted last interval or the
  // accumulated offset a wrap would step by about |D| / 3 or |D|.
  const float uniform_step = glm::length(w.cycle_displacement) / 72.0f;
  EXPECT_LT(largest_step, 1.01f * uniform_step);
  EXPECT_GT(largest_step, 0.99f * uniform_step);
}

TEST(GaitStepJob, OutputIsTheCyclePoseTranslatedByTheRootOffset) {
  const motion::Database db = cycle_database();
  const MotionWindow w = window_at(db, 0.5f);
  GaitState state{0.3, motion::Vec3(1.0f, 2.0f, 3.0f), 4};
  motion::Pose out(6), local(6);
  ASSERT_TRUE((GaitStepJob{&w, 0.0, &state, out.view()}.Run()));
  ASSERT_TRUE((synthesis::MotionPhaseJob{&w, 0.3, local.view()}.Run()));
  for (std::size_t s = 0; s < 6; ++s) {
    EXPECT_EQ(out.position(s), local.position(s) + motion::Vec3(1.0f, 2.0f, 3.0f));
    EXPECT_EQ(out.orientation(s), local.orientation(s));
  }
}

TEST(GaitStepJob, EveryValidateFailureLeavesTheStateUnchanged) {
  const motion::Database db = cycle_database();
  const MotionWindow w = window_at(db, 0.5f);
  const motion::Database finite = interpose::testing::random_motion_database({.segments = 6, .dimensions = 1});
  MotionWindow finite_window;
  const std::array<float, 1> p{0.5f};
  ASSERT_TRUE(MotionWindow::Compute(finite, 0, p, &finite_window));
  motion::Pose out(6), wrong(7);
  const GaitState good{0.5, motion::Vec3(0.0f), 0};
  GaitState state = good;
  const MotionWindow invalid;
  EXPECT_FALSE((GaitStepJob{nullptr, 0.1, &state, out.view()}.Run()));
  EXPECT_FALSE((GaitStepJob{&invalid, 0.1, &state, out.view()}.Run()));
  EXPECT_FALSE((GaitStepJob{&finite_window, 0.1, &state, out.view()}.Run()));
  EXPECT_FALSE((GaitStepJob{&w, -0.1, &state, out.view()}.Run()));
  EXPECT_FALSE((GaitStepJob{&w, std::nan(""), &state, out.view()}.Run()));
  EXPECT_FALSE((GaitStepJob{&w, 0.1, nullptr, out.view()}.Run()));
  EXPECT_FALSE((GaitStepJob{&w, 0.1, &state, {nullptr, 6}}.Run()));
  EXPECT_FALSE((GaitStepJob{&w, 0.1, &state, wrong.view()}.Run()));
  float* grid_storage = const_cast<float*>(db.grids()[0].poses.data());
  EXPECT_FALSE((GaitStepJob{&w, 0.1, &state, {grid_storage, 6}}.Validate()));
  EXPECT_FALSE((GaitStepJob{&w, 0.1, &state, {grid_storage, 6}}.Run()));
  EXPECT_EQ(state.phase, good.phase);
  GaitState bad_phase{1.0, motion::Vec3(0.0f), 0};
  EXPECT_FALSE((GaitStepJob{&w, 0.1, &bad_phase, out.view()}.Run()));
  bad_phase.phase = -0.1;
  EXPECT_FALSE((GaitStepJob{&w, 0.1, &bad_phase, out.view()}.Run()));
  GaitState bad_offset{0.1, motion::Vec3(NAN, 0.0f, 0.0f), 0};
  EXPECT_FALSE((GaitStepJob{&w, 0.1, &bad_offset, out.view()}.Run()));
  EXPECT_EQ(bad_offset.phase, 0.1);
  EXPECT_TRUE((GaitStepJob{&w, 0.1, &state, out.view()}.Run()));
}

}  // namespace
