// interpose::client against a real in-process server on loopback.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>

#include "client_test_support.h"
#include "default_database.h"
#include "interpose/client/scenario.h"
#include "interpose/wire/digest.h"
#include "interpose/wire/quantize.h"

namespace interpose::testing {
namespace {

pb::ParameterUpdate reach(float x, float y, float z) {
  pb::ParameterUpdate update;
  std::string error;
  *update.mutable_reach_pose() = *wire::make_reach_pose({x, y, z}, &error);
  return update;
}

pb::ParameterUpdate wave(float amplitude_deg) {
  pb::ParameterUpdate update;
  std::string error;
  const float values[1] = {amplitude_deg};
  *update.mutable_generic() = *wire::make_generic(1, values, &error);  // grid 1: "wave"
  return update;
}

bool bit_identical(const motion::Pose& a, const motion::Pose& b) {
  return a.view().floats().size() == b.view().floats().size() &&
         std::memcmp(a.view().floats().data(), b.view().floats().data(), a.view().floats().size_bytes()) == 0;
}

// A load generator keeps one replica per avatar in every bot (10^6 for 1000
// bots): playback state lives out of line, made on first synthesis.
// Both clients synthesize `avatar` at server time t_ms, to the same bits.
::testing::AssertionResult same_pose(const client::Client& a, const client::Client& b, std::uint32_t avatar,
                                     double t_ms) {
  const std::size_t segments = a.database()->skeleton().segment_count();
  motion::Pose pa(segments), pb_(segments);
  std::string detail;
  if (!a.synthesize(avatar, t_ms, pa.view(), &detail)) return ::testing::AssertionFailure() << "first: " << detail;
  if (!b.synthesize(avatar, t_ms, pb_.view(), &detail)) return ::testing::AssertionFailure() << "second: " << detail;
  if (motion::validate_pose(pa.view()) != nullptr) return ::testing::AssertionFailure() << "invalid pose";
  if (!bit_identical(pa, pb_)) return ::testing::AssertionFailure() << "poses differ at t " << t_ms;
  return ::testing::AssertionSuccess();
}

TEST(Client, AReplicaIsSmall) {
  EXPECT_LE(sizeof(client::AvatarReplica), 256u);
  client::AvatarReplica replica;
  EXPECT_EQ(replica.prepared, nullptr);
}

TEST(Client, ColdStartDownloadsTheDatabaseOnceIntoTheXdgCache) {
  TestServer server;
  TempDir dir;
  ASSERT_EQ(setenv("XDG_CACHE_HOME", dir.path().c_str(), 1), 0);
  boost::asio::io_context io;
  auto options = client_options(server.port(), {});  // default dir from XDG_CACHE_HOME
  client::Client c(io.get_executor(), options);
  c.start();
  ASSERT_TRUE(run_until(io, [&] { return c.joined(); })) << client::to_string(c.state()) << " "
                                                          << c.last_disconnect_reason();
  EXPECT_EQ(c.stats().database_bytes_received, server.database().bytes().size());
  EXPECT_EQ(server.server().stats().database_bytes_served, server.database().bytes().size());
  EXPECT_EQ(c.database_id(), server.database().id());
  ASSERT_NE(c.database(), nullptr);
  EXPECT_EQ(c.database()->grids().size(), 2u);
  const auto cached = dir.path() / "interpose" / (wire::to_hex(server.database().id()) + ".db");
  EXPECT_TRUE(std::filesystem::exists(cached)) << cached;
  EXPECT_NE(c.avatar(), 0u);
  unsetenv("XDG_CACHE_HOME");
}

TEST(Client, StateChangesAreReportedInOrder) {
  TestServer server;
  TempDir dir;
  boost::asio::io_context io;
  client::Client c(io.get_executor(), client_options(server.port(), dir.path()));
  std::vector<client::ClientState> seen;
  c.on_state_change = [&](client::ClientState s) {
    EXPECT_EQ(s, c.state());  // reported after the change
    seen.push_back(s);
  };
  c.start();
  ASSERT_TRUE(run_until(io, [&] { return !seen.empty() && seen.back() == client::ClientState::kJoined; }));
  using S = client::ClientState;
  EXPECT_EQ(seen, (std::vector<S>{S::kConnecting, S::kHandshaking, S::kDownloading, S::kJoining, S::kJoined}));
  c.stop();
  EXPECT_EQ(seen.back(), S::kStopped);
}

TEST(Client, WarmCacheReceivesNoDatabaseBytes) {
  TestServer server;
  TempDir dir;
  boost::asio::io_context io;
  {
    client::Client first(io.get_executor(), client_options(server.port(), dir.path()));
    first.start();
    ASSERT_TRUE(run_until(io, [&] { return first.joined(); }));
  }
  const std::uint64_t served = server.server().stats().database_bytes_served;
  client::Client second(io.get_executor(), client_options(server.port(), dir.path()));
  second.start();
  ASSERT_TRUE(run_until(io, [&] { return second.joined(); }));
  EXPECT_EQ(second.stats().database_bytes_received, 0u);
  EXPECT_EQ(second.stats().chunks_received, 0u);
  EXPECT_EQ(second.stats().databases_from_cache, 1u);
  EXPECT_EQ(server.server().stats().database_bytes_served, served);
  EXPECT_EQ(second.database_id(), server.database().id());
}

TEST(Client, CorruptedChunkIsDetectedAndRefetched) {
  TestServer server(test_config(), test_database(1024));
  ASSERT_GE(server.database().chunk_count(), 3u);
  TempDir dir;
  boost::asio::io_context io;
  auto options = client_options(server.port(), dir.path());
  int damaged = 0;
  options.chunk_filter = [&](std::uint32_t index, std::string& data) {
    if (index == 1 && damaged++ == 0) data[10] ^= 0x40;
  };
  client::Client c(io.get_executor(), options);
  c.start();
  ASSERT_TRUE(run_until(io, [&] { return c.joined(); })) << c.last_disconnect_reason();
  EXPECT_EQ(c.stats().chunks_corrupted, 1u);
  EXPECT_EQ(c.stats().chunks_received, server.database().chunk_count() + 1);
  EXPECT_EQ(c.database_id(), server.database().id());
}

TEST(Client, InterruptedDownloadResumesFromTheLastVerifiedChunk) {
  TestServer server(test_config(), test_database(1024));
  const std::string& bytes = server.database().bytes();
  ASSERT_GE(server.database().chunk_count(), 4u);
  TempDir dir;
  // Two good chunks, then a damaged third one, then half of a fourth.
  std::string partial = bytes.substr(0, 3 * 1024 + 512);
  partial[2 * 1024 + 7] ^= 0x01;
  client::DatabaseCache cache(dir.path());
  std::string error;
  ASSERT_TRUE(cache.store_partial(server.database().id(), partial, &error)) << error;
  boost::asio::io_context io;
  client::Client c(io.get_executor(), client_options(server.port(), dir.path()));
  c.start();
  ASSERT_TRUE(run_until(io, [&] { return c.joined(); })) << c.last_disconnect_reason();
  EXPECT_EQ(c.stats().resumed_from_chunk, 2u);
  EXPECT_EQ(c.stats().database_bytes_received, bytes.size() - 2 * 1024);
  EXPECT_EQ(server.server().stats().database_bytes_served, bytes.size() - 2 * 1024);
  EXPECT_TRUE(cache.load(server.database().id()));
  EXPECT_TRUE(cache.load_partial(server.database().id()).empty());
}

TEST(Client, DamagedCacheEntryIsReplacedByADownload) {
  TestServer server;
  TempDir dir;
  {
    std::ofstream out(dir.path() / (wire::to_hex(server.database().id()) + ".db"), std::ios::binary);
    out << "not the database";
  }
  boost::asio::io_context io;
  client::Client c(io.get_executor(), client_options(server.port(), dir.path()));
  c.start();
  ASSERT_TRUE(run_until(io, [&] { return c.joined(); })) << c.last_disconnect_reason();
  EXPECT_EQ(c.stats().database_bytes_received, server.database().bytes().size());
}

class Room : public ::testing::Test {
 protected:
  virtual std::shared_ptr<const server::DistributedDatabase> database() { return test_database(); }
  void SetUp() override {
    server_ = std::make_unique<TestServer>(test_config(), database());
    a_ = make("a");
    b_ = make("b");
  }
  std::unique_ptr<client::Client> make(const std::string& name) {
    auto c = std::make_unique<client::Client>(io_.get_executor(), client_options(server_->port(), dir_.path(), name));
    c->start();
    EXPECT_TRUE(run_until(io_, [&] { return c->joined() && c->clock().samples() >= 3; })) << c->last_disconnect_reason();
    return c;
  }
  void send(client::Client& c, pb::ParameterUpdate update) {
    std::string error;
    ASSERT_TRUE(c.send_update(std::move(update), &error)) << error;
  }
  TempDir dir_;
  boost::asio::io_context io_;
  std::unique_ptr<TestServer> server_;
  std::unique_ptr<client::Client> a_, b_;
};

TEST_F(Room, UpdatesReachTheOtherReplica) {
  send(*a_, reach(-0.3f, 1.2f, 0.4f));
  ASSERT_TRUE(run_until(io_, [&] {
    auto it = b_->room().find(a_->avatar());
    return it != b_->room().end() && it->second.has_update;
  }));
  const pb::ParameterUpdate& seen = b_->room().at(a_->avatar()).update;
  EXPECT_EQ(seen.avatar(), a_->avatar());
  EXPECT_EQ(seen.reach_pose().x_mm(), -300);
  EXPECT_EQ(seen.start_ms(), a_->room().at(a_->avatar()).update.start_ms());
  EXPECT_EQ(b_->stats().updates_received, 1u);
  // A second reach continues the first (SendPlacement::kContinue): standing
  // at the origin, so no anchor bytes go on the wire.
  send(*a_, reach(-0.2f, 1.1f, 0.3f));
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 2; }));
  EXPECT_FALSE(b_->room().at(a_->avatar()).update.has_anchor());
}

TEST_F(Room, RemoteSynthesisIsBitIdenticalToTheSendersOwn) {
  for (int round = 0; round < 2; ++round) {
    const std::uint64_t before = b_->stats().updates_received;
    send(*a_, round == 0 ? reach(-0.21f, 1.13f, 0.37f) : wave(27.5f));
    ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received > before; }));
    for (double t : {0.0, 123.0, 777.7, 5000.25}) {
      const double time_ms = static_cast<double>(a_->room().at(a_->avatar()).update.start_ms()) + t;
      EXPECT_TRUE(same_pose(*a_, *b_, a_->avatar(), time_ms)) << "round " << round;
    }
  }
}

TEST_F(Room, AClampedUpdateIsAdoptedByItsSender) {
  send(*a_, reach(-5.0f, 1.2f, 0.4f));  // x far outside the reach grid: the server clamps it
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 1 && a_->stats().own_updates_corrected == 1; }));
  EXPECT_EQ(a_->room().at(a_->avatar()).update.reach_pose().x_mm(), b_->room().at(a_->avatar()).update.reach_pose().x_mm());
  EXPECT_TRUE(same_pose(*a_, *b_, a_->avatar(), a_->server_time_ms()));
  EXPECT_EQ(a_->stats().warnings_received, 1u);
}

// Client prediction, server reconciliation: a second update goes out before
// the server has answered the first, which it clamps. The sender's avatar
// must still play what the room plays: the clamped first motion until the
// second starts, then the second (continued from the clamped first).
TEST_F(Room, UpdatesInFlightEndAsTheRoomPlaysThemWhenTheFirstIsClamped) {
  const auto now = static_cast<std::uint64_t>(a_->server_time_ms());
  pb::ParameterUpdate first = reach(-5.0f, 1.2f, 0.4f);  // x far outside the reach grid
  first.set_start_ms(now + 100);
  pb::ParameterUpdate second = wave(27.5f);
  second.set_start_ms(now + 400);
  send(*a_, first);
  send(*a_, second);  // no I/O in between: both are in flight
  EXPECT_EQ(a_->own_updates_in_flight(), 2u);
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 2 && a_->own_updates_in_flight() == 0; }));
  EXPECT_EQ(a_->stats().own_updates_corrected, 1u);
  EXPECT_EQ(a_->stats().own_updates_rejected, 0u);
  const client::AvatarReplica& mine = a_->room().at(a_->avatar());
  const client::AvatarReplica& seen = b_->room().at(a_->avatar());
  ASSERT_TRUE(mine.has_previous && seen.has_previous);
  EXPECT_EQ(mine.previous.reach_pose().x_mm(), seen.previous.reach_pose().x_mm());
  EXPECT_EQ(mine.update.SerializeAsString(), seen.update.SerializeAsString());
  for (const double t : {150.0, 399.0, 400.0, 1234.5, 5000.0})
    EXPECT_TRUE(same_pose(*a_, *b_, a_->avatar(), static_cast<double>(now) + t)) << "t = now + " << t;
}

// A refused update is withdrawn from the sender's avatar: the room never saw it.
TEST_F(Room, ARejectedUpdateIsWithdrawnByItsSender) {
  const auto now = static_cast<std::uint64_t>(a_->server_time_ms());
  pb::ParameterUpdate first = reach(-0.3f, 1.2f, 0.4f);
  first.set_start_ms(now + 100);
  send(*a_, first);
  pb::ParameterUpdate refused;
  const float values[1] = {0.0f};
  std::string error;
  *refused.mutable_generic() = *wire::make_generic(99, values, &error);  // no such grid
  refused.set_start_ms(now + 300);
  ASSERT_TRUE(a_->send_update(refused, &error, client::SendPlacement::kAsGiven)) << error;
  ASSERT_TRUE(run_until(io_, [&] { return a_->own_updates_in_flight() == 0 && b_->stats().updates_received == 1; }));
  EXPECT_EQ(a_->stats().own_updates_rejected, 1u);
  ASSERT_FALSE(a_->errors().empty());
  EXPECT_EQ(a_->errors().back().code(), pb::ERROR_INVALID_PARAMETER);
  EXPECT_NE(a_->errors().back().update_sequence(), 0u);
  EXPECT_TRUE(a_->room().at(a_->avatar()).update.has_reach_pose());
  for (const double t : {150.0, 300.0, 2000.0})
    EXPECT_TRUE(same_pose(*a_, *b_, a_->avatar(), static_cast<double>(now) + t)) << "t = now + " << t;
  // The room carries on with the next one.
  send(*a_, wave(10.0f));
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 2 && a_->own_updates_in_flight() == 0; }));
  EXPECT_TRUE(same_pose(*a_, *b_, a_->avatar(), a_->server_time_ms() + 500.0));
}

TEST_F(Room, AClientWithoutReplicasSeesEveryUpdateButKeepsOnlyItsOwn) {
  auto options = client_options(server_->port(), dir_.path(), "counter");
  options.keep_replicas = false;
  client::Client counter(io_.get_executor(), options);
  std::vector<std::uint32_t> seen;
  counter.on_update = [&](const pb::ParameterUpdate& u) { seen.push_back(u.avatar()); };
  counter.start();
  ASSERT_TRUE(run_until(io_, [&] { return counter.joined(); }));
  send(*a_, reach(-0.3f, 1.2f, 0.4f));
  send(*b_, reach(-0.2f, 1.1f, 0.3f));
  ASSERT_TRUE(run_until(io_, [&] { return seen.size() == 2; }));
  EXPECT_EQ(counter.stats().updates_received, 2u);
  EXPECT_EQ(counter.room().size(), 1u);  // its own avatar only
  EXPECT_TRUE(counter.room().count(counter.avatar()));
  motion::Pose pose(counter.database()->skeleton().segment_count());
  EXPECT_FALSE(counter.synthesize(a_->avatar(), counter.server_time_ms(), pose.view()));
}

TEST_F(Room, LateJoinerSynthesizesTheCurrentState) {
  send(*a_, wave(40.0f));
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 1; }));
  auto late = make("late");
  ASSERT_TRUE(late->room().count(a_->avatar()));
  ASSERT_TRUE(late->room().at(a_->avatar()).has_update);
  EXPECT_TRUE(same_pose(*a_, *late, a_->avatar(), a_->server_time_ms()));
  EXPECT_TRUE(late->room().count(b_->avatar()));
}

TEST_F(Room, ClockOffsetsConverge) {
  ASSERT_TRUE(run_until(io_, [&] { return a_->clock().samples() >= 5 && b_->clock().samples() >= 5; }));
  // Read the estimates and the true server clock at (nearly) the same instant.
  const double server_ms = static_cast<double>(server_->server().now_ms());
  const double a_ms = a_->server_time_ms(), b_ms = b_->server_time_ms();
  constexpr double kFrameMs = 1000.0 / 60.0;
  EXPECT_NEAR(a_ms, server_ms, kFrameMs);
  EXPECT_NEAR(b_ms, server_ms, kFrameMs);
  EXPECT_NEAR(a_ms, b_ms, kFrameMs);
  EXPECT_GE(a_->clock().round_trip_us(), 0.0);
}

TEST_F(Room, PoseChecksumsAgree) {
  send(*a_, wave(20.0f));
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 1; }));
  std::string error;
  const auto t = static_cast<std::uint64_t>(a_->server_time_ms());
  ASSERT_TRUE(b_->send_checksum(a_->avatar(), t, &error)) << error;
  ASSERT_TRUE(run_until(io_, [&] { return a_->stats().checksums_matched == 1; }));
  EXPECT_EQ(a_->stats().checksums_mismatched, 0u);
}

TEST_F(Room, SendingBeforeJoiningAndEmptyUpdatesAreRefused) {
  client::Client idle(io_.get_executor(), client_options(server_->port(), dir_.path()));
  std::string error;
  EXPECT_FALSE(idle.send_update(reach(-0.3f, 1.0f, 0.3f), &error));
  EXPECT_NE(error.find("idle"), std::string::npos) << error;
  EXPECT_FALSE(a_->send_update(pb::ParameterUpdate{}, &error));
  EXPECT_NE(error.find("no parameter kind"), std::string::npos);
}

// The embedded default database: every parameter kind has its runtime.
class DefaultRoom : public Room {
 protected:
  std::shared_ptr<const server::DistributedDatabase> database() override {
    static const std::shared_ptr<const server::DistributedDatabase> shared = [] {
      std::string error;
      auto out = server::DistributedDatabase::Create(default_database(), {"default", "embedded", "tests"}, 32 * 1024, &error);
      EXPECT_TRUE(out) << error;
      return out;
    }();
    return shared;
  }
};

// A's own synthesis of itself, B's replica and a late joiner's agree to the
// bit through a sequence of every kind, each continuing from the last.
TEST_F(DefaultRoom, EveryKindIsBitIdenticalOnEveryClientThroughContinuations) {
  client::Scenario scenario("mixed", 3);
  const std::size_t segments = a_->database()->skeleton().segment_count();
  std::unique_ptr<client::Client> late;
  for (int change = 0; change < 8; ++change) {
    const std::uint64_t before = b_->stats().updates_received;
    pb::ParameterUpdate update = scenario.next(*a_->database());
    const auto kind = update.kind_case();
    send(*a_, std::move(update));
    ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received > before; }));
    if (change == 4) late = make("late");  // joins mid-sequence: snapshot only, no history
    const pb::ParameterUpdate& mine = a_->room().at(a_->avatar()).update;
    if (late) {  // its own socket: it may get the change after b did
      ASSERT_TRUE(run_until(io_, [&] {
        const auto it = late->room().find(a_->avatar());
        return it != late->room().end() && it->second.update.SerializeAsString() == mine.SerializeAsString();
      })) << "change " << change;
    }
    EXPECT_EQ(b_->room().at(a_->avatar()).update.SerializeAsString(), mine.SerializeAsString());
    // Before the start the previous motion still plays; after it, the new one.
    for (double t : {-20.0, 0.0, 450.0, 1800.0}) {
      const double time_ms = static_cast<double>(mine.start_ms()) + t;
      motion::Pose local(segments), remote(segments), joined(segments);
      std::string detail;
      ASSERT_TRUE(a_->synthesize(a_->avatar(), time_ms, local.view(), &detail)) << "change " << change << ": " << detail;
      ASSERT_TRUE(b_->synthesize(a_->avatar(), time_ms, remote.view(), &detail)) << detail;
      EXPECT_TRUE(bit_identical(local, remote)) << "change " << change << " kind " << kind << " t " << t;
      EXPECT_EQ(motion::validate_pose(local.view()), nullptr);
      if (late && t >= 0.0) {
        ASSERT_TRUE(late->synthesize(a_->avatar(), time_ms, joined.view(), &detail)) << detail;
        EXPECT_TRUE(bit_identical(local, joined)) << "late joiner, change " << change << " t " << t;
      }
    }
  }
  std::string error;
  ASSERT_TRUE(b_->send_checksum(a_->avatar(), static_cast<std::uint64_t>(a_->server_time_ms()), &error)) << error;
  ASSERT_TRUE(run_until(io_, [&] { return a_->stats().checksums_matched == 1; }));
  EXPECT_EQ(a_->stats().checksums_mismatched, 0u);
}

// After walking somewhere the first standing motion carries the anchor; the
// next ones send none (sticky), and replicas and a late joiner still agree.
TEST_F(DefaultRoom, AStandingAvatarSendsNoAnchorBytesAfterTheFirst) {
  pb::ParameterUpdate walk;
  walk.mutable_walk()->set_slope_cdeg(0);
  send(*a_, walk);
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 1; }));
  const std::uint64_t walked = a_->room().at(a_->avatar()).update.start_ms() + 3000;
  pb::ParameterUpdate reach;
  reach.mutable_reach_motion()->set_x_mm(-250), reach.mutable_reach_motion()->set_y_mm(1150);
  reach.mutable_reach_motion()->set_z_mm(400);
  reach.set_start_ms(walked);
  send(*a_, reach);
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 2; }));
  const pb::Anchor placed = b_->room().at(a_->avatar()).update.anchor();
  EXPECT_GT(placed.z_mm(), 2000);  // three seconds of walking
  RawClient raw(server_->port());  // sees the frames as relayed
  raw.enter(server_->database().id());
  reach.set_start_ms(walked + 2500);
  reach.mutable_reach_motion()->set_x_mm(-150);
  send(*a_, reach);
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 3; }));
  const auto relayed = raw.receive_body(pb::Envelope::kUpdate);
  ASSERT_TRUE(relayed);
  EXPECT_FALSE(relayed->update().has_anchor());
  EXPECT_LE(wire::encode_frame(*relayed).size(), 24u);
  const pb::ParameterUpdate& resolved = b_->room().at(a_->avatar()).update;
  EXPECT_EQ(resolved.anchor().SerializeAsString(), placed.SerializeAsString());  // carried
  auto late = make("late");  // the snapshot holds the resolved anchor
  EXPECT_EQ(late->room().at(a_->avatar()).update.anchor().SerializeAsString(), placed.SerializeAsString());
  const double t = static_cast<double>(walked + 3000);
  EXPECT_TRUE(same_pose(*a_, *b_, a_->avatar(), t));
  EXPECT_TRUE(same_pose(*a_, *late, a_->avatar(), t));
  motion::Pose mine(a_->database()->skeleton().segment_count());
  ASSERT_TRUE(a_->synthesize(a_->avatar(), t, mine.view()));
  EXPECT_GT(mine.position(0).z, 2.0f);  // it reaches where it walked to, not at the origin
}

// A walk whose slope changes keeps going from where the avatar is, as every client sees it.
TEST_F(DefaultRoom, WalkChangesContinueFromTheAvatarsPosition) {
  pb::ParameterUpdate walk;
  walk.mutable_walk()->set_slope_cdeg(0);
  send(*a_, walk);
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 1; }));
  const std::size_t segments = a_->database()->skeleton().segment_count();
  // Change the slope 1.5 s of walking later (a start time in the past is within the server's lag bound).
  const std::uint64_t change_ms = a_->room().at(a_->avatar()).update.start_ms() + 1500;
  walk.mutable_walk()->set_slope_cdeg(800);
  walk.set_start_ms(change_ms);
  send(*a_, walk);
  ASSERT_TRUE(run_until(io_, [&] { return b_->stats().updates_received == 2; }));
  const pb::ParameterUpdate& seen = b_->room().at(a_->avatar()).update;
  EXPECT_TRUE(seen.has_anchor());
  EXPECT_GT(seen.anchor().z_mm(), 1000);  // it had walked forward
  EXPECT_GT(seen.anchor().phase_q16(), 0u);
  motion::Pose before(segments), after(segments);
  ASSERT_TRUE(b_->synthesize(a_->avatar(), static_cast<double>(change_ms) - 0.001, before.view()));
  ASSERT_TRUE(b_->synthesize(a_->avatar(), static_cast<double>(change_ms), after.view()));
  EXPECT_LT(glm::length(before.position(0) - after.position(0)), 0.002f);
}

TEST(ClientReconnect, TheDelayIsJitteredBetweenHalfTheBackoffAndAllOfIt) {
  using ms = std::chrono::milliseconds;
  EXPECT_EQ(client::reconnect_delay(ms(100), 0.0), ms(50));
  EXPECT_EQ(client::reconnect_delay(ms(100), 1.0), ms(100));
  EXPECT_EQ(client::reconnect_delay(ms(100), 0.5), ms(75));
  EXPECT_EQ(client::reconnect_delay(ms(5000), 0.25), ms(3125));
  EXPECT_EQ(client::reconnect_delay(ms(101), 0.0), ms(50));
  EXPECT_EQ(client::reconnect_delay(ms(101), 1.0), ms(101));
  EXPECT_EQ(client::reconnect_delay(ms(100), -3.0), ms(50));  // u is clamped
  EXPECT_EQ(client::reconnect_delay(ms(100), 7.0), ms(100));
  EXPECT_EQ(client::reconnect_delay(ms(0), 0.7), ms(0));
}

TEST(ClientReconnect, ResumesWithoutDownloadingAgain) {
  TempDir dir;
  auto server = std::make_unique<TestServer>();
  const std::uint16_t port = server->port();
  boost::asio::io_context io;
  auto options = client_options(port, dir.path(), "reconnecting");
  options.reconnect = true;
  options.reconnect_min = std::chrono::milliseconds(20);
  client::Client c(io.get_executor(), options);
  c.start();
  ASSERT_TRUE(run_until(io, [&] { return c.joined(); }));
  std::string error;
  ASSERT_TRUE(c.send_update(reach(-0.3f, 1.1f, 0.2f), &error)) << error;
  const std::uint64_t downloaded = c.stats().database_bytes_received;
  server.reset();  // the server goes away ...
  ASSERT_TRUE(run_until(io, [&] { return !c.joined(); }));
  auto config = test_config();
  config.port = port;
  server = std::make_unique<TestServer>(config);  // ... and comes back on the same port
  ASSERT_TRUE(run_until(io, [&] { return c.joined(); })) << c.last_disconnect_reason();
  EXPECT_EQ(c.stats().database_bytes_received, downloaded);
  EXPECT_GE(c.stats().connects, 2u);
  // The avatar's state was re-sent: a newcomer sees it in its snapshot.
  RawClient observer(port);
  observer.handshake(server->database().id());
  ASSERT_TRUE(run_until(io, [&] { return server->server().stats().updates_relayed >= 1; }));
  const pb::Joined joined = observer.join();
  ASSERT_EQ(joined.snapshot_size(), 1);
  EXPECT_EQ(joined.snapshot(0).reach_pose().y_mm(), 1100);
}

}  // namespace
}  // namespace interpose::testing
