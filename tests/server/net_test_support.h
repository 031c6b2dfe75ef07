#pragma once
// Helpers for the network integration tests: an in-process server on an
// ephemeral loopback port and a raw protocol client with bounded waits.
// Waits are upper bounds against hangs, never timing assertions.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <spdlog/spdlog.h>

#include "demo_database.h"
#include "interpose/server/server.h"
#include "interpose/wire/framing.h"
#include "interpose/wire/quantize.h"

namespace interpose::testing {

inline constexpr std::chrono::milliseconds kWait{5000};

inline server::ServerConfig test_config() {
  server::ServerConfig config;
  config.stats_interval = std::chrono::milliseconds(0);
  config.database_chunk_bytes = 4096;
  return config;
}

inline std::shared_ptr<const server::DistributedDatabase> test_database(std::size_t chunk_bytes = 4096) {
  static const motion::Database db = test::make_demo_database(2, 8);
  std::string error;
  auto out = server::DistributedDatabase::Create(db, {"test", "2x2x2 reach + wave", "tests"}, chunk_bytes, &error);
  if (!out) ADD_FAILURE() << error;
  return out;
}

// A server running on its own thread until destroyed.
class TestServer {
 public:
  explicit TestServer(server::ServerConfig config = test_config(),
                      std::shared_ptr<const server::DistributedDatabase> database = test_database())
      : database_(database), server_(io_, config, database) {
    spdlog::set_level(std::getenv("INTERPOSE_TEST_LOG") ? spdlog::level::info : spdlog::level::err);
    std::string error;
    if (!server_.start(&error)) ADD_FAILURE() << "server start: " << error;
    thread_ = std::thread([this] { io_.run(); });
  }
  ~TestServer() {
    server_.stop();
    io_.stop();
    thread_.join();
  }
  std::uint16_t port() const { return server_.port(); }
  server::Server& server() { return server_; }
  const server::DistributedDatabase& database() const { return *database_; }

 private:
  boost::asio::io_context io_;
  std::shared_ptr<const server::DistributedDatabase> database_;
  server::Server server_;
  std::thread thread_;
};

// A blocking client speaking raw frames.
class RawClient {
 public:
  explicit RawClient(std::uint16_t port, std::size_t max_frame = 1 << 20, int receive_buffer = 0)
      : socket_(io_), decoder_(max_frame) {
    if (receive_buffer > 0) {
      socket_.open(boost::asio::ip::tcp::v4());
      socket_.set_option(boost::asio::socket_base::receive_buffer_size(receive_buffer));
    }
    socket_.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  }

  void send(const pb::Envelope& envelope) { send_raw(wire::encode_frame(envelope)); }
  void send_raw(const std::string& bytes) {
    boost::system::error_code ec;
    boost::asio::write(socket_, boost::asio::buffer(bytes), ec);
  }
  void shutdown_send() {
    boost::system::error_code ec;
    socket_.shutdown(boost::asio::ip::tcp::socket::shutdown_send, ec);
  }

  // Next envelope, or nullopt on EOF / timeout / decode error (closed() says).
  std::optional<pb::Envelope> receive(std::chrono::milliseconds wait = kWait) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    pb::Envelope envelope;
    for (;;) {
      const auto r = decoder_.next(&envelope);
      if (r == wire::FrameDecoder::Result::kMessage) return envelope;
      if (r == wire::FrameDecoder::Result::kError) {
        ADD_FAILURE() << "client decode error: " << decoder_.error();
        return std::nullopt;
      }
      if (closed_ || std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      if (!read_some(deadline)) return std::nullopt;
    }
  }
  // Next envelope whose body matches (others skipped; pings are answered).
  std::optional<pb::Envelope> receive_body(pb::Envelope::BodyCase body, std::chrono::milliseconds wait = kWait) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    while (std::chrono::steady_clock::now() < deadline) {
      auto e = receive(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (!e) return std::nullopt;
      if (e->body_case() == body) return e;
      if (e->has_ping()) {
        pb::Envelope pong;
        pong.mutable_pong()->set_client_time_us(e->ping().client_time_us());
        send(pong);
      }
    }
    return std::nullopt;
  }
  // True when the server closes the connection within `wait` (messages before
  // the close are skipped; the last Error seen is kept in last_error()).
  bool wait_closed(std::chrono::milliseconds wait = kWait) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    while (!closed_ && std::chrono::steady_clock::now() < deadline) {
      auto e = receive(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (e && e->has_error()) last_error_ = e->error();
    }
    return closed_;
  }
  const std::optional<pb::Error>& last_error() const { return last_error_; }

  pb::Welcome handshake(const std::string& cached_id = {}, std::uint32_t version = wire::kProtocolVersion) {
    pb::Envelope hello;
    hello.mutable_hello()->set_protocol_version(version);
    if (!cached_id.empty()) hello.mutable_hello()->add_cached_database_ids(cached_id);
    send(hello);
    auto welcome = receive_body(pb::Envelope::kWelcome);
    EXPECT_TRUE(welcome.has_value()) << "no Welcome";
    return welcome ? welcome->welcome() : pb::Welcome{};
  }
  pb::Joined join(const std::string& room = "lobby") {
    pb::Envelope join;
    join.mutable_join()->set_room(room);
    send(join);
    auto joined = receive_body(pb::Envelope::kJoined);
    EXPECT_TRUE(joined.has_value()) << "no Joined";
    return joined ? joined->joined() : pb::Joined{};
  }
  // Handshake with the database id as cached (no download) and join.
  std::uint32_t enter(const std::string& database_id, const std::string& room = "lobby") {
    handshake(database_id);
    avatar_ = join(room).avatar();
    return avatar_;
  }
  std::uint32_t avatar() const { return avatar_; }
  bool closed() const { return closed_; }

 private:
  bool read_some(std::chrono::steady_clock::time_point deadline) {
    bool done = false;
    boost::system::error_code result;
    std::size_t got = 0;
    socket_.async_read_some(boost::asio::buffer(buffer_), [&](boost::system::error_code ec, std::size_t n) {
      done = true;
      result = ec;
      got = n;
    });
    io_.restart();
    io_.run_until(deadline);
    if (!done) {
      socket_.cancel();
      io_.restart();
      io_.run();  // the handler runs: aborted, or with data that raced the cancel
      if (!done || result == boost::asio::error::operation_aborted) return false;
    }
    if (result) {
      closed_ = true;
      return false;
    }
    decoder_.feed(std::string_view(buffer_.data(), got));
    return true;
  }

  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  wire::FrameDecoder decoder_;
  std::array<char, 65536> buffer_{};
  bool closed_ = false;
  std::uint32_t avatar_ = 0;
  std::optional<pb::Error> last_error_;
};

inline pb::Envelope reach_update(float x, float y, float z, std::uint32_t claimed_avatar = 0) {
  pb::Envelope envelope;
  std::string error;
  auto pose = wire::make_reach_pose({x, y, z}, &error);
  EXPECT_TRUE(pose) << error;
  *envelope.mutable_update()->mutable_reach_pose() = *pose;
  envelope.mutable_update()->set_avatar(claimed_avatar);
  return envelope;
}

// `sender` sends n distinct updates; `receiver` must get all of them, in
// order, attributed to the sender (updates from others are skipped).
inline void expect_relay_works(RawClient& sender, RawClient& receiver, int n = 20) {
  for (int i = 0; i < n; ++i) sender.send(reach_update(-0.3f, 1.0f + 0.01f * static_cast<float>(i), 0.3f));
  for (int i = 0; i < n; ++i) {
    auto e = receiver.receive_body(pb::Envelope::kUpdate);
    ASSERT_TRUE(e.has_value()) << "update " << i << " of " << n << " not received";
    if (e->update().avatar() != sender.avatar()) {  // accepted earlier from someone else
      --i;
      continue;
    }
    EXPECT_EQ(e->update().reach_pose().y_mm(), 1000 + 10 * i);
  }
}

}  // namespace interpose::testing
