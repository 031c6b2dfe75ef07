#include "session.h"

#include <algorithm>

#include <boost/asio/bind_executor.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <spdlog/spdlog.h>

#include "interpose/server/validation.h"

namespace interpose::server {

namespace asio = boost::asio;
using boost::system::error_code;

namespace {
// Queued frames leave in one gathering write of up to this many frames and
// bytes: a batch of parameter frames costs one syscall instead of one per
// frame, and the receiver reads it at once.
constexpr std::size_t kMaxWriteFrames = 4096;
constexpr std::size_t kMaxWriteBytes = 64 * 1024;
// Frames up to this size are copied into one contiguous buffer rather than
// each given its own iovec: Asio hands the kernel at most 64 buffers per
// sendmsg, so ~20-byte updates as separate buffers would cost a syscall (and
// a receiver wake-up) per 64 frames: measured several times slower at 1000
// members than the copy. Larger frames are gathered without a copy.
constexpr std::size_t kCopyFrameBytes = 1024;
constexpr std::size_t kReservedWriteFrames = 64;  // grows on demand, kept

const char* body_name(const pb::Envelope& envelope) {
  const auto* field = pb::Envelope::GetDescriptor()->FindFieldByNumber(envelope.body_case());
  return field ? field->name().c_str() : "(none)";
}
}  // namespace

Session::Session(asio::ip::tcp::socket socket, std::shared_ptr<SharedState> state)
    : socket_(std::move(socket)),
      state_(std::move(state)),
      config_(state_->config()),
      decoder_(config_.max_frame_bytes),
      handshake_timer_(socket_.get_executor()),
      tick_timer_(socket_.get_executor()),
      linger_timer_(socket_.get_executor()),
      coalesce_timer_(socket_.get_executor()),
      last_receive_(Clock::now()),
      last_send_(Clock::now()),
      tokens_(config_.rate_burst),
      last_refill_(Clock::now()) {
  error_code ec;
  const auto endpoint = socket_.remote_endpoint(ec);
  peer_ = ec ? std::string("?") : endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
  in_flight_.reserve(kReservedWriteFrames);
  in_flight_buffers_.reserve(kReservedWriteFrames);
}

Session::~Session() = default;

void Session::start() {
  asio::dispatch(socket_.get_executor(), [self = shared_from_this()] {
    error_code ec;
    self->socket_.set_option(asio::ip::tcp::no_delay(true), ec);
    if (self->config_.socket_send_buffer > 0)
      self->socket_.set_option(asio::socket_base::send_buffer_size(self->config_.socket_send_buffer), ec);
    self->handshake_timer_.expires_after(self->config_.handshake_timeout);
    self->handshake_timer_.async_wait([self](error_code wait_ec) {
      if (wait_ec || self->closed_ || self->phase_ != Phase::kAwaitHello) return;
      self->fatal(pb::ERROR_HANDSHAKE_TIMEOUT,
                  "no Hello within the handshake timeout of " +
                      std::to_string(self->config_.handshake_timeout.count()) + " ms");
    });
    self->arm_tick();
    self->do_read();
  });
}

// ---- reading ----------------------------------------------------------------

void Session::do_read() {
  socket_.async_read_some(asio::buffer(read_buffer_),
                          [self = shared_from_this()](error_code ec, std::size_t n) { self->on_read(ec, n); });
}

void Session::on_read(error_code ec, std::size_t bytes) {
  if (closed_ || closing_) return;
  if (ec) {
    if (ec == asio::error::eof && decoder_.buffered() > 0) {
      const std::string announced = decoder_.pending_frame_bytes() > 0
                                        ? "a frame of " + std::to_string(decoder_.pending_frame_bytes()) + " bytes"
                                        : "a frame length prefix";
      fatal(pb::ERROR_TRUNCATED_FRAME, "truncated frame: the connection ended after " +
                                           std::to_string(decoder_.buffered()) + " bytes of " + announced);
      return;
    }
    close_now(ec == asio::error::eof ? "connection closed by the client" : "read error: " + ec.message());
    return;
  }
  last_receive_ = Clock::now();
  state_->counters().bytes_in.fetch_add(bytes, std::memory_order_relaxed);
  decoder_.feed(std::string_view(read_buffer_.data(), bytes));
  pb::Envelope envelope;
  for (;;) {
    const auto result = decoder_.next(&envelope);
    if (result == wire::FrameDecoder::Result::kNeedMore) break;
    if (result == wire::FrameDecoder::Result::kError) {
      fatal(decoder_.error_code(), decoder_.error());
      return;
    }
    state_->counters().messages_in.fetch_add(1, std::memory_order_relaxed);
    handle(envelope);
    if (closed_ || closing_) return;
  }
  do_read();
}

bool Session::take_token() {
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - last_refill_).count();
  last_refill_ = now;
  tokens_ = std::min(config_.rate_burst, tokens_ + elapsed * config_.rate_limit_per_s);
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

void Session::handle(pb::Envelope& envelope) {
  if (phase_ == Phase::kAwaitHello) {
    if (envelope.body_case() != pb::Envelope::kHello) {
      fatal(pb::ERROR_NOT_HANDSHAKEN,
            std::string("expected Hello as the first message, got '") + body_name(envelope) + "'");
      return;
    }
    handle_hello(envelope.hello());
    return;
  }
  if (!take_token()) {
    fatal(pb::ERROR_RATE_LIMITED, "rate limit exceeded: more than " + std::to_string(config_.rate_limit_per_s) +
                                      " messages/s sustained (burst " + std::to_string(config_.rate_burst) + ")");
    return;
  }
  switch (envelope.body_case()) {
    case pb::Envelope::kDatabaseRequest:
      handle_database_request(envelope.database_request());
      break;
    case pb::Envelope::kJoin: {
      if (phase_ == Phase::kJoined) {
        send_error(pb::ERROR_UNEXPECTED_MESSAGE, "already in room '" + room + "'");
        break;
      }
      if (envelope.join().room().empty() || envelope.join().room().size() > 128) {
        send_error(pb::ERROR_UNEXPECTED_MESSAGE, "room name must have 1 to 128 bytes");
        break;
      }
      avatar_ = state_->next_avatar_id();
      phase_ = Phase::kJoined;
      pb::Joined joined;
      state_->join(shared_from_this(), envelope.join().room(), &joined);
      spdlog::info("event=join peer={} avatar={} room={} members={}", peer_, avatar_, room, joined.members_size());
      break;
    }
    case pb::Envelope::kUpdate:
      if (phase_ != Phase::kJoined) {
        send_error(pb::ERROR_UNEXPECTED_MESSAGE, "join a room before sending parameter updates",
                   envelope.update().sequence());
        break;
      }
      handle_update(*envelope.mutable_update());
      break;
    case pb::Envelope::kPoseChecksum:
      if (phase_ != Phase::kJoined) {
        send_error(pb::ERROR_UNEXPECTED_MESSAGE, "join a room before sending pose checksums");
        break;
      }
      envelope.mutable_pose_checksum()->set_reporter(avatar_);
      state_->relay_checksum(this, envelope.pose_checksum());
      break;
    case pb::Envelope::kPing: {
      pb::Envelope pong;
      pong.mutable_pong()->set_client_time_us(envelope.ping().client_time_us());
      pong.mutable_pong()->set_server_time_us(state_->now_us());
      send(pong);
      break;
    }
    case pb::Envelope::kPong:
      break;  // heartbeat answer: activity is all that counts
    case pb::Envelope::BODY_NOT_SET:
      send_error(pb::ERROR_UNKNOWN_MESSAGE,
                 "message with no body this server knows (empty envelope or an unknown field number)");
      break;
    default:
      send_error(pb::ERROR_UNEXPECTED_MESSAGE,
                 std::string("message '") + body_name(envelope) + "' is not accepted from a client");
      break;
  }
}

void Session::handle_hello(const pb::Hello& hello) {
  if (hello.protocol_version() != wire::kProtocolVersion) {
    fatal(pb::ERROR_PROTOCOL_VERSION, "client speaks protocol version " + std::to_string(hello.protocol_version()) +
                                          ", this server speaks " + std::to_string(wire::kProtocolVersion));
    return;
  }
  if (!config_.auth_token.empty() && hello.auth_token() != config_.auth_token) {
    fatal(pb::ERROR_AUTH, "authentication failed: wrong or missing auth token");
    return;
  }
  handshake_timer_.cancel();
  phase_ = Phase::kHandshaken;
  const DistributedDatabase& db = state_->database();
  const bool cached = std::find(hello.cached_database_ids().begin(), hello.cached_database_ids().end(), db.id()) !=
                      hello.cached_database_ids().end();
  pb::Envelope welcome;
  pb::Welcome* w = welcome.mutable_welcome();
  w->set_protocol_version(wire::kProtocolVersion);
  w->set_server_time_us(state_->now_us());
  *w->mutable_manifest() = db.manifest();
  w->set_database_cached(cached);
  w->set_max_frame_bytes(static_cast<std::uint32_t>(config_.max_frame_bytes));
  w->set_heartbeat_interval_ms(static_cast<std::uint32_t>(config_.heartbeat_interval.count()));
  send(welcome);
  spdlog::info("event=hello peer={} client={} cached_database={}", peer_, hello.client_name(), cached);
}

void Session::handle_database_request(const pb::DatabaseRequest& request) {
  const DistributedDatabase& db = state_->database();
  if (request.id() != db.id()) {
    send_error(pb::ERROR_BAD_DATABASE_REQUEST, "requested database is not the one this server distributes");
    return;
  }
  if (request.first_chunk() >= db.chunk_count()) {
    send_error(pb::ERROR_BAD_DATABASE_REQUEST, "first_chunk " + std::to_string(request.first_chunk()) +
                                                   " is past the last chunk (" + std::to_string(db.chunk_count()) +
                                                   " chunks)");
    return;
  }
  next_chunk_ = request.first_chunk();
  const bool was_streaming = streaming_;
  streaming_ = true;
  spdlog::info("event=database_download peer={} first_chunk={} chunks={}", peer_, next_chunk_, db.chunk_count());
  if (!was_streaming) {
    // Start the chunk pump if the queue is idle; otherwise on_write continues it.
    std::lock_guard lock(queue_mutex_);
    if (!writing_) {
      writing_ = true;
      asio::post(socket_.get_executor(), [self = shared_from_this()] { self->do_write(); });
    }
  }
}

void Session::handle_update(pb::ParameterUpdate& update) {
  const ValidationResult result =
      validate_update(state_->database().database(), config_, avatar_, state_->now_ms(), &update);
  for (const ValidationWarning& warning : result.warnings) {
    pb::Envelope envelope;
    envelope.mutable_warning()->set_code(warning.code);
    envelope.mutable_warning()->set_message(warning.message);
    send(envelope);
    spdlog::warn("event=parameter_warning peer={} avatar={} warning=\"{}\"", peer_, avatar_, warning.message);
  }
  if (!result.ok()) {
    send_error(pb::ERROR_INVALID_PARAMETER, "update rejected: " + result.error, update.sequence());
    return;
  }
  // The sender reconciles its prediction with what everyone else plays (the
  // echo carries its own avatar id and its sequence); the room gets no sequence.
  pb::Envelope echo;
  *echo.mutable_update() = update;
  send(echo);
  update.clear_sequence();
  state_->relay_update(this, update);
}

// ---- writing ----------------------------------------------------------------

void Session::send(const pb::Envelope& envelope) {
  enqueue(std::make_shared<const std::string>(wire::encode_frame(envelope)), false);
}

void Session::send_error(pb::ErrorCode code, const std::string& message, std::uint32_t update_sequence) {
  state_->counters().protocol_errors.fetch_add(1, std::memory_order_relaxed);
  spdlog::warn("event=protocol_error peer={} avatar={} code={} fatal=false reason=\"{}\"", peer_, avatar_,
               pb::ErrorCode_Name(code), message);
  pb::Envelope envelope;
  envelope.mutable_error()->set_code(code);
  envelope.mutable_error()->set_message(message);
  envelope.mutable_error()->set_update_sequence(update_sequence);
  send(envelope);
}

void Session::deliver(const std::shared_ptr<const std::string>& frame, std::uint32_t frames) {
  enqueue(frame, false, frames);
}

void Session::enqueue(std::shared_ptr<const std::string> frame, bool force, std::uint32_t frames) {
  bool start = false;
  bool overflow = false;
  {
    std::lock_guard lock(queue_mutex_);
    if (closing_.load(std::memory_order_relaxed) && !force) return;
    if (!force && queued_bytes_ + frame->size() > config_.max_send_queue_bytes) {
      overflow = true;
      closing_ = true;
    } else {
      queued_bytes_ += frame->size();
      queue_.push_back(std::move(frame));
      state_->counters().messages_out.fetch_add(frames, std::memory_order_relaxed);
      if (!writing_) writing_ = start = true;
    }
  }
  if (overflow) {
    state_->counters().slow_consumers.fetch_add(1, std::memory_order_relaxed);
    const std::string reason = "slow consumer: send queue exceeded " + std::to_string(config_.max_send_queue_bytes) +
                               " bytes";
    asio::post(socket_.get_executor(), [self = shared_from_this(), reason] { self->close_now(reason); });
    return;
  }
  if (start) asio::post(socket_.get_executor(), [self = shared_from_this()] { self->do_write(); });
}

void Session::do_write() {
  if (closed_) return;
  in_flight_.clear();
  in_flight_buffers_.clear();
  small_frames_.clear();
  // Busy session (and no download in progress, which paces itself): wait
  // out the coalescing interval. writing_ stays set, so deliveries just queue
  // up; the frames held count against the slow-consumer limit as before.
  const auto due = last_write_start_ + config_.write_coalesce;
  if (config_.write_coalesce.count() > 0 && !streaming_ && Clock::now() < due) {
    {
      std::lock_guard lock(queue_mutex_);
      if (queue_.empty()) {  // nothing to hold: the next delivery starts a write
        stop_writing_locked();
        return;
      }
    }
    coalesce_timer_.expires_at(due);
    coalesce_timer_.async_wait([self = shared_from_this()](error_code ec) {
      if (!ec) self->start_write();
    });
    return;
  }
  start_write();
}

// Nothing left to write (queue_mutex_ held): the next delivery starts a write;
// a session marked closing closes now that its queue has drained.
void Session::stop_writing_locked() {
  writing_ = false;
  if (closing_) asio::post(socket_.get_executor(), [self = shared_from_this()] { self->close_now(self->close_reason_); });
}

void Session::start_write() {
  if (closed_) return;
  std::size_t small_bytes = 0;  // of the frames taken, those copied into one run buffer
  {
    std::lock_guard lock(queue_mutex_);
    if (queue_.empty() && streaming_ && !closing_) {
      // The download only proceeds when nothing else waits: parameter traffic
      // to this client is never queued behind a chunk.
      const DistributedDatabase& db = state_->database();
      queue_.push_back(db.chunk_frame(next_chunk_));
      queued_bytes_ += queue_.back()->size();
      state_->counters().messages_out.fetch_add(1, std::memory_order_relaxed);
      state_->counters().database_bytes_served.fetch_add(db.chunk_payload_bytes(next_chunk_),
                                                         std::memory_order_relaxed);
      if (++next_chunk_ == db.chunk_count()) streaming_ = false;
    }
    if (queue_.empty()) {
      stop_writing_locked();
      return;
    }
    std::size_t bytes = 0;
    while (!queue_.empty() && in_flight_.size() < kMaxWriteFrames &&
           (in_flight_.empty() || bytes + queue_.front()->size() <= kMaxWriteBytes)) {
      const std::size_t size = queue_.front()->size();
      bytes += size;
      if (size <= kCopyFrameBytes) small_bytes += size;
      in_flight_.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
  }
  // In order: runs of small frames as one copied buffer each, large frames
  // as they are. small_frames_ is reserved first, so appending never moves it
  // and the buffers into it stay valid.
  small_frames_.reserve(small_bytes);
  bool in_run = false;
  for (const auto& frame : in_flight_) {
    if (frame->size() > kCopyFrameBytes) {
      in_flight_buffers_.emplace_back(frame->data(), frame->size());
      in_run = false;
      continue;
    }
    const std::size_t offset = small_frames_.size();
    small_frames_ += *frame;
    if (in_run) {
      const asio::const_buffer run = in_flight_buffers_.back();
      in_flight_buffers_.back() = asio::const_buffer(run.data(), run.size() + frame->size());
    } else {
      in_flight_buffers_.emplace_back(small_frames_.data() + offset, frame->size());
      in_run = true;
    }
  }
  last_write_start_ = Clock::now();
  asio::async_write(socket_, in_flight_buffers_,
                    [self = shared_from_this()](error_code ec, std::size_t n) { self->on_write(ec, n); });
}

void Session::on_write(error_code ec, std::size_t bytes) {
  if (ec) {
    close_now("write error: " + ec.message());
    return;
  }
  last_send_ = Clock::now();
  state_->counters().bytes_out.fetch_add(bytes, std::memory_order_relaxed);
  {
    std::lock_guard lock(queue_mutex_);
    queued_bytes_ -= bytes;
  }
  do_write();
}

// ---- closing ----------------------------------------------------------------

void Session::shutdown(pb::ErrorCode code, std::string reason) {
  asio::post(socket_.get_executor(), [self = shared_from_this(), code, reason = std::move(reason)] {
    if (!self->closed_) self->fatal(code, reason);
  });
}

void Session::fatal(pb::ErrorCode code, const std::string& reason) {
  if (closed_ || close_reason_.size()) return;
  state_->counters().protocol_errors.fetch_add(1, std::memory_order_relaxed);
  spdlog::warn("event=protocol_error peer={} avatar={} code={} fatal=true reason=\"{}\"", peer_, avatar_,
               pb::ErrorCode_Name(code), reason);
  close_reason_ = reason;
  pb::Envelope envelope;
  envelope.mutable_error()->set_code(code);
  envelope.mutable_error()->set_message(reason);
  envelope.mutable_error()->set_fatal(true);
  {
    std::lock_guard lock(queue_mutex_);
    closing_ = true;
    streaming_ = false;
  }
  enqueue(std::make_shared<const std::string>(wire::encode_frame(envelope)), true);
  // The others learn at once; the socket closes when the Error is flushed or
  // the linger time is over, whichever comes first.
  state_->leave(this, reason);
  linger_timer_.expires_after(config_.close_linger);
  linger_timer_.async_wait([self = shared_from_this()](error_code wait_ec) {
    if (!wait_ec) self->close_now(self->close_reason_);
  });
}

void Session::close_now(const std::string& reason) {
  if (closed_) return;
  closed_ = true;
  closing_ = true;
  state_->leave(this, reason);
  state_->remove_session(this);
  handshake_timer_.cancel();
  tick_timer_.cancel();
  linger_timer_.cancel();
  coalesce_timer_.cancel();
  error_code ec;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  socket_.close(ec);
  spdlog::info("event=close peer={} avatar={} reason=\"{}\"", peer_, avatar_, reason);
}

// ---- timers -----------------------------------------------------------------

void Session::arm_tick() {
  auto period = std::min(config_.heartbeat_interval, config_.idle_timeout / 2);
  period = std::max(period, std::chrono::milliseconds(5));
  tick_timer_.expires_after(period);
  tick_timer_.async_wait([self = shared_from_this()](error_code ec) {
    if (!ec) self->on_tick();
  });
}

void Session::on_tick() {
  if (closed_ || closing_) return;
  const auto now = Clock::now();
  if (now - last_receive_ > config_.idle_timeout) {
    fatal(pb::ERROR_IDLE_TIMEOUT, "idle timeout: nothing received for " +
                                      std::to_string(config_.idle_timeout.count()) + " ms");
    return;
  }
  if (phase_ != Phase::kAwaitHello && now - last_send_ >= config_.heartbeat_interval) {
    pb::Envelope ping;
    ping.mutable_ping()->set_client_time_us(state_->now_us());
    send(ping);
  }
  arm_tick();
}

}  // namespace interpose::server
