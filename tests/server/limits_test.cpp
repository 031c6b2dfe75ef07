// Bad input and limits: each case has its own test. The offender gets a clear
// Error (and, when fatal, is disconnected); the other members keep receiving
// everything.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "net_test_support.h"

namespace interpose::testing {
namespace {

class Limits : public ::testing::Test {
 protected:
  void SetUp() override { start(test_config()); }
  void start(server::ServerConfig config) {
    server_ = std::make_unique<TestServer>(config);
    sender_ = std::make_unique<RawClient>(server_->port());
    observer_ = std::make_unique<RawClient>(server_->port());
    sender_->enter(id());
    observer_->enter(id());
  }
  const std::string& id() const { return server_->database().id(); }
  // The offender is closed with an Error of this code naming the problem.
  void expect_disconnected(RawClient& offender, pb::ErrorCode code, const std::string& needle) {
    ASSERT_TRUE(offender.wait_closed()) << "offender not disconnected";
    ASSERT_TRUE(offender.last_error()) << "no Error before the close";
    EXPECT_EQ(offender.last_error()->code(), code) << offender.last_error()->message();
    EXPECT_TRUE(offender.last_error()->fatal());
    EXPECT_NE(offender.last_error()->message().find(needle), std::string::npos) << offender.last_error()->message();
  }
  void expect_others_unaffected() { expect_relay_works(*sender_, *observer_); }
  // The offender's update is refused with a non-fatal ERROR_INVALID_PARAMETER naming the problem.
  void expect_rejected(RawClient& offender, const pb::Envelope& update, const std::string& needle) {
    offender.send(update);
    auto error = offender.receive_body(pb::Envelope::kError);
    ASSERT_TRUE(error);
    EXPECT_EQ(error->error().code(), pb::ERROR_INVALID_PARAMETER);
    EXPECT_NE(error->error().message().find(needle), std::string::npos) << error->error().message();
    EXPECT_FALSE(error->error().fatal());
  }

  std::unique_ptr<TestServer> server_;
  std::unique_ptr<RawClient> sender_, observer_;
};

TEST_F(Limits, GarbageBytesCloseTheConnection) {
  RawClient offender(server_->port());
  offender.enter(id());
  offender.send_raw(std::string("\x05garbage-garbage", 16));
  expect_disconnected(offender, pb::ERROR_MALFORMED_FRAME, "not a valid protobuf");
  expect_others_unaffected();
}

TEST_F(Limits, OversizedLengthPrefixIsRejectedBeforeAllocation) {
  RawClient offender(server_->port());
  offender.enter(id());
  // Varint of 1 GiB, and no body.
  offender.send_raw(std::string("\x80\x80\x80\x80\x04", 5));
  expect_disconnected(offender, pb::ERROR_FRAME_TOO_LARGE, "exceeds the limit");
  expect_others_unaffected();
}

TEST_F(Limits, MalformedLengthPrefixIsRejected) {
  RawClient offender(server_->port());
  offender.enter(id());
  offender.send_raw(std::string(12, '\xff'));
  expect_disconnected(offender, pb::ERROR_MALFORMED_FRAME, "varint");
  expect_others_unaffected();
}

TEST_F(Limits, TruncatedFrameIsReported) {
  RawClient offender(server_->port());
  offender.enter(id());
  const std::string frame = wire::encode_frame(reach_update(-0.3f, 1.0f, 0.4f));
  offender.send_raw(frame.substr(0, frame.size() - 3));
  offender.shutdown_send();
  expect_disconnected(offender, pb::ERROR_TRUNCATED_FRAME, "truncated frame");
  expect_others_unaffected();
}

TEST_F(Limits, UnknownMessageGetsAnError) {
  RawClient offender(server_->port());
  offender.enter(id());
  // Field 99 (length-delimited), not part of Envelope's oneof.
  offender.send_raw(std::string("\x04\x9a\x06\x01\x00", 5));
  auto error = offender.receive_body(pb::Envelope::kError);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->error().code(), pb::ERROR_UNKNOWN_MESSAGE);
  EXPECT_NE(error->error().message().find("unknown"), std::string::npos);
  expect_others_unaffected();
}

TEST_F(Limits, MessageBeforeHandshakeCloses) {
  RawClient offender(server_->port());
  offender.send(reach_update(-0.3f, 1.0f, 0.4f));
  expect_disconnected(offender, pb::ERROR_NOT_HANDSHAKEN, "expected Hello");
  expect_others_unaffected();
}

TEST_F(Limits, WrongProtocolVersionCloses) {
  RawClient offender(server_->port());
  pb::Envelope hello;
  hello.mutable_hello()->set_protocol_version(wire::kProtocolVersion + 1);
  offender.send(hello);
  expect_disconnected(offender, pb::ERROR_PROTOCOL_VERSION, "protocol version");
  expect_others_unaffected();
}

TEST_F(Limits, OutOfRangeParameterIsClampedWithAWarning) {
  RawClient offender(server_->port());
  offender.enter(id());
  offender.send(reach_update(-5.0f, 1.2f, 0.4f));  // x far outside the reach grid
  auto warning = offender.receive_body(pb::Envelope::kWarning);
  ASSERT_TRUE(warning);
  EXPECT_EQ(warning->warning().code(), pb::WARNING_PARAMETER_CLAMPED);
  EXPECT_NE(warning->warning().message().find("reach_pose x"), std::string::npos) << warning->warning().message();
  // The offender gets the version everyone plays back, under its own id.
  auto echo = offender.receive_body(pb::Envelope::kUpdate);
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->update().reach_pose().x_mm(), -600);
  for (RawClient* r : {sender_.get(), observer_.get()}) {
    auto e = r->receive_body(pb::Envelope::kUpdate);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->update().reach_pose().x_mm(), -600);  // the grid's lower bound
  }
  expect_others_unaffected();
}

TEST_F(Limits, StructurallyInvalidParameterIsRejected) {
  RawClient offender(server_->port());
  offender.enter(id());
  pb::Envelope bad;
  bad.mutable_update()->mutable_generic()->set_grid(7);  // no such grid
  bad.mutable_update()->mutable_generic()->add_values(1);
  expect_rejected(offender, bad, "grid 7");
  pb::Envelope none;
  none.mutable_update();
  expect_rejected(offender, none, "no parameter kind");
  expect_others_unaffected();  // and nothing of the offender's reached them
}

TEST_F(Limits, AnAnchorPhaseBeyondOneCycleIsRejected) {
  RawClient offender(server_->port());
  offender.enter(id());
  pb::Envelope bad;
  bad.mutable_update()->mutable_idle();
  bad.mutable_update()->mutable_anchor()->set_phase_q16(70000);
  expect_rejected(offender, bad, "phase_q16 = 70000");
  expect_others_unaffected();  // and nothing of the offender's reached them
}

// Protocol 3: the Error of a refused update names its sequence, so the
// sender can withdraw exactly that one; an accepted one comes back with its
// own; the others get neither the refused update nor any sequence.
TEST_F(Limits, ARefusedUpdateIsNamedByItsSequence) {
  RawClient offender(server_->port());
  offender.enter(id());
  pb::Envelope bad;
  bad.mutable_update()->mutable_generic()->set_grid(7);  // no such grid
  bad.mutable_update()->mutable_generic()->add_values(1);
  bad.mutable_update()->set_sequence(41);
  pb::Envelope good = reach_update(-0.3f, 1.0f, 0.4f);
  good.mutable_update()->set_sequence(42);
  offender.send_raw(wire::encode_frame(bad) + wire::encode_frame(good));
  auto error = offender.receive_body(pb::Envelope::kError);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->error().code(), pb::ERROR_INVALID_PARAMETER);
  EXPECT_EQ(error->error().update_sequence(), 41u);
  EXPECT_FALSE(error->error().fatal());
  auto echo = offender.receive_body(pb::Envelope::kUpdate);
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->update().sequence(), 42u);
  auto relayed = observer_->receive_body(pb::Envelope::kUpdate);  // the good one only
  ASSERT_TRUE(relayed);
  EXPECT_EQ(relayed->update().avatar(), offender.avatar());
  EXPECT_TRUE(relayed->update().has_reach_pose());
  EXPECT_EQ(relayed->update().sequence(), 0u);
  expect_others_unaffected();
}

TEST_F(Limits, WriteTextOutsideTheAlphabetIsRejected) {
  RawClient offender(server_->port());
  offender.enter(id());
  pb::Envelope bad;
  bad.mutable_update()->mutable_write()->set_text("HI!");
  bad.mutable_update()->mutable_write()->set_letter_height_mm(100);
  expect_rejected(offender, bad, "character '!' at index 2 is not in the alphabet");
  expect_others_unaffected();
  // The offender stays in the room: its next, valid text is relayed, and it is
  // the first of its updates the observer gets (the rejected one never was).
  pb::Envelope good = bad;
  good.mutable_update()->mutable_write()->set_text("HI");
  offender.send(good);
  for (;;) {
    auto e = observer_->receive_body(pb::Envelope::kUpdate);
    ASSERT_TRUE(e) << "the valid write was not relayed";
    if (e->update().avatar() != offender.avatar()) continue;
    EXPECT_EQ(e->update().write().text(), "HI");
    break;
  }
}

TEST_F(Limits, NonFiniteParameterCannotBeQuantized) {
  std::string error;
  EXPECT_FALSE(wire::make_reach_pose({std::nanf(""), 1.0f, 0.0f}, &error));
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  const float inf[1] = {std::numeric_limits<float>::infinity()};
  EXPECT_FALSE(wire::make_generic(0, inf, &error));
  EXPECT_NE(error.find("generic parameter 0"), std::string::npos) << error;
  const float huge[1] = {1e12f};
  EXPECT_FALSE(wire::make_generic(0, huge, &error));
  EXPECT_NE(error.find("32-bit"), std::string::npos) << error;
}

TEST_F(Limits, SpoofedAvatarIdIsOverwritten) {
  RawClient offender(server_->port());
  const std::uint32_t real = offender.enter(id());
  offender.send(reach_update(-0.3f, 1.0f, 0.4f, /*claimed_avatar=*/sender_->avatar()));
  auto warning = offender.receive_body(pb::Envelope::kWarning);
  ASSERT_TRUE(warning);
  EXPECT_EQ(warning->warning().code(), pb::WARNING_AVATAR_ID_OVERWRITTEN);
  auto e = observer_->receive_body(pb::Envelope::kUpdate);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->update().avatar(), real);
  expect_others_unaffected();
}

TEST_F(Limits, FloodBeyondTheRateLimitCloses) {
  auto config = test_config();
  config.rate_limit_per_s = 50;
  config.rate_burst = 30;  // the others' join and 20 updates stay within it
  start(config);
  RawClient offender(server_->port());
  offender.enter(id());
  std::string flood;
  for (int i = 0; i < 200; ++i) flood += wire::encode_frame(reach_update(-0.3f, 1.0f, 0.4f));
  offender.send_raw(flood);
  expect_disconnected(offender, pb::ERROR_RATE_LIMITED, "rate limit");
  expect_others_unaffected();
}

// Parameter: ServerConfig::write_coalesce in ms (held writes count against
// the same limit).
class SlowConsumer : public Limits, public ::testing::WithParamInterface<int> {};

TEST_P(SlowConsumer, ClientThatStopsReadingIsClosedAndOthersGetEverything) {
  auto config = test_config();
  config.write_coalesce = std::chrono::milliseconds(GetParam());
  config.rate_limit_per_s = 1e6;
  config.rate_burst = 1e6;
  config.max_send_queue_bytes = 64 * 1024;  // above one read (16 KiB) of relayed bursts
  config.socket_send_buffer = 4096;
  start(config);
  RawClient staller(server_->port(), 1 << 20, /*receive_buffer=*/4096);
  const std::uint32_t stalled = staller.enter(id());
  // The staller never reads again; the observer reads all the time (its own
  // thread); the sender keeps going.
  constexpr int kMessages = 12000;
  std::atomic<int> received{0};
  std::atomic<bool> saw_left{false};
  std::thread observer_thread([&] {
    while (received < kMessages || !saw_left) {
      auto e = observer_->receive();
      if (!e) return;  // closed or nothing for kWait: the assertions below report it
      if (e->has_update()) ++received;
      if (e->has_avatar_left() && e->avatar_left().avatar() == stalled) {
        saw_left = true;
        EXPECT_NE(e->avatar_left().reason().find("slow consumer"), std::string::npos) << e->avatar_left().reason();
      }
    }
  });
  // The sender reads its own updates' echoes as a client must (one that
  // never reads is a slow consumer, however much it sends).
  std::atomic<int> echoed{0};
  std::thread sender_reader([&] {
    while (echoed < kMessages) {
      auto e = sender_->receive();
      if (!e) return;
      if (e->has_update()) ++echoed;
    }
  });
  std::string batch;
  for (int i = 0; i < kMessages; ++i) {
    batch += wire::encode_frame(reach_update(-0.3f, 0.9f + 0.00005f * static_cast<float>(i), 0.4f));
    if (batch.size() > 4096 || i + 1 == kMessages) {
      sender_->send_raw(batch);
      batch.clear();
      // A healthy reader keeps up: the sender stays at most ~1000 messages
      // ahead of the observer (bounded wait), while the staller falls behind
      // without limit.
      for (int spin = 0; spin < 5000 && received.load() < i - 1000; ++spin)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  observer_thread.join();
  sender_reader.join();
  EXPECT_EQ(received.load(), kMessages) << "the observer lost messages";
  EXPECT_EQ(echoed.load(), kMessages) << "the sender lost echoes";
  EXPECT_TRUE(saw_left.load()) << "the stalled client was not closed";
  EXPECT_EQ(server_->server().stats().slow_consumers, 1u);
  EXPECT_TRUE(staller.wait_closed());
}

INSTANTIATE_TEST_SUITE_P(WriteCoalesceMs, SlowConsumer, ::testing::Values(0, 5));

TEST(LimitsStandalone, HandshakeTimeoutCloses) {
  auto config = test_config();
  config.handshake_timeout = std::chrono::milliseconds(100);
  TestServer server(config);
  RawClient silent(server.port());
  ASSERT_TRUE(silent.wait_closed());
  ASSERT_TRUE(silent.last_error());
  EXPECT_EQ(silent.last_error()->code(), pb::ERROR_HANDSHAKE_TIMEOUT);
}

TEST(LimitsStandalone, IdleClientIsPingedThenClosed) {
  auto config = test_config();
  config.heartbeat_interval = std::chrono::milliseconds(20);
  config.idle_timeout = std::chrono::milliseconds(300);
  TestServer server(config);
  RawClient idle(server.port());
  idle.handshake(server.database().id());
  auto ping = idle.receive();  // a heartbeat arrives before the timeout
  ASSERT_TRUE(ping);
  EXPECT_TRUE(ping->has_ping()) << ping->DebugString();
  ASSERT_TRUE(idle.wait_closed());  // never answers
  ASSERT_TRUE(idle.last_error());
  EXPECT_EQ(idle.last_error()->code(), pb::ERROR_IDLE_TIMEOUT);
}

TEST(LimitsStandalone, MaxClientsRefusesTheNextConnection) {
  auto config = test_config();
  config.max_clients = 2;
  TestServer server(config);
  RawClient a(server.port()), b(server.port());
  a.handshake();
  b.handshake();
  RawClient refused(server.port());
  ASSERT_TRUE(refused.wait_closed());
  ASSERT_TRUE(refused.last_error());
  EXPECT_EQ(refused.last_error()->code(), pb::ERROR_SERVER_FULL);
  EXPECT_EQ(server.server().stats().rejected_full, 1u);
}

TEST(LimitsStandalone, WrongAuthTokenCloses) {
  auto config = test_config();
  config.auth_token = "secret";
  TestServer server(config);
  RawClient client(server.port());
  pb::Envelope hello;
  hello.mutable_hello()->set_protocol_version(wire::kProtocolVersion);
  hello.mutable_hello()->set_auth_token("guess");
  client.send(hello);
  ASSERT_TRUE(client.wait_closed());
  ASSERT_TRUE(client.last_error());
  EXPECT_EQ(client.last_error()->code(), pb::ERROR_AUTH);
}

}  // namespace
}  // namespace interpose::testing
