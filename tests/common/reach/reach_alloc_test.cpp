// Hot-path allocation check: counts global operator new calls while queries run.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "reach_fixture.h"

namespace {
std::atomic<std::size_t> g_allocations{0};
}

// The replaced new/delete are a matched malloc/free pair; GCC 12 at -O2 (the
// sanitizer build) inlines them and wrongly reports them as mismatched.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
  const std::size_t before = g_allocations.load();
  bool all_ok = true;
  for (const Vec3& t : targets) {
    all_ok &= ReachJob{&space, t, false, 0, 1e-4f, pose.view(), &outcome}.Run().ok();
    all_ok &= ReachJob{&space, t, true, 4, 1e-4f, pose.view(), &outcome}.Run().ok();
    all_ok &= NearestExampleJob{&*index, t, pose.view(), nullptr, &outcome}.Run().ok();
  }
  const std::size_t after = g_allocations.load();
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(after - before, 0u);
  // The counter works: an allocation outside the hot path is seen.
  auto* probe = new int(1);
  EXPECT_GT(g_allocations.load(), after);
  delete probe;
}

}  // namespace
}  // namespace interpose::reach
