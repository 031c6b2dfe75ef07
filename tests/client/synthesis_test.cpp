// Client synthesis: pure, deterministic, and faithful to the grid's nodes.
#include <gtest/gtest.h>

#include <cstring>

#include "interpose/client/synthesis.h"
#include "demo_database.h"
#include "interpose/wire/quantize.h"
#include "interpose_test_helpers.h"

namespace interpose::testing {
namespace {

const motion::Database& db() {
  static const motion::Database database = test::make_demo_database(3, 8);
  return database;
}

TEST(Synthesis, StaticGridAtANodeReproducesTheNodePose) {
  const std::size_t segments = db().skeleton().segment_count();
  motion::Pose out(segments);
  float params[3];
  db().grids()[0].grid.node_parameter(13, params);  // the centre node of 3x3x3
  ASSERT_TRUE(client::synthesize_grid(db(), 0, params, 0.0, out.view()));
  EXPECT_TRUE(PoseNear(out.view(), db().node_pose(0, 13, 0), 1e-5f, 1e-4f));
}

TEST(Synthesis, MotionGridAtAKeyReproducesTheSample) {
  const std::size_t segments = db().skeleton().segment_count();
  motion::Pose out(segments);
  const float amplitude[1] = {35.0f};  // node 1 of the wave grid
  // Sample 2 of 8 of a 1.2 s cycle sits at 0.3 s.
  ASSERT_TRUE(client::synthesize_grid(db(), 1, amplitude, 0.3, out.view()));
  EXPECT_TRUE(PoseNear(out.view(), db().node_pose(1, 1, 2), 1e-4f, 1e-3f));
  // A cycle repeats.
  motion::Pose later(segments);
  ASSERT_TRUE(client::synthesize_grid(db(), 1, amplitude, 0.3 + 1.2 * 3, later.view()));
  EXPECT_TRUE(PoseNear(out.view(), later.view(), 1e-4f, 1e-3f));
}

TEST(Synthesis, IsAPureFunction) {
  client::Synthesizer synthesizer(db());
  pb::ParameterUpdate update;
  const float values[1] = {22.2f};
  std::string error;
  *update.mutable_generic() = *wire::make_generic(1, values, &error);
  update.set_start_ms(1000);
  const std::size_t segments = db().skeleton().segment_count();
  motion::Pose a(segments), b(segments);
  ASSERT_TRUE(synthesizer.synthesize(update, 1437.5, a.view()));
  client::Synthesizer other(db());
  ASSERT_TRUE(other.synthesize(update, 1437.5, b.view()));
  EXPECT_EQ(std::memcmp(a.view().floats().data(), b.view().floats().data(), a.view().floats().size_bytes()), 0);
}

TEST(Synthesis, KindsWhoseGridTheDatabaseLacksFailNamingTheGrid) {
  // The demo database holds "reach" and "wave" only.
  const client::Synthesizer synthesizer(db());
  motion::Pose out(db().skeleton().segment_count());
  pb::ParameterUpdate walk;
  walk.mutable_walk()->set_slope_cdeg(500);
  std::string detail;
  EXPECT_FALSE(synthesizer.synthesize(walk, 0.0, out.view(), &detail));
  EXPECT_NE(detail.find("'walk'"), std::string::npos) << detail;
  pb::ParameterUpdate reach;
  reach.mutable_reach_motion()->set_y_mm(1200);
  EXPECT_FALSE(synthesizer.synthesize(reach, 0.0, out.view(), &detail));
  EXPECT_NE(detail.find("reach_motion"), std::string::npos) << detail;
  EXPECT_FALSE(synthesizer.synthesize(pb::ParameterUpdate{}, 0.0, out.view(), &detail));
  EXPECT_NE(detail.find("no parameter kind"), std::string::npos) << detail;
  // What it has still works.
  pb::ParameterUpdate pose;
  pose.mutable_reach_pose()->set_y_mm(1200);
  EXPECT_TRUE(synthesizer.synthesize(pose, 0.0, out.view()));
}

TEST(Synthesis, BadInputIsRejected) {
  motion::Pose out(db().skeleton().segment_count());
  const float two[2] = {0.0f, 1.0f};
  EXPECT_FALSE(client::synthesize_grid(db(), 0, two, 0.0, out.view()));
  const float nan[3] = {std::nanf(""), 1.0f, 0.3f};
  EXPECT_FALSE(client::synthesize_grid(db(), 0, nan, 0.0, out.view()));
  const float one[1] = {20.0f};
  EXPECT_FALSE(client::synthesize_grid(db(), 1, one, std::numeric_limits<double>::infinity(), out.view()));
  EXPECT_FALSE(client::synthesize_grid(db(), 5, one, 0.0, out.view()));
  motion::Pose wrong(3);
  EXPECT_FALSE(client::synthesize_grid(db(), 1, one, 0.0, wrong.view()));
}

}  // namespace
}  // namespace interpose::testing
