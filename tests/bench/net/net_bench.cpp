// Per-message costs on the server and client paths: framing, decoding,
// validation, and synthesis from a parameter message. The fan-out figures
// (deliveries/s, latency) come from interpose-bots against interpose-server;
// see BENCHMARKS.md "## Network".
#include <benchmark/benchmark.h>

#include "interpose/client/synthesis.h"
#include "demo_database.h"
#include "interpose/server/validation.h"
#include "interpose/wire/framing.h"
#include "interpose/wire/quantize.h"

namespace {
using namespace interpose;

const motion::Database& db() {
  static const motion::Database database = test::make_demo_database(5, 32);
  return database;
}

pb::Envelope reach_envelope() {
  pb::Envelope e;
  std::string error;
  *e.mutable_update()->mutable_reach_pose() = *wire::make_reach_pose({-0.31f, 1.23f, 0.37f}, &error);
  e.mutable_update()->set_avatar(517);
  e.mutable_update()->set_start_ms(1'234'567);
  return e;
}

void BM_EncodeUpdateFrame(benchmark::State& state) {
  const pb::Envelope e = reach_envelope();
  std::string out;
  for (auto _ : state) {
    out.clear();
    wire::append_frame(e, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["frame_bytes"] = static_cast<double>(out.size());
}
BENCHMARK(BM_EncodeUpdateFrame);

void BM_DecodeUpdateFrames(benchmark::State& state) {
  std::string stream;
  for (int i = 0; i < 1000; ++i) wire::append_frame(reach_envelope(), &stream);
  pb::Envelope out;
  for (auto _ : state) {
    wire::FrameDecoder decoder(4096);
    decoder.feed(stream);
    int n = 0;
    while (decoder.next(&out) == wire::FrameDecoder::Result::kMessage) ++n;
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
}
BENCHMARK(BM_DecodeUpdateFrames);

void BM_ValidateUpdate(benchmark::State& state) {
  const server::ServerConfig config;
  const pb::Envelope e = reach_envelope();
  pb::ParameterUpdate update;
  for (auto _ : state) {
    update = e.update();
    auto result = server::validate_update(db(), config, 517, 1'234'600, &update);
    benchmark::DoNotOptimize(result.error.data());
  }
}
BENCHMARK(BM_ValidateUpdate);

void BM_SynthesizeReachPose(benchmark::State& state) {
  const client::Synthesizer synthesizer(db());
  const pb::Envelope e = reach_envelope();
  motion::Pose pose(db().skeleton().segment_count());
  for (auto _ : state) {
    auto s = synthesizer.synthesize(e.update(), 1'300'000.0, pose.view());
    benchmark::DoNotOptimize(s.error);
  }
}
BENCHMARK(BM_SynthesizeReachPose);

void BM_SynthesizeWaveCycle(benchmark::State& state) {
  const client::Synthesizer synthesizer(db());
  pb::ParameterUpdate update;
  std::string error;
  const float a[1] = {33.3f};
  *update.mutable_generic() = *wire::make_generic(1, a, &error);
  update.set_start_ms(1000);
  motion::Pose pose(db().skeleton().segment_count());
  double t = 1000.0;
  for (auto _ : state) {
    t += 16.6;
    auto s = synthesizer.synthesize(update, t, pose.view());
    benchmark::DoNotOptimize(s.error);
  }
}
BENCHMARK(BM_SynthesizeWaveCycle);

}  // namespace
