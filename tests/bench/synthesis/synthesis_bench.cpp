// Motion synthesis costs (issue 4 targets). Run:
//   build/<dir>/tests/bench/synthesis/interpose_bench_synthesis
//       --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// One frame of a trilinear motion (p = 3, 31 segments) is compared with one
// static pose (the motion core's PyramidJob) on the same data in the same run.
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "interpose/motion/pyramid.h"
#include "interpose/motions/synthetic_walker.h"
#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_synthesis.h"
#include "random_motion_grid.h"

namespace {

using namespace interpose;

// p = 3, 2x2x2 nodes, 31 segments, 60 samples per motion (durations 0.8-2.5 s).
const motion::Database& trilinear_database() {
  static const motion::Database db = testing::random_motion_database({});
  return db;
}

const motion::Database& gait_database() {
  static const motion::Database db = [] {
    std::string error;
    auto built = motions::synthetic_gait_database(nullptr, &error);
    if (!built) throw std::runtime_error(error);
    return std::move(*built);
  }();
  return db;
}

synthesis::MotionWindow trilinear_window(benchmark::State& state) {
  synthesis::MotionWindow window;
  const std::array<float, 3> params{0.3f, 0.6f, 0.45f};
  if (!synthesis::MotionWindow::Compute(trilinear_database(), 0, params, &window)) state.SkipWithError("window");
  return window;
}

void BM_StaticPosePyramid_p3_31seg(benchmark::State& state) {
  const motion::Database& db = trilinear_database();
  const synthesis::MotionWindow window = trilinear_window(state);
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

// A new instant every call (stepping through the motion at 97 Hz).
void BM_MotionFrame_p3_31seg(benchmark::State& state) {
  const synthesis::MotionWindow window = trilinear_window(state);
  motion::Pose out(window.segment_count);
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

// The same instant every call (between two samples): the frame's arithmetic
// on L1-resident samples, as the static pose benchmark reads one sample.
void BM_MotionFrameSameInstant_p3_31seg(benchmark::State& state) {
  const synthesis::MotionWindow window = trilinear_window(state);
  motion::Pose out(window.segment_count);
  const synthesis::MotionFrameJob job{&window, 0.4567 * window.duration, out.view()};
  for (auto _ : state) {
    if (!job.Run()) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MotionFrameSameInstant_p3_31seg);

// Window lookup + weights + duration (once per parameter change).
void BM_MotionWindowCompute_p3(benchmark::State& state) {
  synthesis::MotionWindow window;
  std::array<float, 3> params{0.3f, 0.6f, 0.45f};
  for (auto _ : state) {
    params[0] = params[0] > 0.9f ? 0.1f : params[0] + 0.01f;
    if (!synthesis::MotionWindow::Compute(trilinear_database(), 0, params, &window)) state.SkipWithError("window");
    benchmark::DoNotOptimize(window.duration);
  }
}
BENCHMARK(BM_MotionWindowCompute_p3);

// The whole motion, window included, rescaled to 2 s and sampled at 120 Hz
// (241 frames): a 2 s reach at 120 Hz.
void BM_WholeMotion_2s_120Hz_p3_31seg(benchmark::State& state) {
  const std::array<float, 3> params{0.3f, 0.6f, 0.45f};
  synthesis::MotionWindow window;
  const std::size_t frames = 241;
  std::vector<float> clip(frames * motion::pose_float_count(31));
  for (auto _ : state) {
    if (!synthesis::MotionWindow::Compute(trilinear_database(), 0, params, &window)) state.SkipWithError("window");
    // Frame rate that spans this window's duration with 241 frames (2 s at 120 Hz).
    const double rate = 240.0 / window.duration;
    if (!(synthesis::MotionClipJob{&window, rate, 0.0, frames, clip}.Run())) state.SkipWithError("run");
    benchmark::DoNotOptimize(clip.data());
    benchmark::ClobberMemory();
  }
  state.counters["frames"] = static_cast<double>(frames);
}
BENCHMARK(BM_WholeMotion_2s_120Hz_p3_31seg)->Unit(benchmark::kMicrosecond);

// Gait (p = 1, 6 segments, walker grid): one frame at a fixed slope.
void BM_GaitFrame_p1_6seg(benchmark::State& state) {
  synthesis::MotionWindow window;
  const float slope = 4.2f;
  if (!synthesis::MotionWindow::Compute(gait_database(), 0, {&slope, 1}, &window)) state.SkipWithError("window");
  motion::Pose out(6);
  synthesis::MotionPhaseJob job{&window, 0.0, out.view()};
  for (auto _ : state) {
    job.normalized_time += 0.0137;
    if (job.normalized_time >= 1.0) job.normalized_time -= 1.0;
    if (!job.Run()) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitFrame_p1_6seg);

// Static pose on the same gait data for comparison.
void BM_GaitStaticPosePyramid_p1_6seg(benchmark::State& state) {
  synthesis::MotionWindow window;
  const float slope = 4.2f;
  if (!synthesis::MotionWindow::Compute(gait_database(), 0, {&slope, 1}, &window)) state.SkipWithError("window");
  std::array<motion::PoseConstView, 2> corners{gait_database().node_pose(0, window.location.corner_nodes[0], 10),
                                               gait_database().node_pose(0, window.location.corner_nodes[1], 10)};
  motion::Pose out(6);
  const motion::PyramidJob job{corners, &window.weights, out.view()};
  for (auto _ : state) {
    if (!job.Run()) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitStaticPosePyramid_p1_6seg);

// Gait playback per frame while the slope changes every frame (window
// recomputed + phase advance + root progression + pose), 60 Hz.
void BM_GaitPlaybackSweepingSlope(benchmark::State& state) {
  synthesis::MotionWindow window;
  synthesis::GaitState gait;
  motion::Pose out(6);
  float slope = -15.0f;
  for (auto _ : state) {
    slope = slope > 15.0f ? -15.0f : slope + 0.05f;
    if (!synthesis::MotionWindow::Compute(gait_database(), 0, {&slope, 1}, &window)) state.SkipWithError("window");
    if (!(synthesis::GaitStepJob{&window, 1.0 / 60.0, &gait, out.view()}.Run())) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitPlaybackSweepingSlope);

// Gait playback per frame at a constant slope (window computed once).
void BM_GaitPlaybackFixedSlope(benchmark::State& state) {
  synthesis::MotionWindow window;
  const float slope = 4.2f;
  if (!synthesis::MotionWindow::Compute(gait_database(), 0, {&slope, 1}, &window)) state.SkipWithError("window");
  synthesis::GaitState gait;
  motion::Pose out(6);
  for (auto _ : state) {
    if (!(synthesis::GaitStepJob{&window, 1.0 / 60.0, &gait, out.view()}.Run())) state.SkipWithError("run");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitPlaybackFixedSlope);

}  // namespace
