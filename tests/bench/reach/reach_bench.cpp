// Reach by interpolation: direct query, refined query (iterative accuracy),
// limb-length enforcement, nearest example, and the build of the default grid.
// Targets are uniform random points inside the grid, cycled so that cache
// behaviour resembles interactive use over the whole grid.
#include <benchmark/benchmark.h>

#include <random>

#include "interpose/motion/tracker_figure.h"
#include "interpose/reach/reach_builder.h"
#include "interpose/reach/reach_query.h"
#include "interpose/reach/synthetic_actor.h"

namespace {

using interpose::motion::Vec3;
namespace reach = interpose::reach;

struct Fixture {
  reach::ReachBuild build = reach::build_default_reach_grid();
  reach::ReachSpace space;
  std::vector<Vec3> targets;
  Fixture() {
    std::string error;
    space = *reach::ReachSpace::Create(interpose::motion::tracker_figure(), build.grid, &error);
    std::mt19937 rng(1);
    const Vec3 lo = space.lower(), hi = space.upper();
    targets.resize(4096);
    for (Vec3& t : targets)
      for (int d = 0; d < 3; ++d) t[d] = std::uniform_real_distribution<float>(lo[d], hi[d])(rng);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void run_queries(benchmark::State& state, bool limbs, std::uint32_t iterations) {
  Fixture& f = fixture();
  interpose::motion::Pose pose(interpose::motion::tracker::kSegmentCount);
  reach::ReachOutcome outcome;
  std::size_t i = 0;
  std::uint64_t iterations_used = 0;
  for (auto _ : state) {
    const reach::ReachJob job{&f.space, f.targets[i++ & 4095], limbs, iterations, 1e-4f, pose.view(), &outcome};
    if (!job.Run()) state.SkipWithError("query failed");
    iterations_used += outcome.iterations;
    benchmark::DoNotOptimize(pose.view().data[0]);
  }
  state.counters["iterations"] =
      benchmark::Counter(static_cast<double>(iterations_used), benchmark::Counter::kAvgIterations);
}

void BM_ReachDirect(benchmark::State& state) { run_queries(state, false, 0); }
void BM_ReachDirectLimbLengths(benchmark::State& state) { run_queries(state, true, 0); }
void BM_ReachRefined(benchmark::State& state) { run_queries(state, false, 4); }
void BM_ReachRefinedLimbLengths(benchmark::State& state) { run_queries(state, true, 4); }

void BM_ReachNearestExample(benchmark::State& state) {
  Fixture& f = fixture();
  std::string error;
  const auto session = reach::capture_reach_session();
  const auto examples = reach::build_example_grid(session, "reach_examples", &error);
  const auto index = reach::ExampleIndex::Create(f.space, *examples, &error);
  interpose::motion::Pose pose(interpose::motion::tracker::kSegmentCount);
  std::size_t i = 0;
  for (auto _ : state) {
    const reach::NearestExampleJob job{&*index, f.targets[i++ & 4095], pose.view(), nullptr, nullptr};
    if (!job.Run()) state.SkipWithError("query failed");
    benchmark::DoNotOptimize(pose.view().data[0]);
  }
}

void BM_ReachCaptureSession(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(reach::capture_reach_session().examples.size());
}

void BM_ReachBuildDefaultGrid(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(reach::build_default_reach_grid().grid.poses.size());
}

void BM_ReachBuildCloud(benchmark::State& state) {
  const auto session = reach::capture_reach_session();
  const auto& g = fixture().build.grid.grid;
  reach::ReachGridOptions options;
  options.axes = std::array<interpose::motion::GridAxis, 3>{g.axis(0), g.axis(1), g.axis(2)};
  std::string error;
  for (auto _ : state) {
    auto build = reach::build_reach_grid_from_cloud(session, options, &error);
    if (!build) state.SkipWithError(error.c_str());
    benchmark::DoNotOptimize(build->grid.poses.size());
  }
}

BENCHMARK(BM_ReachDirect);
BENCHMARK(BM_ReachDirectLimbLengths);
BENCHMARK(BM_ReachRefined);
BENCHMARK(BM_ReachRefinedLimbLengths);
BENCHMARK(BM_ReachNearestExample);
BENCHMARK(BM_ReachCaptureSession)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReachBuildDefaultGrid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReachBuildCloud)->Unit(benchmark::kMillisecond);

}  // namespace
