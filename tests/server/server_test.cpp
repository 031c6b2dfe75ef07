// Integration tests of interpose-server over real loopback sockets.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "interpose/wire/database_codec.h"
#include "interpose/wire/digest.h"
#include "net_test_support.h"

namespace interpose::testing {
namespace {

TEST(Server, HandshakeReturnsManifestOfTheServedDatabase) {
  TestServer server;
  RawClient client(server.port());
  const pb::Welcome welcome = client.handshake();
  EXPECT_EQ(welcome.protocol_version(), wire::kProtocolVersion);
  EXPECT_FALSE(welcome.database_cached());
  const std::string& bytes = server.database().bytes();
  EXPECT_EQ(welcome.manifest().id(), wire::sha256_bytes(bytes));
  EXPECT_EQ(welcome.manifest().size(), bytes.size());
  EXPECT_EQ(welcome.manifest().chunk_count(), (bytes.size() + 4095) / 4096);
  EXPECT_EQ(welcome.manifest().chunk_sha256_size(), static_cast<int>(welcome.manifest().chunk_count()));
}

TEST(Server, DatabaseDownloadIsCompleteAndVerifies) {
  TestServer server;
  RawClient client(server.port());
  const pb::Welcome welcome = client.handshake();
  pb::Envelope request;
  request.mutable_database_request()->set_id(welcome.manifest().id());
  client.send(request);
  std::string bytes;
  for (std::uint32_t i = 0; i < welcome.manifest().chunk_count(); ++i) {
    auto chunk = client.receive_body(pb::Envelope::kDatabaseChunk);
    ASSERT_TRUE(chunk) << "chunk " << i;
    ASSERT_EQ(chunk->database_chunk().index(), i);
    EXPECT_EQ(wire::sha256_bytes(chunk->database_chunk().data()), welcome.manifest().chunk_sha256(static_cast<int>(i)));
    bytes += chunk->database_chunk().data();
  }
  EXPECT_EQ(wire::sha256_bytes(bytes), welcome.manifest().id());
  std::string error;
  EXPECT_TRUE(wire::parse_database(bytes, &error)) << error;
  EXPECT_EQ(server.server().stats().database_bytes_served, bytes.size());
}

TEST(Server, OfferingTheCachedIdSendsNoDatabaseBytes) {
  TestServer server;
  RawClient client(server.port());
  const pb::Welcome welcome = client.handshake(server.database().id());
  EXPECT_TRUE(welcome.database_cached());
  client.join();
  EXPECT_EQ(server.server().stats().database_bytes_served, 0u);
}

TEST(Server, DownloadResumesFromTheRequestedChunk) {
  TestServer server(test_config(), test_database(1024));
  ASSERT_GE(server.database().chunk_count(), 3u);
  RawClient client(server.port());
  const pb::Welcome welcome = client.handshake();
  pb::Envelope request;
  request.mutable_database_request()->set_id(welcome.manifest().id());
  request.mutable_database_request()->set_first_chunk(2);
  client.send(request);
  std::size_t payload = 0;
  for (std::uint32_t i = 2; i < welcome.manifest().chunk_count(); ++i) {
    auto chunk = client.receive_body(pb::Envelope::kDatabaseChunk);
    ASSERT_TRUE(chunk);
    EXPECT_EQ(chunk->database_chunk().index(), i);
    payload += chunk->database_chunk().data().size();
  }
  EXPECT_EQ(payload, server.database().bytes().size() - 2 * 1024);
  EXPECT_EQ(server.server().stats().database_bytes_served, payload);
}

TEST(Server, BadDatabaseRequestIsAnswered) {
  TestServer server;
  RawClient client(server.port());
  client.handshake();
  pb::Envelope request;
  request.mutable_database_request()->set_id(std::string(32, 'x'));
  client.send(request);
  auto error = client.receive_body(pb::Envelope::kError);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->error().code(), pb::ERROR_BAD_DATABASE_REQUEST);
}

TEST(Server, ParametersAreRelayedToEveryOtherMemberWithServerIdAndTime) {
  TestServer server;
  RawClient a(server.port()), b(server.port()), c(server.port());
  const std::string& id = server.database().id();
  a.enter(id);
  b.enter(id);
  c.enter(id);
  EXPECT_NE(a.avatar(), b.avatar());
  EXPECT_NE(b.avatar(), c.avatar());
  pb::Envelope update = reach_update(-0.3f, 1.2f, 0.4f);
  update.mutable_update()->set_sequence(7);
  a.send(update);
  for (RawClient* r : {&b, &c}) {
    auto e = r->receive_body(pb::Envelope::kUpdate);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->update().avatar(), a.avatar());
    EXPECT_GT(e->update().start_ms(), 0u);
    EXPECT_LE(e->update().start_ms(), server.server().now_ms());
    EXPECT_EQ(e->update().reach_pose().x_mm(), -300);
    EXPECT_EQ(e->update().reach_pose().y_mm(), 1200);
    EXPECT_EQ(e->update().reach_pose().z_mm(), 400);
    EXPECT_EQ(e->update().sequence(), 0u) << "the sender's sequence costs the room no bytes";
  }
  // The sender gets the validated version back with its sequence (and the
  // server's id and time), to reconcile its prediction.
  auto echo = a.receive_body(pb::Envelope::kUpdate);
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->update().sequence(), 7u);
  EXPECT_EQ(echo->update().avatar(), a.avatar());
  EXPECT_EQ(echo->update().reach_pose().x_mm(), -300);
  EXPECT_GT(echo->update().start_ms(), 0u);
  // Exactly once: the next thing it sees is the answer to a ping.
  pb::Envelope ping;
  ping.mutable_ping()->set_client_time_us(42);
  a.send(ping);
  for (;;) {
    auto next = a.receive();
    ASSERT_TRUE(next);
    ASSERT_FALSE(next->has_update()) << "the sender got its own update back twice";
    if (next->has_pong()) {
      EXPECT_EQ(next->pong().client_time_us(), 42u);
      break;
    }
  }
}

TEST(Server, RoomsAreSeparate) {
  TestServer server;
  const std::string& id = server.database().id();
  RawClient a(server.port()), b(server.port()), other(server.port());
  a.enter(id, "one");
  b.enter(id, "one");
  other.enter(id, "two");
  a.send(reach_update(-0.3f, 1.2f, 0.4f));
  ASSERT_TRUE(b.receive_body(pb::Envelope::kUpdate));
  pb::Envelope ping;
  ping.mutable_ping();
  other.send(ping);
  for (;;) {
    auto next = other.receive();
    ASSERT_TRUE(next);
    ASSERT_FALSE(next->has_update()) << "room two received: " << next->DebugString();
    if (next->has_pong()) break;
  }
}

TEST(Server, LateJoinerGetsTheCurrentStateOfTheRoom) {
  TestServer server;
  const std::string& id = server.database().id();
  RawClient a(server.port()), b(server.port()), observer(server.port());
  a.enter(id);
  b.enter(id);
  observer.enter(id);
  a.send(reach_update(-0.3f, 1.0f, 0.4f));
  a.send(reach_update(-0.2f, 1.1f, 0.3f));  // only the latest counts
  ASSERT_TRUE(observer.receive_body(pb::Envelope::kUpdate));
  ASSERT_TRUE(observer.receive_body(pb::Envelope::kUpdate));
  RawClient late(server.port());
  late.handshake(id);
  const pb::Joined joined = late.join();
  EXPECT_EQ(joined.members_size(), 3);
  ASSERT_EQ(joined.snapshot_size(), 1);  // b never sent anything
  EXPECT_EQ(joined.snapshot(0).avatar(), a.avatar());
  EXPECT_EQ(joined.snapshot(0).reach_pose().x_mm(), -200);
  EXPECT_EQ(joined.snapshot(0).reach_pose().y_mm(), 1100);
  EXPECT_GT(joined.snapshot(0).start_ms(), 0u);
}

TEST(Server, MembersLearnWhoJoinsAndLeaves) {
  TestServer server;
  const std::string& id = server.database().id();
  RawClient observer(server.port());
  observer.enter(id);
  std::uint32_t joined_id = 0;
  {
    RawClient guest(server.port());
    joined_id = guest.enter(id);
    auto joined = observer.receive_body(pb::Envelope::kAvatarJoined);
    ASSERT_TRUE(joined);
    EXPECT_EQ(joined->avatar_joined().avatar(), joined_id);
  }
  auto left = observer.receive_body(pb::Envelope::kAvatarLeft);
  ASSERT_TRUE(left);
  EXPECT_EQ(left->avatar_left().avatar(), joined_id);
  EXPECT_FALSE(left->avatar_left().reason().empty());
}

// Joins in a burst are announced in batches: every member still learns of
// every other avatar exactly once (from its Joined snapshot or an
// AvatarJoined, never both, never itself), in join order, and of a newcomer
// before anything the newcomer does.
// Parameter: ServerConfig::join_announce_delay in ms (0: the next event-loop turn).
class JoinBurst : public ::testing::TestWithParam<int> {};

TEST_P(JoinBurst, IsAnnouncedOnceToEveryMemberInOrder) {
  auto config = test_config();
  config.join_announce_delay = std::chrono::milliseconds(GetParam());
  TestServer server(config);
  const std::string& id = server.database().id();
  RawClient observer(server.port());
  const std::uint32_t first = observer.enter(id);
  constexpr int kGuests = 24;
  std::vector<std::unique_ptr<RawClient>> guests;
  for (int g = 0; g < kGuests; ++g) {
    guests.push_back(std::make_unique<RawClient>(server.port()));
    guests.back()->handshake(id);
  }
  pb::Envelope join;
  join.mutable_join()->set_room("lobby");
  // All before any Joined is read: one burst. The last guest speaks in the
  // same write as its join, before its join can have been announced.
  for (int g = 0; g + 1 < kGuests; ++g) guests[g]->send(join);
  guests.back()->send_raw(wire::encode_frame(join) + wire::encode_frame(reach_update(-0.3f, 1.1f, 0.4f)));
  std::vector<std::uint32_t> everyone{first};
  std::vector<std::vector<std::uint32_t>> known(kGuests);
  std::vector<std::uint32_t> self_of(kGuests);
  for (int g = 0; g < kGuests; ++g) {
    auto joined = guests[g]->receive_body(pb::Envelope::kJoined);
    ASSERT_TRUE(joined) << "guest " << g;
    self_of[g] = joined->joined().avatar();
    everyone.push_back(self_of[g]);
    for (std::uint32_t m : joined->joined().members()) known[g].push_back(m);
  }
  std::sort(everyone.begin() + 1, everyone.end());
  // The observer: every guest once, in join order, the speaker before its update.
  std::vector<std::uint32_t> observer_seen;
  bool update_seen = false;
  while (observer_seen.size() < static_cast<std::size_t>(kGuests) || !update_seen) {
    auto e = observer.receive();
    ASSERT_TRUE(e) << "the observer heard of " << observer_seen.size() << " guests, update " << update_seen;
    if (e->has_avatar_joined()) observer_seen.push_back(e->avatar_joined().avatar());
    if (e->has_update()) {
      EXPECT_EQ(e->update().avatar(), self_of.back());
      EXPECT_NE(std::find(observer_seen.begin(), observer_seen.end(), self_of.back()), observer_seen.end())
          << "the speaker's update came before its AvatarJoined";
      update_seen = true;
    }
  }
  EXPECT_EQ(observer_seen, std::vector<std::uint32_t>(everyone.begin() + 1, everyone.end())) << "in join order";
  // Every guest: each other avatar once, itself never.
  for (int g = 0; g < kGuests; ++g) {
    const std::uint32_t self = self_of[g];
    const std::size_t from_snapshot = known[g].size();
    while (known[g].size() < static_cast<std::size_t>(kGuests)) {
      auto e = guests[g]->receive();
      ASSERT_TRUE(e) << "avatar " << self << " heard of " << known[g].size() << " others";
      if (e->has_avatar_joined()) known[g].push_back(e->avatar_joined().avatar());
    }
    std::vector<std::uint32_t> got = known[g];
    EXPECT_TRUE(std::is_sorted(got.begin() + static_cast<std::ptrdiff_t>(from_snapshot), got.end())) << "avatar " << self;
    std::sort(got.begin(), got.end());
    std::vector<std::uint32_t> expected;
    for (std::uint32_t a : everyone)
      if (a != self) expected.push_back(a);
    EXPECT_EQ(got, expected) << "avatar " << self;
  }
}

INSTANTIATE_TEST_SUITE_P(JoinAnnounceMs, JoinBurst, ::testing::Values(0, 20));

TEST(Server, UpdateBeforeJoinIsAnError) {
  TestServer server;
  RawClient client(server.port());
  client.handshake(server.database().id());
  client.send(reach_update(-0.3f, 1.0f, 0.4f));
  auto error = client.receive_body(pb::Envelope::kError);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->error().code(), pb::ERROR_UNEXPECTED_MESSAGE);
  EXPECT_FALSE(error->error().fatal());
}

TEST(Server, GracefulStopTellsEveryClient) {
  auto server = std::make_unique<TestServer>();
  RawClient a(server->port()), b(server->port());
  a.enter(server->database().id());
  b.handshake();
  server->server().stop();
  for (RawClient* c : {&a, &b}) {
    EXPECT_TRUE(c->wait_closed());
    ASSERT_TRUE(c->last_error());
    EXPECT_EQ(c->last_error()->code(), pb::ERROR_SHUTTING_DOWN);
  }
}

// Write coalescing (ServerConfig::write_coalesce): writes held for a busy
// session lose nothing and keep every member's order.
server::ServerConfig coalescing_config() {
  auto config = test_config();
  config.write_coalesce = std::chrono::milliseconds(20);
  config.rate_limit_per_s = 1e6;  // bursts beyond the default bucket
  config.rate_burst = 1e6;
  return config;
}

TEST(WriteCoalescing, BurstsReachEveryMemberCompletelyAndInOrder) {
  TestServer server(coalescing_config());
  RawClient a(server.port()), b(server.port()), c(server.port());
  a.enter(server.database().id());
  b.enter(server.database().id());
  c.enter(server.database().id());
  constexpr int kUpdates = 500;
  std::string burst;  // sent in a few writes: many frames per held write
  for (int i = 0; i < kUpdates; ++i) {
    burst += wire::encode_frame(reach_update(-0.3f, 0.9f + 0.001f * static_cast<float>(i), 0.3f));
    if (i % 100 == 99) {
      a.send_raw(burst);
      burst.clear();
    }
  }
  for (RawClient* receiver : {&b, &c})
    for (int i = 0; i < kUpdates; ++i) {
      auto e = receiver->receive_body(pb::Envelope::kUpdate);
      ASSERT_TRUE(e) << "update " << i << " of " << kUpdates << " not received";
      EXPECT_EQ(e->update().avatar(), a.avatar());
      ASSERT_EQ(e->update().reach_pose().y_mm(), 900 + i) << "update " << i << " out of order";
    }
}

// Large frames (database chunks, gathered without a copy) and small ones
// (updates, copied into one buffer) leave in queue order.
TEST(WriteCoalescing, DownloadAndUpdatesInterleaveInOrder) {
  TestServer server(coalescing_config(), test_database(1024));
  ASSERT_GE(server.database().chunk_count(), 3u);
  RawClient sender(server.port());
  sender.enter(server.database().id());
  RawClient downloader(server.port());
  const pb::Welcome welcome = downloader.handshake(server.database().id());
  downloader.join();
  pb::Envelope request;
  request.mutable_database_request()->set_id(server.database().id());
  downloader.send(request);
  constexpr int kUpdates = 50;
  for (int i = 0; i < kUpdates; ++i) sender.send(reach_update(-0.3f, 1.0f + 0.01f * static_cast<float>(i), 0.3f));
  std::string bytes;
  std::uint32_t chunks = 0;
  int updates = 0;
  while (chunks < welcome.manifest().chunk_count() || updates < kUpdates) {
    auto e = downloader.receive();
    ASSERT_TRUE(e) << chunks << " chunks and " << updates << " updates received";
    if (e->has_database_chunk()) {
      ASSERT_EQ(e->database_chunk().index(), chunks++);
      bytes += e->database_chunk().data();
    } else if (e->has_update()) {
      EXPECT_EQ(e->update().reach_pose().y_mm(), 1000 + 10 * updates++);
    }
  }
  EXPECT_EQ(wire::sha256_bytes(bytes), welcome.manifest().id());
}

}  // namespace
}  // namespace interpose::testing

namespace interpose::testing {
namespace {

// Chunks are queued only when a session's send queue is empty, so an update
// for a client that is downloading waits for at most the chunk in flight,
// not for the rest of the download.
TEST(Server, DownloadDoesNotDelayParameterTraffic) {
  auto config = test_config();
  config.socket_send_buffer = 4096;
  std::string error;
  auto big = server::DistributedDatabase::Create(test::make_demo_database(12, 8), {}, 1024, &error);
  ASSERT_TRUE(big) << error;
  ASSERT_GT(big->chunk_count(), 200u);
  TestServer server(config, big);
  RawClient sender(server.port());
  sender.enter(big->id());
  RawClient downloader(server.port(), 1 << 20, /*receive_buffer=*/4096);
  const pb::Welcome welcome = downloader.handshake(big->id());  // cached: join at once ...
  downloader.join();
  pb::Envelope request;  // ... and download anyway
  request.mutable_database_request()->set_id(big->id());
  downloader.send(request);
  // Let the download fill every buffer between server and downloader.
  for (int spin = 0; spin < 1000 && server.server().stats().database_bytes_served < 6 * 1024; ++spin)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  sender.send(reach_update(-0.3f, 1.2f, 0.4f));
  std::uint32_t chunks_before = 0;
  for (;;) {
    auto e = downloader.receive();
    ASSERT_TRUE(e) << "neither the update nor all chunks arrived";
    if (e->has_update()) break;
    if (e->has_database_chunk()) ++chunks_before;
    ASSERT_LT(chunks_before, welcome.manifest().chunk_count()) << "the update came after the whole download";
  }
  EXPECT_LT(chunks_before, welcome.manifest().chunk_count() / 2) << chunks_before << " chunks before the update";
}

}  // namespace
}  // namespace interpose::testing
