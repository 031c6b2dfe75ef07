// Turning gaits: a synthetic walk bent onto a circular arc turns at a known
// rate; the gait builder measures the turn per cycle, stores cycles relative
// to their start heading with a per-node cycle rotation, and GaitStepJob
// composes the rotations so the figure walks round the curve with no pop at
// the wraps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/motions/clip.h"
#include "interpose/motions/gait_builder.h"
#include "interpose/motions/synthetic_walker.h"
#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_window.h"
#include "interpose_test_helpers.h"
#include "walker_gait_fixture.h"

namespace {

using namespace interpose;
using motion::Quat;
using motion::Vec3;

constexpr double kPi = 3.14159265358979323846;

Quat yaw(double angle) { return glm::angleAxis(static_cast<float>(angle), Vec3(0.0f, 1.0f, 0.0f)); }

// The level synthetic walk (which goes along +z) bent onto an arc of `radius`
// metres turning left (towards +x): each frame is moved rigidly so that the
// root's straight-line progress z becomes arc length, i.e. the frame is turned
// by z / radius about the arc's centre (radius, 0, 0). The heading therefore
// changes by (progress per cycle) / radius each cycle.
motions::Clip turning_walk(double radius, std::uint32_t seed) {
  motions::Clip clip = motions::synthesize_walk({0.0, 4.0, 60.0, seed});
  clip.name = "walk_turning_r" + std::to_string(radius);
  const Vec3 centre(static_cast<float>(radius), 0.0f, 0.0f);
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const motion::PoseView pose = clip.frame(f);
    const float progress = pose.position(0).z;
    const Quat turn = yaw(progress / radius);
    for (std::size_t s = 0; s < clip.segment_count; ++s) {
      const Vec3 local = pose.position(s) - Vec3(0.0f, 0.0f, progress);
      pose.set_position(s, centre + turn * (local - centre));
      pose.set_orientation(s, glm::normalize(turn * pose.orientation(s)));
    }
  }
  return clip;
}

struct TurningGait {
  motions::Clip straight, left;
  motions::GaitGridReport report;
  std::optional<motion::Database> built;
  const motion::Database& database() const { return *built; }
};

constexpr double kRadius = 4.0;

const TurningGait& turning_gait() {
  static const TurningGait set = [] {
    TurningGait t{motions::synthesize_walk({0.0, 4.0, 60.0, 3}), turning_walk(kRadius, 3), {}, std::nullopt};
    const std::vector<motions::GaitExample> examples{{&t.straight, 0.0f}, {&t.left, 1.0f}};
    motions::GaitGridOptions options;
    options.parameter_name = "turn";
    std::string error;
    auto grid = motions::build_gait_grid(motion::tracker_figure(), examples, options, &t.report, &error);
    if (!grid) throw std::runtime_error(error);
    std::vector<motion::MotionGrid> grids;
    grids.push_back(std::move(*grid));
    t.built = motion::Database::Create(motion::tracker_figure(), std::move(grids), &error);
    if (!t.built) throw std::runtime_error(error);
    return t;
  }();
  return set;
}

TEST(TurningGait, TheBuilderMeasuresTheTurnPerCycle) {
  const TurningGait& t = turning_gait();
  ASSERT_EQ(t.report.cycles.size(), 2u);
  EXPECT_EQ(t.report.cycles[0].turn_deg, 0.0) << "the straight walk is straight";
  // Expected: the straight walk's progress over the cut, over the radius.
  const motions::CycleReport& r = t.report.cycles[1];
  motion::Pose a(6), b(6);
  motions::sample_clip(t.straight, r.start, a.view());
  motions::sample_clip(t.straight, r.end, b.view());
  const double expected_deg = (b.position(0).z - a.position(0).z) / kRadius * 180.0 / kPi;
  EXPECT_GT(expected_deg, 10.0) << "a clear turn";
  EXPECT_NEAR(r.turn_deg, expected_deg, 0.3);
  // The loop still blends seamlessly (in the turned frame).
  EXPECT_LT(r.seam_position_after, 1e-4);
  EXPECT_LT(r.seam_velocity_after, 0.03);
}

TEST(TurningGait, GridStoresOneYawPerNodeAndCyclesStartFacingForward) {
  const TurningGait& t = turning_gait();
  const motion::MotionGrid& g = t.database().grids()[0];
  ASSERT_EQ(g.cycle_rotations.size(), 2u);
  EXPECT_EQ(g.cycle_rotations[0], Quat(1.0f, 0.0f, 0.0f, 0.0f)) << "straight node: identity, exactly";
  const double turn = t.report.cycles[1].turn_deg * kPi / 180.0;
  EXPECT_TRUE(interpose::testing::QuatNear(g.cycle_rotations[1], yaw(turn), 1e-5f));
  for (std::uint32_t node = 0; node < 2; ++node) {
    // Sample 0 at the origin (root x, z), facing +z: the root's forward axis
    // has no x component beyond the pelvic yaw of the walk (+-4 degrees).
    const motion::PoseConstView s0 = t.database().node_pose(0, node, 0);
    EXPECT_NEAR(s0.position(0).x, 0.0f, 1e-5f);
    EXPECT_NEAR(s0.position(0).z, 0.0f, 1e-5f);
    const Vec3 forward = s0.orientation(0) * Vec3(0.0f, 0.0f, 1.0f);
    EXPECT_LT(std::fabs(std::atan2(forward.x, forward.z)), 5.0 * kPi / 180.0) << "node " << node;
    // Displacement: forward in the start frame, turning left (towards +x).
    EXPECT_GT(g.cycle_displacements[node].z, 0.5f);
  }
  EXPECT_GT(g.cycle_displacements[1].x, 0.05f) << "the turning cycle ends to the left of its start";
}

// Plays the turning node for several cycles at 120 Hz and checks, in world
// space, that every wrap is as smooth as the rest of the motion.
struct Playback {
  std::vector<motion::Pose> frames;
  std::vector<bool> wrapped;  // frame f completed a cycle
  synthesis::GaitState state;
};

Playback play(const motion::Database& db, float parameter, int frames, double dt) {
  synthesis::MotionWindow window;
  EXPECT_TRUE(synthesis::MotionWindow::Compute(db, 0, {&parameter, 1}, &window));
  Playback p;
  for (int f = 0; f < frames; ++f) {
    motion::Pose pose(6);
    const std::uint64_t before = p.state.completed_cycles;
    const motion::JobStatus s = synthesis::GaitStepJob{&window, f == 0 ? 0.0 : dt, &p.state, pose.view()}.Run();
    EXPECT_TRUE(s) << s.error;
    p.wrapped.push_back(p.state.completed_cycles != before);
    p.frames.push_back(std::move(pose));
  }
  return p;
}

// Largest per-frame step and velocity change (second difference) of any
// segment, over the frames that complete a cycle and over all others.
struct Smoothness {
  double step_at_wrap = 0, step_elsewhere = 0, accel_at_wrap = 0, accel_elsewhere = 0;
  double turn_at_wrap = 0, turn_elsewhere = 0;  // largest per-frame segment rotation, radians
  int wraps = 0;
};

Smoothness smoothness(const Playback& p) {
  Smoothness m;
  for (std::size_t f = 2; f < p.frames.size(); ++f) {
    const bool wrap = p.wrapped[f] || p.wrapped[f - 1];
    m.wraps += p.wrapped[f] ? 1 : 0;
    for (std::size_t s = 0; s < 6; ++s) {
      const Vec3 x0 = p.frames[f - 2].position(s), x1 = p.frames[f - 1].position(s), x2 = p.frames[f].position(s);
      const double step = glm::length(x2 - x1), accel = glm::length(x2 - 2.0f * x1 + x0);
      (wrap ? m.step_at_wrap : m.step_elsewhere) = std::max(wrap ? m.step_at_wrap : m.step_elsewhere, step);
      (wrap ? m.accel_at_wrap : m.accel_elsewhere) = std::max(wrap ? m.accel_at_wrap : m.accel_elsewhere, accel);
      const double turn =
          motion::rotation_angle_between(p.frames[f - 1].orientation(s), p.frames[f].orientation(s));
      (wrap ? m.turn_at_wrap : m.turn_elsewhere) = std::max(wrap ? m.turn_at_wrap : m.turn_elsewhere, turn);
    }
  }
  return m;
}

TEST(TurningGait, WrapsWithoutPopInWorldSpace) {
  const TurningGait& t = turning_gait();
  const Playback p = play(t.database(), 1.0f, 600, 1.0 / 120.0);
  const Smoothness m = smoothness(p);
  ASSERT_GE(m.wraps, 3);
  EXPECT_LE(m.step_at_wrap, 1.05 * m.step_elsewhere) << "position continuous at the wrap";
  EXPECT_LE(m.accel_at_wrap, 1.5 * m.accel_elsewhere) << "velocity continuous at the wrap";
  EXPECT_LE(m.turn_at_wrap, 1.05 * m.turn_elsewhere) << "orientations continuous at the wrap";
  RecordProperty("step_at_wrap_m", std::to_string(m.step_at_wrap));
  RecordProperty("step_elsewhere_m", std::to_string(m.step_elsewhere));

  // The same cycles without their rotations pop at every cycle end: a player
  // (or a grid) that ignored the turn would fail the checks above.
  std::vector<motion::MotionGrid> grids(t.database().grids().begin(), t.database().grids().end());
  grids[0].cycle_rotations.clear();
  std::string error;
  const auto unturned = motion::Database::Create(motion::tracker_figure(), grids, &error);
  ASSERT_TRUE(unturned) << error;
  const Smoothness broken = smoothness(play(*unturned, 1.0f, 600, 1.0 / 120.0));
  // (Without rotations the pop is in the cycle's last interval, which blends
  // towards an unturned sample 0, and at the wrap itself.)
  const double turn_broken = std::max(broken.turn_at_wrap, broken.turn_elsewhere);
  const double turn_intact = std::max(m.turn_at_wrap, m.turn_elsewhere);
  EXPECT_GT(turn_broken, 3.0 * turn_intact);
  EXPECT_GT(std::max(broken.step_at_wrap, broken.step_elsewhere), 1.5 * std::max(m.step_at_wrap, m.step_elsewhere));
}

TEST(TurningGait, HeadingAccumulatesByTheCycleRotationEveryCycle) {
  const TurningGait& t = turning_gait();
  synthesis::MotionWindow window;
  const float parameter = 1.0f;
  ASSERT_TRUE(synthesis::MotionWindow::Compute(t.database(), 0, {&parameter, 1}, &window));
  const double turn = t.report.cycles[1].turn_deg * kPi / 180.0;
  synthesis::GaitState state;
  motion::Pose pose(6);
  for (int cycle = 1; cycle <= 8; ++cycle) {
    ASSERT_TRUE((synthesis::GaitStepJob{&window, window.duration, &state, pose.view()}.Run()));
    EXPECT_EQ(state.completed_cycles, static_cast<std::uint64_t>(cycle));
    EXPECT_TRUE(interpose::testing::QuatNear(state.root_rotation, yaw(cycle * turn), 1e-4f)) << "cycle " << cycle;
  }
  // Eight cycles of a left turn of radius kRadius: the root went round the
  // circle: its distance from the centre stays about the radius.
  const Vec3 start_root = t.database().node_pose(0, 1, 0).position(0);
  const Vec3 centre = start_root + Vec3(static_cast<float>(kRadius), 0.0f, 0.0f);
  const Vec3 root = pose.position(0);
  EXPECT_NEAR(std::hypot(root.x - centre.x, root.z - centre.z), kRadius, 0.1);

  // Half way in parameter: half the turn (slerp of identity and the yaw).
  synthesis::MotionWindow half;
  const float mid = 0.5f;
  ASSERT_TRUE(synthesis::MotionWindow::Compute(t.database(), 0, {&mid, 1}, &half));
  EXPECT_TRUE(interpose::testing::QuatNear(half.cycle_rotation, yaw(0.5 * turn), 1e-5f));
  EXPECT_EQ(window.cycle_rotation, t.database().grids()[0].cycle_rotations[1]) << "exact at a node";
}

TEST(TurningGait, StraightGridsHaveNoRotationsAndPlayAsBefore) {
  // The built-in walker set: every cycle straight, no rotations stored, so
  // its poses and playback are what they were before turning support.
  const auto& set = interpose::testing::walker_gait_set();
  for (const motions::CycleReport& r : set.report.cycles) EXPECT_EQ(r.turn_deg, 0.0) << r.clip;
  EXPECT_TRUE(set.database.grids()[0].cycle_rotations.empty());
  synthesis::MotionWindow window;
  const float slope = 3.0f;
  ASSERT_TRUE(synthesis::MotionWindow::Compute(set.database, 0, {&slope, 1}, &window));
  EXPECT_EQ(window.cycle_rotation, Quat(1.0f, 0.0f, 0.0f, 0.0f));
  synthesis::GaitState state;
  motion::Pose pose(6);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE((synthesis::GaitStepJob{&window, 0.7 * window.duration, &state, pose.view()}.Run()));
  EXPECT_EQ(state.root_rotation, Quat(1.0f, 0.0f, 0.0f, 0.0f));
}

TEST(TurningGait, StepRejectsANonUnitRootRotation) {
  const TurningGait& t = turning_gait();
  synthesis::MotionWindow window;
  const float parameter = 1.0f;
  ASSERT_TRUE(synthesis::MotionWindow::Compute(t.database(), 0, {&parameter, 1}, &window));
  synthesis::GaitState state;
  state.root_rotation = Quat(2.0f, 0.0f, 0.0f, 0.0f);
  motion::Pose pose(6);
  const motion::JobStatus s = synthesis::GaitStepJob{&window, 0.01, &state, pose.view()}.Run();
  EXPECT_FALSE(s);
  EXPECT_NE(std::string(s.error).find("root rotation"), std::string::npos) << s.error;
  EXPECT_EQ(state.phase, 0.0) << "state unchanged on failure";
}

}  // namespace
