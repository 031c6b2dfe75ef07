// BVH import/export speed: parse (text -> raw clip), convert (raw -> skeleton
// + absolute poses) and export, on the largest real clip of ../shared/mocap
// (skipped when absent) and on a generated clip of the same size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "interpose/bvh/convert.h"
#include "interpose/bvh/export.h"
#include "interpose/bvh/raw.h"

namespace {

namespace bvh = interpose::bvh;

std::filesystem::path mocap(const char* name) {
  return std::filesystem::path(INTERPOSE_SOURCE_DIR) / ".." / "shared" / "mocap" / name;
}

// A 100-joint chain-and-branches figure, 1100 frames of 303 channels
// (the size of the iClone cmu_002_06 clip, ~3.3 MB).
std::string generated_text() {
  std::string t = "HIERARCHY\nROOT j0\n{\n\tOFFSET 0 100 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
  int open = 1;
  for (int j = 1; j < 100; ++j) {
    t += "JOINT j" + std::to_string(j) + "\n{\n\tOFFSET 1.5 -2.25 0.5\n\tCHANNELS 3 Zrotation Yrotation Xrotation\n";
    ++open;
    if (j % 10 == 9) {
      t += "End Site\n{\n\tOFFSET 0 1 0\n}\n";
      for (int k = 0; k < 9; ++k, --open) t += "}\n";
    }
  }
  for (; open > 0; --open) t += "}\n";
  t += "MOTION\nFrames: 1100\nFrame Time: 0.016667\n";
  char buffer[32];
  for (int f = 0; f < 1100; ++f) {
    for (int c = 0; c < 303; ++c) {
      std::snprintf(buffer, sizeof buffer, "%.6f ", -90.0 + std::fmod(f * 0.37 + c * 1.91, 180.0));
      t += buffer;
    }
    t += "\n";
  }
  return t;
}

void BM_ParseText(benchmark::State& state, const std::string& text) {
  for (auto _ : state) {
    bvh::ParseError error;
    auto clip = bvh::parse(text, "bench.bvh", &error);
    if (!clip) {
      state.SkipWithError(error.to_string().c_str());
      return;
    }
    benchmark::DoNotOptimize(clip->values.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_ParseGenerated(benchmark::State& state) {
  static const std::string text = generated_text();
  BM_ParseText(state, text);
}
BENCHMARK(BM_ParseGenerated)->Unit(benchmark::kMillisecond);

void BM_ParseFile(benchmark::State& state, const char* name) {
  const auto path = mocap(name);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/mocap is absent");
    return;
  }
  // Includes reading the file, as `bvh::load` does.
  for (auto _ : state) {
    bvh::ParseError error;
    auto clip = bvh::load(path, &error);
    if (!clip) {
      state.SkipWithError(error.to_string().c_str());
      return;
    }
    benchmark::DoNotOptimize(clip->values.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * std::filesystem::file_size(path)));
}
BENCHMARK_CAPTURE(BM_ParseFile, iclone_002_06_3MB, "cmu_002_06_bend-scoop-up-lift-arm_iclone.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ParseFile, cmu_131_01, "cmu_131_01_start-walk-stop.bvh")->Unit(benchmark::kMillisecond);

void BM_Convert(benchmark::State& state) {
  static const std::string text = generated_text();
  const auto raw = bvh::parse(text, "bench.bvh", nullptr);
  for (auto _ : state) {
    std::string error;
    auto clip = bvh::convert(*raw, {}, &error);
    benchmark::DoNotOptimize(clip->poses.data());
  }
  state.counters["frames"] = static_cast<double>(raw->frame_count);
}
BENCHMARK(BM_Convert)->Unit(benchmark::kMillisecond);

void BM_Export(benchmark::State& state) {
  static const std::string text = generated_text();
  const auto raw = bvh::parse(text, "bench.bvh", nullptr);
  const auto clip = bvh::convert(*raw, {}, nullptr);
  for (auto _ : state) {
    std::ostringstream out;
    std::string error;
    bvh::write_bvh(out, clip->skeleton, clip->poses, clip->frame_time, {}, &error);
    benchmark::DoNotOptimize(out.str().size());
  }
}
BENCHMARK(BM_Export)->Unit(benchmark::kMillisecond);

}  // namespace
