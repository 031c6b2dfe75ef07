// The load generator behind interpose-bots, small: every delivery accounted for.
#include <gtest/gtest.h>

#include "client_test_support.h"
#include "interpose/client/load_generator.h"

namespace interpose::testing {
namespace {

class LoadGenerator : public ::testing::TestWithParam<std::size_t> {};

TEST_P(LoadGenerator, AccountsForEveryDelivery) {
  TestServer server;
  client::LoadOptions options;
  options.threads = GetParam();
  options.port = server.port();
  options.bots = 4;
  options.rate_hz = 20;
  options.warmup = std::chrono::milliseconds(100);
  options.duration = std::chrono::milliseconds(400);
  options.drain = std::chrono::milliseconds(300);
  const client::LoadReport report = client::run_load(options);
  EXPECT_EQ(report.joined, 4u) << report.error_detail;
  EXPECT_EQ(report.errors, 0u) << report.error_detail;
  EXPECT_GT(report.updates_sent, 0u);
  EXPECT_EQ(report.expected, report.updates_sent * 3);
  EXPECT_EQ(report.deliveries, report.expected);
  EXPECT_EQ(report.lost, 0u);
  EXPECT_EQ(report.database_bytes, server.database().bytes().size());
  EXPECT_EQ(report.database_bytes_other_bots, 0u);  // warm cache after the first bot
  EXPECT_GT(report.update_frame_bytes, 10.0);
  EXPECT_LE(report.update_frame_bytes, 24.0);
  EXPECT_EQ(report.skeleton_segments, 6u);
  EXPECT_DOUBLE_EQ(report.pose_stream_bytes_per_avatar_per_s, 20.0 * (6 * 8 + 12));
  EXPECT_GE(report.cold_first_pose_ms, 0.0);
  EXPECT_NE(report.to_json().find("\"deliveries_per_s\""), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Threads, LoadGenerator, ::testing::Values(std::size_t{1}, std::size_t{2}));

client::LoadOptions small_load(std::uint16_t port, const char* kind) {
  client::LoadOptions options;
  options.port = port;
  options.kind = kind;
  options.bots = 3;
  options.rate_hz = 20;
  options.warmup = std::chrono::milliseconds(100);
  options.duration = std::chrono::milliseconds(300);
  options.drain = std::chrono::milliseconds(300);
  return options;
}

// --kind walk addresses the served database's "walk" grid by name: here the
// fixture's 1-D cycle grid under that name, appended as grid 2.
TEST(LoadGeneratorKinds, WalkSendsGenericUpdatesOverTheWalkGrid) {
  const motion::Database demo = test::make_demo_database(2, 8);
  std::vector<motion::MotionGrid> grids(demo.grids().begin(), demo.grids().end());
  grids.push_back(grids[1]);
  grids.back().name = "walk";
  std::string error;
  auto db = motion::Database::Create(demo.skeleton(), std::move(grids), &error);
  ASSERT_TRUE(db) << error;
  auto distributed = server::DistributedDatabase::Create(std::move(*db), {"walk", "fixture + walk", "tests"}, 4096, &error);
  ASSERT_TRUE(distributed) << error;
  TestServer server(test_config(), distributed);
  const client::LoadReport report = client::run_load(small_load(server.port(), "walk"));
  EXPECT_EQ(report.joined, 3u) << report.error_detail;
  EXPECT_EQ(report.errors, 0u) << report.error_detail;
  EXPECT_GT(report.updates_sent, 0u);
  EXPECT_EQ(report.deliveries, report.expected);
  EXPECT_EQ(report.lost, 0u);
  EXPECT_LE(report.update_frame_bytes, 24.0);
}

TEST(LoadGeneratorKinds, WalkWithoutAWalkGridIsAnErrorAndSendsNothing) {
  TestServer server;  // the fixture database: reach and wave only
  const client::LoadReport report = client::run_load(small_load(server.port(), "walk"));
  EXPECT_EQ(report.updates_sent, 0u);
  EXPECT_GE(report.errors, 3u);
  EXPECT_NE(report.error_detail.find("no 1-D grid 'walk'"), std::string::npos) << report.error_detail;
}

TEST(LoadGeneratorKinds, UnknownKindIsAnError) {
  TestServer server;
  const client::LoadReport report = client::run_load(small_load(server.port(), "wave"));
  EXPECT_EQ(report.updates_sent, 0u);
  EXPECT_GT(report.errors, 0u);
  EXPECT_NE(report.error_detail.find("unknown --kind 'wave'"), std::string::npos) << report.error_detail;
}

}  // namespace
}  // namespace interpose::testing
