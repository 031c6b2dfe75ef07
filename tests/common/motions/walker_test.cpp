#include "interpose/motions/synthetic_walker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "interpose/motion/kinematics.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose_test_helpers.h"
#include "walker_gait_fixture.h"

namespace {

using namespace interpose;

TEST(SyntheticWalker, IsDeterministicAndSeeded) {
  const motions::Clip a = motions::synthesize_walk({7.5, 3.0, 60.0, 3});
  const motions::Clip b = motions::synthesize_walk({7.5, 3.0, 60.0, 3});
  const motions::Clip c = motions::synthesize_walk({7.5, 3.0, 60.0, 4});
  ASSERT_EQ(a.poses.size(), b.poses.size());
  EXPECT_EQ(std::memcmp(a.poses.data(), b.poses.data(), a.poses.size() * sizeof(float)), 0);
  EXPECT_NE(std::memcmp(a.poses.data(), c.poses.data(), a.poses.size() * sizeof(float)), 0);
  EXPECT_EQ(motions::validate_clip(a), "");
  EXPECT_EQ(a.frame_count(), 181u);
}

TEST(SyntheticWalker, EveryFrameHasTheFiguresLimbLengths) {
  const motion::Skeleton& figure = motion::tracker_figure();
  for (double slope : motions::kWalkerSlopesDeg) {
    const motions::Clip clip = motions::synthesize_walk({slope, 3.0, 60.0, 1});
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
      motion::Pose enforced(6);
      std::memcpy(enforced.view().data, clip.frame(f).data, clip.floats_per_pose() * sizeof(float));
      ASSERT_TRUE((motion::LimbLengthJob{&figure, enforced.view()}.Run()));
      EXPECT_TRUE(interpose::testing::PoseNear(enforced, clip.frame(f), 2e-5f, 1e-6f)) << "slope " << slope << " frame " << f;
    }
  }
}

TEST(SyntheticWalker, StanceFootStaysPlantedOnTheSlope) {
  const motion::Skeleton& figure = motion::tracker_figure();
  const auto foot = figure.find_site("left_foot");
  for (double slope : motions::kWalkerSlopesDeg) {
    const motions::Clip clip = motions::synthesize_walk({slope, 3.0, 120.0, 2});
    const double tan_slope = std::tan(slope * 3.14159265358979 / 180.0);
    int planted = 0;
    for (std::size_t f = 1; f < clip.frame_count(); ++f) {
      const auto& site = figure.sites()[*foot];
      const motion::Vec3 a = motion::transform_point(clip.frame(f - 1), site.segment, site.offset);
      const motion::Vec3 b = motion::transform_point(clip.frame(f), site.segment, site.offset);
      if (glm::length(b - a) > 1e-6f) continue;
      ++planted;
      // On the ground plane, ankle height 5 cm above it: the IK reached its target.
      EXPECT_NEAR(b.y, b.z * tan_slope + 0.05, 1e-4) << "slope " << slope << " frame " << f;
    }
    // Planted 60 % of the time (minus the frames at each landing).
    EXPECT_GT(planted, static_cast<int>(0.5 * clip.frame_count())) << "slope " << slope;
  }
}

TEST(SyntheticWalker, ArmsSwingInCounterPhaseToTheLegs) {
  const motion::Skeleton& figure = motion::tracker_figure();
  const motions::Clip clip = motions::synthesize_walk({0.0, 3.0, 60.0, 5});
  const auto& lhand = figure.sites()[*figure.find_site("left_hand")];
  const auto& lfoot = figure.sites()[*figure.find_site("left_foot")];
  // Correlation of (hand z - hips z) with (foot z - hips z) is strongly negative.
  double sxy = 0, sxx = 0, syy = 0, mx = 0, my = 0;
  const std::size_t n = clip.frame_count();
  std::vector<double> xs, ys;
  for (std::size_t f = 0; f < n; ++f) {
    const float hips = clip.frame(f).position(0).z;
    xs.push_back(motion::transform_point(clip.frame(f), lhand.segment, lhand.offset).z - hips);
    ys.push_back(motion::transform_point(clip.frame(f), lfoot.segment, lfoot.offset).z - hips);
    mx += xs.back() / n, my += ys.back() / n;
  }
  for (std::size_t f = 0; f < n; ++f) sxy += (xs[f] - mx) * (ys[f] - my), sxx += (xs[f] - mx) * (xs[f] - mx), syy += (ys[f] - my) * (ys[f] - my);
  EXPECT_LT(sxy / std::sqrt(sxx * syy), -0.8);
}

TEST(SyntheticWalker, TorsoLeansForwardMoreUphill) {
  double previous = -1.0;
  for (double slope : motions::kWalkerSlopesDeg) {
    const motions::Clip clip = motions::synthesize_walk({slope, 3.0, 60.0, 1});
    double lean = 0.0;  // mean forward offset of the chest over the hips
    for (std::size_t f = 0; f < clip.frame_count(); ++f) lean += clip.frame(f).position(1).z - clip.frame(f).position(0).z;
    lean /= clip.frame_count();
    EXPECT_GT(lean, previous) << "slope " << slope;
    previous = lean;
  }
}

TEST(SyntheticWalker, RejectsOptionsOutOfRange) {
  EXPECT_THROW(motions::synthesize_walk({25.0, 4.0, 60.0, 1}), std::invalid_argument);
  EXPECT_THROW(motions::synthesize_walk({0.0, 1.0, 60.0, 1}), std::invalid_argument);
  EXPECT_THROW(motions::synthesize_walk({0.0, 4.0, 0.0, 1}), std::invalid_argument);
  EXPECT_THROW(motions::synthesize_walk({std::nan(""), 4.0, 60.0, 1}), std::invalid_argument);
}

// Measured by the gait builder from the takes (not the generator's parameters).
TEST(SyntheticGait, CycleDurationAndStepLengthAreMonotonicInSlope) {
  const auto& set = interpose::testing::walker_gait_set();
  ASSERT_EQ(set.report.cycles.size(), 5u);
  for (std::size_t i = 1; i < 5; ++i) {
    const auto& lower = set.report.cycles[i - 1];
    const auto& upper = set.report.cycles[i];
    EXPECT_GT(upper.duration, lower.duration + 0.02) << "uphill cycles are longer";
    const double lower_step = 0.5 * std::hypot(lower.displacement.x, lower.displacement.z);
    const double upper_step = 0.5 * std::hypot(upper.displacement.x, upper.displacement.z);
    EXPECT_LT(upper_step, lower_step - 0.01) << "uphill steps are shorter";
    EXPECT_GT(upper.displacement.y, lower.displacement.y) << "the root climbs more per cycle uphill";
  }
  // And they agree with the nominal gait to sub-frame precision (1/60 s frames).
  for (std::size_t i = 0; i < 5; ++i) {
    const auto gait = motions::walker_gait(motions::kWalkerSlopesDeg[i]);
    EXPECT_NEAR(set.report.cycles[i].duration, gait.cycle_seconds, 0.004) << i;
    EXPECT_NEAR(std::hypot(set.report.cycles[i].displacement.x, set.report.cycles[i].displacement.z),
                2.0 * gait.step_length_m, 0.005) << i;
  }
}

}  // namespace
