#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "interpose/motion/database.h"
#include "interpose_test_helpers.h"
#include "reach_fixture.h"

namespace interpose::reach {
namespace {

using ::testing::HasSubstr;

std::string build_error(const ReachExamples& examples, const ReachGridOptions& options = {}) {
  std::string error;
  const auto build = build_reach_grid(examples, options, &error);
  EXPECT_FALSE(build.has_value());
  return error;
}

TEST(ReachBuilder, EveryNodeReproducesItsCoordinateByForwardKinematics) {
  const ReachBuild& build = test::default_build();
  const motion::RegularGrid& grid = build.grid.grid;
  ASSERT_GE(grid.node_count(), 8u * 8u * 4u);
  const std::size_t floats = motion::pose_float_count(motion::tracker::kSegmentCount);
  float worst = 0.0f;
  for (std::uint32_t node = 0; node < grid.node_count(); ++node) {
    std::array<float, 3> g{};
    grid.node_parameter(node, g);
    const motion::PoseConstView pose{build.grid.poses.data() + node * floats, motion::tracker::kSegmentCount};
    const float residual = glm::length(test::site_of(pose) - Vec3(g[0], g[1], g[2]));
    worst = std::max(worst, residual);
    EXPECT_NEAR(build.report.node_residual_m[node], residual, 1e-6f) << "node " << node;
  }
  EXPECT_LE(worst, 1e-5f);
  EXPECT_FLOAT_EQ(build.report.max_residual_m, *std::max_element(build.report.node_residual_m.begin(), build.report.node_residual_m.end()));
}

TEST(ReachBuilder, GridIsRuntimeDataForADatabaseWithReportedBytesAndAccuracy) {
  const ReachBuild& build = test::default_build();
  EXPECT_EQ(build.grid.name, "reach");
  EXPECT_EQ(build.grid.parameter_site, "right_hand");
  EXPECT_EQ(build.grid.parameter_names, (std::vector<std::string>{"hand_x_m", "hand_y_m", "hand_z_m"}));
  EXPECT_EQ(build.grid.kind, motion::MotionKind::kStaticPose);
  EXPECT_EQ(build.report.grid_bytes, build.grid.poses.size() * sizeof(float));
  EXPECT_GT(build.report.accuracy.cell_centre_p95_m, 0.0f);
  EXPECT_LE(build.report.accuracy.cell_centre_p95_m, 0.010f);
  std::string error;
  const auto db = motion::Database::Create(motion::tracker_figure(), {build.grid}, &error);
  ASSERT_TRUE(db.has_value()) << error;
  EXPECT_NE(db->find_grid("reach"), nullptr);
  for (int d = 0; d < 3; ++d) EXPECT_FLOAT_EQ(build.grid.grid.axis(d).spacing, ReachGridOptions{}.spacing[d]);
}

TEST(ReachBuilder, NodePosesObeyTheSkeletonUnlessAskedNotTo) {
  const ReachSpace& space = test::default_space();
  float worst = 0.0f;
  for (std::uint32_t node = 0; node < space.grid->grid.node_count(); ++node)
    worst = std::max(worst, max_relative_limb_length_error(motion::tracker_figure(), space.node_pose(node)));
  EXPECT_LE(worst, 1e-5f);

  ReachGridOptions raw;
  raw.exact_limb_lengths = false;
  std::string error;
  const auto build = build_reach_grid(test::default_session(), raw, &error);
  ASSERT_TRUE(build.has_value()) << error;
  EXPECT_LE(build->report.max_residual_m, 1e-5f);
  const auto raw_space = ReachSpace::Create(motion::tracker_figure(), build->grid, &error);
  ASSERT_TRUE(raw_space.has_value()) << error;
  float raw_worst = 0.0f;
  for (std::uint32_t node = 0; node < raw_space->grid->grid.node_count(); ++node)
    raw_worst = std::max(raw_worst, max_relative_limb_length_error(motion::tracker_figure(), raw_space->node_pose(node)));
  EXPECT_GT(raw_worst, 1e-3f);  // interpolated examples shorten the line links
}

TEST(ReachBuilder, DefaultBuildIsDeterministic) {
  const ReachBuild again = build_default_reach_grid();
  EXPECT_EQ(again.grid.grid, test::default_build().grid.grid);
  EXPECT_EQ(again.grid.poses, test::default_build().grid.poses);
}

TEST(ReachBuilder, CoarserSpacingStoresLessAndIsLessAccurate) {
  ReachGridOptions coarse;
  coarse.spacing = {0.08f, 0.10f, 0.08f};
  std::string error;
  const auto build = build_reach_grid(test::default_session(), coarse, &error);
  ASSERT_TRUE(build.has_value()) << error;
  EXPECT_LT(build->report.grid_bytes, test::default_build().report.grid_bytes / 4);
  EXPECT_GT(build->report.accuracy.cell_centre_p95_m, test::default_build().report.accuracy.cell_centre_p95_m);
  EXPECT_LE(build->report.max_residual_m, 1e-5f);
}

TEST(ReachBuilder, RejectsNonFiniteValueNamingTheExample) {
  ReachExamples examples = test::default_session();
  examples.examples[17].pose.set_position(2, Vec3(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f));
  const std::string error = build_error(examples);
  EXPECT_THAT(error, HasSubstr("example 17"));
  EXPECT_THAT(error, HasSubstr("non-finite"));
}

TEST(ReachBuilder, RejectsNonUnitQuaternionNamingTheExample) {
  ReachExamples examples = test::default_session();
  examples.examples[5].pose.set_orientation(1, motion::Quat(1.2f, 0.0f, 0.0f, 0.0f));
  const std::string error = build_error(examples);
  EXPECT_THAT(error, HasSubstr("example 5"));
  EXPECT_THAT(error, HasSubstr("non-unit"));
  EXPECT_THAT(error, HasSubstr("chest"));
}

TEST(ReachBuilder, RejectsALineWhoseOutputDoesNotAdvance) {
  {  // zero-length interval: the same example twice in a row
    ReachExamples examples = test::default_session();
    auto& line = examples.planes[1][3];
    line.insert(line.begin() + 4, line[4]);
    const std::string error = build_error(examples);
    EXPECT_THAT(error, HasSubstr("example " + std::to_string(line[4])));
    EXPECT_THAT(error, HasSubstr("plane 1 line 3"));
    EXPECT_THAT(error, HasSubstr("does not advance"));
  }
  {  // reversed interval: two samples swapped
    ReachExamples examples = test::default_session();
    auto& line = examples.planes[2][6];
    std::swap(line[3], line[4]);
    const std::string error = build_error(examples);
    EXPECT_THAT(error, HasSubstr("plane 2 line 6"));
    EXPECT_THAT(error, HasSubstr("does not advance"));
  }
}

TEST(ReachBuilder, RejectsAGridCellThatNoExamplesBound) {
  ReachGridOptions options;
  const motion::RegularGrid& g = test::default_build().grid.grid;
  options.axes = std::array<motion::GridAxis, 3>{g.axis(0), g.axis(1), g.axis(2)};
  (*options.axes)[0].nodes += 3;  // beyond the left end of the lines
  const std::string error = build_error(test::default_session(), options);
  EXPECT_THAT(error, HasSubstr("not bounded"));
  EXPECT_THAT(error, HasSubstr("line"));

  ReachGridOptions deep = options;
  deep.axes = std::array<motion::GridAxis, 3>{g.axis(0), g.axis(1), g.axis(2)};
  (*deep.axes)[2].origin -= 0.2f;  // in front of... behind the first plane
  EXPECT_THAT(build_error(test::default_session(), deep), HasSubstr("not bounded"));
  std::string cloud_error;
  EXPECT_FALSE(build_reach_grid_from_cloud(test::default_session(), deep, &cloud_error).has_value());
  EXPECT_THAT(cloud_error, HasSubstr("not bounded"));
}

TEST(ReachBuilder, RejectsMismatchedSkeletons) {
  std::string error;
  std::vector<motion::SegmentDef> segments(motion::tracker_figure().segments().begin(), motion::tracker_figure().segments().end());
  segments[2].length += 0.05f;  // a longer left upper arm
  std::vector<motion::SiteDef> sites(motion::tracker_figure().sites().begin(), motion::tracker_figure().sites().end());
  const auto other = motion::Skeleton::Create(segments, sites, &error);
  ASSERT_TRUE(other.has_value()) << error;
  ReachExamples examples = test::default_session();
  examples.examples[42].skeleton = &*other;
  const std::string mismatch = build_error(examples);
  EXPECT_THAT(mismatch, HasSubstr("example 42"));
  EXPECT_THAT(mismatch, HasSubstr("different skeleton"));

  ReachExamples wrong_count = test::default_session();
  wrong_count.examples[7].pose = motion::Pose(5);
  const std::string count = build_error(wrong_count);
  EXPECT_THAT(count, HasSubstr("example 7"));
  EXPECT_THAT(count, HasSubstr("segments"));
}

TEST(ReachBuilder, UnstructuredCloudGivesTheSameAccuracyClass) {
  const ReachExamples& structured = test::default_session();
  ReachExamples cloud;
  cloud.skeleton = structured.skeleton;
  cloud.site = structured.site;
  std::vector<std::size_t> order(structured.examples.size());
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  for (std::size_t i : order) cloud.examples.push_back(structured.examples[i]);
  ASSERT_TRUE(cloud.planes.empty());
  // Without structure the structured builder refuses, the cloud builder works.
  std::string error;
  EXPECT_FALSE(build_reach_grid(cloud, {}, &error).has_value());
  EXPECT_THAT(error, HasSubstr("planes"));

  const motion::RegularGrid& g = test::default_build().grid.grid;
  ReachGridOptions options;
  options.axes = std::array<motion::GridAxis, 3>{g.axis(0), g.axis(1), g.axis(2)};
  const auto build = build_reach_grid_from_cloud(cloud, options, &error);
  ASSERT_TRUE(build.has_value()) << error;
  const ReachAccuracy& a = build->report.accuracy;
  const ReachAccuracy& reference = test::default_build().report.accuracy;
  EXPECT_LE(a.cell_centre_p95_m, 0.010f);
  EXPECT_LE(a.cell_centre_p95_m, 2.0f * reference.cell_centre_p95_m);
  EXPECT_LE(test::quantile(build->report.node_residual_m, 0.95), 1e-5f);
  EXPECT_LE(build->report.max_residual_m, 1e-4f);
  // Same actor, same poses: the two grids agree closely node by node.
  std::string space_error;
  const auto space = ReachSpace::Create(motion::tracker_figure(), build->grid, &space_error);
  ASSERT_TRUE(space.has_value()) << space_error;
  std::vector<float> chest_difference;
  for (std::uint32_t node = 0; node < g.node_count(); ++node)
    chest_difference.push_back(glm::length(space->node_pose(node).position(motion::tracker::kChest) -
                                           test::default_space().node_pose(node).position(motion::tracker::kChest)));
  EXPECT_LE(test::quantile(chest_difference, 0.95), 0.02f);
}

TEST(ReachBuilder, UnstructuredCloudWithoutAxesUsesTheBoundedPartOfItsBox) {
  ReachExamples cloud = test::default_session();
  cloud.planes.clear();
  std::string error;
  const auto build = build_reach_grid_from_cloud(cloud, {}, &error);
  ASSERT_TRUE(build.has_value()) << error;
  const motion::RegularGrid& g = build->grid.grid;
  for (int d = 0; d < 3; ++d) EXPECT_GE(g.axis(d).nodes, 4u) << "dimension " << d;
  EXPECT_LE(build->report.accuracy.cell_centre_p95_m, 0.010f);
  // A cloud too small to bound a single cell is rejected.
  ReachExamples tiny = cloud;
  tiny.examples.resize(3);
  EXPECT_FALSE(build_reach_grid_from_cloud(tiny, {}, &error).has_value());
  EXPECT_FALSE(error.empty());
}

TEST(ReachBuilder, ExampleGridHoldsEveryExampleAsCaptured) {
  std::string error;
  const auto examples = build_example_grid(test::default_session(), "reach_examples", &error);
  ASSERT_TRUE(examples.has_value()) << error;
  EXPECT_EQ(examples->grid.node_count(), test::default_session().examples.size());
  const auto db = motion::Database::Create(motion::tracker_figure(), {test::default_build().grid, *examples}, &error);
  ASSERT_TRUE(db.has_value()) << error;
  const motion::MotionGrid default_examples = build_default_example_grid();
  EXPECT_EQ(default_examples.name, "reach_examples");
  EXPECT_EQ(default_examples.poses, examples->poses);
  const auto f = test::default_session().examples[123].pose.view().floats();
  const motion::PoseConstView stored = db->node_pose(1, 123, 0);
  EXPECT_TRUE(std::equal(f.begin(), f.end(), stored.data));
}

}  // namespace
}  // namespace interpose::reach
