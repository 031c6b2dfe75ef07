#include "interpose/motions/gait_builder.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>

#include "interpose/motion/tracker_figure.h"
#include "interpose/motions/clip.h"
#include "interpose/motions/synthetic_walker.h"
#include "interpose_test_helpers.h"
#include "walker_gait_fixture.h"

namespace {

using namespace interpose;
using interpose::testing::walker_gait_set;

TEST(LoopBlending, TakesDoNotLoopButBlendedCyclesDo) {
  for (const motions::CycleReport& r : walker_gait_set().report.cycles) {
    // The raw takes do not repeat: cutting alone would pop at the seam.
    EXPECT_GT(r.seam_position_before, 0.005) << r.clip;
    EXPECT_GT(r.seam_velocity_before, 0.03) << r.clip;
    // Blended: the end meets the shifted start in position and velocity.
    EXPECT_LT(r.seam_position_after, 1e-5) << r.clip;
    EXPECT_LT(r.seam_velocity_after, 0.015) << r.clip;
    EXPECT_LT(r.seam_velocity_after, r.seam_velocity_before / 3.0) << r.clip;
    // A walk: the right foot lands half way through the left foot's cycle.
    EXPECT_NEAR(r.right_touchdown_phase, 0.5, 0.01) << r.clip;
  }
}

TEST(LoopBlending, GridCyclesWrapWithContinuousPositionAndVelocity) {
  const motion::Database& db = walker_gait_set().database;
  const motion::MotionGrid& g = db.grids()[0];
  const std::uint32_t n = g.sample_count;
  for (std::uint32_t node = 0; node < g.grid.node_count(); ++node) {
    const motion::Vec3 d = g.cycle_displacements[node];
    // Sample k of the unrolled loop: k in [-1, n]; sample n is sample 0 + d, sample -1 is sample n-1 - d.
    auto at = [&](int k, std::size_t s) {
      if (k < 0) return db.node_pose(0, node, n - 1).position(s) - d;
      if (k >= static_cast<int>(n)) return db.node_pose(0, node, k - n).position(s) + d;
      return db.node_pose(0, node, k).position(s);
    };
    // The take this node was cut from, sampled around the cycle start at the
    // grid's sample spacing: the loop must wrap exactly as the take continues
    // through that instant (same second difference), including the knee's
    // kink at the left foot's landing.
    const motions::CycleReport& r = walker_gait_set().report.cycles[node];
    const motions::Clip take = motions::synthesize_walk({motions::kWalkerSlopesDeg[node], 4.0, 60.0, node + 1});
    const double dt = r.duration / n;
    motion::Pose before(6), at_start(6), after(6);
    motions::sample_clip(take, r.start - dt, before.view());
    motions::sample_clip(take, r.start, at_start.view());
    motions::sample_clip(take, r.start + dt, after.view());
    for (std::size_t s = 0; s < 6; ++s) {
      const motion::Vec3 take_second = after.position(s) - 2.0f * at_start.position(s) + before.position(s);
      const motion::Vec3 seam_second = at(1, s) - 2.0f * at(0, s) + at(-1, s);
      EXPECT_LT(glm::length(seam_second - take_second), 5e-4f) << "node " << node << " segment " << s;
      // And the raw take does not loop: its own end against its start is a jump of centimetres.
      EXPECT_GT(r.seam_position_before, 10.0 * 5e-4);
    }
  }
}

TEST(LoopBlending, CyclePositionsAreRelativeToTheCycleStart) {
  const motion::Database& db = walker_gait_set().database;
  const motion::MotionGrid& g = db.grids()[0];
  for (std::uint32_t node = 0; node < g.grid.node_count(); ++node) {
    const motion::PoseConstView s0 = db.node_pose(0, node, 0);
    EXPECT_NEAR(s0.position(0).x, 0.0f, 1e-6f);
    EXPECT_NEAR(s0.position(0).z, 0.0f, 1e-6f);
    // The lower ankle starts at height 0.
    const auto& left = db.skeleton().sites()[*db.skeleton().find_site("left_foot")];
    const auto& right = db.skeleton().sites()[*db.skeleton().find_site("right_foot")];
    EXPECT_NEAR(std::min(motion::transform_point(s0, left.segment, left.offset).y,
                         motion::transform_point(s0, right.segment, right.offset).y),
                0.0f, 1e-5f);
    // The root ends the cycle near its displacement.
    const motion::PoseConstView last = db.node_pose(0, node, g.sample_count - 1);
    EXPECT_NEAR(last.position(0).z, g.cycle_displacements[node].z * (g.sample_count - 1.0f) / g.sample_count, 0.03f);
  }
}

TEST(GaitGrid, UsesTheLongestCycleAsTheUniformSampleCountAndStoresDurations) {
  const auto& set = walker_gait_set();
  const motion::MotionGrid& g = set.database.grids()[0];
  EXPECT_EQ(g.kind, motion::MotionKind::kCycle);
  EXPECT_EQ(g.grid.node_count(), 5u);
  // The longest cycle is uphill: 1.19 s at 60 Hz -> 72 samples.
  EXPECT_EQ(g.sample_count, static_cast<std::uint32_t>(std::ceil(set.report.cycles[4].duration * 60.0 - 1e-9)));
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_FLOAT_EQ(g.durations[i], static_cast<float>(set.report.cycles[i].duration));
    EXPECT_EQ(g.cycle_displacements[i], set.report.cycles[i].displacement);
  }
}

TEST(GaitGrid, IrregularExamplesAreResampledOntoARegularGrid) {
  const double slopes[] = {-15.0, -5.0, 0.0, 10.0, 15.0};
  std::vector<motions::Clip> clips;
  for (double s : slopes) clips.push_back(motions::synthesize_walk({s, 4.0, 60.0, 9}));
  std::vector<motions::GaitExample> examples;
  // Out of order on purpose: the builder sorts by parameter.
  for (std::size_t i : {3u, 0u, 4u, 2u, 1u}) examples.push_back({&clips[i], static_cast<float>(slopes[i])});
  motions::GaitGridOptions options;
  options.sample_count = 64;
  motions::GaitGridReport report;
  std::string error;
  const auto grid = motions::build_gait_grid(motion::tracker_figure(), examples, options, &report, &error);
  ASSERT_TRUE(grid) << error;
  EXPECT_EQ(grid->grid.axis(0).origin, -15.0f);
  EXPECT_EQ(grid->grid.axis(0).spacing, 7.5f);
  ASSERT_EQ(report.node_parameters.size(), 5u);
  EXPECT_EQ(report.node_parameters[1], -7.5f);
  const std::size_t floats = motion::pose_float_count(6);
  const std::size_t node_floats = 64 * floats;
  auto cycle_of = [&](std::size_t clip) {
    auto c = motions::cut_cycle(motion::tracker_figure(), clips[clip], options.cycle, 64, &error);
    EXPECT_TRUE(c) << error;
    return std::move(*c);
  };
  // Nodes -15, 0 and 15 are examples: copied exactly.
  const std::pair<std::size_t, std::size_t> exact[] = {{0, 0}, {2, 2}, {4, 4}};
  for (auto [node, clip] : exact) {
    const auto c = cycle_of(clip);
    EXPECT_EQ(std::memcmp(grid->poses.data() + node * node_floats, c.poses.data(), node_floats * sizeof(float)), 0)
        << "node " << node;
    EXPECT_EQ(grid->durations[node], c.duration);
  }
  // Node -7.5 lies 3/4 of the way from -15 to -5; node 7.5 3/4 from 0 to 10.
  const std::tuple<std::size_t, std::size_t, std::size_t> between[] = {{1, 0, 1}, {3, 2, 3}};
  for (auto [node, lo, hi] : between) {
    const auto a = cycle_of(lo), b = cycle_of(hi);
    EXPECT_NEAR(grid->durations[node], 0.25f * a.duration + 0.75f * b.duration, 1e-6f);
    for (std::uint32_t k = 0; k < 64; k += 9) {
      const motion::PoseConstView got{grid->poses.data() + node * node_floats + k * floats, 6};
      const motion::PoseConstView pa{a.poses.data() + k * floats, 6}, pb{b.poses.data() + k * floats, 6};
      for (std::size_t s = 0; s < 6; ++s) {
        EXPECT_TRUE(interpose::testing::VecNear(got.position(s), motion::lerp(pa.position(s), pb.position(s), 0.75f), 1e-6f));
        EXPECT_TRUE(interpose::testing::QuatNear(got.orientation(s), motion::slerp(pa.orientation(s), pb.orientation(s), 0.75f), 1e-6f));
      }
    }
  }
}

// Any skeleton: feet given as segment names (as a BVH skeleton would have them).
TEST(GaitGrid, FootPointsMayBeSegmentsOfAnotherSkeleton) {
  std::vector<motion::SegmentDef> segments(motion::tracker_figure().segments().begin(), motion::tracker_figure().segments().end());
  segments.push_back({"LeftAnkle", 4, motion::LinkKind::kRigid, motion::Vec3(0.0f, -0.45f, 0.0f), 0.0f, motion::Vec3(0, -1, 0)});
  segments.push_back({"RightAnkle", 5, motion::LinkKind::kRigid, motion::Vec3(0.0f, -0.45f, 0.0f), 0.0f, motion::Vec3(0, -1, 0)});
  std::string error;
  const auto skeleton = motion::Skeleton::Create(segments, {}, &error);
  ASSERT_TRUE(skeleton) << error;
  const motions::Clip six = motions::synthesize_walk({0.0, 4.0, 60.0, 1});
  motions::Clip eight;
  eight.name = "eight";
  eight.segment_count = 8;
  eight.frame_rate_hz = 60.0;
  for (std::size_t f = 0; f < six.frame_count(); ++f) {
    const motion::PoseView pose = eight.append_frame();
    for (std::size_t s = 0; s < 6; ++s) pose.set_position(s, six.frame(f).position(s)), pose.set_orientation(s, six.frame(f).orientation(s));
    for (std::size_t s : {4u, 5u}) {
      pose.set_orientation(s + 2, six.frame(f).orientation(s));
      pose.set_position(s + 2, motion::transform_point(six.frame(f), s, motion::Vec3(0.0f, -0.45f, 0.0f)));
    }
  }
  motions::CycleOptions by_segment;
  by_segment.left_foot = "LeftAnkle";
  by_segment.right_foot = "RightAnkle";
  const auto a = motions::cut_cycle(*skeleton, eight, by_segment, 0, &error);
  ASSERT_TRUE(a) << error;
  const auto b = motions::cut_cycle(motion::tracker_figure(), six, {}, 0, &error);
  ASSERT_TRUE(b) << error;
  EXPECT_NEAR(a->duration, b->duration, 1e-5);
  EXPECT_NEAR(a->report.start, b->report.start, 1e-5);
}

TEST(GaitGrid, EveryBuildFailureNamesItsCause) {
  const motion::Skeleton& figure = motion::tracker_figure();
  const motions::Clip walk = motions::synthesize_walk({0.0, 4.0, 60.0, 1});
  const motions::Clip other = motions::synthesize_walk({5.0, 4.0, 60.0, 2});
  std::string error;
  auto build = [&](std::vector<motions::GaitExample> examples, motions::GaitGridOptions options = {}) {
    error.clear();
    return motions::build_gait_grid(figure, examples, options, nullptr, &error).has_value();
  };
  EXPECT_FALSE(build({{&walk, 0.0f}}));
  EXPECT_NE(error.find("at least 2 examples"), std::string::npos) << error;
  EXPECT_FALSE(build({{&walk, 0.0f}, {nullptr, 1.0f}}));
  EXPECT_NE(error.find("no clip"), std::string::npos) << error;
  EXPECT_FALSE(build({{&walk, 1.0f}, {&other, 1.0f}}));
  EXPECT_NE(error.find("same parameter"), std::string::npos) << error;
  EXPECT_FALSE(build({{&walk, 0.0f}, {&other, NAN}}));
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  motions::GaitGridOptions bad_foot;
  bad_foot.cycle.left_foot = "no_such_foot";
  EXPECT_FALSE(build({{&walk, 0.0f}, {&other, 5.0f}}, bad_foot));
  EXPECT_NE(error.find("no_such_foot"), std::string::npos) << error;
  motions::GaitGridOptions one_node;
  one_node.grid_nodes = 1;
  EXPECT_FALSE(build({{&walk, 0.0f}, {&other, 5.0f}}, one_node));

  // A figure standing still is not a walk.
  motions::Clip standing;
  standing.name = "standing";
  standing.segment_count = 6;
  standing.frame_rate_hz = 60.0;
  for (int f = 0; f < 120; ++f) {
    const motion::PoseView pose = standing.append_frame();
    std::memcpy(pose.data, walk.frame(0).data, walk.floats_per_pose() * sizeof(float));
  }
  EXPECT_FALSE(build({{&walk, 0.0f}, {&standing, 5.0f}}));
  EXPECT_NE(error.find("example 1"), std::string::npos) << error;
  EXPECT_NE(error.find("not a walk"), std::string::npos) << error;
  // Too short for two landings of the left foot plus the blend window.
  motions::Clip short_take = walk;
  short_take.name = "short";
  short_take.poses.resize(40 * walk.floats_per_pose());
  EXPECT_FALSE(build({{&walk, 0.0f}, {&short_take, 5.0f}}));
  EXPECT_NE(error.find("short"), std::string::npos) << error;
  // Wrong skeleton.
  motions::Clip wrong = walk;
  wrong.segment_count = 3;
  wrong.poses.resize(wrong.floats_per_pose() * 100);
  EXPECT_FALSE(build({{&walk, 0.0f}, {&wrong, 5.0f}}));
  // Bad blend fraction.
  motions::GaitGridOptions bad_blend;
  bad_blend.cycle.blend_fraction = 1.5;
  EXPECT_FALSE(build({{&walk, 0.0f}, {&other, 5.0f}}, bad_blend));
  EXPECT_NE(error.find("blend fraction"), std::string::npos) << error;
}

}  // namespace

namespace {

TEST(MeasureGait, RecoversTheWalkersSlopeSpeedAndNoTurn) {
  using namespace interpose;
  for (double slope : motions::kWalkerSlopesDeg) {
    const motions::Clip take = motions::synthesize_walk({slope, 4.0, 60.0, 3});
    std::string error;
    const auto m = motions::measure_gait(motion::tracker_figure(), take, {}, &error);
    ASSERT_TRUE(m) << error;
    const auto gait = motions::walker_gait(slope);
    EXPECT_NEAR(m->slope_deg, slope, 0.2) << slope;
    EXPECT_NEAR(m->speed_m_s, 2.0 * gait.step_length_m / gait.cycle_seconds, 0.02) << slope;
    EXPECT_NEAR(m->turn_rate_deg_s, 0.0, 0.5) << slope;
    EXPECT_GE(m->footprints, 6u);
  }
}

TEST(MeasureGait, MeasuresATurnFromTheHeading) {
  using namespace interpose;
  // Rotate a straight take progressively about y (a constant turn of 10 deg/s).
  const motions::Clip straight = motions::synthesize_walk({0.0, 4.0, 60.0, 3});
  motions::Clip turning = straight;
  const float rate = 10.0f * 3.14159265f / 180.0f;
  motion::Vec3 position(0.0f);
  for (std::size_t f = 0; f < turning.frame_count(); ++f) {
    const float heading = rate * static_cast<float>(f / 60.0);
    const motion::Quat turn = glm::angleAxis(heading, motion::Vec3(0, 1, 0));
    // Integrate the straight take's root velocity along the turned heading.
    if (f > 0) position += turn * (straight.frame(f).position(0) - straight.frame(f - 1).position(0));
    const motion::PoseView pose = turning.frame(f);
    const motion::Vec3 root = straight.frame(f).position(0);
    for (std::size_t s = 0; s < 6; ++s) {
      pose.set_position(s, position + turn * (straight.frame(f).position(s) - root));
      pose.set_orientation(s, turn * straight.frame(f).orientation(s));
    }
  }
  std::string error;
  const auto m = motions::measure_gait(motion::tracker_figure(), turning, {}, &error);
  ASSERT_TRUE(m) << error;
  EXPECT_NEAR(m->turn_rate_deg_s, 10.0, 1.5);
}

}  // namespace

namespace {

using namespace interpose;

// A foot that steps once per second at 120 Hz: 0.4 s of swing (0.5 m forward,
// smooth speed profile peaking near 2.5 m/s), 0.6 s of stance with +-1 mm of
// seeded per-frame marker jitter on every axis (stance speeds up to ~0.6 m/s,
// above and below the 0.3 m/s threshold many times per stance).
motions::Clip noisy_foot(std::vector<double>* true_touchdowns) {
  motions::Clip clip;
  clip.name = "noisy_foot";
  clip.segment_count = 1;
  clip.frame_rate_hz = 120.0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> jitter(-0.0015f, 0.0015f);
  const int steps = 6;
  for (int f = 0; f <= steps * 120; ++f) {
    const double t = f / 120.0;
    const double phase = t - std::floor(t);
    const int step = static_cast<int>(std::floor(t));
    double x = 0.5 * step;
    bool stance = true;
    if (phase < 0.4) {
      const double s = phase / 0.4;
      x += 0.5 * s * s * (3.0 - 2.0 * s);  // smoothstep swing
      stance = false;
    } else {
      x += 0.5;
    }
    motion::Vec3 p(static_cast<float>(x), 0.05f, 0.0f);
    if (stance) p += motion::Vec3(jitter(rng), jitter(rng), jitter(rng));
    clip.append_frame().set_position(0, p);
  }
  for (int step = 0; step < steps; ++step) true_touchdowns->push_back(step + 0.4);
  return clip;
}

TEST(Touchdowns, HysteresisGivesOneTouchdownPerNoisyStance) {
  std::vector<double> truth;
  const motions::Clip clip = noisy_foot(&truth);
  const motions::BodyPoint foot{0, motion::Vec3(0.0f)};
  const double threshold = 0.3;
  const std::vector<double> plain = motions::touchdown_times(clip, foot, threshold, 1.0);
  const std::vector<double> found = motions::touchdown_times(clip, foot, threshold);
  std::printf("noisy foot, %zu stances: %zu touchdowns without hysteresis, %zu with (release %.1f x threshold)\n",
              truth.size(), plain.size(), found.size(), motions::kContactReleaseFactor);
  EXPECT_GT(plain.size(), 2 * truth.size()) << "the jitter must split stances without hysteresis";
  ASSERT_EQ(found.size(), truth.size());
  // Each touchdown lands where the swing slows through the threshold, just before the stance starts.
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LE(found[i], truth[i] + 1.0 / 120.0) << i;
    EXPECT_GE(found[i], truth[i] - 0.05) << i;
  }
  // Without noise hysteresis changes nothing.
  motions::Clip clean = clip;
  for (std::size_t f = 0; f < clean.frame_count(); ++f) {
    motion::Vec3 p = clean.frame(f).position(0);
    p.y = 0.05f;
    p.z = 0.0f;
    const double phase = f / 120.0 - std::floor(f / 120.0);
    if (phase >= 0.4) p.x = static_cast<float>(0.5 * std::floor(f / 120.0) + 0.5);
    clean.frame(f).set_position(0, p);
  }
  EXPECT_EQ(motions::touchdown_times(clean, foot, threshold), motions::touchdown_times(clean, foot, threshold, 1.0));
}

// The built-in walker's takes have clean contacts: hysteresis finds the same
// touchdowns as the plain detector, so the built-in gait grid (and the
// default database) is unchanged by it.
TEST(Touchdowns, HysteresisKeepsTheWalkerTouchdowns) {
  const motions::CycleOptions options;
  std::string error;
  const auto left = motions::find_body_point(motion::tracker_figure(), options.left_foot, &error);
  const auto right = motions::find_body_point(motion::tracker_figure(), options.right_foot, &error);
  ASSERT_TRUE(left && right) << error;
  for (std::size_t i = 0; i < std::size(motions::kWalkerSlopesDeg); ++i) {
    const motions::Clip take =
        motions::synthesize_walk({motions::kWalkerSlopesDeg[i], 4.0, 60.0, static_cast<std::uint32_t>(i + 1)});
    const motion::Vec3 travel = take.frame(take.frame_count() - 1).position(0) - take.frame(0).position(0);
    const double threshold = options.contact_speed_fraction * std::hypot(travel.x, travel.z) / take.duration();
    for (const motions::BodyPoint& foot : {*left, *right}) {
      const auto found = motions::touchdown_times(take, foot, threshold);
      EXPECT_GE(found.size(), 3u);
      EXPECT_EQ(found, motions::touchdown_times(take, foot, threshold, 1.0)) << motions::kWalkerSlopesDeg[i];
    }
  }
}

}  // namespace
