#include "interpose/synthesis/motion_synthesis.h"

#include "interpose/motion/pyramid.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "interpose_test_helpers.h"
#include "random_motion_grid.h"
#include "reference.h"

namespace {

using namespace interpose;
using interpose::testing::PoseNear;
using interpose::testing::RandomGridSpec;
using interpose::testing::random_motion_database;
using interpose::testing::reference_frame;
using synthesis::MotionWindow;

MotionWindow window_at(const motion::Database& db, std::vector<float> params) {
  MotionWindow w;
  const motion::JobStatus s = MotionWindow::Compute(db, 0, params, &w);
  EXPECT_TRUE(s) << s.error;
  return w;
}

motion::Pose frame(const MotionWindow& w, double t) {
  motion::Pose out(w.segment_count);
  const synthesis::MotionFrameJob job{&w, t, out.view()};
  const motion::JobStatus s = job.Run();
  EXPECT_TRUE(s) << s.error;
  return out;
}

TEST(MotionWindow, DurationKeyTimeAndDisplacementExactAtEveryNode) {
  RandomGridSpec spec;
  spec.nodes_per_axis = 3;
  spec.sample_count = 5;
  spec.segments = 3;
  spec.kind = motion::MotionKind::kCycle;
  spec.displacements = true;
  const motion::Database db = random_motion_database(spec);
  const motion::MotionGrid& g = db.grids()[0];
  for (std::uint32_t node = 0; node < g.grid.node_count(); ++node) {
    std::vector<float> params(3);
    g.grid.node_parameter(node, params);
    const MotionWindow w = window_at(db, params);
    EXPECT_EQ(w.duration, g.durations[node]) << "node " << node;
    EXPECT_TRUE(w.has_key_time);
    EXPECT_EQ(w.key_time, g.key_times[node]) << "node " << node;
    EXPECT_EQ(w.cycle_displacement, g.cycle_displacements[node]) << "node " << node;
  }
}

TEST(MotionWindow, DurationIsThePyramidOfLerpsBetweenNodes) {
  RandomGridSpec spec;
  spec.sample_count = 4;
  spec.segments = 2;
  const motion::Database db = random_motion_database(spec);
  const motion::MotionGrid& g = db.grids()[0];
  const std::array<float, 3> u{0.25f, 0.5f, 0.9f};
  const MotionWindow w = window_at(db, {u[0], u[1], u[2]});
  // Trilinear interpolation written out independently (grid.h node order).
  double expected = 0.0;
  for (std::uint32_t c = 0; c < 8; ++c) {
    double weight = 1.0;
    for (int d = 0; d < 3; ++d) weight *= (c >> d & 1) ? u[d] : 1.0 - u[d];
    expected += weight * g.durations[(c & 1) + 2 * (c >> 1 & 1) + 4 * (c >> 2 & 1)];
  }
  EXPECT_NEAR(w.duration, expected, 1e-5);
}

TEST(MotionWindow, ClampsOutsideTheGridAndSaysSo) {
  const motion::Database db = random_motion_database({.segments = 2, .dimensions = 1, .sample_count = 3});
  const MotionWindow w = window_at(db, {-5.0f});
  EXPECT_TRUE(w.location.outside());
  EXPECT_EQ(w.duration, db.grids()[0].durations[0]);
}

TEST(MotionWindow, EveryComputeFailure) {
  const motion::Database db = random_motion_database({.segments = 2, .dimensions = 2, .sample_count = 3});
  MotionWindow w;
  const std::array<float, 2> good{0.5f, 0.5f};
  EXPECT_FALSE(MotionWindow::Compute(db, 0, good, nullptr));
  EXPECT_FALSE(MotionWindow::Compute(db, 1, good, &w));
  EXPECT_FALSE(w.valid());
  const std::array<float, 1> short_params{0.5f};
  EXPECT_FALSE(MotionWindow::Compute(db, 0, short_params, &w));
  const std::array<float, 2> nan_params{0.5f, std::nanf("")};
  const motion::JobStatus s = MotionWindow::Compute(db, 0, nan_params, &w);
  ASSERT_FALSE(s);
  EXPECT_NE(std::strstr(s.error, "not finite"), nullptr) << s.error;
  EXPECT_FALSE(w.valid());
}

TEST(MotionFrameJob, ReproducesNodeSamplesAtNodesAndSampleTimes) {
  RandomGridSpec spec;
  spec.sample_count = 7;
  spec.segments = 11;
  spec.dimensions = 2;
  spec.nodes_per_axis = 3;
  const motion::Database db = random_motion_database(spec);
  const motion::MotionGrid& g = db.grids()[0];
  for (std::uint32_t node = 0; node < g.grid.node_count(); ++node) {
    std::vector<float> params(2);
    g.grid.node_parameter(node, params);
    const MotionWindow w = window_at(db, params);
    for (std::uint32_t k = 0; k < g.sample_count; ++k) {
      const double t = w.duration * k / (g.sample_count - 1.0);
      EXPECT_TRUE(PoseNear(frame(w, t), db.node_pose(0, node, k), 2e-6f, 2e-5f)) << "node " << node << " sample " << k;
    }
  }
}

// The time blend is nlerp; its worst error against exact slerp is about
// 0.0041 theta^3 for samples theta apart, plus the series slerp's own
// (< 0.01 degree, pyramid.h).
void expect_matches_reference(float max_step_rad) {
  RandomGridSpec spec;
  spec.max_step_rad = max_step_rad;
  spec.sample_count = 20;
  spec.segments = 13;
  const motion::Database db = random_motion_database(spec);
  const MotionWindow w = window_at(db, {0.3f, 0.71f, 0.5f});
  const float nlerp_bound = 0.0042f * max_step_rad * max_step_rad * max_step_rad;
  const float series_bound = 0.01f * 3.14159265f / 180.0f;
  float worst = 0.0f;
  for (int i = 0; i <= 200; ++i) {
    const double normalized = i / 200.0;
    const motion::Pose got = frame(w, normalized * w.duration);
    const motion::Pose want = reference_frame(w, normalized);
    EXPECT_TRUE(PoseNear(got, want, 2e-5f, nlerp_bound + series_bound)) << "at normalized time " << normalized;
    for (std::size_t s = 0; s < w.segment_count; ++s)
      worst = std::max(worst, motion::rotation_angle_between(got.orientation(s), want.orientation(s)));
  }
  ::testing::Test::RecordProperty("worst_angle_rad", std::to_string(worst));
}

TEST(MotionFrameJob, MatchesExactSlerpReferenceCloseSamples) { expect_matches_reference(0.1f); }
TEST(MotionFrameJob, MatchesExactSlerpReferenceSamples30DegreesApart) { expect_matches_reference(0.5236f); }

TEST(MotionFrameJob, NlerpTimeBlendErrorIsMeasurablyBounded) {
  // One dimension, both nodes the same motion, so the pyramid contributes
  // nothing and the difference to the reference is the time blend alone.
  RandomGridSpec spec;
  spec.dimensions = 1;
  spec.segments = 8;
  spec.sample_count = 2;
  spec.max_step_rad = 0.7854f;  // 45 degrees between the two samples
  const motion::Database db = random_motion_database(spec);
  const MotionWindow w = window_at(db, {0.0f});
  float worst = 0.0f;
  for (int i = 0; i <= 100; ++i) {
    const double normalized = i / 100.0;
    const motion::Pose got = frame(w, normalized * w.duration);
    const motion::Pose want = reference_frame(w, normalized);
    for (std::size_t s = 0; s < w.segment_count; ++s)
      worst = std::max(worst, motion::rotation_angle_between(got.orientation(s), want.orientation(s)));
  }
  // Up to 45 degrees (each segment's step is 20-100% of it): <= 0.0041 theta^3 = 0.00199 rad.
  EXPECT_LT(worst, 0.0041f * 0.7854f * 0.7854f * 0.7854f + 1e-4f);
  EXPECT_GT(worst, 1e-4f) << "the nlerp error should be visible at 45 degrees; is the blend really nlerp?";
}

TEST(MotionFrameJob, ClampPolicyHoldsFirstAndLastPose) {
  const motion::Database db = random_motion_database({.segments = 5, .dimensions = 1, .sample_count = 6});
  const MotionWindow w = window_at(db, {0.0f});
  EXPECT_TRUE(PoseNear(frame(w, -3.0), db.node_pose(0, 0, 0), 1e-6f, 1e-5f));
  EXPECT_TRUE(PoseNear(frame(w, w.duration * 7.0), db.node_pose(0, 0, 5), 1e-6f, 1e-5f));
  EXPECT_TRUE(PoseNear(frame(w, w.duration), db.node_pose(0, 0, 5), 1e-6f, 1e-5f));
}

TEST(MotionFrameJob, WrapPolicyLoopsAndShiftsTheLastIntervalByTheDisplacement) {
  RandomGridSpec spec;
  spec.segments = 5;
  spec.dimensions = 1;
  spec.sample_count = 6;
  spec.kind = motion::MotionKind::kCycle;
  spec.displacements = true;
  const motion::Database db = random_motion_database(spec);
  const MotionWindow w = window_at(db, {0.0f});
  const double d = w.duration;
  // Time D is the start of the next cycle: sample 0 (the player adds the displacement).
  EXPECT_TRUE(PoseNear(frame(w, d), db.node_pose(0, 0, 0), 1e-6f, 1e-5f));
  EXPECT_TRUE(PoseNear(frame(w, -0.25 * d), frame(w, 0.75 * d), 1e-6f, 1e-5f));
  EXPECT_TRUE(PoseNear(frame(w, 2.5 * d), frame(w, 0.5 * d), 1e-6f, 1e-5f));
  // Halfway through the last interval: halfway between sample 5 and sample 0 + displacement.
  const motion::Pose mid = frame(w, d * 5.5 / 6.0);
  const motion::Vec3 disp = db.grids()[0].cycle_displacements[0];
  for (std::size_t s = 0; s < 5; ++s) {
    const motion::Vec3 want = 0.5f * (db.node_pose(0, 0, 5).position(s) + db.node_pose(0, 0, 0).position(s) + disp);
    EXPECT_TRUE(interpose::testing::VecNear(mid.position(s), want, 1e-5f)) << "segment " << s;
  }
  // The padding lanes stay neutral through the shift.
  EXPECT_EQ(motion::validate_pose(mid), nullptr);
}

TEST(MotionFrameJob, EveryInstructionSetPathIsBitIdentical) {
  const motion::Database db = random_motion_database({.segments = 29, .dimensions = 3, .sample_count = 9});
  const MotionWindow w = window_at(db, {0.37f, 0.61f, 0.13f});
  const synthesis::SynthesisPath paths[] = {synthesis::SynthesisPath::kBaseline, synthesis::SynthesisPath::kX86_64_V3,
                                            synthesis::SynthesisPath::kX86_64_V4};
  int compared = 0;
  for (int i = 0; i < 50; ++i) {
    const double t = w.duration * i / 49.0;
    motion::Pose dispatched(w.segment_count);
    ASSERT_TRUE((synthesis::MotionFrameJob{&w, t, dispatched.view()}.Run()));
    for (const synthesis::SynthesisPath path : paths) {
      motion::Pose forced(w.segment_count);
      if (!synthesis::run_motion_frame_on_path_for_testing({&w, t, forced.view()}, path)) continue;  // CPU lacks it
      ++compared;
      EXPECT_EQ(std::memcmp(dispatched.view().data, forced.view().data, forced.view().floats().size_bytes()), 0)
          << "time " << t << " path " << static_cast<int>(path);
    }
  }
  EXPECT_GE(compared, 50) << "at least the baseline path must run";
}

// At an exact sample time the time blend is the identity, and the pyramid is
// the motion core's arithmetic: the frame equals PyramidJob on those samples.
TEST(MotionFrameJob, AtSampleTimesEqualsTheStaticPosePyramidBitForBit) {
  const motion::Database db = random_motion_database({.segments = 31, .dimensions = 3, .sample_count = 9});
  const MotionWindow w = window_at(db, {0.37f, 0.61f, 0.13f});
  for (std::uint32_t k = 0; k < 9; ++k) {
    motion::Pose frame_pose(31), static_pose(31);
    // k / 8 is exact in binary, so lookup_sample lands on sample k with alpha 0.
    ASSERT_TRUE((synthesis::MotionPhaseJob{&w, k / 8.0, frame_pose.view()}.Run()));
    std::array<motion::PoseConstView, 8> corners;
    for (std::size_t c = 0; c < 8; ++c) corners[c] = db.node_pose(0, w.location.corner_nodes[c], k);
    ASSERT_TRUE((motion::PyramidJob{corners, &w.weights, static_pose.view()}.Run()));
    EXPECT_EQ(std::memcmp(frame_pose.view().data, static_pose.view().data, static_pose.view().floats().size_bytes()), 0)
        << "sample " << k;
  }
}

TEST(MotionFrameJob, EveryValidateFailure) {
  const motion::Database db = random_motion_database({.segments = 4, .dimensions = 1, .sample_count = 3});
  const MotionWindow w = window_at(db, {0.5f});
  motion::Pose out(4), wrong(5);
  EXPECT_FALSE((synthesis::MotionFrameJob{nullptr, 0.0, out.view()}.Validate()));
  const MotionWindow invalid;
  EXPECT_FALSE((synthesis::MotionFrameJob{&invalid, 0.0, out.view()}.Validate()));
  EXPECT_FALSE((synthesis::MotionFrameJob{&w, std::nan(""), out.view()}.Validate()));
  EXPECT_FALSE((synthesis::MotionFrameJob{&w, INFINITY, out.view()}.Validate()));
  EXPECT_FALSE((synthesis::MotionFrameJob{&w, 0.0, {nullptr, 4}}.Validate()));
  EXPECT_FALSE((synthesis::MotionFrameJob{&w, 0.0, wrong.view()}.Validate()));
  float* grid_storage = const_cast<float*>(db.grids()[0].poses.data());
  EXPECT_FALSE((synthesis::MotionFrameJob{&w, 0.0, {grid_storage, 4}}.Validate()));
  EXPECT_TRUE((synthesis::MotionFrameJob{&w, 0.0, out.view()}.Validate()));
  // Run reports the same failures.
  EXPECT_FALSE((synthesis::MotionFrameJob{&w, std::nan(""), out.view()}.Run()));
  EXPECT_FALSE((synthesis::MotionPhaseJob{&w, std::nan(""), out.view()}.Run()));
  EXPECT_FALSE((synthesis::MotionPhaseJob{nullptr, 0.0, out.view()}.Validate()));
  EXPECT_FALSE((synthesis::MotionPhaseJob{&w, 0.0, wrong.view()}.Validate()));
}

TEST(MotionClipJob, FrameCountAndBitIdenticalFrames) {
  EXPECT_EQ(synthesis::finite_motion_frame_count(2.0, 120.0), 241u);
  EXPECT_EQ(synthesis::finite_motion_frame_count(0.0, 30.0), 1u);
  EXPECT_EQ(synthesis::finite_motion_frame_count(1.01, 10.0), 11u);
  EXPECT_EQ(synthesis::finite_motion_frame_count(-1.0, 10.0), 0u);
  EXPECT_EQ(synthesis::finite_motion_frame_count(1.0, 0.0), 0u);
  EXPECT_EQ(synthesis::finite_motion_frame_count(std::nan(""), 10.0), 0u);

  const motion::Database db = random_motion_database({.segments = 10, .dimensions = 2, .sample_count = 12});
  const MotionWindow w = window_at(db, {0.2f, 0.8f});
  const std::size_t frames = synthesis::finite_motion_frame_count(w.duration, 120.0);
  std::vector<float> clip(frames * w.floats_per_pose);
  ASSERT_TRUE((synthesis::MotionClipJob{&w, 120.0, 0.0, frames, clip}.Run()));
  for (std::size_t k = 0; k < frames; ++k) {
    const motion::Pose one = frame(w, static_cast<double>(k) / 120.0);
    EXPECT_EQ(std::memcmp(one.view().data, clip.data() + k * w.floats_per_pose, w.floats_per_pose * sizeof(float)), 0)
        << "frame " << k;
  }
  // The last frame is the last instant not past the end.
  EXPECT_LE((frames - 1) / 120.0, w.duration);
  EXPECT_GT(frames / 120.0, w.duration);
}

TEST(MotionClipJob, EveryValidateFailure) {
  const motion::Database db = random_motion_database({.segments = 4, .dimensions = 1, .sample_count = 3});
  const MotionWindow w = window_at(db, {0.5f});
  std::vector<float> buffer(3 * w.floats_per_pose);
  using J = synthesis::MotionClipJob;
  EXPECT_TRUE((J{&w, 30.0, 0.0, 3, buffer}.Validate()));
  EXPECT_FALSE((J{nullptr, 30.0, 0.0, 3, buffer}.Validate()));
  const MotionWindow invalid;
  EXPECT_FALSE((J{&invalid, 30.0, 0.0, 3, buffer}.Validate()));
  EXPECT_FALSE((J{&w, 0.0, 0.0, 3, buffer}.Validate()));
  EXPECT_FALSE((J{&w, -30.0, 0.0, 3, buffer}.Validate()));
  EXPECT_FALSE((J{&w, std::nan(""), 0.0, 3, buffer}.Validate()));
  EXPECT_FALSE((J{&w, 30.0, INFINITY, 3, buffer}.Validate()));
  EXPECT_FALSE((J{&w, 30.0, 0.0, 0, buffer}.Validate()));
  EXPECT_FALSE((J{&w, 30.0, 0.0, 4, buffer}.Validate()));
  EXPECT_FALSE((J{&w, 30.0, 0.0, 3, std::span<float>()}.Validate()));
  std::span<float> grid_storage(const_cast<float*>(db.grids()[0].poses.data()), 3 * w.floats_per_pose);
  EXPECT_FALSE((J{&w, 30.0, 0.0, 3, grid_storage}.Validate()));
  EXPECT_FALSE((J{&w, 0.0, 0.0, 3, buffer}.Run()));
}

TEST(MotionFrameJob, StaticPoseGridGivesItsPoseAtAnyTime) {
  RandomGridSpec spec;
  spec.kind = motion::MotionKind::kStaticPose;
  spec.sample_count = 1;
  spec.dimensions = 1;
  spec.segments = 3;
  const motion::Database db = random_motion_database(spec);
  const MotionWindow w = window_at(db, {0.0f});
  EXPECT_TRUE(PoseNear(frame(w, 12.5), db.node_pose(0, 0, 0), 1e-6f, 1e-5f));
}

}  // namespace
