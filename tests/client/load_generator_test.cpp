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

}  // namespace
}  // namespace interpose::testing
