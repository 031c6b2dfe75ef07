// The hot paths do not allocate: PyramidJob::Run (both dispatch paths, every p)
// and LimbLengthJob::Run, checked by counting calls to the global operator new
// while they run.

#include <gtest/gtest.h>

#include "allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "interpose/motion/kinematics.h"
#include "interpose/motion/pyramid.h"
#include "interpose/motion/tracker_figure.h"
#include "motion_test_data.h"


namespace interpose::motion {
namespace {

using interpose::testing::allocations_during;

TEST(NoAllocation, TheCounterSeesAllocations) {
  // The check below can fail: an allocating call is counted.
  const long n = allocations_during([] {
    std::vector<int> v(100);
    v.push_back(1);
    ::testing::internal::GTestFlagSaver* volatile sink = nullptr;
    (void)sink;
  });
  EXPECT_GE(n, 1);
}

TEST(NoAllocation, PyramidJobRunDoesNotAllocate) {
  std::mt19937 rng(51);
  for (std::size_t p = 1; p <= kMaxGridDimensions; ++p) {
    for (const std::size_t segments : {6u, 31u, 100u}) {
      std::vector<Pose> corners;
      for (std::size_t c = 0; c < (std::size_t{1} << p); ++c) corners.push_back(test_data::random_pose(rng, segments));
      std::vector<PoseConstView> views(corners.begin(), corners.end());
      std::vector<float> u(p, 0.3f);
      PyramidWeights weights;
      ASSERT_TRUE(PyramidWeights::Compute(u, &weights));
      Pose out(segments);
      const PyramidJob job{views, &weights, out.view()};
      JobStatus status, baseline;
      (void)job.Run();  // first call resolves the dispatch (a static); count from the second
      EXPECT_EQ(allocations_during([&] {
                  status = job.Run();
                  baseline = run_pyramid_baseline_for_testing(job);
                }),
                0)
          << "p " << p << " segments " << segments;
      EXPECT_TRUE(status);
      EXPECT_TRUE(baseline);
      // The failure path does not allocate either.
      corners[0].set_orientation(0, Quat(3, 0, 0, 0));
      EXPECT_EQ(allocations_during([&] { status = job.Run(); }), 0);
      EXPECT_FALSE(status);
    }
  }
  // Nor does computing the weights.
  PyramidWeights weights;
  const float u[3] = {0.1f, 0.2f, 0.3f};
  JobStatus status;
  EXPECT_EQ(allocations_during([&] { status = PyramidWeights::Compute(u, &weights); }), 0);
  EXPECT_TRUE(status);
}

TEST(NoAllocation, LimbLengthJobRunDoesNotAllocate) {
  std::mt19937 rng(52);
  const Skeleton big = test_data::random_skeleton(rng, 31);
  for (const Skeleton* skeleton : {&tracker_figure(), &big}) {
    Pose pose = test_data::random_pose(rng, skeleton->segment_count());
    const LimbLengthJob job{skeleton, pose.view()};
    JobStatus status;
    EXPECT_EQ(allocations_during([&] { status = job.Run(); }), 0);
    EXPECT_TRUE(status);
  }
}

}  // namespace
}  // namespace interpose::motion
