// Client synthesis on the embedded default database: what a client pays per
// avatar per frame (Synthesizer::evaluate of a prepared update, every kind)
// and once per received change (Synthesizer::prepare).
#include <benchmark/benchmark.h>

#include <string>

#include "interpose/catalog/default_database.h"
#include "interpose/client/synthesis.h"

namespace {

using namespace interpose;

const motion::Database& db() {
  static const motion::Database database = [] {
    std::string error;
    return std::move(*catalog::build_default_database(nullptr, &error));
  }();
  return database;
}

const client::Synthesizer& synthesizer() {
  static const client::Synthesizer s(db());
  return s;
}

pb::ParameterUpdate update_of(int kind) {
  pb::ParameterUpdate u;
  u.set_start_ms(10'000);
  switch (kind) {
    case 0: u.mutable_reach_pose()->set_x_mm(-200), u.mutable_reach_pose()->set_y_mm(1200), u.mutable_reach_pose()->set_z_mm(350); break;
    case 1: u.mutable_reach_motion()->set_x_mm(-250), u.mutable_reach_motion()->set_y_mm(1150), u.mutable_reach_motion()->set_z_mm(400); break;
    case 2: u.mutable_walk()->set_slope_cdeg(730), u.mutable_anchor()->set_heading_cdeg(4500); break;
    case 3: {
      pb::Write* w = u.mutable_write();
      w->set_text("HELLO WORLD");
      w->mutable_board()->set_x_mm(-250), w->mutable_board()->set_y_mm(1350), w->mutable_board()->set_z_mm(420);
      w->set_letter_height_mm(60);
      break;
    }
    default: {
      pb::Helix* h = u.mutable_helix();
      h->set_centre_x_mm(-150), h->set_centre_y_mm(1200), h->set_centre_z_mm(350);
      h->set_radius_mm(100), h->set_rise_mm_per_turn(40), h->set_turns_cturn(200);
      break;
    }
  }
  return u;
}

const char* kKindNames[] = {"reach_pose", "reach_motion", "walk", "write", "helix"};

// One frame of one avatar, at a time that advances (60 Hz) through the motion.
void BM_EvaluateFrame(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  state.SetLabel(kKindNames[kind]);
  client::PreparedMotion prepared;
  if (!synthesizer().prepare(update_of(kind), &prepared)) {
    state.SkipWithError("prepare failed");
    return;
  }
  motion::Pose pose(db().skeleton().segment_count());
  double t = 10'000.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synthesizer().evaluate(prepared, t, pose.view()));
    benchmark::ClobberMemory();
    t += 1000.0 / 60.0;
    if (t > 25'000.0) t = 10'000.0;
  }
}
BENCHMARK(BM_EvaluateFrame)->DenseRange(0, 4);

// Once per received change: plans with their refinement iterations, the text layout.
void BM_Prepare(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  state.SetLabel(kKindNames[kind]);
  const pb::ParameterUpdate update = update_of(kind);
  client::PreparedMotion prepared;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synthesizer().prepare(update, &prepared));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prepare)->DenseRange(0, 4);

}  // namespace
