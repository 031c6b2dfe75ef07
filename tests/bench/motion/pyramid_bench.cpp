// Pose synthesis benchmarks: one PyramidJob::Run per iteration (one pose from
// 2^p corners), PyramidWeights::Compute, LimbLengthJob. Names carry the
// segment count and p (BM_Pyramid/segments:31/p:3) for scripts reading
// --benchmark_format=json.
//
// Corner data: "clustered" = random unit quaternions within 60 degrees of a
// per-segment base orientation (realistic neighbouring grid nodes);
// "unrelated" = independent random rotations (worst case; same cost, the job
// has no data-dependent branches, measured to show it).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "interpose/motion/kinematics.h"
#include "interpose/motion/pyramid.h"
#include "interpose/motion/tracker_figure.h"

namespace interpose::motion {
namespace {

constexpr float kPi = 3.14159265358979f;

Quat random_unit_quat(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return normalize_or_identity(Quat(n(rng), n(rng), n(rng), n(rng)));
}

Quat random_within(std::mt19937& rng, const Quat& base, float max_angle) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  const Vec3 axis = glm::normalize(Vec3(n(rng), n(rng), n(rng)));
  const float angle = std::uniform_real_distribution<float>(0.0f, max_angle)(rng);
  return normalize_or_identity(base * glm::angleAxis(angle, axis));
}

struct Window {
  std::vector<Pose> corners;
  std::vector<PoseConstView> views;
  PyramidWeights weights;
  Pose output;
};

Window make_window(std::size_t segments, std::size_t p, bool unrelated) {
  std::mt19937 rng(static_cast<std::uint32_t>(segments * 16 + p));
  Window w;
  std::vector<Quat> base(segments);
  for (auto& b : base) b = random_unit_quat(rng);
  std::uniform_real_distribution<float> pos(-1.0f, 1.0f);
  for (std::size_t c = 0; c < (std::size_t{1} << p); ++c) {
    Pose pose(segments);
    for (std::size_t s = 0; s < segments; ++s) {
      const Quat q = unrelated ? random_unit_quat(rng) : random_within(rng, base[s], 60.0f * kPi / 180.0f);
      pose.set_orientation(s, c % 3 == 1 ? -q : q);  // mixed signs, as real data has
      pose.set_position(s, Vec3(pos(rng), pos(rng) + 1.0f, pos(rng)));
    }
    w.corners.push_back(std::move(pose));
  }
  w.views.assign(w.corners.begin(), w.corners.end());
  std::vector<float> u(p);
  for (std::size_t d = 0; d < p; ++d) u[d] = 0.15f + 0.7f * static_cast<float>(d) / static_cast<float>(p);
  if (!PyramidWeights::Compute(u, &w.weights)) std::abort();
  w.output = Pose(segments);
  return w;
}

const char* path_name(PyramidPath path);

void run_pyramid_benchmark(benchmark::State& state, bool unrelated) {
  const auto segments = static_cast<std::size_t>(state.range(0));
  const auto p = static_cast<std::size_t>(state.range(1));
  Window w = make_window(segments, p, unrelated);
  const PyramidJob job{w.views, &w.weights, w.output.view()};
  if (!job.Run()) {
    state.SkipWithError("PyramidJob failed");
    return;
  }
  for (auto _ : state) {
    const JobStatus status = job.Run();
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(w.output.view().data);
    benchmark::ClobberMemory();
  }
  state.counters["segments"] = static_cast<double>(segments);
  state.counters["poses_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(path_name(pyramid_dispatched_path()));
}

void BM_Pyramid(benchmark::State& state) { run_pyramid_benchmark(state, false); }
void BM_PyramidUnrelated(benchmark::State& state) { run_pyramid_benchmark(state, true); }

const char* path_name(PyramidPath path) {
  switch (path) {
    case PyramidPath::kX86_64_V4: return "x86-64-v4";
    case PyramidPath::kX86_64_V3: return "x86-64-v3";
    case PyramidPath::kBaseline: break;
  }
  return "baseline";
}

// Each code path forced (path: 0 baseline SSE2, 1 x86-64-v3 AVX2), to compare
// them and to give the figure of machines without AVX2.
void BM_PyramidOnPath(benchmark::State& state) {
  const auto segments = static_cast<std::size_t>(state.range(0));
  const auto p = static_cast<std::size_t>(state.range(1));
  const auto path = static_cast<PyramidPath>(state.range(2));
  if (!pyramid_path_supported(path)) {
    state.SkipWithError("this CPU cannot run the path");
    return;
  }
  Window w = make_window(segments, p, false);
  const PyramidJob job{w.views, &w.weights, w.output.view()};
  for (auto _ : state) {
    const JobStatus status = run_pyramid_on_path_for_testing(job, path);
    benchmark::DoNotOptimize(status);
    benchmark::ClobberMemory();
  }
  state.SetLabel(path_name(path));
}

void pyramid_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"segments", "p"});
  for (const int segments : {6, 31})
    for (const int p : {1, 2, 3, 4}) b->Args({segments, p});
  b->Args({31, 6});
}

BENCHMARK(BM_Pyramid)->Apply(pyramid_args);
BENCHMARK(BM_PyramidUnrelated)->Apply(pyramid_args);
BENCHMARK(BM_PyramidOnPath)->ArgNames({"segments", "p", "path"})->ArgsProduct({{6, 31}, {3}, {0, 1, 2}});

void BM_PyramidWeightsCompute(benchmark::State& state) {
  const auto p = static_cast<std::size_t>(state.range(0));
  std::vector<float> u(p);
  float phase = 0.1f;
  PyramidWeights weights;
  for (auto _ : state) {
    for (std::size_t d = 0; d < p; ++d) u[d] = phase + 0.1f * static_cast<float>(d);
    phase = phase > 0.3f ? 0.1f : phase + 0.0001f;  // new coefficients every call
    const JobStatus status = PyramidWeights::Compute(u, &weights);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(weights);
  }
}
BENCHMARK(BM_PyramidWeightsCompute)->ArgName("p")->Arg(1)->Arg(3)->Arg(6);

// Segments: 6 = the tracker figure; otherwise a random 31-segment tree.
void BM_LimbLength(benchmark::State& state) {
  const auto segments = static_cast<std::size_t>(state.range(0));
  std::mt19937 rng(7);
  std::optional<Skeleton> owned;
  const Skeleton* skeleton = &tracker_figure();
  if (segments != tracker_figure().segment_count()) {
    std::vector<SegmentDef> defs;
    for (std::size_t i = 0; i < segments; ++i) {
      SegmentDef s;
      char name[32];
      std::snprintf(name, sizeof name, "s%zu", i);  // (not operator+: GCC 12 -Wrestrict false positive)
      s.name = name;
      s.parent = i == 0 ? -1 : static_cast<int>(std::uniform_int_distribution<std::size_t>(0, i - 1)(rng));
      s.link = i > 0 && i % 2 ? LinkKind::kLine : LinkKind::kRigid;
      s.attach = Vec3(0.01f * static_cast<float>(i % 5), 0.1f, 0.0f);
      s.length = 0.2f;
      defs.push_back(s);
    }
    owned = Skeleton::Create(std::move(defs), {}, nullptr);
    if (!owned) std::abort();
    skeleton = &*owned;
  }
  Pose source(segments);
  std::uniform_real_distribution<float> pos(-1.0f, 1.0f);
  for (std::size_t i = 0; i < segments; ++i) {
    source.set_position(i, Vec3(pos(rng), pos(rng), pos(rng)));
    source.set_orientation(i, random_unit_quat(rng));
  }
  Pose pose = source;
  const LimbLengthJob job{skeleton, pose.view()};
  for (auto _ : state) {
    const JobStatus status = job.Run();  // idempotent after the first run: same work every time
    benchmark::DoNotOptimize(status);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_LimbLength)->ArgName("segments")->Arg(6)->Arg(31);

}  // namespace
}  // namespace interpose::motion
