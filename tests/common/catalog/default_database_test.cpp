#include "interpose/catalog/default_database.h"

#include <gtest/gtest.h>

#include <cstring>

#include "interpose/motion/tracker_figure.h"
#include "interpose/reach/reach_query.h"
#include "interpose_test_helpers.h"

namespace interpose::catalog {
namespace {

const motion::Database& default_db() {
  static const motion::Database db = [] {
    std::string error;
    auto built = build_default_database(nullptr, &error);
    EXPECT_TRUE(built) << error;
    return std::move(*built);
  }();
  return db;
}

TEST(DefaultDatabase, HoldsTheThreeGridsOnTheTrackerFigure) {
  const motion::Database& db = default_db();
  EXPECT_EQ(db.skeleton(), motion::tracker_figure());
  const motion::MotionGrid* reach = db.find_grid(kReachGrid);
  const motion::MotionGrid* examples = db.find_grid(kReachExamplesGrid);
  const motion::MotionGrid* walk = db.find_grid(kWalkGrid);
  ASSERT_NE(reach, nullptr);
  ASSERT_NE(examples, nullptr);
  ASSERT_NE(walk, nullptr);
  EXPECT_EQ(reach->kind, motion::MotionKind::kStaticPose);
  EXPECT_EQ(reach->grid.dimensions(), 3u);
  EXPECT_EQ(reach->parameter_site, "right_hand");
  EXPECT_EQ(examples->grid.dimensions(), 1u);
  EXPECT_EQ(walk->kind, motion::MotionKind::kCycle);
  EXPECT_EQ(walk->grid.dimensions(), 1u);
  EXPECT_GT(walk->sample_count, 10u);
  EXPECT_EQ(walk->cycle_displacements.size(), walk->grid.node_count());
}

TEST(DefaultDatabase, BuildIsDeterministicToTheBit) {
  std::string error;
  auto again = build_default_database(nullptr, &error);
  ASSERT_TRUE(again) << error;
  const motion::Database& first = default_db();
  ASSERT_EQ(first.grids().size(), again->grids().size());
  for (std::size_t g = 0; g < first.grids().size(); ++g) {
    const auto& a = first.grids()[g];
    const auto& b = again->grids()[g];
    EXPECT_EQ(a.name, b.name);
    ASSERT_EQ(a.poses.size(), b.poses.size()) << a.name;
    EXPECT_EQ(std::memcmp(a.poses.data(), b.poses.data(), a.poses.size() * sizeof(float)), 0) << a.name;
    EXPECT_EQ(a.durations, b.durations) << a.name;
  }
}

TEST(DefaultDatabase, ReachGridPlacesTheHandOnATargetInside) {
  const motion::Database& db = default_db();
  std::string error;
  auto space = reach::ReachSpace::Create(db.skeleton(), *db.find_grid(kReachGrid), &error);
  ASSERT_TRUE(space) << error;
  const motion::Vec3 target = 0.5f * (space->lower() + space->upper());
  motion::Pose pose(db.skeleton().segment_count());
  reach::ReachOutcome outcome;
  reach::ReachJob job;
  job.space = &*space;
  job.target = target;
  job.output = pose.view();
  job.outcome = &outcome;
  ASSERT_TRUE(job.Run()) << job.Run().error;
  EXPECT_FALSE(outcome.clamped());
  EXPECT_TRUE(testing::VecNear(space->site_position(pose), target, 0.010f));
}

TEST(DefaultDatabase, HoldsTheReachMotionGridAndKeepsTheOtherGrids) {
  const motion::Database& db = default_db();
  const motion::MotionGrid* motion_grid = db.find_grid(kReachMotionGrid);
  ASSERT_NE(motion_grid, nullptr);
  EXPECT_EQ(motion_grid->kind, motion::MotionKind::kFinite);
  EXPECT_EQ(motion_grid->grid.dimensions(), 3u);
  EXPECT_EQ(motion_grid->grid.node_count(), 18u);  // two planes of nine goals (paper Fig. 5a)
  EXPECT_EQ(motion_grid->parameter_site, "right_hand");
  EXPECT_EQ(motion_grid->key_times.size(), 18u);
  EXPECT_EQ(motion_grid->durations.size(), 18u);
  EXPECT_GT(motion_grid->sample_count, 2u);
  // The earlier grids come first, unchanged in order.
  ASSERT_GE(db.grids().size(), 4u);
  EXPECT_EQ(db.grids()[0].name, kReachGrid);
  EXPECT_EQ(db.grids()[1].name, kReachExamplesGrid);
  EXPECT_EQ(db.grids()[2].name, kWalkGrid);
  EXPECT_EQ(db.grids()[3].name, kReachMotionGrid);
}

}  // namespace
}  // namespace interpose::catalog
