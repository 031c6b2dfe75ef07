// Hot-path allocation check: counts global operator new calls while queries run.
#include <gtest/gtest.h>

#include "allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

#include "reach_fixture.h"


namespace interpose::reach {
namespace {

TEST(ReachHotPath, QueriesDoNotAllocate) {
  const ReachSpace& space = test::default_space();
  std::string error;
  const auto examples = build_example_grid(test::default_session(), "reach_examples", &error);
  ASSERT_TRUE(examples.has_value());
  const auto index = ExampleIndex::Create(space, *examples, &error);
  ASSERT_TRUE(index.has_value());
  const std::vector<Vec3> targets = test::random_targets(space, 200, 3);
  motion::Pose pose(motion::tracker::kSegmentCount);
  ReachOutcome outcome;
  const std::size_t before = interpose::testing::allocation_count();
  bool all_ok = true;
  for (const Vec3& t : targets) {
    all_ok &= ReachJob{&space, t, false, 0, 1e-4f, pose.view(), &outcome}.Run().ok();
    all_ok &= ReachJob{&space, t, true, 4, 1e-4f, pose.view(), &outcome}.Run().ok();
    all_ok &= NearestExampleJob{&*index, t, pose.view(), nullptr, &outcome}.Run().ok();
  }
  const std::size_t after = interpose::testing::allocation_count();
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(after - before, 0u);
  // The counter works: an allocation outside the hot path is seen.
  auto* probe = new int(1);
  EXPECT_GT(interpose::testing::allocation_count(), after);
  delete probe;
}

}  // namespace
}  // namespace interpose::reach
