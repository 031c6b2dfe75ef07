// Run paths of the synthesis jobs never allocate: counted with a replaced
// global operator new (this test executable only).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_synthesis.h"
#include "random_motion_grid.h"

namespace {
std::atomic<long> g_allocations{0};
}

// The replaced operator new allocates with malloc and the replaced delete
// frees with free, a matched pair; GCC 12 at -O2 (the sanitizer build) inlines
// both into gtest's test factory and wrongly reports new/free as mismatched.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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

  const long before = g_allocations.load();
  ASSERT_TRUE(synthesis::MotionWindow::Compute(db, 0, params, &window));
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE((synthesis::MotionFrameJob{&window, i * 0.037, out.view()}.Run()));
    ASSERT_TRUE((synthesis::GaitStepJob{&window, 1.0 / 60.0, &state, out.view()}.Run()));
  }
  ASSERT_TRUE((synthesis::MotionClipJob{&window, 120.0, 0.0, 50, clip}.Run()));
  EXPECT_EQ(g_allocations.load() - before, 0);

  // The counter works: a vector allocation is seen.
  const long probe = g_allocations.load();
  std::vector<int>* v = new std::vector<int>(10);
  delete v;
  EXPECT_GE(g_allocations.load() - probe, 2);
}

}  // namespace
