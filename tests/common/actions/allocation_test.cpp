// Every run-time job of interpose::actions runs without allocating: counted
// with a replaced global operator new while Run executes.
#include <gtest/gtest.h>

#include "allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

#include "actions_fixture.h"


namespace interpose::actions {
namespace {

using interpose::testing::allocations_during;

TEST(ActionsNoAllocation, TheCounterSeesAllocations) {
  EXPECT_GT(allocations_during([] { std::vector<int> v(10); (void)v; }), 0);
}

TEST(ActionsNoAllocation, ReachMotionJobs) {
  const auto& d = fixture::actions_data();
  motion::Pose key(6), out(6);
  ReachMotionPlan plan;
  std::vector<float> clip(400 * motion::pose_float_count(6));
  // An interior target and one on the near face (key-residual correction).
  for (const Vec3& target : {Vec3(-0.27f, 1.31f, 0.33f), Vec3(-0.08f, 1.30f, 0.25f)}) {
    bool ok = true;
    const long n = allocations_during([&] {
      ok &= ReachMotionPlanJob{&d.motion_space, target, {}, key.view(), &plan}.Run().ok();
      ok &= ReachMotionFrameJob{&plan, 0.4, out.view()}.Run().ok();
      ok &= ReachMotionClipJob{&plan, 120.0, reach_motion_frame_count(plan, 120.0), clip}.Run().ok();
      ok &= ReachMotionJob{&d.motion_space, target, {}, 0.7, out.view(), key.view(), &plan}.Run().ok();
    });
    EXPECT_TRUE(ok);
    EXPECT_EQ(plan.corrected, target.z == 0.25f);
    EXPECT_EQ(n, 0);
  }
}

TEST(ActionsNoAllocation, HelixAndWritingJobs) {
  const auto& d = fixture::actions_data();
  writing::Board board;
  board.origin = Vec3(-0.10f, 1.12f, 0.42f);
  board.right = Vec3(-1.0f, 0.0f, 0.0f);
  std::string error;
  const auto path = writing::layout_text("OK", board, {}, &error);
  ASSERT_TRUE(path) << error;
  motion::Pose scratch(6), out(6);
  PathMotionPlan helix_plan, writing_plan;
  PathFrameInfo info;
  const Helix helix;
  bool ok = true;
  const long n = allocations_during([&] {
    ok &= HelixPlanJob{&d.motion_space, helix, {}, scratch.view(), &helix_plan}.Run().ok();
    for (double t = 0.0; t < helix_plan.duration_seconds; t += 0.05)
      ok &= HelixFrameJob{&helix_plan, &d.reach_space, helix, t, out.view(), scratch.view(), &info}.Run().ok();
    ok &= HelixJob{&d.motion_space, &d.reach_space, helix, {}, 1.0, out.view(), scratch.view(), &info, nullptr}.Run().ok();
    ok &= WritingPlanJob{&d.motion_space, &*path, {}, scratch.view(), &writing_plan}.Run().ok();
    for (double t = 0.0; t < writing_plan.duration_seconds; t += 0.05)
      ok &= WritingFrameJob{&writing_plan, &d.reach_space, &*path, t, out.view(), scratch.view(), &info}.Run().ok();
    ok &= WritingJob{&d.motion_space, &d.reach_space, &*path, {}, 1.0, out.view(), scratch.view(), &info, nullptr}.Run().ok();
  });
  EXPECT_TRUE(ok);
  EXPECT_EQ(n, 0);
}

}  // namespace
}  // namespace interpose::actions
