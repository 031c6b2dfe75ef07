// Run paths of the synthesis jobs never allocate: counted with a replaced
// global operator new (this test executable only).
#include <gtest/gtest.h>

#include "allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_synthesis.h"
#include "random_motion_grid.h"


namespace {

using namespace interpose;

TEST(SynthesisAllocations, WindowFrameClipAndGaitStepAllocateNothing) {
  interpose::testing::RandomGridSpec spec;
  spec.segments = 31;
  spec.kind = motion::MotionKind::kCycle;
  spec.displacements = true;
  const motion::Database db = interpose::testing::random_motion_database(spec);
  motion::Pose out(31);
  std::vector<float> clip(50 * motion::pose_float_count(31));
  synthesis::GaitState state;
  const std::array<float, 3> params{0.2f, 0.4f, 0.9f};
  synthesis::MotionWindow window;

  const long before = interpose::testing::allocation_count();
  ASSERT_TRUE(synthesis::MotionWindow::Compute(db, 0, params, &window));
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE((synthesis::MotionFrameJob{&window, i * 0.037, out.view()}.Run()));
    ASSERT_TRUE((synthesis::GaitStepJob{&window, 1.0 / 60.0, &state, out.view()}.Run()));
  }
  ASSERT_TRUE((synthesis::MotionClipJob{&window, 120.0, 0.0, 50, clip}.Run()));
  EXPECT_EQ(interpose::testing::allocation_count() - before, 0);

  // The counter works: a vector allocation is seen.
  const long probe = interpose::testing::allocation_count();
  std::vector<int>* v = new std::vector<int>(10);
  delete v;
  EXPECT_GE(interpose::testing::allocation_count() - probe, 2);
}

}  // namespace
