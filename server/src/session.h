#pragma once
// One client connection (private to the server library). All handlers run on
// the session's strand (the socket's executor); deliver() and shutdown() may
// be called from any thread.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>

#include "interpose/wire/framing.h"
#include "interpose/wire/protocol.h"
#include "shared_state.h"

namespace interpose::server {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(boost::asio::ip::tcp::socket socket, std::shared_ptr<SharedState> state);
  ~Session();

  void start();
  // Queues encoded frames (one buffer holding `frames` of them; shared,
  // immutable). Thread-safe. A queue beyond max_send_queue_bytes closes the
  // session (slow consumer); frames for a closing session are dropped.
  void deliver(const std::shared_ptr<const std::string>& frame, std::uint32_t frames = 1);
  // Sends Error{code, reason, fatal} and closes. Thread-safe.
  void shutdown(pb::ErrorCode code, std::string reason);

  // Set by SharedState under its rooms lock.
  std::uint32_t avatar() const { return avatar_; }
  std::string room;
  bool in_room = false;
  const std::string& peer() const { return peer_; }

 private:
  using Clock = std::chrono::steady_clock;
  enum class Phase { kAwaitHello, kHandshaken, kJoined };

  void do_read();
  void on_read(boost::system::error_code ec, std::size_t bytes);
  void handle(pb::Envelope& envelope);
  void handle_hello(const pb::Hello& hello);
  void handle_database_request(const pb::DatabaseRequest& request);
  void handle_update(pb::ParameterUpdate& update);
  bool take_token();

  void send(const pb::Envelope& envelope);
  // update_sequence: of the ParameterUpdate the error rejects (0: none).
  void send_error(pb::ErrorCode code, const std::string& message, std::uint32_t update_sequence = 0);
  void fatal(pb::ErrorCode code, const std::string& reason);
  void enqueue(std::shared_ptr<const std::string> frame, bool force, std::uint32_t frames = 1);
  void do_write();
  void start_write();
  void stop_writing_locked();  // queue_mutex_ held
  void on_write(boost::system::error_code ec, std::size_t bytes);
  void close_now(const std::string& reason);
  void arm_tick();
  void on_tick();

  boost::asio::ip::tcp::socket socket_;
  std::shared_ptr<SharedState> state_;
  const ServerConfig& config_;
  std::string peer_;
  std::uint32_t avatar_ = 0;
  Phase phase_ = Phase::kAwaitHello;

  std::array<char, 16 * 1024> read_buffer_{};
  wire::FrameDecoder decoder_;
  boost::asio::steady_timer handshake_timer_;
  boost::asio::steady_timer tick_timer_;
  boost::asio::steady_timer linger_timer_;
  boost::asio::steady_timer coalesce_timer_;  // holds a write (config_.write_coalesce)
  Clock::time_point last_write_start_{};
  Clock::time_point last_receive_;
  Clock::time_point last_send_;
  double tokens_;
  Clock::time_point last_refill_;

  // Database download (strand only).
  bool streaming_ = false;
  std::size_t next_chunk_ = 0;

  // Write queue (guarded by queue_mutex_; the batch in flight is strand-only).
  // queued_bytes_ counts the frames in flight too, until their write completes.
  std::mutex queue_mutex_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  std::atomic<bool> closing_{false};  // no more deliveries; close once flushed
  bool closed_ = false;               // strand only
  // The write in flight: every queued frame at the time (up to a cap), sent
  // by one gathering write. Small frames are copied into small_frames_ (one
  // contiguous buffer per run of them); large ones (database chunks, room
  // snapshots) are referenced where they are, kept alive by in_flight_.
  std::vector<std::shared_ptr<const std::string>> in_flight_;
  std::vector<boost::asio::const_buffer> in_flight_buffers_;
  std::string small_frames_;
  std::string close_reason_;
};

}  // namespace interpose::server
