// Whole motions from a parameter (issue 4): reach motions, helix, writing.
// Run:
//   build/<dir>/tests/bench/actions/interpose_bench_actions
//       --benchmark_repetitions=10 --benchmark_enable_random_interleaving=true
// Data: the default static reach grid and the default reach-motion grid
// (3 x 3 x 2 nodes, 6 segments, 143 samples), tests/common/actions/actions_fixture.h.
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "actions_fixture.h"

namespace {

using namespace interpose;
using namespace interpose::actions;
using fixture::actions_data;

const Vec3 kTarget(-0.17f, 1.26f, 0.36f);

// Plan (window + key-instant refinement) + every frame of a motion stretched
// to 2 s at 120 Hz (241 frames), limb lengths enforced per frame.
void BM_ReachMotionWhole_2s_120Hz(benchmark::State& state) {
  const auto& d = actions_data();
  motion::Pose key(6);
  ReachMotionPlan plan;
  const std::size_t frames = 241;
  std::vector<float> clip(frames * motion::pose_float_count(6));
  for (auto _ : state) {
    if (!ReachMotionPlanJob{&d.motion_space, kTarget, {}, key.view(), &plan}.Run()) state.SkipWithError("plan");
    const double rate = 240.0 / plan.duration_seconds;  // 241 frames span the motion: "2 s at 120 Hz"
    if (!ReachMotionClipJob{&plan, rate, frames, clip}.Run()) state.SkipWithError("clip");
    benchmark::DoNotOptimize(clip.data());
    benchmark::ClobberMemory();
  }
  state.counters["iterations_per_plan"] = plan.iterations;
}
BENCHMARK(BM_ReachMotionWhole_2s_120Hz)->Unit(benchmark::kMicrosecond);

// On the grid's near face, between nodes: the refinement stalls (33.7 mm)
// and the key-residual correction applies (reach_motion.h).
const Vec3 kFaceTarget(-0.08f, 1.30f, 0.25f);

// The plan alone (window once per target, refinement at the key instant).
void run_plan(benchmark::State& state, const Vec3& target) {
  const auto& d = actions_data();
  motion::Pose key(6);
  ReachMotionPlan plan;
  for (auto _ : state) {
    if (!ReachMotionPlanJob{&d.motion_space, target, {}, key.view(), &plan}.Run()) state.SkipWithError("plan");
    benchmark::DoNotOptimize(plan.key_error_m);
  }
  state.counters["iterations"] = plan.iterations;
  state.counters["corrected"] = plan.corrected ? 1.0 : 0.0;
}
void BM_ReachMotionPlan(benchmark::State& state) { run_plan(state, kTarget); }
BENCHMARK(BM_ReachMotionPlan);
void BM_ReachMotionPlanFaceTarget(benchmark::State& state) { run_plan(state, kFaceTarget); }
BENCHMARK(BM_ReachMotionPlanFaceTarget);

// One frame of a planned reach motion at a new instant each call.
void run_frame(benchmark::State& state, const Vec3& target) {
  const auto& d = actions_data();
  motion::Pose key(6), out(6);
  ReachMotionPlan plan;
  if (!ReachMotionPlanJob{&d.motion_space, target, {}, key.view(), &plan}.Run()) state.SkipWithError("plan");
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 97.0;
    if (t > plan.duration_seconds) t -= plan.duration_seconds;
    if (!ReachMotionFrameJob{&plan, t, out.view()}.Run()) state.SkipWithError("frame");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
void BM_ReachMotionFrame(benchmark::State& state) { run_frame(state, kTarget); }
BENCHMARK(BM_ReachMotionFrame);
void BM_ReachMotionFrameFaceTarget(benchmark::State& state) { run_frame(state, kFaceTarget); }
BENCHMARK(BM_ReachMotionFrameFaceTarget);

// Stateless: plan + frame every call (what a client does without caching).
void BM_ReachMotionStatelessFrame(benchmark::State& state) {
  const auto& d = actions_data();
  motion::Pose out(6), scratch(6);
  double t = 0.0;
  for (auto _ : state) {
    t = t > 2.0 ? 0.0 : t + 1.0 / 97.0;
    if (!ReachMotionJob{&d.motion_space, kTarget, {}, t, out.view(), scratch.view(), nullptr}.Run())
      state.SkipWithError("frame");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ReachMotionStatelessFrame);

Helix bench_helix() {
  Helix h;
  h.centre = Vec3(-0.22f, 1.2f, 0.37f);
  h.radius = 0.12f;
  h.pitch = 0.04f;
  h.turns = 2.0f;
  return h;
}

// One helix frame on the path: static reach (ReachJob, limbs, <= 6 iterations).
void BM_HelixFrameOnPath(benchmark::State& state) {
  const auto& d = actions_data();
  const Helix h = bench_helix();
  motion::Pose scratch(6), out(6);
  PathMotionPlan plan;
  if (!HelixPlanJob{&d.motion_space, h, {}, scratch.view(), &plan}.Run()) state.SkipWithError("plan");
  double t = plan.path_start_seconds;
  for (auto _ : state) {
    t += 1.0 / 97.0;
    if (t > plan.path_end_seconds) t = plan.path_start_seconds;
    if (!HelixFrameJob{&plan, &d.reach_space, h, t, out.view(), scratch.view(), nullptr}.Run()) state.SkipWithError("frame");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_HelixFrameOnPath);

// One helix frame anywhere in the action (approach / path / return mix).
void BM_HelixFrameWholeAction(benchmark::State& state) {
  const auto& d = actions_data();
  const Helix h = bench_helix();
  motion::Pose scratch(6), out(6);
  PathMotionPlan plan;
  if (!HelixPlanJob{&d.motion_space, h, {}, scratch.view(), &plan}.Run()) state.SkipWithError("plan");
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 97.0;
    if (t > plan.duration_seconds) t = 0.0;
    if (!HelixFrameJob{&plan, &d.reach_space, h, t, out.view(), scratch.view(), nullptr}.Run()) state.SkipWithError("frame");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_HelixFrameWholeAction);

// One writing frame on the path ("HELLO", 7 cm letters).
void BM_WritingFrameOnPath(benchmark::State& state) {
  const auto& d = actions_data();
  writing::Board board;
  board.origin = Vec3(-0.02f, 1.12f, 0.42f);
  board.right = Vec3(-1.0f, 0.0f, 0.0f);
  writing::LayoutOptions layout;
  layout.letter_height = 0.07f;
  std::string error;
  const auto path = writing::layout_text("HELLO", board, layout, &error);
  if (!path) {
    state.SkipWithError("layout");
    return;
  }
  motion::Pose scratch(6), out(6);
  PathMotionPlan plan;
  if (!WritingPlanJob{&d.motion_space, &*path, {}, scratch.view(), &plan}.Run()) state.SkipWithError("plan");
  double t = plan.path_start_seconds;
  for (auto _ : state) {
    t += 1.0 / 97.0;
    if (t > plan.path_end_seconds) t = plan.path_start_seconds;
    if (!WritingFrameJob{&plan, &d.reach_space, &*path, t, out.view(), scratch.view(), nullptr}.Run())
      state.SkipWithError("frame");
    benchmark::DoNotOptimize(out.view().data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_WritingFrameOnPath);

}  // namespace
