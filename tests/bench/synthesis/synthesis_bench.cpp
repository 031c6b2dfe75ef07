// Motion synthesis costs (issue 4 targets): one frame of a trilinear motion
// against one static pose (PyramidJob) on the same data in the same run.
#include <benchmark/benchmark.h>

#include <array>

#include "interpose/motion/pyramid.h"
#include "interpose/synthesis/motion_synthesis.h"
#include "random_motion_grid.h"

namespace {

using namespace interpose;

const motion::Database& trilinear_database() {
  static const motion::Database db = testing::random_motion_database({});
  return db;
}

void BM_StaticPosePyramid_p3_31seg(benchmark::State& state) {
  const motion::Database& db = trilinear_database();
  synthesis::MotionWindow window;
  const std::array<float, 3> params{0.3f, 0.6f, 0.45f};
  if (!synthesis::MotionWindow::Compute(db, 0, params, &window)) state.SkipWithError("window");
  std::array<motion::PoseConstView, 8> corners;
  for (std::size_t c = 0; c < 8; ++c) corners[c] = db.node_pose(0, window.location.corner_nodes[c], 17);
  motion::Pose out(db.skeleton().segment_count());
  const motion::PyramidJob job{corners, &window.weights, out.view()};
  for (auto _ : state) {
    if (!job.Run()) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_StaticPosePyramid_p3_31seg);

void BM_MotionFrame_p3_31seg(benchmark::State& state) {
  const motion::Database& db = trilinear_database();
  synthesis::MotionWindow window;
  const std::array<float, 3> params{0.3f, 0.6f, 0.45f};
  if (!synthesis::MotionWindow::Compute(db, 0, params, &window)) state.SkipWithError("window");
  motion::Pose out(db.skeleton().segment_count());
  synthesis::MotionFrameJob job{&window, 0.0, out.view()};
  double t = 0.0;
  for (auto _ : state) {
    job.time_seconds = t;
    t += 1.0 / 97.0;
    if (t > window.duration) t -= window.duration;
    if (!job.Run()) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MotionFrame_p3_31seg);

// Same, at one fixed instant: the corners' two samples stay in L1, as the
// static pose's corners do in BM_StaticPosePyramid_p3_31seg.
void BM_MotionFrameFixedTime_p3_31seg(benchmark::State& state) {
  const motion::Database& db = trilinear_database();
  synthesis::MotionWindow window;
  const std::array<float, 3> params{0.3f, 0.6f, 0.45f};
  if (!synthesis::MotionWindow::Compute(db, 0, params, &window)) state.SkipWithError("window");
  motion::Pose out(db.skeleton().segment_count());
  const synthesis::MotionFrameJob job{&window, 0.2871 * window.duration, out.view()};
  for (auto _ : state) {
    if (!job.Run()) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MotionFrameFixedTime_p3_31seg);

}  // namespace
